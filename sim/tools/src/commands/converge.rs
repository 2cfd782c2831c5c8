//! `chassis-sim converge`: the time-step convergence check behind the default timing. Runs a
//! scenario at its step and at successive halvings of it (the substep count fixed, so each
//! substep halves too) and prints every summary figure with its relative change.

use anyhow::Context;
use sim::metrics::{FIGURES, Summary, figure};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file; the shipped default (the paper's 30° articulation at 9 m/s) when left out.
    scenario: Option<PathBuf>,
    /// How many times to halve the step (each halving must stay above the step's floor).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(0..=30))]
    halvings: u32,
    /// Override a key of the scenario.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

/// Figures of the summary's list left out of the comparison: a tyre's number, and the share of
/// steps with a wheel unloaded, which counts steps rather than measuring the motion.
const NOT_COMPARED: [&str; 2] = ["first_liftoff_tyre", "wheel_unloaded_fraction"];

/// The figures compared, by summary name, in the summary's order.
fn figures(s: &Summary) -> Vec<(&'static str, Option<f64>)> {
    FIGURES
        .iter()
        .filter(|f| !NOT_COMPARED.contains(f))
        .map(|&f| (f, figure(s, f).flatten()))
        .collect()
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let file = args
        .scenario
        .as_deref()
        .map(sim_tools::shipped::resolve)
        .transpose()?;
    let prepare = |extra: &[String]| {
        let mut sets = args.set.clone();
        sets.extend_from_slice(extra);
        sim::run::prepare(file.as_deref(), &sets)
    };
    let base = prepare(&[])?.scenario;
    // Every halving prepared (and so checked: the step has a floor) before any runs.
    let mut runs = Vec::new();
    for k in 0..=args.halvings {
        let dt = base.timing.dt_s / 2f64.powi(k as i32);
        let prepared = prepare(&[format!("timing.dt_s={dt}")])
            .with_context(|| format!("--halvings {}: the step halved {k} times", args.halvings))?;
        runs.push((dt, prepared));
    }
    let scratch =
        Scratch(std::env::temp_dir().join(format!("chassis-sim-converge-{}", std::process::id())));
    let mut columns: Vec<(f64, Summary)> = Vec::new();
    for (k, (dt, prepared)) in runs.into_iter().enumerate() {
        let summary = prepared.run_headless(&scratch.0.join(k.to_string()))?;
        columns.push((dt, summary));
    }
    drop(scratch);
    outln!(
        "scenario: {}  ({} solver substeps per step)",
        base.name,
        base.timing.solver_iterations
    );
    out!("{:<26}", "figure");
    for (dt, _) in &columns {
        out!("{:>14}", format!("dt {dt}"));
    }
    outln!("{:>12}", "last change");
    let rows: Vec<Vec<(&str, Option<f64>)>> = columns.iter().map(|(_, s)| figures(s)).collect();
    for i in 0..rows[0].len() {
        let values: Vec<Option<f64>> = rows.iter().map(|r| r[i].1).collect();
        if values.iter().all(Option::is_none) {
            continue;
        }
        out!("{:<26}", rows[0][i].0);
        for v in &values {
            match v {
                Some(v) => out!("{v:>14.5}"),
                None => out!("{:>14}", "-"),
            }
        }
        let n = values.len();
        match (values[n.saturating_sub(2)], values[n - 1]) {
            (Some(a), Some(b)) if n > 1 && b != 0.0 => {
                outln!("{:>11.2}%", 100.0 * (a - b).abs() / b.abs())
            }
            _ => outln!("{:>12}", "-"),
        }
    }
    for (dt, s) in &columns {
        outln!(
            "dt {dt}: {:?}, real-time factor {:.1}",
            s.status,
            s.realtime_factor.unwrap_or(0.0)
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The runs' scratch folder, removed however the command ends.
struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0); // only ever this command's own folder
    }
}
