//! The recording's entity paths and its timeline: one place, shared by the writer, the layout and
//! the reader.

use chassis_model::BodyId;

/// The timeline of every temporal row: simulated time, a duration in seconds.
pub const TIMELINE: &str = "sim_time";

/// The 3D scene's root (z up).
pub const WORLD: &str = "world";
pub const TERRAIN: &str = "world/terrain";
pub const MACHINE: &str = "world/machine";
pub const CONTACT_FORCES: &str = "world/contact_forces";
pub const SUPPORT_POLYGON: &str = "world/support_polygon";
pub const TILT_AXIS: &str = "world/tilt_axis";
pub const CM: &str = "world/cm";
pub const EFFECTIVE_FORCE: &str = "world/effective_force";
/// The time series' root.
pub const PLOTS: &str = "plots";
/// The text log of events.
pub const EVENTS: &str = "events";

/// A body's entity under [`MACHINE`], by its model name (`rear_frame`, `leg_front_left`, …).
pub fn body(id: BodyId) -> String {
    format!("{MACHINE}/{}", id.name())
}
