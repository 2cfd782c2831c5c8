//! Validation of a chassis description: every problem, each with its key path. [`problems`]
//! is a list of named checks, one per part of the description, in file order.

use super::{Side, Tyre, bogie_mechanism, front_mechanism, inertials, rear_mechanism, total_mass};
use crate::check::Checks;
use crate::description::{
    ChassisDescription, Drive, FrameBody, Geometry, Hydraulics, MassProps, Waist, WaistAxis, Wheel,
};
use crate::error::Problem;

/// The mounting triangle must stay this far from folding flat over the swing range.
const MIN_INCLUDED_ANGLE_DEG: f64 = 5.0;
/// Body masses must add up to the full load within this.
const MASS_TOLERANCE_KG: f64 = 0.5;
/// The length servo with the valve's lag, `τ·s² + s + K`, is overdamped while `K·τ` is at most
/// this: a length target is then approached without overshoot.
const MAX_SERVO_GAIN_TIMES_LAG: f64 = 0.25;

/// Every problem with a description, in file order. Empty when it is valid.
pub fn problems(d: &ChassisDescription) -> Vec<Problem> {
    let mut c = Checks::new();
    name(&mut c, d);
    geometry(&mut c, &d.geometry);
    wheel(&mut c, &d.wheel);
    bodies(&mut c, d);
    waist(&mut c, &d.waist);
    legs(&mut c, d);
    hydraulics(&mut c, &d.hydraulics);
    drive(&mut c, &d.drive);
    nominal_pose(&mut c, d);
    mountings(&mut c, d);
    c.positive("full_load_mass_kg", d.full_load_mass_kg);
    tyres(&mut c, d);
    variation(&mut c, &d.variation);
    // The mechanisms and the masses' sum only make sense once their inputs are sane.
    if c.is_empty() {
        mechanisms(&mut c, d);
        mass_balance(&mut c, d);
    }
    c.into_problems()
}

fn name(c: &mut Checks, d: &ChassisDescription) {
    if d.name.trim().is_empty() {
        c.fail("name", "must not be empty");
    }
}

fn geometry(c: &mut Checks, g: &Geometry) {
    c.positive("geometry.track_m", g.track_m);
    c.positive("geometry.waist_to_front_pivot_m", g.waist_to_front_pivot_m);
    c.finite("geometry.front_pivot_z_m", g.front_pivot_z_m);
    c.finite_all("geometry.rear_pivot_m", &g.rear_pivot_m);
    if g.rear_pivot_m[0] >= 0.0 {
        c.fail(
            "geometry.rear_pivot_m",
            "the rear leg hinge must lie behind the waist (x < 0)",
        );
    }
    c.positive("geometry.leg_plane_half_width_m", g.leg_plane_half_width_m);
    if g.leg_plane_half_width_m > 0.5 * g.track_m {
        c.fail(
            "geometry.leg_plane_half_width_m",
            format!(
                "{} puts the legs outboard of the wheels (half track {})",
                g.leg_plane_half_width_m,
                0.5 * g.track_m
            ),
        );
    }
}

fn wheel(c: &mut Checks, w: &Wheel) {
    c.positive("wheel.radius_m", w.radius_m);
    c.positive("wheel.width_m", w.width_m);
    c.positive("wheel.mass_kg", w.mass_kg);
    for (i, v) in w.inertia_kg_m2.iter().enumerate() {
        c.positive(&format!("wheel.inertia_kg_m2[{i}]"), *v);
    }
    principal_moments(c, "wheel.inertia_kg_m2", w.inertia_kg_m2);
    c.positive("wheel.friction", w.friction);
    c.positive("wheel.radial_stiffness_n_m", w.radial_stiffness_n_m);
    c.non_negative("wheel.radial_damping_n_s_m", w.radial_damping_n_s_m);
    c.positive("wheel.radial_travel_m", w.radial_travel_m);
    c.positive("wheel.brake_torque_n_m", w.brake_torque_n_m);
}

