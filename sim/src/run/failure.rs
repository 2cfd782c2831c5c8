//! Why a run that started stopped before its end: the engine's solution diverged (while the
//! machine settled, or during the manoeuvre), the watchdog found the machine where no machine
//! can be, or the controller said it cannot go on. The stage that finds it sets it in the
//! state, the loop stops, and the summary says it in words: its text is the summary's
//! `failure`, the same words the terminal shows.

use super::watchdog::WatchdogProblem;
use chassis_model::BodyId;
use std::fmt;

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum RunFailure {
    /// The solution diverged `into_s` into the `settle_s` of settling before t = 0.
    DivergedSettling {
        into_s: f64,
        settle_s: f64,
        divergence: Divergence,
    },
    /// The solution diverged in the physics step that ended at `time_s`.
    Diverged { time_s: f64, divergence: Divergence },
    /// The watchdog stopped the run at the log tick at `time_s`.
    Watchdog {
        time_s: f64,
        problem: WatchdogProblem,
    },
    /// The controller reported a failure at the control tick at `time_s`.
    ControllerFailed { time_s: f64, why: String },
}

impl fmt::Display for RunFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunFailure::DivergedSettling {
                into_s,
                settle_s,
                divergence,
            } => write!(
                f,
                "diverged while settling, {into_s:.4} s into the {settle_s:.1} s before t = 0: \
                 {divergence}"
            ),
            RunFailure::Diverged { time_s, divergence } => {
                write!(f, "diverged at t = {time_s:.4} s: {divergence}")
            }
            RunFailure::Watchdog { time_s, problem } => {
                write!(f, "stopped at t = {time_s:.3} s: {problem}")
            }
            RunFailure::ControllerFailed { time_s, why } => {
                write!(f, "the controller failed at t = {time_s:.4} s: {why}")
            }
        }
    }
}

/// The first body whose state is not finite or has run away: where it was and how fast, as
/// the engine had it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Divergence {
    pub body: BodyId,
    pub position_m: [f32; 3],
    pub velocity_m_s: [f32; 3],
}

impl fmt::Display for Divergence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "body {} at position {:?}, velocity {:?} m/s",
            self.body.name(),
            self.position_m,
            self.velocity_m_s
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The words are the summary's `failure` as runs wrote it before the failure had a type:
    /// sweeps' results and the verdicts compare them, so they must not move.
    #[test]
    fn each_failure_reads_as_the_summary_has_always_written_it() {
        let divergence = Divergence {
            body: BodyId::RearFrame,
            position_m: [1.0, f32::NAN, 2.5],
            velocity_m_s: [0.0, 1.0e4, -3.0],
        };
        let cases = [
            (
                RunFailure::DivergedSettling {
                    into_s: 0.0125,
                    settle_s: 1.0,
                    divergence,
                },
                "diverged while settling, 0.0125 s into the 1.0 s before t = 0: body rear_frame \
                 at position [1.0, NaN, 2.5], velocity [0.0, 10000.0, -3.0] m/s",
            ),
            (
                RunFailure::Diverged {
                    time_s: 2.5,
                    divergence,
                },
                "diverged at t = 2.5000 s: body rear_frame at position [1.0, NaN, 2.5], velocity \
                 [0.0, 10000.0, -3.0] m/s",
            ),
            (
                RunFailure::ControllerFailed {
                    time_s: 0.3,
                    why: "FMU x.fmu: doStep failed".into(),
                },
                "the controller failed at t = 0.3000 s: FMU x.fmu: doStep failed",
            ),
        ];
        for (failure, text) in cases {
            assert_eq!(failure.to_string(), text);
        }
    }
}
