//! The control tick, every `timing.control_period_s`: the machine sensed as the metrics see it
//! and as the controller may (what a real machine could measure), the controller asked, its
//! command held until the next tick.

use super::{Model, State, sense};

/// Ask the controller on the steps that start a control period.
pub(super) fn tick(m: &Model<'_>, s: &mut State<'_>, k: u64, t: f64) {
    if !k.is_multiple_of(m.clock.control_every) {
        return;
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
}
