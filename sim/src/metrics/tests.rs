//! Oracles for the metrics: a box-shaped machine on a tilted plane, lateral acceleration on
//! level ground, load transfer, the collapsed support polygon and the summary's bookkeeping.

use super::*;
use crate::hydraulics::Saturation;

const G: f64 = 9.81;
/// Half track, wheelbase half-length and CM height of the box.
const A: f64 = 0.513;
const L: f64 = 0.8;
const H: f64 = 0.6;

pub(crate) fn config() -> MetricsConfig {
    let chassis = Chassis::default_asset().expect("the shipped chassis is valid");
    // The `[rollover]` defaults: 50 N, 0.05 s, 45°.
    let c = MetricsConfig::new(&chassis, 50.0, 0.05, 45.0);
    assert_eq!(c.tilt_axis(Side::Right).map(|t| t.number), [2, 6]);
    c
}

/// Ground coordinates of the six contacts: tyre 1 left front .. 6 right rear.
fn box_contacts() -> [Point3<f64>; 6] {
    [(L, A), (L, -A), (0.0, A), (0.0, -A), (-L, A), (-L, -A)].map(|(x, y)| Point3::new(x, y, 0.0))
}

/// The box standing on a plane tilted by `slope_rad` about x, rising to the left, every group
/// accelerating at `accel` (world), loads `load_n`.
pub(crate) fn box_sample(slope_rad: f64, accel: Vector3<f64>, load_n: [f64; 6]) -> Sample {
    let world_from_ground = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), slope_rad);
    let to_world = |p: Point3<f64>| world_from_ground * p;
    let contacts = box_contacts().map(to_world);
    let group = |mass_kg: f64, x: f64| GroupSample {
        mass_kg,
        cm_m: to_world(Point3::new(x, 0.0, H)),
        cm_accel_m_s2: accel,
    };
    let frame = FrameSample {
        world_from_frame: world_from_ground,
        angular_velocity_rad_s: Vector3::zeros(),
    };
    let cylinder = CylinderSample {
        length_m: 0.6,
        rate_m_s: 0.0,
        force_n: 1.0e4,
        stop_force_n: 0.0,
        saturation: Saturation::default(),
    };
    Sample {
        time_s: 0.0,
        ground_normal: world_from_ground * Vector3::z(),
        gravity_m_s2: Vector3::new(0.0, 0.0, -G),
        downhill: Side::Right,
        tyres: std::array::from_fn(|i| TyreSample {
            contact_m: contacts[i],
            load_n: load_n[i],
            ground_speed_m_s: 0.0,
            slip_m_s: 0.0,
        }),
        whole: group(960.0, 0.0),
        front: group(560.0, 0.4),
        rear: group(400.0, -0.5),
        front_frame: frame,
        rear_frame: frame,
        speed_m_s: 0.0,
        sideslip_m_s: 0.0,
        articulation_rad: 0.0,
        cylinders: [cylinder; 6],
        body_ground_contact: None,
    }
}

pub(crate) const EVEN: [f64; 6] = [1570.0; 6];

#[test]
fn index_on_a_30_degree_slope_is_tan_of_the_difference() {
    let slope = 30f64.to_radians();
    let m = evaluate(&config(), &box_sample(slope, Vector3::zeros(), EVEN));
    let expected = ((A / H).atan() - slope).tan();
    for (name, e) in [
        ("whole", m.index_whole),
        ("front", m.index_front),
        ("rear", m.index_rear),
    ] {
        assert!(
            (e.index - expected).abs() < 1e-12,
            "{name}: {} vs {expected}",
            e.index
        );
    }
    // The downhill edge is the least stable one of the polygon; tyre 4 lies on it.
    let p = m.polygon.expect("six loaded contacts");
    assert!((p.edge.index - expected).abs() < 1e-12);
    let mut edge = [p.from.number, p.to.number];
    edge.sort();
    assert_eq!(edge, [2, 6]);
    assert_eq!(p.loaded, 6);
    // Lying on the slope: no roll, no pitch relative to it.
    assert!(m.front.roll_rad.abs() < 1e-12 && m.rear.pitch_rad.abs() < 1e-12);
}

#[test]
fn lateral_acceleration_of_g_d_over_h_on_level_ground_is_critical() {
    // Turning left: the CM accelerates towards +y and the effective force leans to the right,
    // towards the axis through tyres 2 and 6.
    let accel = Vector3::new(0.0, G * A / H, 0.0);
    let m = evaluate(&config(), &box_sample(0.0, accel, EVEN));
    assert!(m.index_whole.index.abs() < 1e-12, "{}", m.index_whole.index);
    assert!(m.index_front.index.abs() < 1e-12);
    let p = m.polygon.expect("six loaded contacts");
    assert!(p.edge.index.abs() < 1e-12);
}

