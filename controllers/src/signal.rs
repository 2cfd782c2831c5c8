//! The measured signal a controller regulates and the sign of its error.

use crate::boundary::Observation;
use serde::{Deserialize, Serialize};

/// What a controller watches. Every choice yields an error `e` oriented the same way:
/// positive `e` means "less stable than wanted", to be answered by raising the downhill side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RegulatedSignal {
    /// The whole machine's index; `e = target - index`.
    #[default]
    IndexWhole,
    IndexFront,
    IndexRear,
    /// The smallest of the three indices: the frame closest to tipping.
    IndexMin,
    /// The front frame's roll toward the downhill side (rad); `e = lean - target`.
    RollFront,
    RollRear,
}

impl RegulatedSignal {
    /// The raw measured value (index, or downhill lean in rad).
    pub fn value(self, obs: &Observation) -> f64 {
        let up = obs.uphill_side;
        match self {
            RegulatedSignal::IndexWhole => obs.index_whole,
            RegulatedSignal::IndexFront => obs.index_front,
            RegulatedSignal::IndexRear => obs.index_rear,
            RegulatedSignal::IndexMin => obs.index_whole.min(obs.index_front).min(obs.index_rear),
            RegulatedSignal::RollFront => obs.front.downhill_lean_rad(up),
            RegulatedSignal::RollRear => obs.rear.downhill_lean_rad(up),
        }
    }

    /// Whether the signal is a stability index (the others are a frame's downhill lean).
    pub fn is_index(self) -> bool {
        !matches!(self, RegulatedSignal::RollFront | RegulatedSignal::RollRear)
    }

    /// +1 when a falling value is the danger (indices), -1 when a growing one is (lean).
    pub fn orientation(self) -> f64 {
        if self.is_index() { 1.0 } else { -1.0 }
    }

    /// The oriented pair `(setpoint, measurement)` with `e = setpoint - measurement` positive
    /// when less stable than wanted.
    pub fn oriented(self, target: f64, obs: &Observation) -> (f64, f64) {
        let s = self.orientation();
        (s * target, s * self.value(obs))
    }
}
