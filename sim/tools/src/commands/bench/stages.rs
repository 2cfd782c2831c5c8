//! `chassis-sim bench --stages`: where a step's time goes, by the loop's stages and by the
//! engine's own.

use sim::run::StageTimes;
use std::time::Duration;

/// The table's rows: a name, its indent (the engine's own stages under its step), and the
/// stage's time in one run.
type Pick = fn(&StageTimes) -> Duration;

const ROWS: &[(&str, usize, Pick)] = &[
    ("control ticks", 0, |t| t.control),
    ("actuators", 0, |t| t.actuate),
    ("engine step", 0, |t| t.engine_step),
    ("user changes", 1, |t| t.engine.user_changes),
    ("broad phase", 1, |t| t.engine.broad_phase),
    ("narrow phase", 1, |t| t.engine.narrow_phase),
    ("islands", 1, |t| t.engine.islands),
    ("body update", 1, |t| t.engine.body_update),
    ("solver assembly", 1, |t| t.engine.assembly),
    ("solve", 1, |t| t.engine.solve),
    ("solver, rest", 1, |t| t.engine.solver_rest),
    ("ccd", 1, |t| t.engine.ccd),
    ("not in a counter", 1, |t| {
        t.engine_step.saturating_sub(t.engine.counted())
    }),
    ("readback", 0, |t| t.readback),
    ("log ticks", 0, |t| t.log),
    ("observer", 0, |t| t.observer),
];

/// The table of `runs` (each run's stage times per step after t = 0, the median per stage).
pub fn table(title: &str, runs: &[StageTimes]) -> Vec<String> {
    let per_step = |t: &StageTimes, d: Duration| d.as_secs_f64() * 1e6 / t.steps.max(1) as f64;
    let total = super::median(runs.iter().map(|t| per_step(t, t.in_loop())).collect());
    let mut lines = vec![format!(
        "stages of {title}: µs per step, median of {} run(s) of {} steps (the settling apart)",
        runs.len(),
        runs.first().map_or(0, |t| t.steps)
    )];
    for (name, indent, pick) in ROWS {
        let us = super::median(runs.iter().map(|t| per_step(t, pick(t))).collect());
        lines.push(format!(
            "  {:<w$}{us:>8.2}  {:>5.1} %",
            format!("{}{name}", "  ".repeat(*indent)),
            100.0 * us / total.max(1e-12),
            w = 22
        ));
    }
    lines.push(format!("  {:<22}{total:>8.2}  100.0 %", "the loop"));
    lines.push(
        "  (solve: each substep's rows brought up to date, the PGS iterations, the integration and \
         the writeback, which the engine's counters do not split)"
            .into(),
    );
    lines
}
