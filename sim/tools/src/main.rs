//! `chassis-sim`: the simulator's command line.
//!
//! Exit codes: 0 success, 1 an expectation failed, 2 bad input or a failed run.

/// `println!` to standard output, without the panic on a closed pipe (see [`commands::stdout`]).
macro_rules! outln {
    () => {
        $crate::commands::stdout(format_args!("\n"))?
    };
    ($($arg:tt)*) => {
        $crate::commands::stdout(format_args!("{}\n", format_args!($($arg)*)))?
    };
}

/// `print!` to standard output, as [`outln!`].
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::commands::stdout(format_args!($($arg)*))?
    };
}

mod commands;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Debug, Parser)]
#[command(
    name = "chassis-sim",
    version,
    about = "Six wheel-legged forest chassis simulator"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario headless: timeseries.csv, summary.json and the resolved scenario.toml;
    /// with --rrd, --spawn or --connect also a Rerun recording of it.
    Run(commands::run::Args),
    /// Run every scenario with an [expect] table; exit 0 all pass, 1 a failure, 2 bad input.
    Check(commands::check::Args),
    /// Run a scenario over a grid of overrides and Monte-Carlo draws, in parallel: results.csv,
    /// summary.md and the stability map; resumable, and in shards with --shard K/N.
    Sweep(commands::sweep::Args),
    /// Combine the output folders of a sweep's shards into the files one run would write.
    Merge(commands::sweep::MergeArgs),
    /// Rank the candidates of a finished sweep (the values of its --by axes) over its other
    /// axes' cases: fewest rollovers, then the largest least index, then the least speed given
    /// up; tune.csv and tune.md beside results.csv.
    Tune(commands::tune::Args),
    /// Run the paper's cases and write the comparison report (markdown and PNG plots).
    Report(commands::report::Args),
    /// Steps per second and real-time factor of the reference scenario (median of runs), and
    /// with --recording the overhead of a viewer recording.
    Bench(commands::bench::Args),
    /// The time-step convergence check: a scenario at its step and at halvings of it.
    Converge(commands::converge::Args),
    /// Wheel centres, tyre contacts, CMs and the paper's index for one pose, as JSON.
    Kinematics(commands::kinematics::Args),
    /// The paper's section 3 analysis: static index on a side slope and the quasi-static
    /// rollover speed over articulation angles.
    Static(commands::static_analysis::Args),
    /// Evaluate a fuzzy rule base (TOML or MATLAB .fis) at one input, like `evalfis`.
    FuzzyEval(commands::fuzzy_eval::Args),
    /// Write the machine as another engine's model: `export mjcf` for MuJoCo.
    Export(commands::export::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => commands::run::run(&args),
        Command::Bench(args) => commands::bench::run(&args),
        Command::Converge(args) => commands::converge::run(&args),
        Command::Check(args) => commands::check::run(&args),
        Command::Report(args) => commands::report::run(&args),
        Command::Sweep(args) => commands::sweep::run(&args),
        Command::Merge(args) => commands::sweep::merge(&args),
        Command::Tune(args) => commands::tune::run(&args),
        Command::Kinematics(args) => commands::kinematics::run(&args),
        Command::Static(args) => commands::static_analysis::run(&args),
        Command::FuzzyEval(args) => commands::fuzzy_eval::run(&args),
        Command::Export(args) => commands::export::run(&args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            // The error and its causes, `: `-separated: each error states only its own failure
            // and hands its cause on as the source.
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
