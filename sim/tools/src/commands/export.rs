//! `chassis-sim export`: the machine written for another engine (`sim_tools::export`).

use anyhow::Context;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    format: Format,
}

#[derive(Debug, clap::Subcommand)]
enum Format {
    /// MuJoCo's MJCF: the fourteen bodies placed as the simulator places them, their masses
    /// and inertias, the joints and their ranges, the tyres' springs, the cylinders, the
    /// steering, the drive and the brakes as actuators, the slope; comments on what is
    /// approximated.
    Mjcf(MjcfArgs),
}

#[derive(Debug, clap::Args)]
struct MjcfArgs {
    /// Chassis description (TOML); the shipped forest_6wl when left out.
    chassis: Option<PathBuf>,
    /// The ground's slope, rising to the machine's left (0: level ground).
    #[arg(long, default_value_t = 0.0)]
    slope_deg: f64,
    /// Write the model into this file (replaced whole) instead of standard output.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    match &args.format {
        Format::Mjcf(a) => mjcf(a),
    }
}

fn mjcf(args: &MjcfArgs) -> anyhow::Result<ExitCode> {
    let chassis = super::load_chassis(args.chassis.as_deref())?;
    let text = sim_tools::export::mjcf(&chassis, args.slope_deg)?;
    match &args.out {
        Some(path) => sim::record::write_atomically(path, text.as_bytes())
            .with_context(|| format!("writing {}", path.display()))?,
        None => out!("{text}"),
    }
    Ok(ExitCode::SUCCESS)
}
