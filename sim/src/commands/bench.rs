//! `chassis-sim bench`: the step loop's speed on the reference scenario, on one core.

use sim::scenario::Scenario;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// How many runs; the median is reported.
    #[arg(long, default_value_t = 3)]
    runs: usize,
    /// Override a key of the reference scenario (the paper's 30° articulation at 9 m/s).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Also time each run with a viewer recording to a file (as `run --rrd`) and report the
    /// recording's overhead.
    #[arg(long)]
    recording: bool,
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
    let mut plain_s = Vec::new();
    let mut recorded_s = Vec::new();
    let mut rrd_bytes = 0;
    for _ in 0..args.runs.max(1) {
        let controller = scenario.controller.build(std::path::Path::new("."))?;
        let started = Instant::now();
        let s = sim::run::run(&scenario, &chassis, controller, &dir)?;
        plain_s.push(started.elapsed().as_secs_f64());
        rates.push(s.steps_per_s.unwrap_or(0.0));
        factors.push(s.realtime_factor.unwrap_or(0.0));
        if args.recording {
            let rrd = dir.join("bench.rrd");
            let targets = sim::visual::Targets {
                rrd: Some(rrd.clone()),
                ..Default::default()
            };
            let controller = scenario.controller.build(std::path::Path::new("."))?;
            let started = Instant::now();
            let id = sim::visual::recording_id(&scenario, &chassis);
            let mut recorder = sim::visual::Recorder::open(&targets, &id)?;
            sim::run::run_observed(&scenario, &chassis, controller, &dir, &mut recorder)?;
            recorder.close()?;
            recorded_s.push(started.elapsed().as_secs_f64());
            rrd_bytes = std::fs::metadata(&rrd).map(|m| m.len()).unwrap_or(0);
        }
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
    if args.recording {
        let (plain, recorded) = (median(plain_s), median(recorded_s));
        println!("median wall_s without recording: {plain:.3}");
        println!(
            "median wall_s with recording (3D every {} s, plots every {} s): {recorded:.3}",
            scenario.output.visual_period_s, scenario.output.log_period_s
        );
        println!(
            "recording overhead: {:.1} %",
            100.0 * (recorded / plain.max(1e-9) - 1.0)
        );
        println!("recording size: {:.2} MB", rrd_bytes as f64 / 1e6);
    }
    Ok(ExitCode::SUCCESS)
}
