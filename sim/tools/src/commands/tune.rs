//! `chassis-sim tune`: the candidates of a finished sweep ranked over its training cases (see
//! `sim_tools::tune` for the objective). Exit 0 ranked, 2 bad input.

use anyhow::Context;
use sim_tools::tune::{self, TUNE_STEM};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The sweep's output folder (its --out), with results.csv.
    dir: PathBuf,
    /// The candidates' axes, as named in results.csv (`controller.kp,controller.kd`); every
    /// other axis is a training case.
    #[arg(
        long,
        required = true,
        value_delimiter = ',',
        value_name = "AXIS[,AXIS...]"
    )]
    by: Vec<String>,
    /// Where to write the ranking: FILE_PREFIX.csv and FILE_PREFIX.md (default DIR/tune).
    #[arg(long, value_name = "FILE_PREFIX")]
    out: Option<PathBuf>,
    /// Print the ranking as JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let ranking = tune::rank_folder(&args.dir, &args.by).context("ranking the candidates")?;
    if !ranking.speed_column {
        eprintln!(
            "note: {} has no `{}` column: the third criterion (speed given up) is left out",
            ranking.results.display(),
            tune::SPEED_FIGURE
        );
    }
    let prefix = args.out.clone().unwrap_or_else(|| args.dir.join(TUNE_STEM));
    let files = ranking.write_files(&prefix)?;
    if args.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&ranking.to_json(&files))?
        );
    } else {
        out!("{}", ranking.table());
        for f in &files {
            outln!("wrote {}", f.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}