#[test]
fn load_transfer_ratio_is_plus_minus_one_when_one_side_carries_all() {
    let right_only = [0.0, 3000.0, 0.0, 3000.0, 0.0, 3400.0];
    let m = evaluate(&config(), &box_sample(0.0, Vector3::zeros(), right_only));
    assert_eq!(
        (m.ltr, m.ltr_front, m.ltr_rear),
        (Some(1.0), Some(1.0), Some(1.0))
    );
    let left_only = [3000.0, 0.0, 3000.0, 0.0, 3400.0, 0.0];
    let m = evaluate(&config(), &box_sample(0.0, Vector3::zeros(), left_only));
    assert_eq!(
        (m.ltr, m.ltr_front, m.ltr_rear),
        (Some(-1.0), Some(-1.0), Some(-1.0))
    );
    let m = evaluate(&config(), &box_sample(0.0, Vector3::zeros(), EVEN));
    assert_eq!(m.ltr, Some(0.0));
    let m = evaluate(&config(), &box_sample(0.0, Vector3::zeros(), [0.0; 6]));
    assert_eq!(m.ltr, None);
}

#[test]
fn polygon_uses_only_the_loaded_contacts() {
    let slope = 30f64.to_radians();
    // The rear wheels are in the air: the polygon is the front four's rectangle.
    let loads = [2400.0, 2400.0, 2400.0, 2400.0, 0.0, 20.0];
    let m = evaluate(&config(), &box_sample(slope, Vector3::zeros(), loads));
    let p = m.polygon.expect("four loaded contacts");
    assert_eq!(p.loaded, 4);
    assert!(p.from.number <= 4 && p.to.number <= 4);
    assert_eq!(m.unloaded, [false, false, false, false, true, true]);
    // The CM (x = 0) is over the rear edge 3–4 of that rectangle: index 0.
    assert!(p.edge.index.abs() < 1e-12, "{p:?}");
}

#[test]
fn a_collapsed_polygon_falls_back_to_the_line_and_then_to_none() {
    let slope = 30f64.to_radians();
    // Only the downhill tyres 2 and 6 carry load (4 lies between them): the line 2–6, with
    // inside towards the six contacts' centroid, is the tilt axis itself.
    let loads = [0.0, 4700.0, 0.0, 0.0, 0.0, 4700.0];
    let m = evaluate(&config(), &box_sample(slope, Vector3::zeros(), loads));
    let p = m.polygon.expect("two loaded contacts make a line");
    assert_eq!(p.loaded, 2);
    assert!((p.edge.index - m.index_whole.index).abs() < 1e-12);
    let one = [0.0, 9400.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(
        evaluate(&config(), &box_sample(slope, Vector3::zeros(), one)).polygon,
        None
    );
}

#[test]
fn rollover_and_liftoff_through_the_state() {
    let c = config();
    let mut state = MetricsState::new(&c);
    let mut rolled = None;
    let mut liftoffs = Vec::new();
    for k in 0..200_u32 {
        let t = f64::from(k) * 0.01;
        let mut loads = EVEN;
        if t >= 0.5 {
            loads[0] = 0.0;
        }
        let mut s = box_sample(30f64.to_radians(), Vector3::zeros(), loads);
        s.time_s = t;
        // The front frame rolls over from 1.0 s at 100°/s, relative to the slope; it passes
        // 45° between the steps at 1.44 and 1.45 s.
        let roll = (100.0 * (t - 1.0) + 0.5).max(0.0).to_radians();
        s.front_frame.world_from_frame *= UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll);
        // The tumbling after the rollover loads a cylinder far beyond its working load and
        // throws the waist against its stops: no maximum may come from there.
        s.cylinders[2].force_n = if t > 1.45 { 9.0e4 } else { 1.0e4 + t };
        s.articulation_rad = if t > 1.45 { 0.6 } else { 0.1 * t };
        let report = state.step(&c, &s);
        liftoffs.extend(report.liftoffs);
        if let Some(r) = report.rollover {
            assert!(rolled.is_none(), "reported once");
            rolled = Some(r);
        }
    }
    let r = rolled.expect("the front frame passed 45°");
    assert_eq!(r.cause.code(), "roll_limit:front_frame");
    assert!((r.time_s - 1.45).abs() < 1e-9, "{}", r.time_s);
    assert_eq!(liftoffs.len(), 1);
    let summary = state.summary();
    assert_eq!(summary.first_liftoff_s, Some(0.5));
    assert_eq!(summary.first_liftoff_tyre, Some(1));
    assert!(summary.rollover);
    assert_eq!(summary.rollover_time_s, Some(r.time_s));
    assert_eq!(summary.steps, 200);
    assert_eq!(summary.wheel_unloaded_fraction, Some(0.75));
    // Every extreme stops at the step the rollover was detected on.
    assert_eq!(summary.max_cylinder_force_n, Some(1.0e4 + 1.45));
    let art = summary.max_abs_articulation_deg.expect("articulation");
    assert!((art - 0.145_f64.to_degrees()).abs() < 1e-9, "{art}");
    state.reset(&c);
    assert_eq!(state.summary().steps, 0);
    assert!(state.rollover().is_none());
}

