//! One module per subcommand.

pub mod bench;
pub mod check;
pub mod converge;
pub mod fuzzy_eval;
pub mod kinematics;
pub mod report;
pub mod run;
pub mod static_analysis;
pub mod sweep;

use anyhow::Context;
use chassis_model::Chassis;
use std::path::Path;

/// The chassis named on the command line, or the shipped one.
pub fn load_chassis(path: Option<&Path>) -> anyhow::Result<Chassis> {
    match path {
        Some(p) => Chassis::load(p).context("loading the chassis description"),
        None => Chassis::default_asset().context("the embedded chassis description"),
    }
}
