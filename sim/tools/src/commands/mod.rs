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

pub use sim::run::load_chassis;
