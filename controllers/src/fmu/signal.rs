//! The observation's signals by name, with their units: what an FMU input can be fed.

use crate::boundary::{CylinderId, FrameState, NUM_CYLINDERS, Observation, Side};
use serde::{Deserialize, Serialize};

/// The unit of a signal or a command, as FMI names it and as SI base-unit exponents
/// (m, s, rad), so that an FMU that names a unit differently but defines it the same passes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    One,
    Second,
    Metre,
    MetrePerSecond,
    Radian,
    RadianPerSecond,
}

impl Unit {
    /// The name FMI model descriptions usually give it.
    pub fn name(self) -> &'static str {
        match self {
            Unit::One => "1",
            Unit::Second => "s",
            Unit::Metre => "m",
            Unit::MetrePerSecond => "m/s",
            Unit::Radian => "rad",
            Unit::RadianPerSecond => "rad/s",
        }
    }

    /// Exponents of m, s and rad.
    pub fn exponents(self) -> [i32; 3] {
        match self {
            Unit::One => [0, 0, 0],
            Unit::Second => [0, 1, 0],
            Unit::Metre => [1, 0, 0],
            Unit::MetrePerSecond => [1, -1, 0],
            Unit::Radian => [0, 0, 1],
            Unit::RadianPerSecond => [0, -1, 1],
        }
    }
}

/// A frame's quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FrameQuantity {
    Roll,
    Pitch,
    RollRate,
    PitchRate,
    /// The roll toward the downhill side ([`FrameState::downhill_lean_rad`]).
    DownhillLean,
    DownhillLeanRate,
}

impl FrameQuantity {
    const ALL: [Self; 6] = [
        Self::Roll,
        Self::Pitch,
        Self::RollRate,
        Self::PitchRate,
        Self::DownhillLean,
        Self::DownhillLeanRate,
    ];

    fn name_unit(self) -> (&'static str, Unit) {
        match self {
            Self::Roll => ("roll_rad", Unit::Radian),
            Self::Pitch => ("pitch_rad", Unit::Radian),
            Self::RollRate => ("roll_rate_rad_s", Unit::RadianPerSecond),
            Self::PitchRate => ("pitch_rate_rad_s", Unit::RadianPerSecond),
            Self::DownhillLean => ("downhill_lean_rad", Unit::Radian),
            Self::DownhillLeanRate => ("downhill_lean_rate_rad_s", Unit::RadianPerSecond),
        }
    }
}

/// A per-cylinder array of the observation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CylinderQuantity {
    Length,
    Rate,
    Swing,
}

impl CylinderQuantity {
    const ALL: [Self; 3] = [Self::Length, Self::Rate, Self::Swing];

