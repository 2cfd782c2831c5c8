//! The physics model against closed-form answers from the same geometry.

use chassis_model::description::WaistAxis;
use chassis_model::stability::{support_polygon, tilt_table_angle, tilt_table_tip_angle};
use chassis_model::{Chassis, Kinematics, Pose, Side, Tyre};
use nalgebra::{Point3, Vector3};
use sim::record::Timeseries;
use sim::run::{LogTick, ObserverError, RunObserver, RunStart};

/// The shipped chassis with a rigid waist (pitch and roll locked) and grippy tyres: the
/// machine the tilt table's closed form describes, and one that tips before it slides.
fn rigid_grippy() -> Chassis {
    let mut d = Chassis::default_asset()
        .expect("chassis")
        .description()
        .clone();
    d.waist.pitch = WaistAxis::Locked;
    d.waist.roll = WaistAxis::Locked;
    d.wheel.friction = 1.2;
    Chassis::from_description(d, "rigid waist, friction 1.2").expect("valid")
}

/// tan φ = d/h about the downhill edge, from the kinematics at the nominal pose.
fn analytic_tilt_deg(chassis: &Chassis) -> f64 {
    let config = Kinematics::new(chassis).configuration(&Pose::nominal(chassis));
    let contacts = config.contacts(chassis.wheel_radius(), &Vector3::z());
    let hull = support_polygon(&contacts, &Vector3::z());
    let inside = Point3::from(
        hull.iter()
            .map(|&i| contacts[i].coords)
            .sum::<Vector3<f64>>()
            / hull.len() as f64,
    );
    let [a, b] = chassis.tilt_axis(Side::Right);
    tilt_table_angle(
        &contacts[a.index()],
        &contacts[b.index()],
        &inside,
        &config.whole.cm(),
        &Vector3::z(),
    )
    .to_degrees()
}

/// The tilt table's geometric answer for a pose: the table angle, turning about the machine's
/// long axis with the left side rising, at which gravity's line through the CM leaves the
/// support polygon of the six contacts (the kinematics' rigid geometry).
fn analytic_tip_deg(chassis: &Chassis, articulation_deg: f64) -> f64 {
    let mut pose = Pose::nominal(chassis);
    pose.articulation_rad = articulation_deg.to_radians();
    let config = Kinematics::new(chassis).configuration(&pose);
    let contacts = config.contacts(chassis.wheel_radius(), &Vector3::z());
    tilt_table_tip_angle(&contacts, &config.whole.cm(), &Vector3::z(), &Vector3::x())
        .expect("tips before 90°")
        .to_degrees()
}

/// The statically determinate load of the uphill side of a straight rigid machine on a table
/// at φ: contacts on two lines 2a apart, CM at height h over the centre line, so
/// N_up / W = (a cos φ − h sin φ) / 2a. The angle at which it falls to `fraction`.
fn straight_liftoff_deg(a: f64, h: f64, fraction: f64) -> f64 {
    // a cos φ − h sin φ = R cos(φ + α) with R = √(a² + h²), α = atan(h/a).
    let r = a.hypot(h);
    ((2.0 * a * fraction / r).acos() - (h / a).atan()).to_degrees()
}

/// Run the shipped tilt table (0.25°/s from 30°) on the rigid, grippy machine.
fn tilt_table(chassis: &Chassis, articulation_deg: f64) -> sim::metrics::Summary {
    tilt_table_observed(chassis, articulation_deg, &mut sim::run::NoObserver)
}

/// [`tilt_table`], telling `observer` about every logged step.
fn tilt_table_observed(
    chassis: &Chassis,
    articulation_deg: f64,
    observer: &mut dyn RunObserver,
) -> sim::metrics::Summary {
    let s = chassis_tests::scenario(
        "scenarios/examples/tilt_table.toml",
        &[
            "terrain.friction=1.2".into(),
            "manoeuvre.max_tilt_deg=45".into(),
            format!("manoeuvre.articulation_deg={articulation_deg}"),
        ],
    );
    let controller = s
        .controller
        .build(std::path::Path::new("."))
        .expect("controller");
    let dir = std::env::temp_dir().join(format!("chassis_validation_tilt_{articulation_deg}"));
    sim::run::run_observed(&s, chassis, controller, &dir, observer).expect("run")
}

