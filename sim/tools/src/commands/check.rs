//! `chassis-sim check`: run every scenario with expectations under the given paths, print one
//! line each, write the JSON and JUnit reports. Exit 0 all pass, 1 an expectation failed,
//! 2 bad input.

use sim_tools::batch;
use sim_tools::check::{self, Options};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario files or folders (searched recursively for .toml files); a path that does not
    /// exist names a shipped one (`paper`, `validation/tilt_table_straight`). Default
    /// `scenarios`, the shipped ones when there is no such folder here.
    paths: Vec<PathBuf>,
    /// Check the shipped scenarios (embedded in the binary), wherever this runs.
    #[arg(long, conflicts_with = "paths")]
    shipped: bool,
    /// No progress lines or bar while the scenarios run.
    #[arg(long, short = 'q')]
    quiet: bool,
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
    let paths = if args.shipped {
        vec![sim_tools::shipped::scenarios()?]
    } else if args.paths.is_empty() {
        vec![sim_tools::shipped::resolve(Path::new("scenarios"))?]
    } else {
        let resolved: Result<Vec<PathBuf>, _> = args
            .paths
            .iter()
            .map(|p| sim_tools::shipped::resolve(p))
            .collect();
        resolved?
    };
    let shipped = paths
        .iter()
        .any(|p| sim_tools::shipped::relative(p).is_some());
    anyhow::ensure!(
        !(shipped && args.update_golden),
        "--update-golden rewrites the golden traces of scenario files in a checkout; the shipped \
         scenarios are built into the binary"
    );
    if shipped && !args.shipped {
        eprintln!("no such path here: checking the shipped scenarios of that name");
    }
    let files = batch::discover(&paths)?;
    let scenarios = batch::load_all(&files)?;
    let mut opts = Options::new(&args.report);
    if let Some(j) = args.jobs {
        anyhow::ensure!(j >= 1, "--jobs must be at least 1");
        opts.jobs = j;
    }
    opts.update_golden = args.update_golden;
    if !args.quiet {
        opts.progress = sim_tools::progress::Progress::Auto;
    }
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
