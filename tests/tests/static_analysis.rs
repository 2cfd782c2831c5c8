//! The paper's section 3 analysis for the shipped chassis, checked against closed forms built
//! from the same geometry: the rigid side-slope index, the level-ground turning bound and the
//! articulated steering radii.

use chassis_model::steering::{
    AxleDistances, SideSlope, TurnDirection, front_turn_radius, static_analysis,
};
use chassis_model::{Chassis, Kinematics, Pose, Side};

fn chassis() -> Chassis {
    Chassis::default_asset().expect("shipped chassis")
}

/// Half track and CM height of the straight machine at its nominal pose.
fn a_and_h(c: &Chassis) -> (f64, f64) {
    let config = Kinematics::new(c).configuration(&Pose::nominal(c));
    let ground = config.wheel_centres[0].z - c.wheel_radius();
    (c.half_track(), config.whole.cm_m[2] - ground)
}

#[test]
fn straight_on_a_side_slope_the_index_is_tan_of_the_angle_difference() {
    let c = chassis();
    let (a, h) = a_and_h(&c);
    for deg in [0.0_f64, 15.0, 30.0, 40.0] {
        let slope = SideSlope {
            slope_rad: deg.to_radians(),
            uphill: Side::Left,
            gravity_m_s2: 9.81,
        };
        let row = &static_analysis(&c, &slope, TurnDirection::Uphill, &[0.0])[0];
        let expected = ((a / h).atan() - deg.to_radians()).tan();
        assert!(
            (row.index_paper_axis - expected).abs() < 1e-6,
            "{deg}°: {} vs {expected}",
            row.index_paper_axis
        );
        assert!((row.index_polygon_min - expected).abs() < 1e-6);
    }
}

#[test]
fn level_ground_critical_speed_is_the_papers_formula() {
    let c = chassis();
    let slope = SideSlope {
        slope_rad: 0.0,
        uphill: Side::Left,
        gravity_m_s2: 9.81,
    };
    for row in static_analysis(&c, &slope, TurnDirection::Uphill, &[10.0, 25.0, 30.0]) {
        // On level ground the speed at which the 2-6 index reaches zero is sqrt(g·r·d/h) when
        // the CM's centripetal acceleration is normal to the 2-6 axis. It points at the turn
        // centre instead, a few degrees off that normal (θ), so the solved speed is
        // sqrt(g·r·d/(h·cos θ)): never below the formula, and above it by under 1 % while θ
        // stays under 11° (the shipped CM, 0.84 m ahead of the rear axle: 0.14 % at 30°).
        let (v_formula, v_solved) = (
            row.v_level_paper_m_s.expect("turning"),
            row.v_slope_paper_axis_m_s.expect("tips"),
        );
        assert!(
            v_solved >= v_formula * (1.0 - 1e-9) && v_solved < 1.01 * v_formula,
            "{}°: {v_formula} vs {v_solved}",
            row.articulation_deg
        );
    }
}

#[test]
fn the_slope_lowers_the_critical_speed_and_more_articulation_lowers_it_further() {
    let c = chassis();
    let slope = SideSlope {
        slope_rad: 30f64.to_radians(),
        uphill: Side::Left,
        gravity_m_s2: 9.81,
    };
    let rows = static_analysis(&c, &slope, TurnDirection::Uphill, &[10.0, 20.0, 30.0]);
    for w in rows.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        assert!(b.v_slope_polygon_m_s < a.v_slope_polygon_m_s);
        assert!(b.index_paper_axis < a.index_paper_axis);
    }
    for r in &rows {
        assert!(r.v_slope_paper_axis_m_s < r.v_level_paper_m_s);
    }
}

#[test]
fn front_radius_follows_the_articulated_steering_formula() {
    let c = chassis();
    let pose = Pose::nominal(&c);
    let axles = AxleDistances::of(&c, &pose);
    let slope = SideSlope {
        slope_rad: 0.0,
        uphill: Side::Left,
        gravity_m_s2: 9.81,
    };
    let row = &static_analysis(&c, &slope, TurnDirection::Uphill, &[30.0])[0];
    let g = 30f64.to_radians();
    let expected = (axles.front_m * g.cos() + axles.rear_m) / g.sin();
    assert!((row.front_radius_m.expect("turning") - expected).abs() < 1e-12);
    assert!((front_turn_radius(axles.front_m, axles.rear_m, g) - expected).abs() < 1e-12);
}
