//! `chassis-sim run`: one scenario, headless, results into a folder.

use anyhow::Context;
use sim::scenario::{Limits, Scenario};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (TOML); the paper's 30° articulation at 9 m/s on the 30° slope when left out.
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
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let scenario = match &args.scenario {
        Some(path) => Scenario::load(path, &args.set)?,
        None => Scenario::load_default(&args.set)?,
    };
    let chassis = super::load_chassis(scenario.chassis.as_deref())?;
    let (lo, hi) = chassis.waist_axes()[0].range_deg();
    if let Err(problems) = scenario.validate_with(&Limits {
        articulation_limit_deg: hi.min(-lo),
    }) {
        anyhow::bail!(
            "the scenario does not fit the chassis {}:\n{}",
            chassis.source(),
            chassis_model::error::bullet_list(&problems)
        );
    }
    let base = args
        .scenario
        .as_ref()
        .and_then(|p| p.parent().map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from("."));
    let controller = scenario.controller.build(&base).with_context(|| {
        let file = args
            .scenario
            .as_deref()
            .unwrap_or(std::path::Path::new("(built in)"));
        format!("{}: [controller]", file.display())
    })?;
    let targets = sim::visual::Targets {
        rrd: args.rrd.clone(),
        spawn: args.spawn,
        connect: args.connect.clone(),
    };
    // Opened before the run writes anything: a bad path or address leaves earlier results be.
    let summary = if targets.any() {
        let id = sim::visual::recording_id(&scenario, &chassis);
        let mut recorder =
            sim::visual::Recorder::open(&targets, &id).context("the viewer recording")?;
        let summary =
            sim::run::run_observed(&scenario, &chassis, controller, &args.out, &mut recorder)?;
        recorder
            .close()
            .context("the run finished, but its viewer recording did not")?;
        summary
    } else {
        sim::run::run(&scenario, &chassis, controller, &args.out)?
    };
    let json = serde_json::to_string_pretty(&summary)?;
    println!("{json}");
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
