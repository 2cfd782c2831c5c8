//! Reading the vehicle's state back from the engine: joint coordinates and contact loads.

use super::Vehicle;
use super::convert;
use chassis_model::{BodyId, CylinderId, Kinematics, Pose};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

/// A body's pose as f64.
pub fn body_pose(world: &PhysicsWorld, vehicle: &Vehicle, id: BodyId) -> Isometry3<f64> {
    convert::to_isometry(world.bodies[vehicle.body(id)].position())
}

/// The rotation angle of `child` relative to `parent` about `axis` (given in the parent's frame),
/// for rotations about that axis alone.
fn angle_about(parent: &Isometry3<f64>, child: &Isometry3<f64>, axis: &Vector3<f64>) -> f64 {
    let rel: UnitQuaternion<f64> = parent.rotation.inverse() * child.rotation;
    rel.scaled_axis().dot(axis)
}

/// The joint coordinates of the machine as the engine has them now: hinge angles from the legs'
/// rotations relative to their parents, waist angles by a yaw-pitch-roll decomposition of the
/// front frame relative to the rear one (the kinematics' order).
pub fn measured_pose(world: &PhysicsWorld, vehicle: &Vehicle) -> Pose {
    let pose_of = |id| body_pose(world, vehicle, id);
    let rear = pose_of(BodyId::RearFrame);
    let front = pose_of(BodyId::FrontFrame);
    let (roll, pitch, yaw) = (rear.rotation.inverse() * front.rotation).euler_angles();
    Pose {
        articulation_rad: yaw,
        waist_pitch_rad: pitch,
        waist_roll_rad: roll,
        swing_rad: CylinderId::ALL.map(|id| {
            let parent = pose_of(Kinematics::cylinder_parent(id));
            angle_about(
                &parent,
                &pose_of(BodyId::Leg(id)),
                &Kinematics::hinge_axis(id),
            )
        }),
    }
}

/// The normal load on a wheel, N: the whole step's contact impulses over the step.
pub fn wheel_load_n(world: &PhysicsWorld, collider: ColliderHandle) -> f64 {
    let dt = f64::from(world.integration_parameters.dt);
    world
        .narrow_phase
        .contact_pairs_with(collider)
        .map(|pair| f64::from(pair.total_impulse_magnitude()))
        .sum::<f64>()
        / dt
}
