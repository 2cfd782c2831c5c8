//! `chassis-sim sweep` and `chassis-sim merge`: a scenario over a grid of overrides and random
//! draws, in parallel, resumable, in shards; shards combined. Exit 0 every case ran to the end,
//! 1 a case diverged or could not run (the others are all recorded; counted over every selected
//! case in the folder, those run before included), 2 bad input (a case that loads but whose
//! every run is refused, as by a malformed chassis or rule base file, is bad input too).

use anyhow::Context;
use sim_tools::sweep::{self, Options, Progress, Shard, Sweep};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The sweep file (TOML: a base scenario, axes, Monte-Carlo draws, the map).
    file: PathBuf,
    /// Output folder; run again with the same folder to go on where an interrupted run stopped.
    #[arg(long)]
    out: PathBuf,
    /// Cases run at once, one physics world per thread (default: one per core).
    #[arg(long, short = 'j')]
    jobs: Option<usize>,
    /// Run only the K-th of N deterministic slices (1 <= K <= N), for a job array.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Run only these cases (ids as in results.csv), again if already done, and keep their run
    /// folders (time series, summary, resolved scenario) under runs/.
    #[arg(long = "case", value_name = "ID")]
    cases: Vec<usize>,
    /// Keep every case's run folder (time series, summary, resolved scenario) under runs/.
    #[arg(long)]
    keep_runs: bool,
    /// Run again the cases recorded as diverged or not runnable.
    #[arg(long)]
    retry_failed: bool,
    /// Stop after this many newly run cases (for time-limited jobs; run again to go on).
    #[arg(long, value_name = "N")]
    max_cases: Option<usize>,
    /// No progress output.
    #[arg(long, short = 'q')]
    quiet: bool,
    /// TrueType font for the map's text (default: the system's DejaVu or Liberation sans).
    #[arg(long)]
    font: Option<PathBuf>,
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let sweep = Sweep::load(&sim_tools::shipped::resolve(&args.file)?)?;
    let mut opts = Options::new(&args.out);
    if let Some(j) = args.jobs {
        anyhow::ensure!(j >= 1, "--jobs must be at least 1");
        opts.jobs = j;
    }
    opts.shard = args.shard;
    opts.only = (!args.cases.is_empty()).then(|| args.cases.clone());
    opts.keep_runs = args.keep_runs;
    opts.retry_failed = args.retry_failed;
    opts.max_cases = args.max_cases;
    opts.font.clone_from(&args.font);
    if args.quiet {
        opts.progress = Progress::Quiet;
    }
    if let Some(font) = &args.font {
        sim_tools::plot::use_font(Some(font))?;
    }
    let r = sweep::run(&sweep, &opts)?;
    let throughput = if r.wall_s > 0.0 {
        r.ran as f64 / r.wall_s
    } else {
        0.0
    };
    let shard = args
        .shard
        .map(|s| format!(" (shard {}/{})", s.index, s.count))
        .unwrap_or_default();
    outln!(
        "{}: {} of {} cases{shard}: {} run now ({} diverged, {} could not run), {} already done; \
         {:.1} s, {throughput:.2} cases/s on {} threads",
        sweep.name,
        r.ran + r.skipped,
        r.selected,
        r.ran,
        r.failed,
        r.errors,
        r.skipped,
        r.wall_s,
        opts.jobs
    );
    if r.left > 0 {
        outln!(
            "{} cases left (--max-cases): run the same command again to go on",
            r.left
        );
    }
    if let Some(note) = &r.map_note {
        outln!("map not drawn: {note}");
    }
    for f in &r.files {
        outln!("wrote {}", f.display());
    }
    if let Some((id, why)) = &r.first_error {
        if r.recorded_errors == r.selected {
            anyhow::bail!(
                "{}: no case of the sweep could run; case {id}: {why}",
                args.file.display()
            );
        }
        eprintln!(
            "{} of the {} cases could not run; the first, case {id}: {why}",
            r.recorded_errors, r.selected
        );
    }
    if r.recorded_failed > 0 {
        eprintln!(
            "{} of the {} cases diverged (results.csv has their status)",
            r.recorded_failed, r.selected
        );
    }
    Ok(ExitCode::from(
        if r.recorded_failed + r.recorded_errors > 0 {
            1
        } else {
            0
        },
    ))
}

#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Output folders of the shards (or of any runs of the same sweep).
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Folder for the combined results.
    #[arg(long)]
    out: PathBuf,
    /// TrueType font for the map's text.
    #[arg(long)]
    font: Option<PathBuf>,
}

/// Exit 0 every case of the sweep is in the inputs, 1 some are missing (what is there is
/// written), 2 bad input.
pub fn merge(args: &MergeArgs) -> anyhow::Result<ExitCode> {
    if let Some(font) = &args.font {
        sim_tools::plot::use_font(Some(font))?;
    }
    let r = sweep::merge(&args.dirs, &args.out, args.font.as_deref())
        .context("merging sweep outputs")?;
    outln!(
        "{} of {} cases from {} folders",
        r.cases,
        r.case_count,
        args.dirs.len()
    );
    if let Some(note) = &r.map_note {
        outln!("map not drawn: {note}");
    }
    for f in &r.files {
        outln!("wrote {}", f.display());
    }
    if r.missing.is_empty() {
        Ok(ExitCode::SUCCESS)
    } else {
        let ids: Vec<String> = r.missing.iter().map(ToString::to_string).collect();
        eprintln!(
            "incomplete: {} cases missing (first: {})",
            r.case_count - r.cases,
            ids.join(", ")
        );
        Ok(ExitCode::from(1))
    }
}
