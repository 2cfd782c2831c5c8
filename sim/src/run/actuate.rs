//! The actuator stage: the manoeuvre's targets of this step (after the controller's speed
//! limit), then the wheels (the hydrostatic drive's torques, or the pump at zero flow and the
//! parking brakes holding each wheel where it stopped), the steering servo and each cylinder's
//! held command through the hydraulic model into the oil spring on its leg's hinge. Saturation
//! and actuator dynamics belong here, never to the controller.

use super::world::World;
use super::{Model, State};
use crate::drive::{BrakeMode, BrakeSense};
use crate::scenario::{Manoeuvre, Scenario};
use crate::vehicle::inputs::{Brake, HingeSpring};
use crate::vehicle::{ContactModel, convert, inputs, readout};
use chassis_model::{CylinderId, Tyre};
use controllers::Command;
use nalgebra::{UnitQuaternion, Vector3};

/// A braked wheel turning slower than this on its carrier has stopped, rad/s (6 mm/s at the
/// tread): from then on its parking brake holds its angle. Smaller would wait out the machine's
/// rocking on its tyres after the stop, during which a wheel's spin rate swings by about
/// 0.01 rad/s around zero.
const BRAKE_STOPPED_RAD_S: f64 = 0.02;

/// Steering gain of the driver that holds the contour, rad of articulation per rad of heading
/// error, and its authority.
const CONTOUR_GAIN: f64 = 0.3;
const CONTOUR_MAX_RAD: f64 = 0.035;

/// The manoeuvre's targets at one step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Targets {
    pub speed_m_s: f64,
    pub articulation_rad: f64,
    /// The table's tilt beyond the terrain's slope.
    pub tilt_rad: f64,
}

/// This step's targets, then every actuator.
pub(super) fn actuate(model: &Model<'_>, state: &mut State<'_>, t: f64) {
    state.targets = targets(model.scenario, &state.world, t, &state.command);
    let speed_m_s = (!model.scenario.brakes_applied(t)).then_some(state.targets.speed_m_s);
    let Targets {
        articulation_rad,
        tilt_rad,
        ..
    } = state.targets;
    apply(
        model,
        &mut state.world,
        tilt_rad,
        speed_m_s,
        articulation_rad,
        &state.command,
    );
}

/// Gravity for the table's tilt, the drive set for `speed_m_s` (braked with `None`), the
/// steering at `articulation_rad` and the cylinders under `command`.
pub(super) fn apply(
    model: &Model<'_>,
    world: &mut World<'_>,
    tilt_rad: f64,
    speed_m_s: Option<f64>,
    articulation_rad: f64,
    command: &Command,
) {
    world.set_gravity_tilt(tilt_rad);
    world.drive_wheels(&model.contact, speed_m_s, model.clock.dt);
    inputs::set_articulation(
        &mut world.physics,
        &world.vehicle,
        &model.contact,
        &world.joints,
        articulation_rad,
    );
    world.actuate_cylinders(command, model.clock.dt);
}

/// The manoeuvre's targets at time t, after the controller's speed limit.
fn targets(scenario: &Scenario, world: &World<'_>, t: f64, command: &Command) -> Targets {
    let mut speed = scenario.target_speed_m_s(t);
    if let Some(limit) = command.speed_limit_m_s {
        speed = speed.min(limit.max(0.0));
    }
    let mut art = scenario.target_articulation_rad(t);
    if let Manoeuvre::DriveTurn(turn) = &scenario.manoeuvre
        && t < turn.turn_start_s
    {
        art += contour_hold_rad(world);
    }
    Targets {
        speed_m_s: speed,
        articulation_rad: art,
        tilt_rad: scenario.ground_tilt_rad(t) - world.terrain.slope_rad(),
    }
}

/// The driver of a drive_turn until the turn: steer back to the heading the run started on
/// (the scenario's `heading_deg`; the contour, world x, by default) when the rear frame's
/// heading in the slope plane wanders, as a driver on the slope would. Without it any
/// asymmetry (the cylinders levelling the frames, for one) steers the machine up or down the
/// slope before the manoeuvre starts.
fn contour_hold_rad(world: &World<'_>) -> f64 {
    let rear = world.pose(chassis_model::BodyId::RearFrame);
    let forward = rear.rotation * Vector3::x();
    let left_in_plane = world.terrain.ground_frame() * Vector3::y();
    let heading = forward.dot(&left_in_plane).atan2(forward.x);
    let mut error = heading - world.heading_rad;
    if error.abs() > std::f64::consts::PI {
        error -= std::f64::consts::TAU.copysign(error);
    }
    (-CONTOUR_GAIN * error).clamp(-CONTOUR_MAX_RAD, CONTOUR_MAX_RAD)
}

/// Gravity for a table tilted `extra_rad` beyond the terrain's slope, towards its downhill side.
fn tilted_gravity(uphill_sign: f64, extra_rad: f64) -> Vector3<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -uphill_sign * extra_rad)
        * Vector3::new(0.0, 0.0, -chassis_model::GRAVITY_M_S2)
}

