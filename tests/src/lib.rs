//! Integration tests live in `tests/`; this library holds what they share with the examples:
//! [`fmu`] builds the controller FMUs of `assets/fmu/` from C.

pub mod fmu;
