//! The ground truth the indices predict: wheel lift-off and rollover detectors.
//!
//! Both are driven by the logged steps only, hold no clock of their own and give the same events
//! for the same inputs; `reset()` returns them to the start of a run.

use chassis_model::{FrameId, Tyre};
use serde::{Deserialize, Serialize};

/// Slack on the debounce comparison: logged times are sums of a period, so 1.05 − 1.00 may come
/// out a few ulps short of 0.05.
const TIME_SLACK_S: f64 = 1e-9;

/// A wheel that stayed unloaded for the debounce time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LiftoffEvent {
    /// When its load first fell below the threshold (the lift-off itself).
    pub time_s: f64,
    /// Tyre number 1..6.
    pub tyre: u8,
    /// The logged step at which the debounce confirmed it.
    pub confirmed_s: f64,
}

/// Per wheel: a load below `threshold_n` on every logged step for at least `debounce_s` is a
/// lift-off. A step at or above the threshold (a re-touch) resets that wheel, so it can lift off
/// again later. Based on the normal load, not on whether a contact exists: a wheel skimming the
/// ground with no load has lifted off.
#[derive(Debug, Clone, PartialEq)]
pub struct LiftoffDetector {
    threshold_n: f64,
    debounce_s: f64,
    /// When each wheel's current unloaded stretch began.
    onset_s: [Option<f64>; 6],
    /// Whether the current stretch has already been reported.
    reported: [bool; 6],
}

impl LiftoffDetector {
    pub fn new(threshold_n: f64, debounce_s: f64) -> Self {
        Self {
            threshold_n,
            debounce_s,
            onset_s: [None; 6],
            reported: [false; 6],
        }
    }

    pub fn threshold_n(&self) -> f64 {
        self.threshold_n
    }

    /// Whether a load counts as unloaded.
    pub fn is_unloaded(&self, load_n: f64) -> bool {
        load_n < self.threshold_n
    }

    pub fn reset(&mut self) {
        *self = Self::new(self.threshold_n, self.debounce_s);
    }

    /// Take one logged step's loads (tyre order); the lift-offs confirmed on this step, in tyre
    /// order.
    pub fn update(&mut self, time_s: f64, load_n: &[f64; 6]) -> Vec<LiftoffEvent> {
        let mut events = Vec::new();
        for tyre in Tyre::ALL {
            let i = tyre.index();
            if !self.is_unloaded(load_n[i]) {
                self.onset_s[i] = None;
                self.reported[i] = false;
                continue;
            }
            let onset = *self.onset_s[i].get_or_insert(time_s);
            if !self.reported[i] && time_s - onset + TIME_SLACK_S >= self.debounce_s {
                self.reported[i] = true;
                events.push(LiftoffEvent {
                    time_s: onset,
                    tyre: tyre.number,
                    confirmed_s: time_s,
                });
            }
        }
        events
    }
}

/// Why the machine counts as rolled over.
#[derive(Debug, Clone, PartialEq)]
pub enum RolloverCause {
    /// A frame's roll relative to the slope passed the limit.
    RollLimit { frame: FrameId, roll_deg: f64 },
    /// A body other than a wheel touched the ground.
    BodyContact { body: String },
}