/// Every body's mass properties, then the frames' boxes.
fn bodies(c: &mut Checks, d: &ChassisDescription) {
    for (key, m) in inertials(d) {
        inertial(c, key, m);
    }
    frame_box(c, "rear_frame", &d.rear_frame);
    frame_box(c, "front_frame", &d.front_frame);
}

fn inertial(c: &mut Checks, key: &str, m: &MassProps) {
    c.positive(&format!("{key}.mass_kg"), m.mass_kg);
    c.finite_all(&format!("{key}.cm_m"), &m.cm_m);
    let k = format!("{key}.inertia_kg_m2");
    for (i, v) in m.inertia_kg_m2.iter().enumerate() {
        c.positive(&format!("{k}[{i}]"), *v);
    }
    principal_moments(c, &k, m.inertia_kg_m2);
}

/// Principal moments of a real body satisfy the triangle inequality.
fn principal_moments(c: &mut Checks, key: &str, i: [f64; 3]) {
    let [a, b, d] = i;
    let slack = 1e-9 * (a + b + d);
    if a + b + slack < d || a + d + slack < b || b + d + slack < a {
        c.fail(
            key,
            format!("{i:?} violates the triangle inequality no real body can break"),
        );
    }
}

fn frame_box(c: &mut Checks, key: &str, f: &FrameBody) {
    c.finite_all(&format!("{key}.box_center_m"), &f.box_center_m);
    for (i, v) in f.box_half_extents_m.iter().enumerate() {
        c.positive(&format!("{key}.box_half_extents_m[{i}]"), *v);
    }
}

fn waist(c: &mut Checks, w: &Waist) {
    waist_axis(c, "waist.yaw", &w.yaw);
    waist_axis(c, "waist.pitch", &w.pitch);
    waist_axis(c, "waist.roll", &w.roll);
}

fn waist_axis(c: &mut Checks, key: &str, axis: &WaistAxis) {
    match *axis {
        WaistAxis::Locked => {}
        WaistAxis::Free { min_deg, max_deg } => waist_range(c, key, min_deg, max_deg),
        WaistAxis::Actuated {
            min_deg,
            max_deg,
            max_rate_deg_s,
            max_torque_n_m,
        } => {
            waist_range(c, key, min_deg, max_deg);
            c.positive(&format!("{key}.max_rate_deg_s"), max_rate_deg_s);
            c.positive(&format!("{key}.max_torque_n_m"), max_torque_n_m);
        }
    }
}

fn waist_range(c: &mut Checks, key: &str, min: f64, max: f64) {
    let ok = c.finite(&format!("{key}.min_deg"), min) & c.finite(&format!("{key}.max_deg"), max);
    if ok && !(min < 0.0 && 0.0 < max && min >= -90.0 && max <= 90.0) {
        c.fail(
            key,
            format!("limits {min}..{max}° must contain 0 strictly and lie within -90..90°"),
        );
    }
}

/// The legs' lengths, the bogie's arms and every swing range.
fn legs(c: &mut Checks, d: &ChassisDescription) {
    let (rear, front, bogie) = (&d.rear_leg, &d.front_leg, &d.bogie);
    c.positive("rear_leg.length_m", rear.length_m);
    swing_range(
        c,
        "rear_leg.swing",
        rear.swing_min_deg,
        rear.swing_max_deg,
        90.0,
    );
    c.positive("front_leg.length_m", front.length_m);
    swing_range(
        c,
        "front_leg.swing",
        front.swing_min_deg,
        front.swing_max_deg,
        90.0,
    );
    c.positive("bogie.arm_length_m", bogie.arm_length_m);
    if c.finite("bogie.arm_angle_deg", bogie.arm_angle_deg)
        && !(0.0 < bogie.arm_angle_deg && bogie.arm_angle_deg < 180.0)
    {
        c.fail(
            "bogie.arm_angle_deg",
            "must lie strictly between 0 and 180°",
        );
    }
    swing_range(
        c,
        "bogie.swing",
        bogie.swing_min_deg,
        bogie.swing_max_deg,
        180.0,
    );
}

