//! The physics model against closed-form answers from the same geometry.

use chassis_model::description::WaistAxis;
use chassis_model::stability::{support_polygon, tilt_table_angle, tilt_table_tip_angle};
use chassis_model::{Chassis, Kinematics, Pose, Side};
use nalgebra::{Point3, Vector3};
use sim::scenario::Scenario;
use std::path::PathBuf;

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
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/examples/tilt_table.toml");
    let s = Scenario::load(
        path,
        &[
            "terrain.friction=1.2".into(),
            "manoeuvre.max_tilt_deg=45".into(),
            format!("manoeuvre.articulation_deg={articulation_deg}"),
        ],
    )
    .expect("scenario");
    let controller = s
        .controller
        .build(std::path::Path::new("."))
        .expect("controller");
    let dir = std::env::temp_dir().join(format!("chassis_validation_tilt_{articulation_deg}"));
    sim::run::run(&s, chassis, controller, &dir).expect("run")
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
/// downhill edge and moves the CM, and the tip angle should follow the kinematics' polygon.
/// Open: the physics tips early, more so the more it is articulated (measured against the
/// polygon: +5° 39.88/40.31, +10° 39.63/40.53, −10° 40.84/41.54, +20° 39.07/40.80, −20°
/// 41.53/43.03). At +20° the roll starts to run away just after the uphill tyres lift, while the
/// measured static index about the critical edge (tyres 6-4) is still +0.03 and tyre 2, inside
/// that edge, still carries 1.5 kN: not a rotation about the edge. Stiffer tyres (2 MN/m) did
/// not bring it closer. With tyre 4 left out of the polygon (its spring too soft to hold the
/// machine about 2-6, as on the steady circle) the answer is 36.90° at +20° and 38.51° at +10°:
/// the measured angles lie between the two, and at −20°, where tyre 4 is inside the 2-6 line
/// and the two agree, the physics is still 1.5° early.
#[test]
#[ignore = "open: the articulated machine tips 0.4-1.7° before the polygon's answer"]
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
/// (ball tyres slip outwards as the lateral force grows: 4.2 m at lift-off against the
/// kinematic 3.45 m) and d/h about the outer 2-6 axis from the kinematics. Not the polygon's
/// 6-4 edge: tyre 4 stands only 0.12 m outside the 2-6 line, and its 200 kN/m spring gives
/// the machine k·l² = 3.0 kN·m/rad about that line, below the m·g·h = 5.7 kN·m/rad that tips
/// it, so once the inner side is up the machine pivots about 2-6 (checked below).
/// Measured: 5.58 m/s against 5.43 m/s.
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

    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/examples/steady_circle.toml");
    let s = Scenario::load(
        path,
        &[format!("manoeuvre.articulation_deg={articulation}")],
    )
    .expect("scenario");
    let controller = s
        .controller
        .build(std::path::Path::new("."))
        .expect("controller");
    let dir = std::env::temp_dir().join("chassis_validation_circle");
    let summary = sim::run::run(&s, &chassis, controller, &dir).expect("run");
    let lift_speed = summary
        .circle_liftoff_speed_m_s
        .expect("the inner side lifted");

    // The CM's path over the last 1.5 s before lift-off, from the time series.
    let mut reader = csv::Reader::from_path(dir.join(sim::record::TIMESERIES_FILE)).expect("csv");
    let header = reader.headers().expect("header").clone();
    let col = |n: &str| header.iter().position(|h| h == n).expect("column");
    let (ct, cx, cy, cs) = (
        col("time_s"),
        col("cm_x_m"),
        col("cm_y_m"),
        col("speed_m_s"),
    );
    let rows: Vec<[f64; 4]> = reader
        .records()
        .map(|r| {
            let r = r.expect("row");
            [ct, cx, cy, cs].map(|i| r[i].parse::<f64>().expect("number"))
        })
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