    fn name_unit(self) -> (&'static str, Unit) {
        match self {
            Self::Length => ("cylinder_length_m", Unit::Metre),
            Self::Rate => ("cylinder_rate_m_s", Unit::MetrePerSecond),
            Self::Swing => ("leg_swing_rad", Unit::Radian),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    Time,
    Dt,
    Speed,
    Articulation,
    Frame {
        front: bool,
        quantity: FrameQuantity,
    },
    IndexWhole,
    IndexFront,
    IndexRear,
    IndexMin,
    Cylinder {
        quantity: CylinderQuantity,
        index: usize,
    },
    Slope,
    UphillSign,
}

/// One signal of the [`Observation`], named as in a scenario's `[controller.inputs]`:
/// `speed_m_s`, `front.roll_rad`, `cylinder_length_m.rear_left`, ... ([`Signal::all`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct Signal(Source);

const PLAIN: [(Source, &str, Unit); 10] = [
    (Source::Time, "time_s", Unit::Second),
    (Source::Dt, "dt_s", Unit::Second),
    (Source::Speed, "speed_m_s", Unit::MetrePerSecond),
    (Source::Articulation, "articulation_rad", Unit::Radian),
    (Source::IndexWhole, "index_whole", Unit::One),
    (Source::IndexFront, "index_front", Unit::One),
    (Source::IndexRear, "index_rear", Unit::One),
    (Source::IndexMin, "index_min", Unit::One),
    (Source::Slope, "slope_rad", Unit::Radian),
    (Source::UphillSign, "uphill_sign", Unit::One),
];

impl Signal {
    /// Every signal, in a fixed order: the plain ones, each frame's, each cylinder's.
    pub fn all() -> Vec<Signal> {
        let mut out: Vec<Signal> = PLAIN.iter().map(|p| Signal(p.0)).collect();
        for front in [true, false] {
            for quantity in FrameQuantity::ALL {
                out.push(Signal(Source::Frame { front, quantity }));
            }
        }
        for quantity in CylinderQuantity::ALL {
            for index in 0..NUM_CYLINDERS {
                out.push(Signal(Source::Cylinder { quantity, index }));
            }
        }
        out
    }

    pub fn name(self) -> String {
        match self.0 {
            Source::Frame { front, quantity } => {
                let frame = if front { "front" } else { "rear" };
                format!("{frame}.{}", quantity.name_unit().0)
            }
            Source::Cylinder { quantity, index } => {
                format!(
                    "{}.{}",
                    quantity.name_unit().0,
                    CylinderId::ALL[index].name()
                )
            }
            plain => PLAIN
                .iter()
                .find(|p| p.0 == plain)
                .map_or_else(String::new, |p| p.1.to_string()),
        }
    }

    pub fn unit(self) -> Unit {
        match self.0 {
            Source::Frame { quantity, .. } => quantity.name_unit().1,
            Source::Cylinder { quantity, .. } => quantity.name_unit().1,
            plain => PLAIN
                .iter()
                .find(|p| p.0 == plain)
                .map_or(Unit::One, |p| p.2),
        }
    }

    /// The signal's value in `obs`.
    pub fn value(self, obs: &Observation) -> f64 {
        let up = obs.uphill_side;
        match self.0 {
            Source::Time => obs.time_s,
            Source::Dt => obs.dt_s,
            Source::Speed => obs.speed_m_s,
            Source::Articulation => obs.articulation_rad,
            Source::Frame { front, quantity } => {
                let f: &FrameState = if front { &obs.front } else { &obs.rear };
                match quantity {
                    FrameQuantity::Roll => f.roll_rad,
                    FrameQuantity::Pitch => f.pitch_rad,
                    FrameQuantity::RollRate => f.roll_rate_rad_s,
                    FrameQuantity::PitchRate => f.pitch_rate_rad_s,
                    FrameQuantity::DownhillLean => f.downhill_lean_rad(up),
                    FrameQuantity::DownhillLeanRate => f.downhill_lean_rate_rad_s(up),
                }
            }
            Source::IndexWhole => obs.index_whole,
            Source::IndexFront => obs.index_front,
            Source::IndexRear => obs.index_rear,
            Source::IndexMin => obs.index_whole.min(obs.index_front).min(obs.index_rear),
            Source::Cylinder { quantity, index } => match quantity {
                CylinderQuantity::Length => obs.cylinder_length_m[index],
                CylinderQuantity::Rate => obs.cylinder_rate_m_s[index],
                CylinderQuantity::Swing => obs.leg_swing_rad[index],
            },
            Source::Slope => obs.slope_rad,
            Source::UphillSign => match up {
                Side::Left => 1.0,
                Side::Right => -1.0,
            },
        }
    }
}

impl TryFrom<String> for Signal {
    type Error = String;

    fn try_from(name: String) -> Result<Self, Self::Error> {
        Signal::all()
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| {
                format!(
                    "unknown signal `{name}`: one of time_s, dt_s, speed_m_s, articulation_rad, \
                     index_whole, index_front, index_rear, index_min, slope_rad, uphill_sign, \
                     front.<q> and rear.<q> (q: roll_rad, pitch_rad, roll_rate_rad_s, \
                     pitch_rate_rad_s, downhill_lean_rad, downhill_lean_rate_rad_s), \
                     cylinder_length_m.<cyl>, cylinder_rate_m_s.<cyl>, leg_swing_rad.<cyl> \
                     (cyl: rear_left .. bogie_right)"
                )
            })
    }
}

impl From<Signal> for String {
    fn from(s: Signal) -> String {
        s.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_signal_name_reads_back_to_itself_and_names_are_unique() {
        let all = Signal::all();
        assert_eq!(all.len(), 10 + 2 * 6 + 3 * 6);
        for (i, s) in all.iter().enumerate() {
            assert_eq!(Signal::try_from(s.name()), Ok(*s));
            assert!(
                all[..i].iter().all(|o| o.name() != s.name()),
                "{}",
                s.name()
            );
        }
        let e = Signal::try_from("front.yaw_rad".to_string()).expect_err("no such signal");
        assert!(e.contains("unknown signal `front.yaw_rad`"), "{e}");
    }

    #[test]
    fn signals_read_the_observation_with_the_documented_signs() {
        let mut obs = Observation {
            uphill_side: Side::Right,
            index_front: 0.2,
            index_rear: 0.4,
            index_whole: 0.3,
            ..Observation::default()
        };
        obs.rear.roll_rad = 0.1;
        obs.cylinder_rate_m_s[5] = 0.02;
        let value = |name: &str| Signal::try_from(name.to_string()).map(|s| s.value(&obs));
        assert_eq!(value("rear.roll_rad"), Ok(0.1));
        // Uphill on the right: a positive roll (left up) leans the frame uphill.
        assert_eq!(value("rear.downhill_lean_rad"), Ok(-0.1));
        assert_eq!(value("uphill_sign"), Ok(-1.0));
        assert_eq!(value("index_min"), Ok(0.2));
        assert_eq!(value("cylinder_rate_m_s.bogie_right"), Ok(0.02));
        let unit = |name: &str| Signal::try_from(name.to_string()).map(Signal::unit);
        assert_eq!(unit("front.pitch_rate_rad_s"), Ok(Unit::RadianPerSecond));
        assert_eq!(unit("leg_swing_rad.front_left"), Ok(Unit::Radian));
        assert_eq!(unit("index_whole"), Ok(Unit::One));
    }
}