/// A swing range `key_min_deg..key_max_deg`, ordered and within `0..hi` degrees.
fn swing_range(c: &mut Checks, key: &str, min: f64, max: f64, hi: f64) {
    let (kmin, kmax) = (format!("{key}_min_deg"), format!("{key}_max_deg"));
    if !(c.finite(&kmin, min) & c.finite(&kmax, max)) {
        return;
    }
    if min >= max {
        c.fail(
            &kmin,
            format!("must be less than {kmax} = {max}, found {min}"),
        );
    }
    if min < 0.0 || max > hi {
        c.fail(
            &format!("{key}_min_deg/_max_deg"),
            format!("swing range {min}..{max}° must lie within 0..{hi}°"),
        );
    }
}

/// The cylinders, their supply, their oil and their valves.
fn hydraulics(c: &mut Checks, h: &Hydraulics) {
    c.positive("hydraulics.bore_m", h.bore_m);
    c.positive("hydraulics.rod_m", h.rod_m);
    if h.rod_m >= h.bore_m {
        c.fail(
            "hydraulics.rod_m",
            format!("{} must be smaller than the bore {}", h.rod_m, h.bore_m),
        );
    }
    c.positive("hydraulics.supply_pressure_pa", h.supply_pressure_pa);
    c.positive("hydraulics.pump_flow_l_min", h.pump_flow_l_min);
    c.non_negative("hydraulics.min_dead_length_m", h.min_dead_length_m);
    c.positive("hydraulics.barrel_mass_kg", h.barrel_mass_kg);
    c.positive("hydraulics.rod_mass_kg", h.rod_mass_kg);
    c.non_negative("hydraulics.hinge_armature_kg_m2", h.hinge_armature_kg_m2);
    c.positive("hydraulics.bulk_modulus_pa", h.bulk_modulus_pa);
    c.non_negative("hydraulics.hose_volume_l", h.hose_volume_l);
    c.positive("hydraulics.dead_volume_l", h.dead_volume_l);
    c.non_negative("hydraulics.damping_n_s_m", h.damping_n_s_m);
    valve_and_servo(c, h);
}

/// The valve's lag, the length servo's gain (overdamped together) and the stroke-end cushion.
fn valve_and_servo(c: &mut Checks, h: &Hydraulics) {
    c.non_negative("hydraulics.valve_time_constant_s", h.valve_time_constant_s);
    c.positive("hydraulics.servo_gain_per_s", h.servo_gain_per_s);
    c.non_negative("hydraulics.end_band_m", h.end_band_m);
    let product = h.servo_gain_per_s * h.valve_time_constant_s;
    if product > MAX_SERVO_GAIN_TIMES_LAG {
        c.fail(
            "hydraulics.servo_gain_per_s",
            format!(
                "{} with valve_time_constant_s = {} gives K·τ = {product}, above \
                 {MAX_SERVO_GAIN_TIMES_LAG}: the length servo would overshoot",
                h.servo_gain_per_s, h.valve_time_constant_s
            ),
        );
    }
}

fn drive(c: &mut Checks, dr: &Drive) {
    c.positive(
        "drive.motor_displacement_cc_rev",
        dr.motor_displacement_cc_rev,
    );
    c.positive("drive.relief_pressure_pa", dr.relief_pressure_pa);
    c.positive("drive.line_volume_l", dr.line_volume_l);
    c.positive("drive.bulk_modulus_pa", dr.bulk_modulus_pa);
    c.non_negative("drive.leakage_l_min_mpa", dr.leakage_l_min_mpa);
    c.positive("drive.max_pump_flow_l_min", dr.max_pump_flow_l_min);
    c.non_negative("drive.speed_gain", dr.speed_gain);
    c.non_negative("drive.speed_integral_per_s", dr.speed_integral_per_s);
    c.non_negative("drive.anti_spin_slip", dr.anti_spin_slip);
    c.positive("drive.max_decel_m_s2", dr.max_decel_m_s2);
    c.non_negative("drive.anti_spin_response_s", dr.anti_spin_response_s);
    c.non_negative("drive.brake_response_s", dr.brake_response_s);
    c.non_negative(
        "drive.brake_overspeed_start_m_s",
        dr.brake_overspeed_start_m_s,
    );
    c.positive(
        "drive.brake_overspeed_full_m_s",
        dr.brake_overspeed_full_m_s,
    );
    c.positive("drive.hill_hold_speed_m_s", dr.hill_hold_speed_m_s);
    if dr.brake_overspeed_full_m_s <= dr.brake_overspeed_start_m_s
        && dr.brake_overspeed_full_m_s.is_finite()
    {
        c.fail(
            "drive.brake_overspeed_full_m_s",
            format!(
                "{} must exceed drive.brake_overspeed_start_m_s = {}",
                dr.brake_overspeed_full_m_s, dr.brake_overspeed_start_m_s
            ),
        );
    }
}