/// ISO 16333-style tilt table, straight machine. Two readings of the same run:
/// - the table angle at which the CM's line of gravity leaves the loaded contacts' polygon,
///   measured on the physics bodies, against tan φ = d/h from the kinematics (40.04°; measured
///   40.02°: the tyres' deflection rolls the body and lowers the CM, and the two nearly cancel);
/// - the lift-off as the summary defines it (uphill load below 1 % of the weight), against the
///   statics of the same geometry for that threshold (39.32°; measured 39.15°). The uphill
///   load falls linearly to zero at the tip angle, so the 1 % threshold comes 0.7° earlier.
#[test]
fn tilt_table_straight_tips_at_d_over_h() {
    let chassis = rigid_grippy();
    let expected = analytic_tilt_deg(&chassis);
    assert!((expected - 40.04).abs() < 0.05, "analytic {expected}");
    let polygon = analytic_tip_deg(&chassis, 0.0);
    assert!((polygon - expected).abs() < 1e-6, "{polygon} vs {expected}");
    let summary = tilt_table(&chassis, 0.0);
    let tip = summary.tilt_tip_deg.expect("the machine tipped");
    assert!(
        (tip - expected).abs() < 0.5,
        "tipped at {tip}° against d/h {expected}°"
    );
    let config = Kinematics::new(&chassis).configuration(&Pose::nominal(&chassis));
    let contacts = config.contacts(chassis.wheel_radius(), &Vector3::z());
    let h = config.whole.cm().z - contacts[0].z;
    let liftoff_expected = straight_liftoff_deg(chassis.half_track(), h, 0.01);
    let liftoff = summary.tilt_liftoff_deg.expect("the uphill side lifted");
    assert!(
        (liftoff - liftoff_expected).abs() < 0.5,
        "lift-off at {liftoff}° against {liftoff_expected}° for the 1 % threshold"
    );
}

/// The same table with the waist articulated 20° either way: the front frame's yaw skews the
/// downhill edge and moves the CM, and the tip angle should follow the kinematics' polygon. Open,
/// and not for a drifting pose: the rigid polygon is the wrong oracle for this machine on its
/// tyres. Measured on the logged bodies just before the tip: the waist holds its angle to 0.012°
/// (pitch and roll 0), the legs theirs to 0.1°, and the kinematics at those measured joint angles
/// give the nominal polygon's answer to 0.02°. The deformed geometry the physics holds just before
/// the roll runs away (downhill tyres 11-17 mm in, the frames rolled 0.6-1.1° towards the downhill
/// side) lowers it by only 0.15-0.25° (+20°: 40.58°, −20°: 42.87°, +10°: 40.37°). The physics tips
/// at (measured/polygon) +5° 39.88/40.31, +10° 39.63/40.53, −10° 40.83/41.54, +20° 39.07/40.80,
/// −20° 41.52/43.03, each 0.2-0.4° after the last uphill tyre's load reached zero (39.65°, 39.34°,
/// 40.54°, 38.72°, 41.11°): the six-tyre support is indeterminate, the tyres' springs share the
/// load, and on the three downhill tyres alone the machine cannot stand, so it rolls over as soon
/// as the uphill side clears. The next test checks that against the tyres' statics. Left open
/// there: with 2 MN/m tyres at +20° the uphill side still clears at 38.78° (the equal-spring answer
/// does not depend on the stiffness) and the machine tips at 39.35°, 1.45° before the polygon,
/// although tyre 4's k·l² (19 kN·m/rad) would then exceed m·g·h (5.7 kN·m/rad); the legs' and
/// cylinders' own compliance, no longer small beside such tyres, was not measured.
#[test]
#[ignore = "open: on its tyres it tips when the uphill side clears, 0.4-1.7° before the polygon"]
fn tilt_table_articulated_tips_where_the_polygon_says() {
    let chassis = rigid_grippy();
    for articulation in [20.0, -20.0] {
        let expected = analytic_tip_deg(&chassis, articulation);
        let summary = tilt_table(&chassis, articulation);
        let tip = summary.tilt_tip_deg.expect("the machine tipped");
        assert!(
            (tip - expected).abs() < 0.5,
            "{articulation}°: tipped at {tip}° against {expected}°"
        );
    }
}

