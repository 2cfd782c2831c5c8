//! What the six wheel-legged forest chassis is: its description, its screw-theory kinematics, its
//! cylinder geometry and its stability measures, as pure functions with no physics engine.
//!
//! ```
//! use chassis_model::{Chassis, Kinematics, Pose, stability};
//! use nalgebra::Vector3;
//!
//! let chassis = Chassis::default_asset().expect("the shipped chassis is valid");
//! let pose = Pose::nominal(&chassis);
//! let config = Kinematics::new(&chassis).configuration(&pose);
//! let contacts = config.contacts(chassis.wheel_radius(), &Vector3::z());
//! let hull = stability::support_polygon(&contacts, &Vector3::z());
//! let weight = Vector3::new(0.0, 0.0, -9.81 * config.whole.mass_kg);
//! let (_, _, least) = stability::min_polygon_stability(&contacts, &hull, &config.whole.cm(), &weight)
//!     .expect("six contacts make a polygon");
//! assert!(least.index > 0.0, "standing on level ground is stable");
//! ```

pub mod check;
pub mod cylinder;
pub mod description;
pub mod error;
pub mod kinematics;
pub mod model;
pub mod screw;
pub mod stability;
pub mod standing;
pub mod statics;
pub mod steering;

/// Standard gravity, m/s², the value every analysis and run of the chassis uses.
pub const GRAVITY_M_S2: f64 = 9.81;

pub use check::Checks;
pub use cylinder::{CylinderRatings, SwingMechanism};
pub use description::ChassisDescription;
pub use error::{ChassisError, Problem};
pub use kinematics::{BodyId, Configuration, Kinematics, MassPoint, Pose};
pub use model::{Chassis, CylinderId, FrameId, LegKind, Side, Tyre, WheelMount};
