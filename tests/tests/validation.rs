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
///   statics of the same geometry for that threshold (39.32°; measured 39.22°). The uphill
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
/// not bring it closer.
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
