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
/// The ground point under the CM, its axes the world's: the 3D view's origin, so the view's
/// camera follows the machine. What is logged under it moves with it.
pub const FOLLOW: &str = "world/follow";
/// Gravity's direction, an arrow above the machine (under [`FOLLOW`]).
pub const GRAVITY: &str = "world/follow/gravity";
/// The slope's uphill direction, an arrow on the ground beside the machine (under [`FOLLOW`]).
pub const UPHILL: &str = "world/follow/uphill";
/// A level (horizontal) line across the slope through the followed point (under [`FOLLOW`]).
pub const LEVEL: &str = "world/follow/level";
/// A label where the machine was when it rolled over, from then on.
pub const ROLLOVER: &str = "world/rollover";
/// The text beside the 3D view: the logged step's time, speed, articulation, roll and indices.
pub const OVERLAY: &str = "overlay";
/// The time series' root.
pub const PLOTS: &str = "plots";
/// The rollover's marker in the stability angles' plot.
pub const ROLLOVER_MARKER: &str = "plots/stability_angle_deg/rollover";
/// The text log of events.
pub const EVENTS: &str = "events";

/// A body's entity under [`MACHINE`], by its model name (`rear_frame`, `leg_front_left`, …).
pub fn body(id: BodyId) -> String {
    format!("{MACHINE}/{}", id.name())
}
