//! The vehicle's inputs: what the actuator stage (`run`'s `actuate`) writes into the engine's
//! joints (the steering servo and the waist's limits, the wheel torques, the brakes, the
//! cylinders' springs on the leg hinges). It is that stage's only contact with the engine.

use super::{ContactModel, Vehicle, convert};
use chassis_model::{BodyId, Kinematics, Pose, Tyre};
use nalgebra::{UnitQuaternion, Vector3};
use rapier3d::prelude::*;

/// The engine's angle about axis `axis` (0 x, 1 y, 2 z) of a joint's relative rotation, as its
/// limit rows measure it: twice the angle of the rotation's quaternion component about that
/// axis. For a rotation about that axis alone it is the rotation angle; combined with rotations
/// about the other axes it is not the yaw-pitch-roll chain's angle.
fn limit_angle(q: &UnitQuaternion<f64>, axis: usize) -> f64 {
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    2.0 * (s * q.imag()[axis]).atan2(s * q.w)
}

/// The same as the engine's motor rows measure it: twice the arcsine of that component.
fn motor_angle(q: &UnitQuaternion<f64>, axis: usize) -> f64 {
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    2.0 * (s * q.imag()[axis]).clamp(-1.0, 1.0).asin()
}

/// The waist: the steering servo's target yaw, and every axis' limits, given as the yaw, pitch
/// and roll of the kinematics' chain (the hinge angles of the real waist) and written in the
/// engine's own angle for the frames' present pitch and roll. The two differ by a second-order
/// cross term (0.9° of yaw at 30° yaw with 10° of pitch and roll), which let the waist pass its
/// ±30° stops by up to several degrees. `now` is the machine's present joint coordinates.
pub fn set_articulation(
    world: &mut PhysicsWorld,
    vehicle: &Vehicle,
    model: &ContactModel,
    now: &Pose,
    target_rad: f64,
) {
    let chain =
        |yaw: f64, pitch: f64, roll: f64| UnitQuaternion::from_euler_angles(roll, pitch, yaw);
    let (yaw, pitch, roll) = (
        now.articulation_rad,
        now.waist_pitch_rad,
        now.waist_roll_rad,
    );
    let Some(j) = world.impulse_joints.get_mut(vehicle.waist, true) else {
        return;
    };
    j.data.set_motor_position(
        JointAxis::AngZ,
        motor_angle(&chain(target_rad, pitch, roll), 2) as f32,
        model.steering_stiffness_n_m_rad,
        model.steering_damping_n_m_s_rad,
    );
    let [yaw_range, pitch_range, roll_range] = vehicle.waist_ranges_rad;
    let limits = [
        (
            JointAxis::AngZ,
            2,
            yaw_range.map(|r| r.map(|a| chain(a, pitch, roll))),
        ),
        (
            JointAxis::AngY,
            1,
            pitch_range.map(|r| r.map(|a| chain(yaw, a, roll))),
        ),
        (
            JointAxis::AngX,
            0,
            roll_range.map(|r| r.map(|a| chain(yaw, pitch, a))),
        ),
    ];
    let present = chain(yaw, pitch, roll);
    for (axis, index, ends) in limits {
        if let Some([lo, hi]) = ends {
            j.data.set_limits(
                axis,
                [
                    limit_angle(&lo, index) as f32,
                    limit_angle(&hi, index) as f32,
                ],
            );
            let at = limit_angle(&present, index) as f32;
            stop_only_near_its_ends(&mut j.data, axis, at, STOP_CLEARANCE_RAD);
        }
    }
}

/// A stop's row is left out of a step while the joint is this far inside both of its ends and
/// the stop carried nothing on the step before, rad: inside its range the engine's limit row has
/// zero impulse bounds for the whole step (it is built from the poses at the step's start), so
/// the step is the same without it, and the engine solves a row less. The margin covers the
/// difference between the engine's measure of the angle and the readout's, which is far smaller.
const STOP_CLEARANCE_RAD: f32 = 0.01;

/// [`STOP_CLEARANCE_RAD`] for a linear stop (the tyres' radial travel), m.
const STOP_CLEARANCE_M: f32 = 1e-3;

/// The joint's stop axes with the stop on `axis` solved only where it can act: see
/// [`STOP_CLEARANCE_RAD`]. `at` is the joint's present coordinate on that axis, as its limits
/// are given.
fn stops_near_their_ends(
    data: &GenericJoint,
    axis: JointAxis,
    at: f32,
    clearance: f32,
) -> JointAxesMask {
    let stop = &data.limits[axis as usize];
    let clear = at > stop.min + clearance && at < stop.max - clearance && stop.impulse == 0.0;
    if clear {
        data.limit_axes - axis.into()
    } else {
        data.limit_axes | axis.into()
    }
}

/// [`stops_near_their_ends`] applied to a joint being set.
fn stop_only_near_its_ends(data: &mut GenericJoint, axis: JointAxis, at: f32, clearance: f32) {
    data.limit_axes = stops_near_their_ends(data, axis, at, clearance);
}

