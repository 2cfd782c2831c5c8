//! `chassis-sim check`: run every scenario with expectations under the given paths, print one
//! line each, write the JSON and JUnit reports. Exit 0 all pass, 1 an expectation failed,
//! 2 bad input.

use sim_tools::batch;
use sim_tools::check::{self, Options};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario files or folders (searched recursively for .toml files).
    #[arg(default_value = "scenarios")]
    paths: Vec<PathBuf>,
    /// Scenarios run at once, one physics world per thread (default: one per core).
    #[arg(long, short = 'j')]
    jobs: Option<usize>,
    /// Folder for check.json, check.xml (JUnit) and each run's outputs (runs/).
    #[arg(long, default_value = "check-report")]
    report: PathBuf,
    /// Rewrite the golden traces from this check's runs instead of comparing with them.
    #[arg(long)]
    update_golden: bool,
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let files = batch::discover(&args.paths)?;
    let scenarios = batch::load_all(&files)?;
    let mut opts = Options::new(&args.report);
    if let Some(j) = args.jobs {
        anyhow::ensure!(j >= 1, "--jobs must be at least 1");
        opts.jobs = j;
    }
    opts.update_golden = args.update_golden;
    let outcome = check::run_all(&scenarios, &opts)?;
    for line in outcome.lines() {
        outln!("{line}");
    }
    let (json, xml) = check::write_reports(&outcome, &args.report)?;
    for s in &outcome.scenarios {
        if let Some(g) = &s.golden_updated {
            outln!("golden trace rewritten: {g}");
        }
    }
    outln!(
        "{} passed, {} failed, {} could not be checked, {} without expectations; {:.1} s; \
         reports: {}, {}",
        outcome.passed,
        outcome.failed,
        outcome.errors,
        outcome.without_expectations.len(),
        outcome.wall_s,
        json.display(),
        xml.display()
    );
    Ok(ExitCode::from(
        u8::try_from(outcome.exit_code()).unwrap_or(2),
    ))
}
