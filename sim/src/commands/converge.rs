//! `chassis-sim converge`: the time-step convergence check behind the default timing. Runs a
//! scenario at its step and at successive halvings of it (the substep count fixed, so each
//! substep halves too) and prints every summary figure with its relative change.

use sim::metrics::Summary;
use sim::scenario::Scenario;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file; the shipped default (the paper's 30° articulation at 9 m/s) when left out.
    scenario: Option<PathBuf>,
    /// How many times to halve the step.
    #[arg(long, default_value_t = 1)]
    halvings: u32,
    /// Override a key of the scenario.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

/// The figures compared, by summary name.
fn figures(s: &Summary) -> Vec<(&'static str, Option<f64>)> {
    vec![
        ("min_index", s.min_index),
        ("min_index_time_s", s.min_index_time_s),
        ("min_index_front", s.min_index_front),
        ("min_index_rear", s.min_index_rear),
        ("min_index_polygon", s.min_index_polygon),
        ("max_abs_ltr", s.max_abs_ltr),
        ("first_liftoff_s", s.first_liftoff_s),
        ("rollover_time_s", s.rollover_time_s),
        ("max_cylinder_force_n", s.max_cylinder_force_n),
        ("tilt_liftoff_deg", s.tilt_liftoff_deg),
        ("tilt_tip_deg", s.tilt_tip_deg),
        ("circle_liftoff_speed_m_s", s.circle_liftoff_speed_m_s),
    ]
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let load = |extra: &[String]| {
        let mut sets = args.set.clone();
        sets.extend_from_slice(extra);
        match &args.scenario {
            Some(p) => Scenario::load(p, &sets),
            None => Scenario::load_default(&sets),
        }
    };
    let base = load(&[])?;
    let chassis = super::load_chassis(base.chassis.as_deref())?;
    let dir = std::env::temp_dir().join(format!("chassis-sim-converge-{}", std::process::id()));
    let mut columns: Vec<(f64, Summary)> = Vec::new();
    for k in 0..=args.halvings {
        let dt = base.timing.dt_s / f64::from(1u32 << k);
        let scenario = load(&[format!("timing.dt_s={dt}")])?;
        let controller = scenario.controller.build(std::path::Path::new("."))?;
        let summary = sim::run::run(&scenario, &chassis, controller, &dir.join(k.to_string()))?;
        columns.push((dt, summary));
    }
    let _ = std::fs::remove_dir_all(&dir);
    println!(
        "scenario: {}  ({} solver substeps per step)",
        base.name, base.timing.solver_iterations
    );
    print!("{:<26}", "figure");
    for (dt, _) in &columns {
        print!("{:>14}", format!("dt {dt}"));
    }
    println!("{:>12}", "last change");
    let rows: Vec<Vec<(&str, Option<f64>)>> = columns.iter().map(|(_, s)| figures(s)).collect();
    for i in 0..rows[0].len() {
        let values: Vec<Option<f64>> = rows.iter().map(|r| r[i].1).collect();
        if values.iter().all(Option::is_none) {
            continue;
        }
        print!("{:<26}", rows[0][i].0);
        for v in &values {
            match v {
                Some(v) => print!("{v:>14.5}"),
                None => print!("{:>14}", "-"),
            }
        }
        let n = values.len();
        match (values[n.saturating_sub(2)], values[n - 1]) {
            (Some(a), Some(b)) if n > 1 && b != 0.0 => {
                println!("{:>11.2}%", 100.0 * (a - b).abs() / b.abs())
            }
            _ => println!("{:>12}", "-"),
        }
    }
    for (dt, s) in &columns {
        println!(
            "dt {dt}: {:?}, real-time factor {:.1}",
            s.status,
            s.realtime_factor.unwrap_or(0.0)
        );
    }
    Ok(ExitCode::SUCCESS)
}