/// The loads of six equal radial springs under a rigid machine on a table at `phi`, `None` once
/// the loaded ones can no longer hold it (fewer than three, or in a line). The table frame: z its
/// normal, x the axis it turns about, the left side rising. With equal springs and a structure
/// much stiffer than the tyres, the loads are a linear function of the contact position over the
/// loaded tyres, a + b·x + c·y, and their centre of pressure lies where gravity's line through
/// the CM meets the table (friction acts in the table's plane: no moment about its lines). A
/// spring that would pull leaves; one the plane would press into comes back. Stiffness and
/// weight cancel from the answer.
fn spring_bed_loads(contacts: &[Point3<f64>; 6], cm: &Point3<f64>, phi: f64) -> Option<[f64; 6]> {
    let h = cm.z - contacts.iter().map(|c| c.z).sum::<f64>() / 6.0;
    let centre = (cm.x, cm.y - h * phi.tan());
    let mut loaded = [true; 6];
    for _ in 0..24 {
        let mut m = nalgebra::Matrix3::<f64>::zeros();
        for (c, _) in contacts.iter().zip(loaded).filter(|(_, on)| *on) {
            let r = Vector3::new(1.0, c.x, c.y);
            m += r * r.transpose();
        }
        if m.determinant().abs() < 1e-9 {
            return None;
        }
        let abc = m.lu().solve(&Vector3::new(1.0, centre.0, centre.1))?;
        let load = contacts.map(|c| abc[0] + abc[1] * c.x + abc[2] * c.y);
        let pulling = (0..6)
            .filter(|&i| loaded[i] && load[i] < 0.0)
            .min_by(|&a, &b| load[a].total_cmp(&load[b]));
        let pressing = (0..6)
            .filter(|&i| !loaded[i] && load[i] > 1e-12)
            .max_by(|&a, &b| load[a].total_cmp(&load[b]));
        match (pulling, pressing) {
            (Some(i), _) => loaded[i] = false,
            (None, Some(i)) => loaded[i] = true,
            (None, None) => {
                return Some(std::array::from_fn(
                    |i| {
                        if loaded[i] { load[i] } else { 0.0 }
                    },
                ));
            }
        }
    }
    None
}

