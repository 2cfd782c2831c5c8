//! `chassis-sim static`: the paper's section 3 analysis for a chassis.

use chassis_model::steering::{StaticRow, TurnDirection};
use std::path::PathBuf;
use std::process::ExitCode;

use sim_tools::inspect::statics::PAPER_BOUND_M_S;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Chassis description (TOML); the shipped forest_6wl when left out.
    chassis: Option<PathBuf>,
    /// Side-slope angle.
    #[arg(long, default_value_t = 30.0)]
    slope_deg: f64,
    /// Largest articulation angle of the table; rows run from 0 in 5° steps up to it.
    #[arg(long, default_value_t = 30.0)]
    articulation_deg: f64,
    /// The side the slope rises to.
    #[arg(long, value_enum, default_value = "left")]
    uphill: super::kinematics::SideArg,
    /// Turn towards the uphill side (the paper's dangerous case) or downhill.
    #[arg(long, value_enum, default_value = "uphill")]
    turn: TurnArg,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum TurnArg {
    Uphill,
    Downhill,
}

fn speed(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |v| format!("{v:.2}"))
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let chassis = super::load_chassis(args.chassis.as_deref())?;
    let turn = match args.turn {
        TurnArg::Uphill => TurnDirection::Uphill,
        TurnArg::Downhill => TurnDirection::Downhill,
    };
    let s = sim_tools::inspect::statics::analyse(
        chassis,
        args.slope_deg,
        args.articulation_deg,
        args.uphill.into(),
        turn,
    )?;
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&s.json())?);
    } else {
        print_table(&s.chassis, args, &s.rows)?;
    }
    Ok(ExitCode::SUCCESS)
}

fn print_table(
    chassis: &chassis_model::Chassis,
    args: &Args,
    rows: &[StaticRow],
) -> std::io::Result<()> {
    let axis = chassis.tilt_axis(chassis_model::Side::from(args.uphill).opposite());
    outln!(
        "{}: {}° side slope, uphill on the {}, turning {}; paper's tilt axis {}-{}",
        chassis.source(),
        args.slope_deg,
        chassis_model::Side::from(args.uphill).name(),
        if matches!(args.turn, TurnArg::Uphill) {
            "uphill"
        } else {
            "downhill"
        },
        axis[0].number,
        axis[1].number
    );
    outln!(
        "{:>6} {:>8} {:>8} {:>6} {:>9} {:>9} {:>5} {:>9} {:>9} {:>9}",
        "art°",
        "R_front",
        "r_cm",
        "h",
        "i_axis",
        "i_min",
        "edge",
        "v_level",
        "v_axis",
        "v_min"
    );
    outln!(
        "{:>6} {:>8} {:>8} {:>6} {:>9} {:>9} {:>5} {:>9} {:>9} {:>9}",
        "",
        "m",
        "m",
        "m",
        "static",
        "static",
        "",
        "m/s",
        "m/s",
        "m/s"
    );
    for r in rows {
        outln!(
            "{:>6.1} {:>8} {:>8} {:>6.3} {:>9.3} {:>9.3} {:>5} {:>9} {:>9} {:>9}",
            r.articulation_deg,
            r.front_radius_m.map_or("inf".into(), |v| format!("{v:.3}")),
            r.cm_radius_m.map_or("inf".into(), |v| format!("{v:.3}")),
            r.cm_height_m,
            r.index_paper_axis,
            r.index_polygon_min,
            format!("{}-{}", r.polygon_min_edge[0], r.polygon_min_edge[1]),
            speed(r.v_level_paper_m_s),
            speed(r.v_slope_paper_axis_m_s),
            speed(r.v_slope_polygon_m_s),
        );
    }
    outln!();
    outln!(
        "i_axis, i_min: static index i = d/h about the paper's axis and the least over the support polygon."
    );
    outln!(
        "v_level: the paper's bound v = sqrt(g*r*d/h) on level ground (r = r_cm; the paper gives {PAPER_BOUND_M_S} m/s for its chassis)."
    );
    outln!(
        "v_axis, v_min: steady-turn speed on this slope at which i_axis, i_min reach zero (0 = unstable at rest)."
    );
    Ok(())
}