/// One cylinder as the engine sees it: a spring-damper on its leg's hinge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HingeSpring {
    /// The swing at which the spring carries no torque at the step's start, rad, and how fast
    /// the valve's flow moves it, rad/s.
    pub rest_rad: f64,
    pub rest_rate_rad_s: f64,
    pub stiffness_n_m_rad: f64,
    pub damping_n_m_s_rad: f64,
    pub max_torque_n_m: f64,
    /// The hinge's present swing, rad: the swing stops' row is solved only near a stop.
    pub swing_rad: f64,
}

/// One cylinder's spring on its leg's hinge: an implicit spring-damper motor bounded by the
/// relief limit. The engine's motor applies `k·(rest + h·rate − θ) + c·(rate − θ̇)` at the end
/// of each substep h: with one substep per step that is the oil spring with its rest moved by
/// the step's flow, damped against the rod's motion relative to the valve's.
pub fn set_cylinder(world: &mut PhysicsWorld, vehicle: &Vehicle, index: usize, s: &HingeSpring) {
    if let Some(j) = world.impulse_joints.get_mut(vehicle.hinges[index], true) {
        j.data
            .set_motor_model(JointAxis::AngX, MotorModel::ForceBased);
        j.data.set_motor(
            JointAxis::AngX,
            s.rest_rad as f32,
            s.rest_rate_rad_s as f32,
            s.stiffness_n_m_rad as f32,
            s.damping_n_m_s_rad as f32,
        );
        j.data
            .set_motor_max_force(JointAxis::AngX, s.max_torque_n_m as f32);
        stop_only_near_its_ends(
            &mut j.data,
            JointAxis::AngX,
            s.swing_rad as f32,
            STOP_CLEARANCE_RAD,
        );
    }
}

/// Each wheel's drive torque about its axle (tyre order), the reaction on its carrier. The
/// engine keeps a body's applied torque from step to step, so every body's is cleared first.
pub fn set_wheel_torques(world: &mut PhysicsWorld, vehicle: &Vehicle, torque_n_m: &[f64; 6]) {
    for (_, h) in &vehicle.bodies {
        world.bodies[*h].reset_torques(false);
    }
    for t in Tyre::ALL {
        let wheel = vehicle.body(BodyId::Wheel(t));
        let carrier = vehicle.body(BodyId::Leg(Kinematics::wheel_carrier(t)));
        let axle = convert::to_isometry(world.bodies[wheel].position()).rotation * Vector3::y();
        let torque = convert::vec(&(axle * torque_n_m[t.index()]));
        world.bodies[wheel].add_torque(torque, false);
        world.bodies[carrier].add_torque(-torque, false);
    }
}

/// A tyre's radial travel stop, solved only near its ends ([`STOP_CLEARANCE_RAD`]);
/// `deflection_m` is the tyre's present deflection ([`super::readout::tyre_deflection_m`]).
pub fn set_tyre_travel_stop(
    world: &mut PhysicsWorld,
    vehicle: &Vehicle,
    tyre: Tyre,
    deflection_m: f64,
) {
    // Nothing else sets this joint every step: it is touched only when its stop row changes.
    let handle = vehicle.wheels[tyre.index()];
    let Some(j) = world.impulse_joints.get(handle) else {
        return;
    };
    let axes = stops_near_their_ends(
        &j.data,
        JointAxis::LinX,
        deflection_m as f32,
        STOP_CLEARANCE_M,
    );
    if axes != j.data.limit_axes
        && let Some(j) = world.impulse_joints.get_mut(handle, true)
    {
        j.data.limit_axes = axes;
    }
}

/// What a wheel's brake does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Brake {
    Released,
    /// Stopping the wheel: a friction torque against its spin, up to the brake's capacity.
    Stopping,
    /// Holding the wheel at this spin angle (rad, as [`super::readout::wheel_spin_rad`] reads
    /// it) with a stiff spring, up to the brake's capacity.
    Holding(f64),
}

/// A wheel's spring-applied brake: released, stopping the wheel or holding it where it stopped,
/// with `capacity_n_m` of torque at most.
pub fn set_brake(
    world: &mut PhysicsWorld,
    vehicle: &Vehicle,
    model: &ContactModel,
    tyre: Tyre,
    brake: Brake,
    capacity_n_m: f64,
) {
    if let Some(j) = world
        .impulse_joints
        .get_mut(vehicle.wheels[tyre.index()], true)
    {
        let (target, stiffness, damping) = match brake {
            Brake::Released => {
                j.data.motor_axes.remove(JointAxesMask::ANG_Y);
                return;
            }
            // A stiff speed servo to zero: the friction torque needed, up to the capacity.
            Brake::Stopping => (0.0, 0.0, model.brake_stopping_damping_n_m_s_rad),
            Brake::Holding(hold) => (
                hold,
                model.brake_stiffness_n_m_rad,
                model.brake_damping_n_m_s_rad,
            ),
        };
        j.data
            .set_motor_model(JointAxis::AngY, MotorModel::ForceBased);
        j.data
            .set_motor(JointAxis::AngY, target as f32, 0.0, stiffness, damping);
        j.data
            .set_motor_max_force(JointAxis::AngY, capacity_n_m as f32);
    }
}
