//! The chassis as a Rapier articulated rigid-body model: a tree of impulse joints.
//!
//! The machine's fourteen bodies (two frames, six legs, six wheels) are rigid bodies placed by
//! the kinematics and joined in a tree by thirteen impulse joints, about 85 one-dimensional
//! constraint rows solved by the engine's PGS iterations with the ground contacts (reduced
//! coordinates were measured slower in rapier 0.36: `docs/performance.md`). The joints' error
//! against the kinematics is the iterations' residual, held under a millimetre by the default
//! solver settings (`run::tests`). The joints:
//!
//! - waist: one joint through W, its linear axes locked, its yaw (steering, a stiff position
//!   servo up to the waist's torque), pitch and roll each free with limits or locked, the
//!   limits given in the engine's measure for the present pitch and roll;
//! - legs: a hinge each, whose coordinate is the swing angle, limited to the swing range (the
//!   cylinder's stroke ends);
//! - wheels: a joint each, free to spin about the axle (driven by a torque from the hydrostatic
//!   drive, held by a parking brake spring) and to move along the frame's downward normal
//!   against a spring-damper (the tyre's radial compliance, which makes the four-wheel front
//!   support share its load); the ball collider is the tyre;
//! - cylinders: no bodies. Each is a force element between its pins B and C; the hydraulic
//!   model ([`crate::hydraulics`]) gives its oil spring, which acts on the leg's hinge through
//!   the mounting triangle's lever arm (eqs 7-12) as an implicit spring-damper bounded by the
//!   relief limits, as MuJoCo turns a tendon actuator into a generalized force. The barrel's
//!   and rod's masses ride on the bodies they are pinned to.

mod build;
pub mod convert;
pub mod inputs;
pub mod readout;

pub use build::{ContactModel, Vehicle, build_vehicle, tyre_radial_axis};

/// Solve tyre friction in the engine's position-correcting pass as well as in its velocity pass.
/// By default friction sits out the correcting pass, so every joint correction may slide the
/// tyres a little: parked on 30° that alone let the machine creep several mm/s. With it, the
/// legs' armature (see the chassis asset) and brakes that hold an angle, the parked machine
/// holds to about 0.04 mm/s.
pub const FRICTION_IN_BIAS_PASS: bool = true;
