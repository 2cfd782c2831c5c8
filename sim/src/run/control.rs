//! The control tick, every `timing.control_period_s`: the machine sensed as the metrics see it
//! and as the controller may (what a real machine could measure), the controller asked, its
//! command held until the next tick. A controller that says it cannot go on (an FMU whose step
//! failed) ends the run as failed at that tick.

use super::failure::RunFailure;
use super::{Model, State, sense};
use std::ops::ControlFlow;

/// Ask the controller on the steps that start a control period; break if it failed.
pub(super) fn tick(model: &Model<'_>, state: &mut State<'_>, k: u64, t: f64) -> ControlFlow<()> {
    if !k.is_multiple_of(model.clock.control_every) {
        return ControlFlow::Continue(());
    }
    let sample = sense::take(&state.world, t);
    let metrics = crate::metrics::evaluate(&model.metrics, &sample);
    let obs = sense::observation(
        &state.world,
        &sample,
        &metrics,
        model.scenario.timing.control_period_s,
    );
    state.command = state.controller.update(&obs);
    match state.controller.failure() {
        Some(why) => {
            state.failure = Some(RunFailure::ControllerFailed { time_s: t, why });
            ControlFlow::Break(())
        }
        None => ControlFlow::Continue(()),
    }
}
