//! `chassis-sim fuzzy-eval`: evaluate a rule base the way `evalfis` does.

use anyhow::Context;
use controllers::fuzzy::Fis;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Rule base: a TOML asset or a MATLAB .fis file.
    file: PathBuf,
    /// Input values in input order, comma separated.
    #[arg(long, value_name = "X1,X2,...", allow_hyphen_values = true)]
    input: String,
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let fis = Fis::load(&args.file)?;
    let inputs = args
        .input
        .split(',')
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .with_context(|| format!("--input: {s:?} is not a number"))
        })
        .collect::<anyhow::Result<Vec<f64>>>()?;
    let outputs = fis
        .eval(&inputs)
        .with_context(|| format!("evaluating {}", args.file.display()))?;
    for (var, value) in fis.outputs().iter().zip(&outputs) {
        outln!("{} = {value}", var.name);
    }
    Ok(ExitCode::SUCCESS)
}
