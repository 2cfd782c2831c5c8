//! `chassis-sim bench`: the step loop's speed on the reference scenario, on one core.

mod stages;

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
    /// Also time each run's stages (control, actuators, the engine's step and its own stages,
    /// readback, logging, the observer), in runs of their own after the timed ones, and print
    /// them per step.
    #[arg(long)]
    stages: bool,
    /// Instead: the throughput of this sweep file (cases per second) on 1 thread and on
    /// `--jobs` threads, each from an empty output folder.
    #[arg(long, value_name = "FILE")]
    sweep: Option<std::path::PathBuf>,
    /// With --sweep: time only the first N cases (spread over the grid: every k-th case).
    #[arg(long, value_name = "N")]
    cases: Option<usize>,
    /// With --sweep: the threads of the parallel timing.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    if let Some(file) = &args.sweep {
        return sweep_throughput(file, args.cases, args.jobs);
    }
    let scenario = sim::run::prepare(None, &args.set)?.scenario;
    let dir = std::env::temp_dir().join(format!("chassis-sim-bench-{}", std::process::id()));
    let mut rates = Vec::new();
    let mut factors = Vec::new();
    let mut plain_s = Vec::new();
    let mut recorded_s = Vec::new();
    let mut rrd_bytes = 0;
    for _ in 0..args.runs.max(1) {
        let prepared = sim::run::prepare(None, &args.set)?;
        let started = Instant::now();
        let s = prepared.run_headless(&dir)?;
        plain_s.push(started.elapsed().as_secs_f64());
        rates.push(s.steps_per_s.unwrap_or(0.0));
        factors.push(s.realtime_factor.unwrap_or(0.0));
        if args.recording {
            let rrd = dir.join("bench.rrd");
            let targets = sim_tools::visual::Targets {
                rrd: Some(rrd.clone()),
                ..Default::default()
            };
            let prepared = sim::run::prepare(None, &args.set)?;
            let started = Instant::now();
            sim_tools::visual::run_recorded(prepared, &dir, &targets)?;
            recorded_s.push(started.elapsed().as_secs_f64());
            rrd_bytes = std::fs::metadata(&rrd).map(|m| m.len()).unwrap_or(0);
        }
    }
    let mut staged = Vec::new();
    let mut staged_recorded = Vec::new();
    if args.stages {
        for _ in 0..args.runs.max(1) {
            let mut timer = sim::run::StageTimer::default();
            sim::run::prepare(None, &args.set)?.run(&dir, &mut timer)?;
            staged.extend(timer.times);
            if args.recording {
                let targets = sim_tools::visual::Targets {
                    rrd: Some(dir.join("bench.rrd")),
                    ..Default::default()
                };
                let mut timer = sim::run::StageTimer::default();
                let prepared = sim::run::prepare(None, &args.set)?;
                sim_tools::visual::run_recorded_with(prepared, &dir, &targets, &mut timer)?;
                staged_recorded.extend(timer.times);
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    let t = &scenario.timing;
    outln!(
        "scenario: {} ({} s simulated)",
        scenario.name,
        scenario.duration_s()
    );
    outln!(
        "dt_s: {}  solver substeps: {}  pgs iterations: {}",
        t.dt_s,
        t.solver_iterations,
        t.pgs_iterations
    );
    outln!("runs: {}", rates.len());
    outln!("median steps_per_s: {:.0}", median(rates));
    outln!("median realtime_factor: {:.1}", median(factors));
    if args.recording {
        let (plain, recorded) = (median(plain_s), median(recorded_s));
        outln!("median wall_s without recording: {plain:.3}");
        outln!(
            "median wall_s with recording (3D every {} s, plots every {} s): {recorded:.3}",
            scenario.output.visual_period_s,
            scenario.output.log_period_s
        );
        outln!(
            "recording overhead: {:.1} %",
            100.0 * (recorded / plain.max(1e-9) - 1.0)
        );
        outln!("recording size: {:.2} MB", rrd_bytes as f64 / 1e6);
    }
    if !staged.is_empty() {
        for line in stages::table("the run", &staged) {
            outln!("{line}");
        }
    }
    if !staged_recorded.is_empty() {
        for line in stages::table("the run with its recording", &staged_recorded) {
            outln!("{line}");
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Cases per second of a sweep on 1 thread and on `jobs` threads, and their ratio.
fn sweep_throughput(
    file: &std::path::Path,
    cases: Option<usize>,
    jobs: usize,
) -> anyhow::Result<ExitCode> {
    use sim_tools::sweep::{self, Options, Progress, Sweep};
    anyhow::ensure!(jobs >= 1, "--jobs must be at least 1");
    let sweep = Sweep::load(file)?;
    let total = sweep.case_count();
    let n = cases.unwrap_or(total).clamp(1, total);
    // Every k-th case, so the timing sees the whole grid's mix of fast and slow cases.
    let only: Vec<usize> = (0..n).map(|i| i * total / n).collect();
    let root = std::env::temp_dir().join(format!("chassis-sim-bench-sweep-{}", std::process::id()));
    let mut rates = Vec::new();
    for threads in [1, jobs] {
        let out = root.join(format!("jobs{threads}"));
        let _ = std::fs::remove_dir_all(&out);
        let mut o = Options::new(&out);
        o.jobs = threads;
        o.only = Some(only.clone());
        o.keep_runs = false;
        o.progress = Progress::Quiet;
        let started = Instant::now();
        let r = sweep::run(&sweep, &o)?;
        let wall = started.elapsed().as_secs_f64();
        let rate = r.ran as f64 / wall;
        outln!(
            "{threads} thread(s): {} cases in {wall:.1} s: {rate:.3} cases/s",
            r.ran
        );
        rates.push(rate);
    }
    let _ = std::fs::remove_dir_all(&root);
    outln!("sweep: {} ({n} of its {total} cases)", sweep.name);
    outln!(
        "speed-up on {jobs} threads: {:.2}x (machine: {} logical cores)",
        rates[1] / rates[0].max(1e-12),
        std::thread::available_parallelism().map_or(1, usize::from)
    );
    Ok(ExitCode::SUCCESS)
}
