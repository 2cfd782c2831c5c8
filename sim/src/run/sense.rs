//! Sensing: the engine's state as the metrics' sample and the controller's observation (what a real
//! machine could measure).

use super::world::World;
use crate::metrics::{CylinderSample, FrameSample, GroupSample, Metrics, Sample, TyreSample};
use crate::vehicle::readout;
use chassis_model::steering::{self, AxleDistances};
use chassis_model::{BodyId, CylinderId, Tyre};
use controllers::{FrameState, Observation};
use nalgebra::{Point3, Vector3};

/// The metrics' view of the machine now.
pub fn take(world: &World<'_>, time_s: f64) -> Sample {
    let n = world.terrain.normal();
    let r = world.chassis.wheel_radius();
    let tyres = Tyre::ALL.map(|t| {
        let id = BodyId::Wheel(t);
        let pose = world.pose(id);
        let centre = pose.translation.vector;
        let (v, w) = readout::body_velocity(&world.physics, &world.vehicle, id);
        // The wheel spins: its heading is its axle's, turned into the ground plane.
        let axle = pose.rotation * Vector3::y();
        let heading = axle
            .cross(&n)
            .try_normalize(1e-9)
            .unwrap_or_else(Vector3::x);
        let along = v.dot(&heading);
        TyreSample {
            contact_m: Point3::from(centre - r * n),
            load_n: readout::wheel_load_n(&world.physics, world.vehicle.wheel_colliders[t.index()]),
            ground_speed_m_s: along,
            slip_m_s: w.dot(&axle) * r - along,
        }
    });
    let group = |i: usize| GroupSample {
        mass_kg: world.groups[i].mass_kg,
        cm_m: Point3::from(world.groups[i].cm_m),
        cm_accel_m_s2: world.cm_accel[i],
    };
    let frame = |id: BodyId| FrameSample {
        world_from_frame: world.pose(id).rotation,
        angular_velocity_rad_s: readout::body_velocity(&world.physics, &world.vehicle, id).1,
    };
    let cylinders = CylinderId::ALL.map(|id| {
        let cylinder = world.cylinders[id.index()].state();
        CylinderSample {
            length_m: cylinder.length_m,
            rate_m_s: cylinder.rate_m_s,
            force_n: cylinder.force_n,
            stop_force_n: cylinder.stop_force_n,
            saturation: cylinder.saturation,
        }
    });
    let touching = [(BodyId::RearFrame, 0), (BodyId::FrontFrame, 1)]
        .into_iter()
        .find(|(_, i)| readout::frame_touches(&world.physics, world.vehicle.frame_colliders[*i]))
        .map(|(id, _)| id.name());
    let rear_frame = frame(BodyId::RearFrame);
    let gravity_m_s2 = world.gravity();
    let downhill = crate::metrics::downhill_side_now(
        &rear_frame.world_from_frame,
        &gravity_m_s2,
        &n,
        world.terrain.uphill_side().opposite(),
    );
    Sample {
        time_s,
        ground_normal: n,
        gravity_m_s2,
        downhill,
        tyres,
        whole: group(0),
        front: group(1),
        rear: group(2),
        front_frame: frame(BodyId::FrontFrame),
        rear_frame,
        speed_m_s: world.speed_m_s(),
        sideslip_m_s: sideslip_m_s(world, &n),
        articulation_rad: world.joints.articulation_rad,
        cylinders,
        body_ground_contact: touching,
    }
}

/// The rear axle's speed across the rear frame's heading in the ground plane (normal `n`):
/// the mean of the two rear wheels' centres.
fn sideslip_m_s(world: &World<'_>, n: &Vector3<f64>) -> f64 {
    let rear = world.pose(BodyId::RearFrame);
    let left = rear.rotation * Vector3::y();
    let across = crate::metrics::in_ground_plane(&left, n)
        .try_normalize(1e-9)
        .unwrap_or(left);
    let rear_wheels = Tyre::ALL
        .iter()
        .filter(|t| t.mount == chassis_model::WheelMount::RearLeg);
    let (sum, count) = rear_wheels.fold((0.0, 0.0), |(s, c), t| {
        let (v, _) = readout::body_velocity(&world.physics, &world.vehicle, BodyId::Wheel(*t));
        (s + v.dot(&across), c + 1.0)
    });
    sum / count
}

fn frame_state(attitude: &crate::metrics::Attitude, frame: &FrameSample) -> FrameState {
    // Nose up is a negative turn about the frame's own y.
    let y = frame.world_from_frame * Vector3::y();
    FrameState {
        roll_rad: attitude.roll_rad,
        pitch_rad: attitude.pitch_rad,
        roll_rate_rad_s: attitude.roll_rate_rad_s,
        pitch_rate_rad_s: -frame.angular_velocity_rad_s.dot(&y),
    }
}

/// What the controller sees: what a real machine could measure.
pub fn observation(
    world: &World<'_>,
    sample: &Sample,
    metrics: &Metrics,
    control_period_s: f64,
) -> Observation {
    let strokes = world.strokes_m();
    let (edge_gamma_downhill_rad, edge_gamma_uphill_rad) = crate::metrics::side_edges_rad(sample);
    Observation {
        time_s: sample.time_s,
        dt_s: control_period_s,
        speed_m_s: sample.speed_m_s,
        articulation_rad: sample.articulation_rad,
        front: frame_state(&metrics.front, &sample.front_frame),
        rear: frame_state(&metrics.rear, &sample.rear_frame),
        index_whole: metrics.index_whole.index,
        index_front: metrics.index_front.index,
        index_rear: metrics.index_rear.index,
        edge_gamma_downhill_rad,
        edge_gamma_uphill_rad,
        turn_curvature_1_m: turn_curvature_1_m(&world.axles, sample.articulation_rad),
        cylinder_length_m: sample.cylinders.map(|c| c.length_m),
        cylinder_rate_m_s: sample.cylinders.map(|c| c.rate_m_s),
        leg_swing_rad: world.joints.swing_rad,
        cylinder_min_length_m: strokes.map(|l| l.0),
        cylinder_max_length_m: strokes.map(|l| l.1),
        slope_rad: world.terrain.slope_rad(),
        heading_off_contour_rad: metrics.heading_off_contour_rad,
        uphill_side: sample.downhill.opposite(),
        wheel_load_n: Some(metrics.load_n),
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
