//! `chassis-sim fuzzy-eval`: evaluate a rule base the way `evalfis` does: each input named with
//! its universe and whether it was clipped to it, then `output = value` lines.

use anyhow::Context;
use controllers::fuzzy::Fis;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Rule base: a TOML asset or a MATLAB .fis file, or a shipped one
    /// (`assets/fuzzy/anti_rollover_e_ec.toml`).
    file: PathBuf,
    /// Input values in input order, comma separated.
    #[arg(long, value_name = "X1,X2,...", allow_hyphen_values = true)]
    input: String,
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let fis = Fis::load(sim_tools::shipped::resolve_rule_base(&args.file)?)?;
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
    let count = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    outln!(
        "{}: {}, {}, {}",
        fis.name(),
        count(fis.inputs().len(), "input"),
        count(fis.outputs().len(), "output"),
        count(fis.spec().rules.len(), "rule")
    );
    let width = fis
        .inputs()
        .iter()
        .chain(fis.outputs())
        .map(|v| v.name.len())
        .max()
        .unwrap_or(0);
    for (var, &x) in fis.inputs().iter().zip(&inputs) {
        let [lo, hi] = var.range;
        let clipped = x.clamp(lo, hi);
        let note = if clipped == x {
            String::new()
        } else {
            format!(", outside it: clipped to {clipped}")
        };
        outln!(
            "  input  {:<width$} = {x}  (universe {lo} .. {hi}{note})",
            var.name
        );
    }
    for (var, value) in fis.outputs().iter().zip(&outputs) {
        let [lo, hi] = var.range;
        outln!(
            "  output {:<width$} = {value}  (universe {lo} .. {hi})",
            var.name
        );
    }
    Ok(ExitCode::SUCCESS)
}
