//! The chassis as a Rapier articulated rigid-body model.
//!
//! Every body of [`chassis_model::BodyId`] becomes a rigid body placed where the kinematics puts
//! it; the joints are all impulse joints (maximal coordinates), because the cylinders close a
//! loop at every leg (frame → barrel → rod → leg → frame), impulse joints write back the
//! constraint impulses the cylinder forces are read from, and a multibody tree with impulse
//! loop closures, tried on the parked machine, diverged and ran ten times slower. The joints:
//!
//! - waist: one generic joint between the frames at W, linear axes locked, each rotation locked,
//!   free with limits or driven, as the chassis description says (AngZ yaw, AngY pitch, AngX roll);
//! - legs: a revolute hinge each, whose angle is the swing angle (both frames are parallel at
//!   swing zero, so the joint's zero is the kinematics' zero);
//! - wheels: one generic joint each, free to spin about the axle (a stiff speed servo with a
//!   torque limit driving it; braked, a stiff servo holding the spin angle at which the wheel
//!   stopped, up to the same limit) and to move along the frame's downward normal
//!   against a spring-damper (the tyre's radial compliance, which makes the four-wheel front
//!   support share its load instead of rocking on three wheels); the ball collider is the tyre;
//! - cylinders: parent → barrel spherical at B, barrel → rod prismatic along B→C (the actuator),
//!   rod → leg spherical at C. The idle spin of barrel and rod about their own axis is harmless.

pub mod actuate;
mod build;
pub mod convert;
pub mod sense;

pub use build::{ContactModel, Vehicle, build_vehicle};

/// Projected Gauss-Seidel iterations per substep. Two instead of the engine's one cut the parked
/// machine's creep on 30° from 12 mm/s to 3 mm/s for about a fifth more step time.
pub const PGS_ITERATIONS: usize = 2;

/// Solve tyre friction in the engine's position-correcting pass as well as in its velocity pass.
/// By default friction sits out the correcting pass, so every joint correction may slide the
/// tyres a little: parked on 30° that alone let the machine creep several mm/s. With it, the
/// legs' armature (see the chassis asset) and brakes that hold an angle, the parked machine
/// holds to about 0.04 mm/s.
pub const FRICTION_IN_BIAS_PASS: bool = true;

#[cfg(test)]
mod tests;