/// Every swing of the assembly pose within its leg's range.
fn nominal_pose(c: &mut Checks, d: &ChassisDescription) {
    let p = &d.nominal_pose;
    for (key, v, lo, hi) in [
        (
            "nominal_pose.rear_swing_deg",
            p.rear_swing_deg,
            d.rear_leg.swing_min_deg,
            d.rear_leg.swing_max_deg,
        ),
        (
            "nominal_pose.front_swing_deg",
            p.front_swing_deg,
            d.front_leg.swing_min_deg,
            d.front_leg.swing_max_deg,
        ),
        (
            "nominal_pose.bogie_swing_deg",
            p.bogie_swing_deg,
            d.bogie.swing_min_deg,
            d.bogie.swing_max_deg,
        ),
    ] {
        if c.finite(key, v) && !(lo <= v && v <= hi) {
            c.fail(
                key,
                format!("{v}° lies outside the swing range {lo}..{hi}°"),
            );
        }
    }
}

/// The cylinders' mounting points, finite.
fn mountings(c: &mut Checks, d: &ChassisDescription) {
    for (key, mount) in [
        ("rear_leg.cylinder", &d.rear_leg.cylinder),
        ("front_leg.cylinder", &d.front_leg.cylinder),
        ("bogie.cylinder", &d.bogie.cylinder),
    ] {
        c.finite_all(&format!("{key}.base_m"), &mount.base_m);
        c.finite_all(&format!("{key}.rod_end_m"), &mount.rod_end_m);
    }
}

fn tyres(c: &mut Checks, d: &ChassisDescription) {
    for (key, pair, side) in [
        (
            "tyres.tilt_axis_right",
            d.tyres.tilt_axis_right,
            Side::Right,
        ),
        ("tyres.tilt_axis_left", d.tyres.tilt_axis_left, Side::Left),
    ] {
        if pair.iter().any(|n| !(1..=6).contains(n)) || pair[0] == pair[1] {
            c.fail(key, format!("{pair:?} must name two different tyres 1..6"));
            continue;
        }
        let tyres = pair.map(|n| Tyre::ALL[usize::from(n - 1)]);
        if tyres.iter().any(|t| t.side != side) {
            c.fail(key, format!("{pair:?} must both be {} tyres", side.name()));
        }
        if tyres[0].frame() == tyres[1].frame() {
            c.fail(
                key,
                format!("{pair:?} must join a front-frame and a rear-frame tyre"),
            );
        }
    }
}

/// Each mounting triangle over its swing range, its stroke against the cylinder's dead length,
/// and the cushion against its stroke.
fn mechanisms(c: &mut Checks, d: &ChassisDescription) {
    let min_angle = MIN_INCLUDED_ANGLE_DEG.to_radians();
    let h = &d.hydraulics;
    for (key, m) in [
        ("rear_leg.cylinder", rear_mechanism(d)),
        ("front_leg.cylinder", front_mechanism(d)),
        ("bogie.cylinder", bogie_mechanism(d)),
    ] {
        m.check(c, key, min_angle);
        let (lo, hi) = m.stroke_limits();
        let stroke = hi - lo;
        if lo - stroke < h.min_dead_length_m - 1e-9 {
            c.fail(
                key,
                format!(
                    "the swing range needs a stroke of {stroke:.3} m from a retracted length of \
                     {lo:.3} m, leaving {:.3} m for gland and piston, less than \
                     hydraulics.min_dead_length_m = {}",
                    lo - stroke,
                    h.min_dead_length_m
                ),
            );
        }
        if h.end_band_m >= 0.5 * stroke {
            c.fail(
                "hydraulics.end_band_m",
                format!(
                    "{} m leaves no stroke between the cushions of {key} (a stroke of \
                     {stroke:.3} m): it must be under half of every stroke",
                    h.end_band_m
                ),
            );
        }
    }
}

