//! Validation of a chassis description: every problem, each with its key path.

use super::{Side, Tyre, bogie_mechanism, front_mechanism, inertials, rear_mechanism, total_mass};
use crate::description::{ChassisDescription, MassProps, WaistAxis};
use crate::error::Problem;

/// The mounting triangle must stay this far from folding flat over the swing range.
const MIN_INCLUDED_ANGLE_DEG: f64 = 5.0;
/// Body masses must add up to the full load within this.
const MASS_TOLERANCE_KG: f64 = 0.5;

/// The largest magnitude of any number in a description, in its SI unit. The largest real
/// values are the oil's and the lines' bulk moduli, about 1.5e9 Pa; a value far beyond is a slip
/// of the exponent (`1e308` for `0.308`), and would reach the physics engine as an infinity.
const MAX_MAGNITUDE: f64 = 1e12;

#[derive(Default)]
struct Checker {
    problems: Vec<Problem>,
}

impl Checker {
    fn fail(&mut self, key: impl Into<String>, message: impl Into<String>) {
        self.problems.push(Problem {
            key: key.into(),
            message: message.into(),
        });
    }

    fn finite(&mut self, key: &str, v: f64) -> bool {
        if !v.is_finite() {
            self.fail(key, format!("must be a finite number, found {v}"));
            false
        } else if v.abs() > MAX_MAGNITUDE {
            self.fail(
                key,
                format!("{v:e} is no size of this machine (every value is below {MAX_MAGNITUDE:e} in SI units)"),
            );
            false
        } else {
            true
        }
    }

    fn positive(&mut self, key: &str, v: f64) {
        if self.finite(key, v) && v <= 0.0 {
            self.fail(key, format!("must be positive, found {v}"));
        }
    }

    fn non_negative(&mut self, key: &str, v: f64) {
        if self.finite(key, v) && v < 0.0 {
            self.fail(key, format!("must not be negative, found {v}"));
        }
    }

    fn finite_all(&mut self, key: &str, v: &[f64]) {
        for (i, x) in v.iter().enumerate() {
            self.finite(&format!("{key}[{i}]"), *x);
        }
    }

    fn range(&mut self, key: &str, min: f64, max: f64, lo: f64, hi: f64) {
        let (kmin, kmax) = (format!("{key}_min_deg"), format!("{key}_max_deg"));
        if !(self.finite(&kmin, min) & self.finite(&kmax, max)) {
            return;
        }
        if min >= max {
            self.fail(
                &kmin,
                format!("must be less than {kmax} = {max}, found {min}"),
            );
        }
        if min < lo || max > hi {
            self.fail(
                key.to_string() + "_min_deg/_max_deg",
                format!("swing range {min}..{max}° must lie within {lo}..{hi}°"),
            );
        }
    }

    fn inertial(&mut self, key: &str, m: &MassProps) {
        self.positive(&format!("{key}.mass_kg"), m.mass_kg);
        self.finite_all(&format!("{key}.cm_m"), &m.cm_m);
        let k = format!("{key}.inertia_kg_m2");
        for (i, v) in m.inertia_kg_m2.iter().enumerate() {
            self.positive(&format!("{k}[{i}]"), *v);
        }
        principal_moments(self, &k, m.inertia_kg_m2);
    }
}

/// Principal moments of a real body satisfy the triangle inequality.
fn principal_moments(c: &mut Checker, key: &str, i: [f64; 3]) {
    let [a, b, d] = i;
    let slack = 1e-9 * (a + b + d);
    if a + b + slack < d || a + d + slack < b || b + d + slack < a {
        c.fail(
            key,
            format!("{i:?} violates the triangle inequality no real body can break"),
        );
    }
}

