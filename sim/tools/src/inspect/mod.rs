//! The machine analysed without a run of the step loop (but for the parked loads): the
//! kinematics at one pose and the paper's quasi-static analysis, as plain data for the command
//! line's tables and JSON and for the Python package.

pub mod kinematics;
pub mod statics;