#[test]
fn summary_keeps_the_first_minimum_with_its_time() {
    let c = config();
    let mut summary = Summary::new();
    let base = evaluate(&c, &box_sample(0.0, Vector3::zeros(), EVEN));
    let rows = [
        (0.0, 0.9, 0.8, 0.7, 0.6, Some(0.1), 1.0e4),
        (0.1, 0.2, 0.9, 0.9, f64::INFINITY, Some(-0.4), -3.0e4),
        (0.2, 0.5, 0.1, 0.9, 0.3, None, 2.0e4),
        (0.3, 0.2, 0.5, -0.2, 0.3, Some(0.2), 0.0),
    ];
    for (t, whole, front, rear, polygon, ltr, force) in rows {
        let mut m = base.clone();
        m.time_s = t;
        m.index_whole.index = whole;
        m.index_front.index = front;
        m.index_rear.index = rear;
        if let Some(p) = m.polygon.as_mut() {
            p.edge.index = polygon;
        }
        (m.ltr, m.ltr_front, m.ltr_rear) = (ltr, None, None);
        m.cylinders[3].force_n = force;
        m.cylinders[1].saturation = Saturation {
            force: t > 0.15,
            speed: true,
            stroke: false,
        };
        summary.observe(&m, &[], None);
    }
    assert_eq!(
        (summary.min_index, summary.min_index_time_s),
        (Some(0.2), Some(0.1))
    );
    assert_eq!(
        (summary.min_index_front, summary.min_index_front_time_s),
        (Some(0.1), Some(0.2))
    );
    assert_eq!(
        (summary.min_index_rear, summary.min_index_rear_time_s),
        (Some(-0.2), Some(0.3))
    );
    assert_eq!(
        (summary.min_index_polygon, summary.min_index_polygon_time_s),
        (Some(0.3), Some(0.2))
    );
    assert_eq!(summary.max_abs_ltr, Some(0.4));
    assert_eq!(summary.max_cylinder_force_n, Some(3.0e4));
    let sat = summary
        .saturation_counts
        .get(chassis_model::CylinderId::ALL[1]);
    assert_eq!((sat.force, sat.speed, sat.stroke), (2, 4, 0));
    assert_eq!(
        summary.saturation_counts.rear_left,
        SaturationCount::default()
    );
    assert_eq!(summary.first_liftoff_s, None);
    assert_eq!(summary.wheel_unloaded_fraction, Some(0.0));
    assert_eq!(
        summary.status,
        Status::Failed,
        "unfinished until the caller says so"
    );
    summary.complete();
    assert_eq!(
        (summary.status, summary.failure.as_deref()),
        (Status::Completed, None)
    );
}

/// A machine lifted off its downhill edge and tipping uphill: the CM passes below the 2-6 axis
/// and d/h runs through −∞. Those samples do not make the run's minimum.
#[test]
fn the_minimum_skips_samples_where_the_cm_is_below_the_axis() {
    let c = config();
    let mut summary = Summary::new();
    let base = evaluate(&c, &box_sample(0.0, Vector3::zeros(), EVEN));
    for (t, index, h_m) in [(0.0, 0.4, 0.6), (0.1, 0.3, 0.02), (0.2, -3910.0, -1.0e-4)] {
        let mut m = base.clone();
        m.time_s = t;
        for e in [&mut m.index_whole, &mut m.index_front, &mut m.index_rear] {
            (e.index, e.h_m) = (index, h_m);
        }
        if let Some(p) = m.polygon.as_mut() {
            (p.edge.index, p.edge.h_m) = (index, h_m);
        }
        summary.observe(&m, &[], None);
    }
    for (min, at) in [
        (summary.min_index, summary.min_index_time_s),
        (summary.min_index_front, summary.min_index_front_time_s),
        (summary.min_index_rear, summary.min_index_rear_time_s),
        (summary.min_index_polygon, summary.min_index_polygon_time_s),
    ] {
        assert_eq!((min, at), (Some(0.3), Some(0.1)));
    }
}

