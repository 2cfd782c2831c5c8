//! `chassis-sim report paper`: run the paper's cases and write the comparison report.

use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Which report: `paper`, the paper's manoeuvres against this model.
    #[arg(value_parser = ["paper"])]
    which: String,
    /// Folder for README.md and the figures (the repository's copy is docs/paper).
    #[arg(long, default_value = "paper-report")]
    out: PathBuf,
    /// The folder of the paper's scenario files (default: the shipped ones).
    #[arg(long)]
    scenarios: Option<PathBuf>,
    /// Scenarios run at once (default: one per core).
    #[arg(long, short = 'j')]
    jobs: Option<usize>,
    /// TrueType font for the plots' text (default: the system's DejaVu or Liberation sans).
    #[arg(long)]
    font: Option<PathBuf>,
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    // Before any run, so a missing font costs nothing.
    sim_tools::plot::use_font(args.font.as_deref())?;
    let jobs = args.jobs.unwrap_or_else(sim_tools::batch::default_jobs);
    let runs = std::env::temp_dir().join(format!("chassis_sim_report_{}", std::process::id()));
    let scenarios = match &args.scenarios {
        Some(dir) if !dir.is_dir() => {
            anyhow::bail!("--scenarios {}: no such folder", dir.display())
        }
        Some(dir) => dir.clone(),
        None => sim_tools::shipped::scenarios()?.join("paper"),
    };
    let path = sim_tools::paper::write_comparison(
        &scenarios,
        &args.out,
        &runs,
        jobs.max(1),
        sim_tools::progress::Progress::Auto,
    )?;
    let _ = std::fs::remove_dir_all(&runs); // only the folder this command made
    outln!("{}", path.display());
    Ok(ExitCode::SUCCESS)
}
