//! The machine written for another engine: its twin in MuJoCo's MJCF, what
//! `chassis-sim export mjcf` prints. The same fourteen bodies, placed, weighed and jointed as
//! the simulator builds them (its kinematics, its physics engine's mass properties, its joints'
//! limits, its springs and servos), so the two engines can be held to each other and timed on
//! the same machine.
//!
//! - [`machine`]: the machine gathered from the simulator as plain data (the world a parked run
//!   builds, read back);
//! - [`mjcf`]: that data written as MJCF, with comments on what has no counterpart there;
//! - [`xml`]: the small XML writer both use, numbers written the same way every time.
//!
//! ```
//! let chassis = chassis_model::Chassis::default_asset().expect("the shipped chassis");
//! let text = sim_tools::export::mjcf(&chassis, 30.0).expect("on a 30° slope");
//! assert!(text.contains("<mujoco model=\"forest_6wl\">"));
//! assert_eq!(text.matches("<body ").count(), 14);
//! ```

pub mod machine;
pub mod mjcf;
pub mod xml;

pub use machine::Machine;

/// Why a machine could not be exported.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error(
        "the slope, {slope_deg}°, must lie within 0..{}°",
        machine::MAX_SLOPE_DEG
    )]
    Slope { slope_deg: f64 },
    #[error("building the machine in the simulator")]
    World(#[source] sim::run::RunError),
}

/// The machine of `chassis` on a plane of `slope_deg` as an MJCF document.
pub fn mjcf(chassis: &chassis_model::Chassis, slope_deg: f64) -> Result<String, ExportError> {
    Machine::assemble(chassis, slope_deg).map(|m| mjcf::to_mjcf(&m))
}
