//! The physics step: the engine's substeps, the check that every body is finite and in
//! range (a divergence stops the run with a report), then what the stages after it read back:
//! each cylinder's length, rate and force into the hydraulic model, and the groups' masses,
//! CMs and filtered CM accelerations.

use super::failure::{Divergence, RunFailure};
use super::profile::Stage;
use super::world::{World, groups};
use super::{Flow, Model, State};
use crate::hydraulics::Measurement;
use crate::vehicle::readout;
use chassis_model::CylinderId;
use std::ops::ControlFlow;

/// A body this far from the origin, or this fast, means the solution has exploded.
const RUNAWAY_DISTANCE_M: f32 = 1.0e4;
const RUNAWAY_SPEED_M_S: f32 = 1.0e3;

/// Step `k` of the run (from t to t + dt); breaks when the world diverged.
pub(super) fn step(model: &Model<'_>, state: &mut State<'_>, k: u64, t: f64) -> Flow {
    state.world.physics.step();
    state.clock.lap(Stage::EngineStep);
    state
        .clock
        .step_done(&state.world.physics.physics_pipeline.counters);
    let advanced = state.world.read_back(model.clock.dt);
    state.clock.lap(Stage::Readback);
    state.done = k + 1;
    match advanced {
        Ok(()) => ControlFlow::Continue(()),
        Err(divergence) => {
            state.failure = Some(RunFailure::Diverged {
                time_s: t + model.clock.dt,
                divergence,
            });
            ControlFlow::Break(())
        }
    }
}

/// One engine step of `dt`, then the read-back; the first diverged body, if one did.
pub(super) fn advance(world: &mut World<'_>, dt: f64) -> Result<(), Divergence> {
    world.physics.step();
    world.read_back(dt)
}

impl World<'_> {
    /// What follows each engine step: the first diverged body, if one did; else the
    /// cylinders and the groups read back.
    fn read_back(&mut self, dt: f64) -> Result<(), Divergence> {
        if let Some(divergence) = self.divergence() {
            return Err(divergence);
        }
        self.observe_cylinders();
        self.after_step(dt);
        Ok(())
    }

    /// Measure the joint coordinates the step left ([`World::joints`]) and feed the engine's
    /// cylinder lengths, rates and forces back into the hydraulic model: the length and rate
    /// through the mounting triangle from the hinge's swing, the force from the torque the
    /// hinge passed over its lever arm.
    pub fn observe_cylinders(&mut self) {
        self.joints = readout::measured_pose(&self.physics, &self.vehicle);
        let pose = &self.joints;
        for id in CylinderId::ALL {
            let mechanism = self.chassis.mechanism(id.kind);
            let swing = pose.swing(id);
            let arm = mechanism.length_rate(swing);
            let rate = readout::swing_rate_rad_s(&self.physics, &self.vehicle, id);
            let (oil, stops) = readout::hinge_torques_n_m(&self.physics, &self.vehicle, id);
            self.cylinders[id.index()].observe(Measurement {
                length_m: mechanism.length(swing),
                rate_m_s: arm * rate,
                force_n: oil / arm,
                stop_force_n: stops / arm,
            });
        }
    }

    /// Book-keeping after each physics step: the groups and their CM accelerations.
    pub fn after_step(&mut self, dt: f64) {
        let now = groups(&self.physics, &self.vehicle);
        let alpha = if self.accel_filter_hz > 0.0 {
            let tau = 1.0 / (2.0 * std::f64::consts::PI * self.accel_filter_hz);
            dt / (tau + dt)
        } else {
            1.0
        };
        for ((accel, new), old) in self.cm_accel.iter_mut().zip(&now).zip(&self.groups) {
            let raw = (new.velocity_m_s - old.velocity_m_s) / dt;
            // Before the first step the engine has not computed the masses yet: no previous
            // velocity, no acceleration.
            if raw.iter().all(|x| x.is_finite()) {
                *accel += alpha * (raw - *accel);
            }
        }
        self.groups = now;
    }

    /// The first body whose state is not finite or has run away, if any, in model order.
    pub fn divergence(&self) -> Option<Divergence> {
        self.vehicle.bodies.iter().find_map(|(id, h)| {
            let b = &self.physics.bodies[*h];
            let (p, v) = (b.translation(), b.linvel());
            let bad = !p.is_finite()
                || !v.is_finite()
                || p.length() > RUNAWAY_DISTANCE_M
                || v.length() > RUNAWAY_SPEED_M_S;
            bad.then(|| Divergence {
                body: *id,
                position_m: p.to_array(),
                velocity_m_s: v.to_array(),
            })
        })
    }
}