fn waist_axis(c: &mut Checker, key: &str, axis: &WaistAxis) {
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

fn waist_range(c: &mut Checker, key: &str, min: f64, max: f64) {
    let ok = c.finite(&format!("{key}.min_deg"), min) & c.finite(&format!("{key}.max_deg"), max);
    if ok && !(min < 0.0 && 0.0 < max && min >= -90.0 && max <= 90.0) {
        c.fail(
            key,
            format!("limits {min}..{max}° must contain 0 strictly and lie within -90..90°"),
        );
    }
}

/// Every problem with a description, in file order. Empty when it is valid.
pub fn problems(d: &ChassisDescription) -> Vec<Problem> {
    let mut c = Checker::default();
    if d.name.trim().is_empty() {
        c.fail("name", "must not be empty");
    }
    let g = &d.geometry;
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

    let w = &d.wheel;
    c.positive("wheel.radius_m", w.radius_m);
    c.positive("wheel.width_m", w.width_m);
    c.positive("wheel.mass_kg", w.mass_kg);
    for (i, v) in w.inertia_kg_m2.iter().enumerate() {
        c.positive(&format!("wheel.inertia_kg_m2[{i}]"), *v);
    }
    principal_moments(&mut c, "wheel.inertia_kg_m2", w.inertia_kg_m2);
    c.positive("wheel.friction", w.friction);
    c.positive("wheel.radial_stiffness_n_m", w.radial_stiffness_n_m);
    c.non_negative("wheel.radial_damping_n_s_m", w.radial_damping_n_s_m);
    c.positive("wheel.radial_travel_m", w.radial_travel_m);
    c.positive("wheel.brake_torque_n_m", w.brake_torque_n_m);

    for (key, m) in inertials(d) {
        c.inertial(key, m);
    }
    for (key, f) in [
        ("rear_frame", &d.rear_frame),
        ("front_frame", &d.front_frame),
    ] {
        c.finite_all(&format!("{key}.box_center_m"), &f.box_center_m);
        for (i, v) in f.box_half_extents_m.iter().enumerate() {
            c.positive(&format!("{key}.box_half_extents_m[{i}]"), *v);
        }
    }

    waist_axis(&mut c, "waist.yaw", &d.waist.yaw);
    waist_axis(&mut c, "waist.pitch", &d.waist.pitch);
    waist_axis(&mut c, "waist.roll", &d.waist.roll);

    c.positive("rear_leg.length_m", d.rear_leg.length_m);
    c.range(
        "rear_leg.swing",
        d.rear_leg.swing_min_deg,
        d.rear_leg.swing_max_deg,
        0.0,
        90.0,
    );
    c.positive("front_leg.length_m", d.front_leg.length_m);
    c.range(
        "front_leg.swing",
        d.front_leg.swing_min_deg,
        d.front_leg.swing_max_deg,
        0.0,
        90.0,
    );
    c.positive("bogie.arm_length_m", d.bogie.arm_length_m);
    if c.finite("bogie.arm_angle_deg", d.bogie.arm_angle_deg)
        && !(0.0 < d.bogie.arm_angle_deg && d.bogie.arm_angle_deg < 180.0)
    {
        c.fail(
            "bogie.arm_angle_deg",
            "must lie strictly between 0 and 180°",
        );
    }
    c.range(
        "bogie.swing",
        d.bogie.swing_min_deg,
        d.bogie.swing_max_deg,
        0.0,
        180.0,
    );

    let h = &d.hydraulics;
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

    let dr = &d.drive;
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

    for (key, mount) in [
        ("rear_leg.cylinder", &d.rear_leg.cylinder),
        ("front_leg.cylinder", &d.front_leg.cylinder),
        ("bogie.cylinder", &d.bogie.cylinder),
    ] {
        c.finite_all(&format!("{key}.base_m"), &mount.base_m);
        c.finite_all(&format!("{key}.rod_end_m"), &mount.rod_end_m);
    }
    c.positive("full_load_mass_kg", d.full_load_mass_kg);

    tyres(&mut c, d);

    // The mechanisms only make sense once their inputs are sane.
    if c.problems.is_empty() {
        mechanisms(&mut c, d);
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
    c.problems
}

fn tyres(c: &mut Checker, d: &ChassisDescription) {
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

fn mechanisms(c: &mut Checker, d: &ChassisDescription) {
    let min_angle = MIN_INCLUDED_ANGLE_DEG.to_radians();
    for (key, m) in [
        ("rear_leg.cylinder", rear_mechanism(d)),
        ("front_leg.cylinder", front_mechanism(d)),
        ("bogie.cylinder", bogie_mechanism(d)),
    ] {
        for p in m.problems(min_angle) {
            c.fail(key, p);
        }
        let (lo, hi) = m.stroke_limits();
        let stroke = hi - lo;
        if lo - stroke < d.hydraulics.min_dead_length_m - 1e-9 {
            c.fail(
                key,
                format!(
                    "the swing range needs a stroke of {stroke:.3} m from a retracted length of \
                     {lo:.3} m, leaving {:.3} m for gland and piston, less than \
                     hydraulics.min_dead_length_m = {}",
                    lo - stroke,
                    d.hydraulics.min_dead_length_m
                ),
            );
        }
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