#[test]
fn saturation_counts_are_named_and_ordered_as_the_cylinders() {
    let json = serde_json::to_value(SaturationCounts::default()).expect("serialisable");
    let names: Vec<&str> = json
        .as_object()
        .expect("an object")
        .keys()
        .map(String::as_str)
        .collect();
    let expected: Vec<&str> = chassis_model::CylinderId::ALL
        .iter()
        .map(|c| c.name())
        .collect();
    assert_eq!(names, expected);
    let mut counts = SaturationCounts::default();
    for (k, id) in chassis_model::CylinderId::ALL.into_iter().enumerate() {
        counts.get_mut(id).stroke = k as u64;
    }
    for (k, id) in chassis_model::CylinderId::ALL.into_iter().enumerate() {
        assert_eq!(counts.get(id).stroke, k as u64);
    }
}

/// On a 30° slope rising to the left of a machine heading along +x: the heading's angle off
/// the contour is the angle it has turned toward the fall line, whichever way, and the side
/// facing down the slope changes once it has crossed the fall line.
#[test]
fn the_downhill_side_and_the_heading_follow_the_slope_at_each_instant() {
    let slope = 30f64.to_radians();
    let ground = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), slope);
    let n = ground * Vector3::z();
    let g = Vector3::new(0.0, 0.0, -G);
    // Turned by `yaw` in the ground plane from the contour (+x), toward the uphill side (+y).
    let frame = |yaw_deg: f64| {
        ground * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw_deg.to_radians())
    };
    for (yaw, off, downhill) in [
        (0.0, 0.0, Side::Right),
        (45.0, 45.0, Side::Right),
        (80.0, 80.0, Side::Right),
        (100.0, 80.0, Side::Left),
        (180.0, 0.0, Side::Left),
        (-60.0, 60.0, Side::Right),
        (-120.0, 60.0, Side::Left),
    ] {
        let f = frame(yaw);
        let got = heading_off_contour_rad(&f, &g, &n).to_degrees();
        assert!(
            (got - off).abs() < 1e-9,
            "yaw {yaw}: {got}° off the contour"
        );
        assert_eq!(
            downhill_side_now(&f, &g, &n, Side::Right),
            downhill,
            "yaw {yaw}"
        );
    }
    // Facing straight up the fall line no side faces down it; on level ground there is no
    // contour: the scenario's side, and no angle.
    assert_eq!(
        downhill_side_now(&frame(90.0), &g, &n, Side::Right),
        Side::Right
    );
    let level = Vector3::z();
    assert_eq!(
        downhill_side_now(&frame(100.0), &g, &level, Side::Right),
        Side::Right
    );
    assert_eq!(heading_off_contour_rad(&frame(30.0), &g, &level), 0.0);
}

/// The paper's index counts while the heading is within 45° of the contour; past it the
/// polygon's least edge goes on being taken, and the moment it left is kept.
#[test]
fn the_paper_index_is_taken_on_the_contour_and_the_polygon_over_the_whole_run() {
    let mut summary = Summary::new();
    let base = evaluate(&config(), &box_sample(0.0, Vector3::zeros(), EVEN));
    // (time, heading off the contour in degrees, whole-machine index, polygon index)
    for (t, off, whole, polygon) in [
        (0.0, 0.0, 0.3, 0.3),
        (0.1, 30.0, 0.2, 0.25),
        (0.2, 50.0, -0.5, 0.1),
        (0.3, 20.0, -0.6, -0.1),
    ] {
        let mut m = base.clone();
        m.time_s = t;
        m.heading_off_contour_rad = f64::to_radians(off);
        m.index_whole.index = whole;
        if let Some(p) = m.polygon.as_mut() {
            p.edge.index = polygon;
        }
        summary.observe(&m, &[], None);
    }
    assert_eq!(summary.off_contour_time_s, Some(0.2));
    assert_eq!(
        (summary.min_index, summary.min_index_time_s),
        (Some(0.2), Some(0.1))
    );
    assert_eq!(
        (summary.min_index_polygon, summary.min_index_polygon_time_s),
        (Some(-0.1), Some(0.3))
    );
}
