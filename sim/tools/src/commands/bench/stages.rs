//! `chassis-sim bench --stages`: where a step's time goes, by the loop's stages and by the
//! engine's own.

use sim::metrics::Summary;
use sim::run::{EngineTimes, ObserverError, RunObserver, StageTimes};
use std::time::Duration;

/// An observer that asks the loop for its stage times and keeps them.
#[derive(Debug, Default)]
pub struct StageTimer {
    pub times: Option<StageTimes>,
}

impl RunObserver for StageTimer {
    fn on_start(&mut self, _: &sim::run::RunStart<'_>) -> Result<(), ObserverError> {
        Ok(())
    }
    fn on_log_tick(&mut self, _: &sim::run::LogTick<'_>) -> Result<(), ObserverError> {
        Ok(())
    }
    fn on_finish(&mut self, _: &Summary) -> Result<(), ObserverError> {
        Ok(())
    }
    fn times_stages(&self) -> bool {
        true
    }
    fn on_stage_times(&mut self, times: &StageTimes) {
        self.times = Some(times.clone());
    }
}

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
        t.engine_step.saturating_sub(engine_counted(&t.engine))
    }),
    ("readback", 0, |t| t.readback),
    ("log ticks", 0, |t| t.log),
    ("observer", 0, |t| t.observer),
];

/// The engine's step as its counters account for it.
fn engine_counted(e: &EngineTimes) -> Duration {
    e.user_changes
        + e.broad_phase
        + e.narrow_phase
        + e.islands
        + e.body_update
        + e.assembly
        + e.solve
        + e.solver_rest
        + e.ccd
}

fn loop_total(t: &StageTimes) -> Duration {
    t.control + t.actuate + t.engine_step + t.readback + t.log + t.observer
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The table of `runs` (each run's stage times per step after t = 0, the median per stage).
pub fn table(title: &str, runs: &[StageTimes]) -> Vec<String> {
    let per_step = |t: &StageTimes, d: Duration| d.as_secs_f64() * 1e6 / t.steps.max(1) as f64;
    let total = median(runs.iter().map(|t| per_step(t, loop_total(t))).collect());
    let mut lines = vec![format!(
        "stages of {title}: µs per step, median of {} run(s) of {} steps (the settling apart)",
        runs.len(),
        runs.first().map_or(0, |t| t.steps)
    )];
    for (name, indent, pick) in ROWS {
        let us = median(runs.iter().map(|t| per_step(t, pick(t))).collect());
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
