//! The roll-levelling law: each frame's lean toward the downhill side, times a gain, clipped to
//! a rate limit, is the differential rate of that frame's leg cylinders (the rear legs for the
//! rear frame, the front legs for the front one), raising the downhill side; the bogies follow
//! their front legs. `assets/fmu/roll_levelling` is the same law in C, as an FMU.

use controllers::{Command, Controller, LegKind, NUM_CYLINDERS, Observation};

#[derive(Debug, Clone)]
pub struct RollLevelling {
    /// Cylinder rate per radian of lean, m/s per rad.
    pub gain_m_s_per_rad: f64,
    /// The largest differential rate, m/s.
    pub max_rate_m_s: f64,
    /// The leg swings at the first tick: the bogies' levelled attitude.
    neutral_swing_rad: Option<[f64; NUM_CYLINDERS]>,
}

impl RollLevelling {
    pub fn new(gain_m_s_per_rad: f64, max_rate_m_s: f64) -> Self {
        RollLevelling {
            gain_m_s_per_rad,
            max_rate_m_s,
            neutral_swing_rad: None,
        }
    }
}

impl Controller for RollLevelling {
    fn update(&mut self, obs: &Observation) -> Command {
        let up = obs.uphill_side;
        let mut command = Command::hold();
        let neutral = *self.neutral_swing_rad.get_or_insert(obs.leg_swing_rad);
        command.level_bogies(obs, &neutral);
        for (legs, frame) in [(LegKind::Rear, &obs.rear), (LegKind::Front, &obs.front)] {
            let u = (self.gain_m_s_per_rad * frame.downhill_lean_rad(up))
                .clamp(-self.max_rate_m_s, self.max_rate_m_s);
            command.set_differential_rate(&[legs], up, u);
        }
        command
    }

    fn reset(&mut self) {
        self.neutral_swing_rad = None;
    }

    fn name(&self) -> &str {
        "roll_levelling"
    }
}
