//! The wheels' drive and brakes of the actuator stage, stepped every physics step:
//! `hydrostatic`, the pump and the six motors (the speed controller, the shared pressure, the
//! anti-spin valves); `service_brakes`, when the wheel brakes join it: parked, going downhill
//! faster than the drive alone can hold, and holding a machine that cannot climb (hill-hold).

mod hydrostatic;
mod service_brakes;

/// The fraction of the way a first-order lag of time constant `tau_s` moves in a step of
/// `dt_s` (all of it without a lag): the drive's valves and the brakes follow their commands
/// by it.
fn lag_fraction(dt_s: f64, tau_s: f64) -> f64 {
    if tau_s > 0.0 {
        dt_s / (tau_s + dt_s)
    } else {
        1.0
    }
}

pub use hydrostatic::{DriveSpec, DriveSpecError, DriveState, HydrostaticDrive};
pub use service_brakes::{BrakeMode, BrakeOrder, BrakeSense, ServiceBrakeSpec, ServiceBrakes};