/// The departure from the description: a machine of this family, not another one.
fn variation(c: &mut Checks, v: &crate::description::Variation) {
    let key = "variation.total_mass_scale";
    let s = v.total_mass_scale;
    if c.finite(key, s) && !(0.5..=1.5).contains(&s) {
        c.fail(
            key,
            format!("{s} is outside 0.5..=1.5 of the described mass"),
        );
    }
    let key = "variation.front_cm_height_offset_m";
    let dz = v.front_cm_height_offset_m;
    if c.finite(key, dz) && dz.abs() > 0.3 {
        c.fail(key, format!("{dz} m is outside ±0.3 m"));
    }
}

/// The bodies' masses add up to the full load.
fn mass_balance(c: &mut Checks, d: &ChassisDescription) {
    let total = total_mass(d);
    // Written so a NaN on either side fails too.
    let agrees = (total - d.full_load_mass_kg).abs() <= MASS_TOLERANCE_KG;
    if !agrees {
        c.fail(
            "full_load_mass_kg",
            format!(
                "{} kg, but the bodies add up to {total:.2} kg (frames, 6 legs, 6 wheels, 6 \
                 cylinders)",
                d.full_load_mass_kg
            ),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::ChassisError;
    use crate::model::{Chassis, DEFAULT_CHASSIS_TOML, LegKind};

    fn desc() -> ChassisDescription {
        toml::from_str(DEFAULT_CHASSIS_TOML).expect("shipped chassis parses")
    }

    /// Apply a mistake and check that validation names the key and that `Chassis` refuses it.
    fn rejects(key: &str, mistake: impl FnOnce(&mut ChassisDescription)) {
        let mut d = desc();
        mistake(&mut d);
        let problems = problems(&d);
        assert!(
            problems.iter().any(|p| p.key.starts_with(key)),
            "expected a problem at {key}, got {problems:?}"
        );
        let err = Chassis::from_description(d, "test.toml").expect_err("invalid");
        let text = err.to_string();
        assert!(text.contains("test.toml") && text.contains(key), "{text}");
    }

    #[test]
    fn the_shipped_chassis_is_valid() {
        assert_eq!(problems(&desc()), vec![]);
    }

    #[test]
    fn every_kind_of_mistake_names_its_key() {
        rejects("name", |d| d.name = " ".into());
        rejects("geometry.track_m", |d| d.geometry.track_m = -1.0);
        rejects("geometry.track_m", |d| d.geometry.track_m = f64::NAN);
        rejects("geometry.rear_pivot_m", |d| {
            d.geometry.rear_pivot_m[0] = 0.2
        });
        rejects("geometry.leg_plane_half_width_m", |d| {
            d.geometry.leg_plane_half_width_m = 0.6
        });
        rejects("wheel.radius_m", |d| d.wheel.radius_m = 0.0);
        rejects("wheel.friction", |d| d.wheel.friction = -0.1);
        rejects("wheel.inertia_kg_m2", |d| {
            d.wheel.inertia_kg_m2 = [0.1, 0.1, 0.5]
        });
        rejects("rear_frame.inertial.mass_kg", |d| {
            d.rear_frame.inertial.mass_kg = 0.0
        });
        rejects("front_frame.inertial.inertia_kg_m2", |d| {
            d.front_frame.inertial.inertia_kg_m2[1] = -3.0
        });
        rejects("bogie.inertial.inertia_kg_m2", |d| {
            d.bogie.inertial.inertia_kg_m2 = [1.0, 0.1, 0.1]
        });
        rejects("front_frame.box_half_extents_m", |d| {
            d.front_frame.box_half_extents_m[2] = 0.0
        });
        rejects("rear_leg.swing_min_deg", |d| {
            d.rear_leg.swing_min_deg = 70.0
        });
        rejects("front_leg.swing", |d| d.front_leg.swing_max_deg = 95.0);
        rejects("bogie.arm_angle_deg", |d| d.bogie.arm_angle_deg = 180.0);
        rejects("waist.yaw", |d| {
            d.waist.yaw = WaistAxis::Actuated {
                min_deg: 5.0,
                max_deg: 30.0,
                max_rate_deg_s: 15.0,
                max_torque_n_m: 1e4,
            }
        });
        rejects("waist.yaw.max_rate_deg_s", |d| {
            d.waist.yaw = WaistAxis::Actuated {
                min_deg: -30.0,
                max_deg: 30.0,
                max_rate_deg_s: 0.0,
                max_torque_n_m: 1e4,
            }
        });
        rejects("waist.roll", |d| {
            d.waist.roll = WaistAxis::Free {
                min_deg: 10.0,
                max_deg: -10.0,
            }
        });
        rejects("hydraulics.rod_m", |d| d.hydraulics.rod_m = 0.09);
        rejects("hydraulics.pump_flow_l_min", |d| {
            d.hydraulics.pump_flow_l_min = 0.0
        });
        rejects("nominal_pose.front_swing_deg", |d| {
            d.nominal_pose.front_swing_deg = 60.0
        });
        rejects("tyres.tilt_axis_right", |d| {
            d.tyres.tilt_axis_right = [2, 2]
        });
        rejects("tyres.tilt_axis_right", |d| {
            d.tyres.tilt_axis_right = [1, 6]
        });
        rejects("tyres.tilt_axis_left", |d| d.tyres.tilt_axis_left = [1, 3]);
        rejects("tyres.tilt_axis_left", |d| d.tyres.tilt_axis_left = [0, 9]);
        rejects("full_load_mass_kg", |d| d.full_load_mass_kg = 1200.0);
        rejects("variation.total_mass_scale", |d| {
            d.variation.total_mass_scale = 2.0
        });
        rejects("variation.total_mass_scale", |d| {
            d.variation.total_mass_scale = f64::NAN
        });
        rejects("variation.front_cm_height_offset_m", |d| {
            d.variation.front_cm_height_offset_m = -0.5
        });
        // A triangle that folds flat inside the swing range: base on the leg's line of swing.
        rejects("rear_leg.cylinder", |d| {
            d.rear_leg.cylinder.base_m = [-0.85, -0.3624]
        });
        // A mounting that shortens the cylinder as the leg swings down.
        rejects("front_leg.cylinder", |d| {
            d.front_leg.cylinder.base_m = [0.30, -0.45]
        });
        // A stroke too long for its retracted length.
        rejects("bogie.cylinder", |d| d.hydraulics.min_dead_length_m = 0.6);
        rejects("hydraulics.valve_time_constant_s", |d| {
            d.hydraulics.valve_time_constant_s = -0.01
        });
        rejects("hydraulics.servo_gain_per_s", |d| {
            d.hydraulics.servo_gain_per_s = 0.0
        });
        // 10 /s with a 30 ms valve: K·τ = 0.3, a servo that overshoots its length target.
        rejects("hydraulics.servo_gain_per_s", |d| {
            d.hydraulics.servo_gain_per_s = 10.0
        });
        // Cushions of 3 cm meet in the middle of the bogie's 51 mm stroke.
        rejects("hydraulics.end_band_m", |d| d.hydraulics.end_band_m = 0.03);
        rejects("hydraulics.end_band_m", |d| {
            d.hydraulics.end_band_m = f64::NAN
        });
    }

    /// A chassis file written before the valve, servo and cushion were keys of its own reads
    /// as the values they had in code, which the shipped file now states.
    #[test]
    fn the_valve_servo_and_cushion_default_to_the_shipped_values() {
        let shipped = desc();
        let h = &shipped.hydraulics;
        assert_eq!(
            [h.valve_time_constant_s, h.servo_gain_per_s, h.end_band_m],
            [0.030, 5.0, 0.005]
        );
        let older = DEFAULT_CHASSIS_TOML
            .replace("valve_time_constant_s = 0.030\n", "")
            .replace("servo_gain_per_s = 5.0\n", "")
            .replace("end_band_m = 0.005\n", "");
        assert!(!older.contains("servo_gain_per_s ="));
        let read: ChassisDescription = toml::from_str(&older).expect("parses");
        assert_eq!(read, shipped);
    }

    #[test]
    fn several_mistakes_are_all_reported() {
        let mut d = desc();
        d.wheel.radius_m = -1.0;
        d.hydraulics.bore_m = 0.0;
        d.rear_leg.length_m = 0.0;
        assert!(problems(&d).len() >= 3);
    }

    fn parse_error(text: &str) -> String {
        match Chassis::from_toml(text, "bad.toml") {
            Err(e @ ChassisError::Parse { .. }) => e.to_string(),
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    #[test]
    fn file_level_mistakes_name_the_file_and_key() {
        let unknown =
            DEFAULT_CHASSIS_TOML.replace("track_m = 1.026", "track_m = 1.026\ntrak = 1.0");
        let e = parse_error(&unknown);
        assert!(
            e.contains("bad.toml") && e.contains("geometry") && e.contains("trak"),
            "{e}"
        );

        let wrong_type = DEFAULT_CHASSIS_TOML.replace("radius_m = 0.26", "radius_m = \"big\"");
        let e = parse_error(&wrong_type);
        assert!(e.contains("wheel.radius_m"), "{e}");

        let missing = DEFAULT_CHASSIS_TOML.replace("width_m = 0.20", "");
        let e = parse_error(&missing);
        assert!(e.contains("wheel") && e.contains("width_m"), "{e}");

        let bad_mode = DEFAULT_CHASSIS_TOML
            .replace("mode = \"locked\"", "mode = \"welded\"")
            .replace("pitch = { mode = \"free\"", "pitch = { mode = \"welded\"");
        let e = parse_error(&bad_mode);
        assert!(e.contains("waist.pitch") && e.contains("welded"), "{e}");

        let e = parse_error("name = \"x\"\n[geometry\n");
        assert!(e.contains("bad.toml") && e.contains("line 2"), "{e}");
    }

    #[test]
    fn a_missing_file_is_an_error_naming_it() {
        let e =
            Chassis::load(std::path::Path::new("/nonexistent/chassis.toml")).expect_err("missing");
        assert!(e.to_string().contains("/nonexistent/chassis.toml"));
    }

    #[test]
    fn table_1_swing_ranges_are_the_stroke_limits() {
        let c = Chassis::default_asset().expect("valid");
        let d = c.description();
        for (kind, lo_deg, hi_deg) in [
            (
                LegKind::Rear,
                d.rear_leg.swing_min_deg,
                d.rear_leg.swing_max_deg,
            ),
            (
                LegKind::Front,
                d.front_leg.swing_min_deg,
                d.front_leg.swing_max_deg,
            ),
            (LegKind::Bogie, d.bogie.swing_min_deg, d.bogie.swing_max_deg),
        ] {
            let m = c.mechanism(kind);
            let (retracted, extended) = m.stroke_limits();
            // Fully retracted is the lowest swing, fully extended the highest.
            let lo = m
                .swing_from_length(retracted)
                .expect("reachable")
                .to_degrees();
            let hi = m
                .swing_from_length(extended)
                .expect("reachable")
                .to_degrees();
            assert!(
                (lo - lo_deg).abs() < 1e-9 && (hi - hi_deg).abs() < 1e-9,
                "{kind:?}: {lo}..{hi}"
            );
            // The paper's measured cylinder lengths fall inside every stroke.
            assert!(
                retracted < 0.585 && 0.618 < extended,
                "{kind:?}: {retracted}..{extended}"
            );
        }
    }
}
