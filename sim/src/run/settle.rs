//! Settling before t = 0: the machine, placed just above the ground, lands and comes to rest as
//! its manoeuvre starts: on its parking brakes, or (a manoeuvre that drives) held by the drive
//! at zero speed with the brakes off, so its wheels settle into the loads they will roll with;
//! the articulation at its starting target and the cylinders holding. Nothing is logged and the
//! controller is not asked.

use super::failure::RunFailure;
use super::{Model, State, actuate, physics};
use controllers::Command;

/// Step the world for `timing.settle_s`; a divergence ends the run before it starts.
pub(super) fn settle(model: &Model<'_>, state: &mut State<'_>) {
    let scenario = model.scenario;
    let dt = model.clock.dt;
    let speed_m_s = (!scenario.brakes_applied(0.0)).then_some(0.0);
    for k in 0..model.clock.settle_steps {
        let tilt_rad = scenario.ground_tilt_rad(0.0) - state.world.terrain.slope_rad();
        let articulation_rad = scenario.target_articulation_rad(0.0);
        actuate::apply(
            model,
            &mut state.world,
            tilt_rad,
            speed_m_s,
            articulation_rad,
            &Command::hold(),
        );
        if let Err(divergence) = physics::advance(&mut state.world, dt) {
            state.failure = Some(RunFailure::DivergedSettling {
                into_s: (k + 1) as f64 * dt,
                settle_s: scenario.timing.settle_s,
                divergence,
            });
            return;
        }
    }
}
