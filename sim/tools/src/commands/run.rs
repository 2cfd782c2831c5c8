//! `chassis-sim run`: one scenario, headless, results into a folder.

use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (TOML), or the name of a shipped one (`paper/drive_turn_30deg_5ms`); the
    /// paper's 30° articulation at 9 m/s on the 30° slope when left out.
    scenario: Option<PathBuf>,
    /// Output folder for timeseries.csv, summary.json and the resolved scenario.toml.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Override a scenario key, as KEY.PATH=VALUE (TOML syntax for the value).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Save a Rerun recording of the run (3D scene, plots, events) to this .rrd file.
    #[arg(long, value_name = "FILE")]
    rrd: Option<PathBuf>,
    /// Start the Rerun viewer (`rerun` on PATH) and stream the run to it live.
    #[arg(long)]
    spawn: bool,
    /// Stream the run live to a running Rerun viewer, e.g. rerun+http://127.0.0.1:9876/proxy.
    #[arg(long, value_name = "URL")]
    connect: Option<String>,
    /// Print the summary as JSON (the text of summary.json) instead of in words.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let file = args
        .scenario
        .as_deref()
        .map(sim_tools::shipped::resolve)
        .transpose()?;
    let prepared = sim::run::prepare(file.as_deref(), &args.set)?;
    for w in &prepared.warnings {
        eprintln!("warning: {w}");
    }
    let targets = sim_tools::visual::Targets {
        rrd: args.rrd.clone(),
        spawn: args.spawn,
        connect: args.connect.clone(),
    };
    let (scenario, chassis) = (prepared.scenario.clone(), prepared.chassis.clone());
    let source = match &file {
        Some(f) => match sim_tools::shipped::relative(f) {
            Some(rel) => format!("{} (shipped)", rel.display()),
            None => f.display().to_string(),
        },
        None => sim::scenario::DEFAULT_SCENARIO_SOURCE.to_string(),
    };
    let summary = if targets.any() {
        sim_tools::visual::run_recorded(prepared, &args.out, &targets)?
    } else {
        prepared.run_headless(&args.out)?
    };
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        let mut files: Vec<PathBuf> = [
            sim::record::SUMMARY_FILE,
            sim::record::TIMESERIES_FILE,
            sim::record::SCENARIO_FILE,
        ]
        .iter()
        .map(|f| args.out.join(f))
        .collect();
        files.extend(args.rrd.clone());
        let cx = sim_tools::verdict::Context {
            scenario: &scenario,
            chassis: &chassis,
            source: &source,
            files,
        };
        out!("{}", sim_tools::verdict::describe(&summary, &cx));
    }
    Ok(match summary.status {
        sim::metrics::Status::Completed => ExitCode::SUCCESS,
        _ => {
            eprintln!(
                "error: the run failed: {}",
                summary.failure.unwrap_or_default()
            );
            ExitCode::from(2)
        }
    })
}
