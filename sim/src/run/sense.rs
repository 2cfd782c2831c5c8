//! Sensing: the engine's state as the metrics' sample and the controller's observation (what a real
//! machine could measure).

use super::world::World;
use crate::metrics::{CylinderSample, FrameSample, GroupSample, Metrics, Sample, TyreSample};
use crate::vehicle::sense;
use chassis_model::steering::{self, AxleDistances};
use chassis_model::{BodyId, CylinderId, Tyre};
use controllers::{FrameState, Observation};
use nalgebra::{Point3, Vector3};

/// The metrics' view of the machine now.
pub fn take(w: &World<'_>, time_s: f64) -> Sample {
    let n = w.terrain.normal();
    let r = w.chassis.wheel_radius();
    let tyres = Tyre::ALL.map(|t| {
        let centre = w.pose(BodyId::Wheel(t)).translation.vector;
        TyreSample {
            contact_m: Point3::from(centre - r * n),
            load_n: sense::wheel_load_n(&w.physics, w.vehicle.wheel_colliders[t.index()]),
        }
    });
    let group = |i: usize| GroupSample {
        mass_kg: w.groups[i].mass_kg,
        cm_m: Point3::from(w.groups[i].cm_m),
        cm_accel_m_s2: w.cm_accel[i],
    };
    let frame = |id: BodyId| FrameSample {
        world_from_frame: w.pose(id).rotation,
        angular_velocity_rad_s: sense::body_velocity(&w.physics, &w.vehicle, id).1,
    };
    let cylinders = CylinderId::ALL.map(|id| {
        let s = w.cylinders[id.index()].state();
        CylinderSample {
            length_m: s.length_m,
            rate_m_s: s.rate_m_s,
            force_n: s.force_n,
            stop_force_n: s.stop_force_n,
            saturation: s.saturation,
        }
    });
    let touching = [(BodyId::RearFrame, 0), (BodyId::FrontFrame, 1)]
        .into_iter()
        .find(|(_, i)| sense::frame_touches(&w.physics, w.vehicle.frame_colliders[*i]))
        .map(|(id, _)| id.name());
    Sample {
        time_s,
        ground_normal: n,
        gravity_m_s2: w.gravity(),
        downhill: w.terrain.uphill_side().opposite(),
        tyres,
        whole: group(0),
        front: group(1),
        rear: group(2),
        front_frame: frame(BodyId::FrontFrame),
        rear_frame: frame(BodyId::RearFrame),
        speed_m_s: w.speed_m_s(),
        articulation_rad: w.joints.articulation_rad,
        cylinders,
        body_ground_contact: touching,
    }
}

fn frame_state(m: &crate::metrics::Attitude, f: &FrameSample) -> FrameState {
    // Nose up is a negative turn about the frame's own y.
    let y = f.world_from_frame * Vector3::y();
    FrameState {
        roll_rad: m.roll_rad,
        pitch_rad: m.pitch_rad,
        roll_rate_rad_s: m.roll_rate_rad_s,
        pitch_rate_rad_s: -f.angular_velocity_rad_s.dot(&y),
    }
}

/// What the controller sees: what a real machine could measure.
pub fn observation(w: &World<'_>, s: &Sample, m: &Metrics, control_period_s: f64) -> Observation {
    let strokes = w.strokes_m();
    let (edge_gamma_downhill_rad, edge_gamma_uphill_rad) = crate::metrics::side_edges_rad(s);
    Observation {
        time_s: s.time_s,
        dt_s: control_period_s,
        speed_m_s: s.speed_m_s,
        articulation_rad: s.articulation_rad,
        front: frame_state(&m.front, &s.front_frame),
        rear: frame_state(&m.rear, &s.rear_frame),
        index_whole: m.index_whole.index,
        index_front: m.index_front.index,
        index_rear: m.index_rear.index,
        edge_gamma_downhill_rad,
        edge_gamma_uphill_rad,
        turn_curvature_1_m: turn_curvature_1_m(&w.axles, s.articulation_rad),
        cylinder_length_m: s.cylinders.map(|c| c.length_m),
        cylinder_rate_m_s: s.cylinders.map(|c| c.rate_m_s),
        leg_swing_rad: w.joints.swing_rad,
        cylinder_min_length_m: strokes.map(|l| l.0),
        cylinder_max_length_m: strokes.map(|l| l.1),
        slope_rad: w.terrain.slope_rad(),
        uphill_side: w.terrain.uphill_side(),
        wheel_load_n: Some(m.load_n),
    }
}

/// The mean of the front and rear axles' path curvatures at `articulation_rad` (1/m, positive
/// turning left; [`chassis_model::steering`]).
pub fn turn_curvature_1_m(axles: &AxleDistances, articulation_rad: f64) -> f64 {
    if articulation_rad.abs() < 1e-9 {
        return 0.0;
    }
    let (f, r) = (axles.front_m, axles.rear_m);
    0.5 * (1.0 / steering::front_turn_radius(f, r, articulation_rad)
        + 1.0 / steering::rear_turn_radius(f, r, articulation_rad))
}