impl World<'_> {
    /// Tilt gravity by `extra_rad` beyond the terrain's slope (the tilt table).
    pub fn set_gravity_tilt(&mut self, extra_rad: f64) {
        let g = tilted_gravity(self.terrain.uphill_side().sign(), extra_rad);
        self.physics.gravity = convert::vec(&g);
    }

    /// The wheels: the drive's pump set for `target_speed_m_s` (`None`: at zero flow, parked),
    /// the service brakes as `sim::drive::service_brakes` asks for them. Parked, a wheel that
    /// still turns is stopped by its brake's friction (and its motor pumping against the
    /// closed pump) and, once stopped, held at the spin angle where it stopped; retarding, each
    /// brake's friction acts against its wheel's spin; holding, every wheel is held at the
    /// angle where the hold began.
    pub fn drive_wheels(&mut self, model: &ContactModel, target_speed_m_s: Option<f64>, dt: f64) {
        let spins =
            Tyre::ALL.map(|t| readout::wheel_spin_rate_rad_s(&self.physics, &self.vehicle, t));
        let speed = self.speed_m_s();
        let target_speed_m_s = self.drive.follow(target_speed_m_s, speed, dt);
        let held_torque_n_m = self.brake_torque_n_m();
        let order = self.service_brakes.step(
            &BrakeSense {
                target_speed_m_s,
                speed_m_s: speed,
                drive_at_relief: self.drive.state().at_relief,
                drive_braking: self.drive.state().pressure_pa < 0.0,
                held_torque_n_m,
            },
            dt,
        );
        self.drive.set_held(order.mode == BrakeMode::Holding);
        // Held and not starting, the pump holds zero speed with the brakes rather than push
        // against them.
        let pump_target = if order.pump_holds {
            Some(0.0)
        } else {
            target_speed_m_s
        };
        let torques = self.drive.step(pump_target, speed, &spins, dt);
        inputs::set_wheel_torques(&mut self.physics, &self.vehicle, &torques);
        self.wheel_torques_n_m = torques;
        for t in Tyre::ALL {
            let i = t.index();
            let before = self.brakes[i];
            self.brakes[i] = match (order.mode, before) {
                (BrakeMode::Released, _) => Brake::Released,
                (BrakeMode::Retarding, _) => Brake::Stopping,
                (BrakeMode::Holding, Brake::Holding(at)) if !order.hold_started => {
                    Brake::Holding(at)
                }
                (BrakeMode::Holding, _) => {
                    Brake::Holding(readout::wheel_spin_rad(&self.physics, &self.vehicle, t))
                }
                (BrakeMode::Parked, Brake::Holding(at)) => Brake::Holding(at),
                (BrakeMode::Parked, _) if spins[i].abs() < BRAKE_STOPPED_RAD_S => {
                    Brake::Holding(readout::wheel_spin_rad(&self.physics, &self.vehicle, t))
                }
                (BrakeMode::Parked, _) => Brake::Stopping,
            };
            let deflection = readout::tyre_deflection_m(&self.physics, &self.vehicle, t);
            inputs::set_tyre_travel_stop(&mut self.physics, &self.vehicle, t, deflection);
            // The capacity moves with the brakes' lag: set every step they are on.
            if self.brakes[i] != before || self.brakes[i] != Brake::Released {
                inputs::set_brake(
                    &mut self.physics,
                    &self.vehicle,
                    model,
                    t,
                    self.brakes[i],
                    order.capacity_n_m,
                );
            }
        }
    }

    /// Each held command through the hydraulic model into the oil spring on its leg's hinge:
    /// the cylinder's stiffness and force bound turned into the hinge's through the mounting
    /// triangle's lever arm at the present swing, its rest length into a rest swing.
    pub fn actuate_cylinders(&mut self, command: &Command, dt: f64) {
        for id in CylinderId::ALL {
            let i = id.index();
            let mechanism = self.chassis.mechanism(id.kind);
            let resolved = crate::hydraulics::resolve_swing(mechanism, command.cylinder(id));
            let out = self.cylinders[i].step(&resolved, dt);
            let swing = self.joints.swing(id);
            let length = mechanism.length(swing);
            // dL/dθ: the lever arm; positive, a longer cylinder is a larger swing.
            let arm = mechanism.length_rate(swing);
            let rest_at_start = out.rest_length_m - out.valve_speed_m_s * dt;
            let spring = HingeSpring {
                rest_rad: swing + (rest_at_start - length) / arm,
                rest_rate_rad_s: out.valve_speed_m_s / arm,
                stiffness_n_m_rad: out.stiffness_n_m * arm * arm,
                damping_n_m_s_rad: out.damping_n_s_m * arm * arm,
                max_torque_n_m: out.force_bound_n(length) * arm,
                swing_rad: swing,
            };
            inputs::set_cylinder(&mut self.physics, &self.vehicle, i, &spring);
        }
    }
}
