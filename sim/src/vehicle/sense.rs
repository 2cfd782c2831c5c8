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

/// A wheel's joint: the carrier and wheel bodies, and the joint's frame on each, in the world.
fn wheel_joint_frames<'w>(
    world: &'w PhysicsWorld,
    vehicle: &Vehicle,
    tyre: chassis_model::Tyre,
) -> Option<([&'w RigidBody; 2], [rapier3d::math::Pose; 2])> {
    let joint = world.impulse_joints.get(vehicle.wheels[tyre.index()])?;
    let (carrier, wheel) = (&world.bodies[joint.body1()], &world.bodies[joint.body2()]);
    let frames = [
        *carrier.position() * joint.data.local_frame1,
        *wheel.position() * joint.data.local_frame2,
    ];
    Some(([carrier, wheel], frames))
}

/// A wheel's spin angle on its carrier, rad in (−π, π], zero at assembly: the angle the
/// engine's servo on the joint's AngY axis works with (twice the arcsine of the relative
/// rotation's axle component, the rotation taken with a non-negative real part).
pub fn wheel_spin_rad(world: &PhysicsWorld, vehicle: &Vehicle, tyre: chassis_model::Tyre) -> f64 {
    let Some((_, [f1, f2])) = wheel_joint_frames(world, vehicle, tyre) else {
        return 0.0;
    };
    let mut rel = f1.rotation.inverse() * f2.rotation;
    if rel.w < 0.0 {
        rel = -rel;
    }
    2.0 * f64::from(rel.y.clamp(-1.0, 1.0)).asin()
}

/// A wheel's spin rate on its carrier, rad/s, about the axle.
pub fn wheel_spin_rate_rad_s(
    world: &PhysicsWorld,
    vehicle: &Vehicle,
    tyre: chassis_model::Tyre,
) -> f64 {
    let Some(([carrier, wheel], [f1, _])) = wheel_joint_frames(world, vehicle, tyre) else {
        return 0.0;
    };
    let axle = f1.rotation * Vector::Y;
    f64::from((wheel.angvel() - carrier.angvel()).dot(axle))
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

/// A cylinder's pin-to-pin length and its rate, from the barrel's origin (B) and the rod's (C).
pub fn cylinder_length_rate(world: &PhysicsWorld, vehicle: &Vehicle, id: CylinderId) -> (f64, f64) {
    let barrel = &world.bodies[vehicle.body(BodyId::Barrel(id))];
    let rod = &world.bodies[vehicle.body(BodyId::Rod(id))];
    let (b, c) = (barrel.translation(), rod.translation());
    let axis = c - b;
    let length = axis.length();
    let rel = rod.velocity_at_point(c) - barrel.velocity_at_point(b);
    let rate = if length > 0.0 {
        rel.dot(axis) / length
    } else {
        0.0
    };
    (f64::from(length), f64::from(rate))
}

/// A cylinder's force, N, positive pushing: its servo's and its end stops' impulses over the
/// last substep (joint impulses are per substep).
pub fn cylinder_force_n(world: &PhysicsWorld, vehicle: &Vehicle, index: usize) -> f64 {
    let p = &world.integration_parameters;
    let per_step = p.num_solver_iterations as f64 / f64::from(p.dt);
    world
        .impulse_joints
        .get(vehicle.cylinders[index])
        .map_or(0.0, |j| {
            let motor = j.data.motor(JointAxis::LinX).map_or(0.0, |m| m.impulse);
            let limit = j.data.limits(JointAxis::LinX).map_or(0.0, |l| l.impulse);
            // The impulse is the reaction on the barrel along +x (towards the rod end): a push
            // appears as a negative reaction.
            -f64::from(motor + limit) * per_step
        })
}

/// Whether a frame's box carries any ground load: the machine lies on its body.
pub fn frame_touches(world: &PhysicsWorld, collider: ColliderHandle) -> bool {
    wheel_load_n(world, collider) > 1.0
}
