//! `chassis-sim bench --stages`: where a step's time goes, by the loop's stages and by the
//! engine's own.

use sim::metrics::Summary;
use sim::run::{ObserverError, RunObserver, StageTimes};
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

/// One row of the table: a name, its indent, and the stage's time in one run.
struct Row {
    name: &'static str,
    indent: usize,
    pick: fn(&StageTimes) -> Duration,
}

const ROWS: &[Row] = &[
    Row {
        name: "control ticks",
        indent: 0,
        pick: |t| t.control,
    },
    Row {
        name: "actuators",
        indent: 0,
        pick: |t| t.actuate,
    },
    Row {
        name: "engine step",
        indent: 0,
        pick: |t| t.engine_step,
    },
    Row {
        name: "user changes",
        indent: 1,
        pick: |t| t.engine.user_changes,
    },
    Row {
        name: "broad phase",
        indent: 1,
        pick: |t| t.engine.broad_phase,
    },
    Row {
        name: "narrow phase",
        indent: 1,
        pick: |t| t.engine.narrow_phase,
    },
    Row {
        name: "islands",
        indent: 1,
        pick: |t| t.engine.islands,
    },
    Row {
        name: "body update",
        indent: 1,
        pick: |t| t.engine.body_update,
    },
    Row {
        name: "solver assembly",
        indent: 1,
        pick: |t| t.engine.assembly,
    },
    Row {
        name: "solve",
        indent: 1,
        pick: |t| t.engine.solve,
    },
    Row {
        name: "solver, rest",
        indent: 1,
        pick: |t| t.engine.solver_rest,
    },
    Row {
        name: "ccd",
        indent: 1,
        pick: |t| t.engine.ccd,
    },
    Row {
        name: "not in a counter",
        indent: 1,
        pick: |t| {
            let e = &t.engine;
            let counted = e.user_changes
                + e.broad_phase
                + e.narrow_phase
                + e.islands
                + e.body_update
                + e.assembly
                + e.solve
                + e.solver_rest
                + e.ccd;
            t.engine_step.saturating_sub(counted)
        },
    },
    Row {
        name: "readback",
        indent: 0,
        pick: |t| t.readback,
    },
    Row {
        name: "log ticks",
        indent: 0,
        pick: |t| t.log,
    },
    Row {
        name: "observer",
        indent: 0,
        pick: |t| t.observer,
    },
];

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
    for row in ROWS {
        let us = median(runs.iter().map(|t| per_step(t, (row.pick)(t))).collect());
        lines.push(format!(
            "  {:<w$}{us:>8.2}  {:>5.1} %",
            format!("{}{}", "  ".repeat(row.indent), row.name),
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
