//! The chassis as a Rapier articulated rigid-body model: a tree in reduced coordinates.
//!
//! The machine's fourteen bodies (two frames, six legs, six wheels) form one multibody rooted at
//! the rear frame, whose coordinates are exactly the kinematics' joint coordinates (the waist's
//! yaw, pitch and roll, the six swing angles), plus each tyre's radial travel and spin. No
//! constraint row holds a joint together: the engine integrates the tree's generalized
//! coordinates, so a light leg between a heavy frame and a wheel costs nothing in convergence.
//! The only rows are the ground contacts, the joint limits, the steering servo and the six
//! cylinders. The joints:
//!
//! - waist: three hinges through W in the kinematics' order, yaw (steering, a stiff position
//!   servo up to the waist's torque), then pitch, then roll (free with limits, or locked), joined
//!   by two links without mass;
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

pub use build::{ContactModel, Vehicle, build_vehicle};

/// Solve tyre friction in the engine's position-correcting pass as well as in its velocity pass.
/// By default friction sits out the correcting pass, so every joint correction may slide the
/// tyres a little: parked on 30° that alone let the machine creep several mm/s. With it, the
/// legs' armature (see the chassis asset) and brakes that hold an angle, the parked machine
/// holds to about 0.04 mm/s.
pub const FRICTION_IN_BIAS_PASS: bool = true;
