//! The control tick, every `timing.control_period_s`: the machine sensed as the metrics see it
//! and as the controller may (what a real machine could measure), the controller asked, its
//! command held until the next tick. A controller that says it cannot go on (an FMU whose step
//! failed) ends the run as failed at that tick.

use super::{Model, State, sense};
use std::ops::ControlFlow;

/// Ask the controller on the steps that start a control period; break if it failed.
pub(super) fn tick(m: &Model<'_>, s: &mut State<'_>, k: u64, t: f64) -> ControlFlow<()> {
    if !k.is_multiple_of(m.clock.control_every) {
        return ControlFlow::Continue(());
    }
    let sample = sense::take(&s.world, t);
    let metrics = crate::metrics::evaluate(&m.metrics, &sample);
    let obs = sense::observation(
        &s.world,
        &sample,
        &metrics,
        m.scenario.timing.control_period_s,
    );
    s.command = s.controller.update(&obs);
    match s.controller.failure() {
        Some(why) => {
            s.failure = Some(format!("the controller failed at t = {t:.4} s: {why}"));
            ControlFlow::Break(())
        }
        None => ControlFlow::Continue(()),
    }
}