/// The table angle at which that spring bed has no load left on the uphill tyres 1, 3, 5, for
/// the nominal kinematic pose with the waist at `articulation_deg`.
fn spring_bed_uphill_clear_deg(chassis: &Chassis, articulation_deg: f64) -> f64 {
    let mut pose = Pose::nominal(chassis);
    pose.articulation_rad = articulation_deg.to_radians();
    let config = Kinematics::new(chassis).configuration(&pose);
    let contacts = config.contacts(chassis.wheel_radius(), &Vector3::z());
    let cm = config.whole.cm();
    let uphill = Tyre::ALL.map(|t| t.side == Side::Left);
    let held = |deg: f64| {
        spring_bed_loads(&contacts, &cm, deg.to_radians())
            .is_some_and(|l| (0..6).any(|i| uphill[i] && l[i] > 0.0))
    };
    let (mut lo, mut hi) = (0.0, 80.0);
    assert!(held(lo) && !held(hi));
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if held(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// What a tilt-table run held, logged step by step: the table angle, the tyre loads and the
/// waist angle.
#[derive(Debug)]
struct TiltLog {
    /// (table angle °, loads N, waist yaw rad).
    ticks: Vec<(f64, [f64; 6], f64)>,
}

impl RunObserver for TiltLog {
    fn on_start(&mut self, _: &RunStart<'_>) -> Result<(), ObserverError> {
        Ok(())
    }
    fn on_log_tick(&mut self, tick: &LogTick<'_>) -> Result<(), ObserverError> {
        let s = tick.sample;
        let g = s.gravity_m_s2;
        let table_deg = (-g.dot(&s.ground_normal) / g.norm()).acos().to_degrees();
        self.ticks
            .push((table_deg, s.tyres.map(|t| t.load_n), s.articulation_rad));
        Ok(())
    }
    fn on_finish(&mut self, _: &sim::metrics::Summary) -> Result<(), ObserverError> {
        Ok(())
    }
}

/// The articulated machine on the table is a statically indeterminate six-tyre support, and its
/// tyres (200 kN/m) are what share the load: the kinematics' polygon is the answer only for
/// rigid contacts. With the tyres' statics on the kinematics' nominal geometry (the spring bed
/// above: no free parameter) the uphill side clears at +20° 40.16°, −20° 40.21° (the polygon at
/// +20°: 42.17°; straight, both give d/h; on the uneven machine of forest_6wl_uneven.toml, whose
/// CM stood 0.05 m further back, 38.88° and 41.43°). Then the machine stands on the three
/// downhill tyres 2, 4, 6, nearly in a line: tyre 4's spring gives less about that line than the
/// m·g·h that tips it (checked below, as on the steady circle, whichever side of the line tyre 4
/// is on), and it rolls over as soon as the uphill side is clear. Measured at +20°: the tip at
/// 40.44°; the waist holds its angle to 0.05°.
#[test]
fn tilt_table_articulated_tips_when_the_tyres_clear_the_uphill_side() {
    let chassis = rigid_grippy();
    let straight = spring_bed_uphill_clear_deg(&chassis, 0.0);
    let d_over_h = analytic_tilt_deg(&chassis);
    assert!(
        (straight - d_over_h).abs() < 0.01,
        "straight: the spring bed's {straight}° against d/h {d_over_h}°"
    );
    let k = chassis.description().wheel.radial_stiffness_n_m;
    let weight = chassis.total_mass() * chassis_model::GRAVITY_M_S2;
    for articulation in [20.0, -20.0] {
        let expected = spring_bed_uphill_clear_deg(&chassis, articulation);
        // The oracle's premise: the three downhill tyres cannot hold the machine alone.
        let mut pose = Pose::nominal(&chassis);
        pose.articulation_rad = f64::to_radians(articulation);
        let config = Kinematics::new(&chassis).configuration(&pose);
        let c = config.contacts(chassis.wheel_radius(), &Vector3::z());
        let (p2, p4, p6) = (c[1], c[3], c[5]);
        let u = (p6 - p2).normalize();
        let lever = ((p4 - p2) - u * u.dot(&(p4 - p2))).norm();
        let h = config.whole.cm().z - p2.z;
        assert!(
            k * lever * lever < weight * h,
            "{articulation}°: tyre 4 holds the machine about 2-6 (lever {lever} m)"
        );

        let mut log = TiltLog { ticks: Vec::new() };
        let summary = tilt_table_observed(&chassis, articulation, &mut log);
        let tip = summary.tilt_tip_deg.expect("the machine tipped");
        let before_tip = || log.ticks.iter().take_while(|t| t.0 < tip);
        let drift = before_tip()
            .map(|t| (t.2.to_degrees() - articulation).abs())
            .fold(0.0, f64::max);
        assert!(drift < 0.05, "{articulation}°: the waist moved {drift}°");
        let cleared = before_tip()
            .find(|t| {
                t.0 > 30.05
                    && Tyre::ALL
                        .iter()
                        .all(|y| y.side != Side::Left || t.1[y.index()] < 0.001 * weight)
            })
            .map(|t| t.0)
            .expect("the uphill side cleared before the tip");
        assert!(
            (cleared - expected).abs() < 0.5,
            "{articulation}°: the uphill side cleared at {cleared}° against the tyres' statics {expected}°"
        );
        assert!(
            (tip - expected).abs() < 0.5,
            "{articulation}°: tipped at {tip}° against the tyres' statics {expected}°"
        );
    }
}

/// A circle through points in the plane (Kåsa's least squares): centre and radius.
fn fit_circle(points: &[(f64, f64)]) -> (f64, f64, f64) {
    // Minimise Σ (x² + y² + D x + E y + F)²: a 3×3 linear system.
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut rhs = Vector3::<f64>::zeros();
    for &(x, y) in points {
        let row = Vector3::new(x, y, 1.0);
        m += row * row.transpose();
        rhs += row * -(x * x + y * y);
    }
    let sol = m.lu().solve(&rhs).expect("points not on a line");
    let (cx, cy) = (-sol[0] / 2.0, -sol[1] / 2.0);
    (cx, cy, (cx * cx + cy * cy - sol[2]).sqrt())
}

/// ISO 4138-style steady circle on level ground, waist 25° left, speed ramped at 0.05 m/s²:
/// the inner side lifts where v² = g·r·d/h says, with r the radius the CM actually runs on
/// (ball tyres slip outwards as the lateral force grows: 4.1 m at lift-off against the
/// kinematic 3.45 m) and d/h about the outer 2-6 axis from the kinematics. Not the polygon's
/// 6-4 edge: tyre 4 stands only 0.12 m outside the 2-6 line, and its 200 kN/m spring gives
/// the machine k·l² = 3.0 kN·m/rad about that line, below the m·g·h = 5.7 kN·m/rad that tips
/// it, so once the inner side is up the machine pivots about 2-6 (checked below).
/// Measured: the CM at 5.64 m/s on a 4.11 m circle against 5.52 m/s.
#[test]
fn steady_circle_lift_off_matches_g_r_d_over_h() {
    let chassis = rigid_grippy();
    let articulation: f64 = 25.0;
    // d/h about the outer (right) axis 2-6 under gravity, and the middle tyre's lever.
    let mut pose = Pose::nominal(&chassis);
    pose.articulation_rad = articulation.to_radians();
    let config = Kinematics::new(&chassis).configuration(&pose);
    let contacts = config.contacts(chassis.wheel_radius(), &Vector3::z());
    let [a, b] = chassis.tilt_axis(Side::Right);
    let (p, q) = (contacts[a.index()], contacts[b.index()]);
    let inside = Point3::from(contacts.iter().map(|c| c.coords).sum::<Vector3<f64>>() / 6.0);
    let cm = config.whole.cm();
    let edge = chassis_model::stability::edge_stability(&p, &q, &inside, &cm, &-Vector3::z());
    let middle = contacts[chassis_model::Tyre::ALL[3].index()];
    let u = (q - p).normalize();
    let lever = ((middle - p) - u * u.dot(&(middle - p))).norm();
    let w = chassis.description().wheel.radial_stiffness_n_m;
    let tipping = chassis.total_mass() * chassis_model::GRAVITY_M_S2 * edge.h_m;
    assert!(
        w * lever * lever < tipping,
        "tyre 4 holds the machine about 2-6 ({} vs {tipping} N·m/rad, lever {lever} m): the oracle must be the polygon",
        w * lever * lever
    );

    let s = chassis_tests::scenario(
        "scenarios/examples/steady_circle.toml",
        &[format!("manoeuvre.articulation_deg={articulation}")],
    );
    let dir = std::env::temp_dir().join("chassis_validation_circle");
    let summary = chassis_tests::run(&s, &chassis, &dir);
    let lift_speed = summary
        .circle_liftoff_speed_m_s
        .expect("the inner side lifted");

    // The CM's path over the last 1.5 s before lift-off, from the time series.
    let series = Timeseries::read_columns(
        &dir.join(sim::record::TIMESERIES_FILE),
        &["time_s", "cm_x_m", "cm_y_m", "speed_m_s"],
    )
    .expect("the time series");
    let rows: Vec<[f64; 4]> = series
        .rows
        .iter()
        .map(|r| [r[0], r[1], r[2], r[3]])
        .collect();
    let lift = rows
        .iter()
        .position(|r| r[3] >= lift_speed)
        .expect("the lift-off row");
    let t_lift = rows[lift][0];
    let window: Vec<&[f64; 4]> = rows[..=lift]
        .iter()
        .filter(|r| r[0] > t_lift - 1.5)
        .collect();
    let (x0, y0, radius) = fit_circle(&window.iter().map(|r| (r[1], r[2])).collect::<Vec<_>>());
    // The CM's own speed: its angular rate about the fitted centre times the radius.
    let angle = |r: &[f64; 4]| (r[2] - y0).atan2(r[1] - x0);
    let (first, last) = (window[window.len() - 11], window[window.len() - 1]);
    let mut turned = angle(last) - angle(first);
    if turned.abs() > std::f64::consts::PI {
        turned -= turned.signum() * 2.0 * std::f64::consts::PI;
    }
    let cm_speed = turned.abs() / (last[0] - first[0]) * radius;
    let expected = (chassis_model::GRAVITY_M_S2 * radius * edge.d_m / edge.h_m).sqrt();
    assert!(
        (cm_speed - expected).abs() < 0.05 * expected,
        "lift-off with the CM at {cm_speed} m/s on a {radius} m circle against {expected} m/s"
    );
}
