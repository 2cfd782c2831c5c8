//! The wheels' drive and brakes of the actuator stage, stepped every physics step:
//! `hydrostatic`, the pump and the six motors (the speed controller, the shared pressure, the
//! anti-spin valves); `service_brakes`, when the wheel brakes join it: parked, going downhill
//! faster than the drive alone can hold, and holding a machine that cannot climb (hill-hold).

mod hydrostatic;
mod service_brakes;

pub use hydrostatic::{DriveSpec, DriveSpecError, DriveState, HydrostaticDrive};
pub use service_brakes::{BrakeMode, BrakeOrder, BrakeSense, ServiceBrakeSpec, ServiceBrakes};
