//! `chassis-sim bench`: the step loop's speed on the reference scenario, on one core.

use sim::scenario::Scenario;
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// How many runs; the median is reported.
    #[arg(long, default_value_t = 3)]
    runs: usize,
    /// Override a key of the reference scenario (the paper's 30° articulation at 9 m/s).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let scenario = Scenario::load_default(&args.set)?;
    let chassis = super::load_chassis(scenario.chassis.as_deref())?;
    let dir = std::env::temp_dir().join(format!("chassis-sim-bench-{}", std::process::id()));
    let mut rates = Vec::new();
    let mut factors = Vec::new();
    for _ in 0..args.runs.max(1) {
        let controller = scenario.controller.build(std::path::Path::new("."))?;
        let s = sim::run::run(&scenario, &chassis, controller, &dir)?;
        rates.push(s.steps_per_s.unwrap_or(0.0));
        factors.push(s.realtime_factor.unwrap_or(0.0));
    }
    let _ = std::fs::remove_dir_all(&dir);
    let t = &scenario.timing;
    println!(
        "scenario: {} ({} s simulated)",
        scenario.name,
        scenario.duration_s()
    );
    println!(
        "dt_s: {}  solver substeps: {}  pgs iterations: {}",
        t.dt_s,
        t.solver_iterations,
        sim::vehicle::PGS_ITERATIONS
    );
    println!("runs: {}", rates.len());
    println!("median steps_per_s: {:.0}", median(rates));
    println!("median realtime_factor: {:.1}", median(factors));
    Ok(ExitCode::SUCCESS)
}
