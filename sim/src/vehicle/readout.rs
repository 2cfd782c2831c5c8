//! The vehicle's readout: its state read back from the engine (poses, velocities, joint
//! coordinates, wheel loads, hinge torques), for the sensing and the physics step.

use super::Vehicle;
use super::convert;
use chassis_model::{BodyId, CylinderId, Kinematics, Pose};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

/// A body's pose as f64. The barrel and rod of a cylinder, which are no bodies of the physics,
/// are placed on the line between its pins as the kinematics places them.
pub fn body_pose(world: &PhysicsWorld, vehicle: &Vehicle, id: BodyId) -> Isometry3<f64> {
    match id {
        BodyId::Barrel(c) | BodyId::Rod(c) => {
            let (b, e) = cylinder_ends(world, vehicle, c);
            let rot = UnitQuaternion::rotation_between(&Vector3::x(), &(e - b))
                .unwrap_or_else(UnitQuaternion::identity);
            let origin = if matches!(id, BodyId::Barrel(_)) {
                b
            } else {
                e
            };
            Isometry3::from_parts(nalgebra::Translation3::from(origin.coords), rot)
        }
        _ => convert::to_isometry(world.bodies[vehicle.body(id)].position()),
    }
}

/// A body's mass properties as the engine holds them (its own, its share of the cylinders' and,
/// for a leg, the armature about its hinge), in its own frame, from the engine's f32 values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    pub mass_kg: f64,
    pub cm_m: nalgebra::Point3<f64>,
    /// The inertia tensor about the CM in the body's axes, kg·m².
    pub inertia_kg_m2: nalgebra::Matrix3<f64>,
}

/// The mass properties of one of the bodies of the physics (a frame, a leg or a wheel).
pub fn inertial(world: &PhysicsWorld, vehicle: &Vehicle, id: BodyId) -> Inertial {
    // The engine sums a body's mass properties (its own and its colliders') at its first step:
    // a world just built has none yet, so they are summed here, on a copy.
    let mut body = world.bodies[vehicle.body(id)].clone();
    body.recompute_mass_properties_from_colliders(&world.colliders);
    let m = &body.mass_properties().local_mprops;
    let columns = m.reconstruct_inertia_matrix().to_cols_array_2d();
    Inertial {
        mass_kg: f64::from(m.mass()),
        cm_m: nalgebra::Point3::from(convert::to_vec(m.local_com)),
        inertia_kg_m2: nalgebra::Matrix3::from_fn(|r, c| f64::from(columns[c][r])),
    }
}

/// A body's CM velocity and angular velocity, world.
pub fn body_velocity(
    world: &PhysicsWorld,
    vehicle: &Vehicle,
    id: BodyId,
) -> (Vector3<f64>, Vector3<f64>) {
    let b = &world.bodies[vehicle.body(id)];
    (convert::to_vec(b.linvel()), convert::to_vec(b.angvel()))
}

/// A leg's swing rate, rad/s: its angular velocity relative to its parent about the hinge.
pub fn swing_rate_rad_s(world: &PhysicsWorld, vehicle: &Vehicle, id: CylinderId) -> f64 {
    let parent = vehicle.body(Kinematics::cylinder_parent(id));
    let leg = vehicle.body(BodyId::Leg(id));
    let rel = world.bodies[leg].angvel() - world.bodies[parent].angvel();
    let axis =
        convert::to_isometry(world.bodies[parent].position()).rotation * Kinematics::hinge_axis(id);
    convert::to_vec(rel).dot(&axis)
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

/// A tyre's radial deflection on its joint, m: the wheel's offset from its place on the carrier
/// along the joint's radial axis (LinX, the frame's downward normal), as the engine's travel stop
/// measures it.
pub fn tyre_deflection_m(
    world: &PhysicsWorld,
    vehicle: &Vehicle,
    tyre: chassis_model::Tyre,
) -> f64 {
    let Some((_, [f1, f2])) = wheel_joint_frames(world, vehicle, tyre) else {
        return 0.0;
    };
    f64::from((f2.translation - f1.translation).dot(f1.rotation * Vector::X))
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

/// What turns a joint row's impulse, as the engine writes it back after the last of a step's
/// substeps, into the torque it stood for, 1/s: the substeps per step over the step.
fn impulse_to_torque(world: &PhysicsWorld) -> f64 {
    let p = &world.integration_parameters;
    p.num_solver_iterations as f64 / f64::from(p.dt)
}

/// The torques a leg's hinge passed to the leg about its swing axis over the last step, N·m,
/// positive swinging it down, from the engine's impulses: the cylinder's oil spring (the
/// hinge's motor) and its stroke ends' stops (the hinge's limits), in that order.
pub fn hinge_torques_n_m(world: &PhysicsWorld, vehicle: &Vehicle, id: CylinderId) -> (f64, f64) {
    let per_step = impulse_to_torque(world);
    world
        .impulse_joints
        .get(vehicle.hinges[id.index()])
        .map_or((0.0, 0.0), |j| {
            let motor = j.data.motor(JointAxis::AngX).map_or(0.0, |m| m.impulse);
            let limit = j.data.limits(JointAxis::AngX).map_or(0.0, |l| l.impulse);
            // The engine reports the impulse on the parent: the leg gets its opposite.
            (-f64::from(motor) * per_step, -f64::from(limit) * per_step)
        })
}

/// The torque a wheel's brake passed to the wheel about its axle over the last step, N·m,
/// positive turning it forward (0 with the brake released), from the engine's impulses.
pub fn brake_torque_n_m(world: &PhysicsWorld, vehicle: &Vehicle, tyre: chassis_model::Tyre) -> f64 {
    let per_step = impulse_to_torque(world);
    world
        .impulse_joints
        .get(vehicle.wheels[tyre.index()])
        .filter(|j| j.data.motor_axes.contains(JointAxesMask::ANG_Y))
        .and_then(|j| j.data.motor(JointAxis::AngY))
        // The engine reports the impulse on the parent: the wheel gets its opposite.
        .map_or(0.0, |m| -f64::from(m.impulse) * per_step)
}

/// A cylinder's base B and rod end C, world.
pub fn cylinder_ends(
    world: &PhysicsWorld,
    vehicle: &Vehicle,
    id: CylinderId,
) -> (nalgebra::Point3<f64>, nalgebra::Point3<f64>) {
    let (b, c) = vehicle.cylinder_mounts[id.index()];
    let parent = body_pose(world, vehicle, Kinematics::cylinder_parent(id));
    let leg = body_pose(world, vehicle, BodyId::Leg(id));
    (parent * b, leg * c)
}

/// Whether a frame's box carries any ground load: the machine lies on its body.
pub fn frame_touches(world: &PhysicsWorld, collider: ColliderHandle) -> bool {
    wheel_load_n(world, collider) > 1.0
}
