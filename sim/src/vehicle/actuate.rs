//! Driving the vehicle's joint motors: the actuator stage's only contact with the engine.

use super::{ContactModel, Vehicle};
use chassis_model::Tyre;
use rapier3d::prelude::*;

/// Every wheel's speed servo: `wheel_rad_s` about the axle.
pub fn set_wheel_speed(
    world: &mut PhysicsWorld,
    vehicle: &Vehicle,
    model: &ContactModel,
    wheel_rad_s: f64,
) {
    for t in Tyre::ALL {
        set_one_wheel_speed(world, vehicle, model, t, wheel_rad_s);
    }
}

/// One wheel's speed servo: `wheel_rad_s` about the axle, up to the torque limit (at zero, the
/// brake stopping a wheel that still turns).
pub fn set_one_wheel_speed(
    world: &mut PhysicsWorld,
    vehicle: &Vehicle,
    model: &ContactModel,
    tyre: Tyre,
    wheel_rad_s: f64,
) {
    if let Some(j) = world
        .impulse_joints
        .get_mut(vehicle.wheels[tyre.index()], true)
    {
        j.data.set_motor_velocity(
            JointAxis::AngY,
            wheel_rad_s as f32,
            model.drive_damping_n_m_s,
        );
    }
}

/// One wheel's brake holding: its spin angle kept at `hold_rad` (as
/// [`super::sense::wheel_spin_rad`] reads it) by a stiff servo, up to the torque limit.
pub fn hold_wheel(
    world: &mut PhysicsWorld,
    vehicle: &Vehicle,
    model: &ContactModel,
    tyre: Tyre,
    hold_rad: f64,
) {
    if let Some(j) = world
        .impulse_joints
        .get_mut(vehicle.wheels[tyre.index()], true)
    {
        j.data.set_motor(
            JointAxis::AngY,
            hold_rad as f32,
            0.0,
            model.brake_stiffness_n_m_rad,
            model.brake_damping_n_m_s_rad,
        );
    }
}

/// The steering servo's target angle.
pub fn set_articulation(
    world: &mut PhysicsWorld,
    vehicle: &Vehicle,
    model: &ContactModel,
    target_rad: f64,
) {
    if let Some(j) = world.impulse_joints.get_mut(vehicle.waist, true) {
        j.data.set_motor_position(
            JointAxis::AngZ,
            target_rad as f32,
            model.steering_stiffness_n_m_rad,
            model.steering_damping_n_m_s_rad,
        );
    }
}

/// One cylinder's servo: track `length_m` moving at `speed_m_s`, with at most `max_force_n`.
pub fn set_cylinder(
    world: &mut PhysicsWorld,
    vehicle: &Vehicle,
    model: &ContactModel,
    index: usize,
    length_m: f64,
    speed_m_s: f64,
    max_force_n: f64,
) {
    let offset = length_m - vehicle.assembly_length_m[index];
    if let Some(j) = world.impulse_joints.get_mut(vehicle.cylinders[index], true) {
        j.data.set_motor(
            JointAxis::LinX,
            offset as f32,
            speed_m_s as f32,
            model.cylinder_stiffness_n_m,
            model.cylinder_damping_n_s_m,
        );
        j.data
            .set_motor_max_force(JointAxis::LinX, max_force_n as f32);
    }
}