impl RolloverCause {
    /// A short stable code for the summary: `roll_limit:front_frame`, `body_contact:<body>`.
    pub fn code(&self) -> String {
        match self {
            RolloverCause::RollLimit {
                frame: FrameId::Front,
                ..
            } => "roll_limit:front_frame".to_string(),
            RolloverCause::RollLimit {
                frame: FrameId::Rear,
                ..
            } => "roll_limit:rear_frame".to_string(),
            RolloverCause::BodyContact { body } => format!("body_contact:{body}"),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct RolloverEvent {
    pub time_s: f64,
    pub cause: RolloverCause,
}

/// Rollover: either frame's roll relative to the slope beyond ±`roll_limit_rad`, or a non-wheel
/// body touching the ground. Latched: reported once, on the first step it happens. When several
/// causes arise on the same step, body contact is named first (it is the direct evidence), then
/// the front frame, then the rear.
#[derive(Debug, Clone, PartialEq)]
pub struct RolloverDetector {
    roll_limit_rad: f64,
    event: Option<RolloverEvent>,
}

impl RolloverDetector {
    pub fn new(roll_limit_rad: f64) -> Self {
        Self {
            roll_limit_rad,
            event: None,
        }
    }

    pub fn reset(&mut self) {
        self.event = None;
    }

    /// The rollover, once it has happened.
    pub fn event(&self) -> Option<&RolloverEvent> {
        self.event.as_ref()
    }

    /// Take one logged step; the rollover if it happens on this step.
    pub fn update(
        &mut self,
        time_s: f64,
        roll_front_rad: f64,
        roll_rear_rad: f64,
        body_ground_contact: Option<&str>,
    ) -> Option<RolloverEvent> {
        if self.event.is_some() {
            return None;
        }
        let past = |roll: f64| roll.abs() > self.roll_limit_rad;
        let cause = if let Some(body) = body_ground_contact {
            RolloverCause::BodyContact {
                body: body.to_string(),
            }
        } else if past(roll_front_rad) {
            RolloverCause::RollLimit {
                frame: FrameId::Front,
                roll_deg: roll_front_rad.to_degrees(),
            }
        } else if past(roll_rear_rad) {
            RolloverCause::RollLimit {
                frame: FrameId::Rear,
                roll_deg: roll_rear_rad.to_degrees(),
            }
        } else {
            return None;
        };
        let event = RolloverEvent { time_s, cause };
        self.event = Some(event.clone());
        Some(event)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.01;

    /// Run the detector over steps k = 0..n, tyre 3 unloaded on steps in `dip`.
    fn run(det: &mut LiftoffDetector, n: u32, dip: std::ops::Range<u32>) -> Vec<LiftoffEvent> {
        let mut events = Vec::new();
        for k in 0..n {
            let mut loads = [1500.0; 6];
            if dip.contains(&k) {
                loads[2] = 10.0;
            }
            events.extend(det.update(f64::from(k) * DT, &loads));
        }
        events
    }

    #[test]
    fn a_dip_shorter_than_the_debounce_is_no_liftoff() {
        let mut det = LiftoffDetector::new(50.0, 0.05);
        // Unloaded on steps 10..15: from 0.10 to 0.14 s, 0.04 s.
        assert!(run(&mut det, 100, 10..15).is_empty());
    }

    #[test]
    fn a_longer_dip_is_exactly_one_liftoff_at_its_onset() {
        let mut det = LiftoffDetector::new(50.0, 0.05);
        // Unloaded from 0.10 s to 0.39 s.
        let events = run(&mut det, 100, 10..40);
        assert_eq!(events.len(), 1, "{events:?}");
        let e = events[0];
        assert_eq!(e.tyre, 3);
        assert_eq!(e.time_s, 10.0 * DT);
        assert_eq!(e.confirmed_s, 15.0 * DT);
    }

    #[test]
    fn retouching_resets_and_a_second_liftoff_is_reported() {
        let mut det = LiftoffDetector::new(50.0, 0.05);
        let mut events = Vec::new();
        for k in 0..100_u32 {
            let unloaded = (10..20).contains(&k) || (50..70).contains(&k);
            let mut loads = [1500.0; 6];
            if unloaded {
                loads[2] = 0.0;
            }
            events.extend(det.update(f64::from(k) * DT, &loads));
        }
        let onsets: Vec<f64> = events.iter().map(|e| e.time_s).collect();
        assert_eq!(onsets, vec![10.0 * DT, 50.0 * DT]);
        det.reset();
        assert_eq!(det, LiftoffDetector::new(50.0, 0.05));
    }

    #[test]
    fn the_load_decides_not_the_contact() {
        // A wheel at exactly the threshold is loaded; just below it is not.
        let det = LiftoffDetector::new(50.0, 0.05);
        assert!(!det.is_unloaded(50.0));
        assert!(det.is_unloaded(49.999));
    }

    #[test]
    fn rollover_by_roll_limit_is_latched() {
        let mut det = RolloverDetector::new(45f64.to_radians());
        assert_eq!(det.update(0.0, 0.5, -0.5, None), None);
        let e = det
            .update(1.25, 0.1, -46f64.to_radians(), None)
            .expect("the rear frame is past the limit");
        assert_eq!(e.time_s, 1.25);
        assert_eq!(e.cause.code(), "roll_limit:rear_frame");
        assert!(
            matches!(e.cause, RolloverCause::RollLimit { frame: FrameId::Rear, roll_deg } if (roll_deg + 46.0).abs() < 1e-9)
        );
        // Reported once only.
        assert_eq!(det.update(1.26, 1.0, -1.0, None), None);
        assert_eq!(det.event().map(|e| e.time_s), Some(1.25));
        det.reset();
        assert_eq!(det.event(), None);
    }

    #[test]
    fn rollover_by_body_contact() {
        let mut det = RolloverDetector::new(45f64.to_radians());
        let e = det
            .update(2.5, 0.0, 0.0, Some("rear_frame"))
            .expect("a frame on the ground is a rollover");
        assert_eq!(e.cause.code(), "body_contact:rear_frame");
        assert_eq!(e.time_s, 2.5);
    }
}
