//! `chassis-sim kinematics`: the product-of-exponentials model at one pose and the machine
//! standing there (`chassis_model::standing`), on level ground or a side slope, as a table or
//! as JSON, with each tyre's load on level ground: rolling freely (`chassis_model::statics`) and
//! parked on the brakes (the physics, at the nominal pose).

use chassis_model::Side;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Chassis description (TOML); the shipped forest_6wl when left out.
    chassis: Option<PathBuf>,
    /// Joint angles, as KEY=DEGREES: articulation_deg, waist_pitch_deg, waist_roll_deg, rear_deg,
    /// front_deg, bogie_deg (both sides), or one cylinder's leg, e.g. rear_left_deg. Unset angles
    /// keep the chassis's nominal pose.
    #[arg(long = "pose", value_name = "KEY=DEGREES")]
    pose: Vec<String>,
    /// Side-slope angle under the machine: the weight leans downhill by it (0: level ground).
    #[arg(long, default_value_t = 0.0)]
    slope_deg: f64,
    /// The side the slope rises to; the downhill side's tyres form the paper's tilt axis.
    #[arg(long, value_enum, default_value = "left", conflicts_with = "downhill")]
    uphill: SideArg,
    /// The downhill side instead of --uphill (the opposite one).
    #[arg(long, value_enum)]
    downhill: Option<SideArg>,
    /// Print JSON instead of tables.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum SideArg {
    Left,
    Right,
}

impl From<SideArg> for Side {
    fn from(s: SideArg) -> Self {
        match s {
            SideArg::Left => Side::Left,
            SideArg::Right => Side::Right,
        }
    }
}

pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let chassis = super::load_chassis(args.chassis.as_deref())?;
    let uphill = match args.downhill {
        Some(d) => Side::from(d).opposite(),
        None => args.uphill.into(),
    };
    let k = sim_tools::inspect::kinematics::analyse(chassis, &args.pose, args.slope_deg, uphill)?;
    if let Some(w) = k.warning() {
        eprintln!("warning: {w}");
    }
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&k.json())?);
    } else {
        out!("{}", k.table());
    }
    Ok(ExitCode::SUCCESS)
}
