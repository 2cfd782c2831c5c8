//! Bring your own controller: a roll-levelling law written as a [`controllers::Controller`]
//! (`law.rs`), run headless on a shipped scenario, the run's summary printed as JSON.
//!
//! ```text
//! cargo run --release -p sim --example roll_levelling [-- SCENARIO [KEY=VALUE ...]]
//! ```
//!
//! Without arguments it runs the paper's 30° case at 9 m/s
//! (`scenarios/paper/drive_turn_30deg_9ms.toml`) for its first 10 s (the turn starts at 8 s).
//! The optional `KEY=VALUE` pairs are the scenario overrides of `chassis-sim run --set`. The
//! run's files go to `out/roll_levelling/`.

mod law;

use chassis_model::Chassis;
use sim::scenario::Scenario;
use std::error::Error;
use std::path::{Path, PathBuf};

/// The example's gains: 0.5 m/s of cylinder rate per rad of lean, at most 0.05 m/s.
pub const GAIN_M_S_PER_RAD: f64 = 0.5;
pub const MAX_RATE_M_S: f64 = 0.05;

/// Runs `scenario` (a file, with `--set`-style overrides) under the roll-levelling law and
/// returns its summary.
fn run(
    scenario: &Path,
    overrides: &[String],
    out: &Path,
) -> Result<sim::metrics::Summary, Box<dyn Error>> {
    let scenario = Scenario::load(scenario, overrides)?;
    let chassis = match &scenario.chassis {
        Some(path) => Chassis::load(path)?,
        None => Chassis::default_asset()?,
    };
    let controller = Box::new(law::RollLevelling::new(GAIN_M_S_PER_RAD, MAX_RATE_M_S));
    Ok(sim::run::run(&scenario, &chassis, controller, out)?)
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let (scenario, overrides) = match args.next() {
        Some(file) => (PathBuf::from(file), args.collect()),
        None => (
            repo().join("scenarios/paper/drive_turn_30deg_9ms.toml"),
            vec!["manoeuvre.duration_s=10".to_string()],
        ),
    };
    let summary = run(&scenario, &overrides, Path::new("out/roll_levelling"))?;
    println!("{}", serde_json::to_string_pretty(&summary)?);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The example keeps building and running: the paper's drive cut to its first second (the
    /// turn brought forward into it), the law acting on the 30° slope from the start.
    #[test]
    fn the_example_runs_a_shipped_scenario() {
        let out = std::env::temp_dir().join(format!("roll_levelling_{}", std::process::id()));
        let scenario = repo().join("scenarios/paper/drive_turn_30deg_9ms.toml");
        let sets = ["manoeuvre.duration_s=1", "manoeuvre.turn_start_s=0.5"].map(String::from);
        let summary = run(&scenario, &sets, &out).expect("the example's run");
        assert_eq!(summary.status, sim::metrics::Status::Completed);
        assert!(summary.result_hash.is_some());
        let _ = std::fs::remove_dir_all(out);
    }
}
