//! What the machine is asked to do, and the pure profile functions the step loop calls.
//!
//! Angles in the file are degrees; the profile functions return radians. An articulation angle is
//! positive turning left (the front frame yawed toward +y relative to the rear frame).

use serde::{Deserialize, Serialize};

use chassis_model::Side;

use super::sections::TerrainConfig;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Manoeuvre {
    DriveTurn(DriveTurn),
    TiltTable(TiltTable),
    SteadyCircle(SteadyCircle),
    Park(Park),
}

/// Which way a drive_turn turns, relative to the slope.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Turn {
    /// Toward the uphill side: the downhill tilt axis is on the outside of the turn, the
    /// dangerous case.
    #[default]
    Uphill,
    Downhill,
}

/// Accelerate from rest along the contour to a speed and hold it; at `turn_start_s` ramp the
/// articulation at a limited rate to an angle and hold it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveTurn {
    /// Cruise speed, m/s.
    pub speed_m_s: f64,
    /// Acceleration from rest to the cruise speed, m/s².
    #[serde(default = "default_accel")]
    pub accel_m_s2: f64,
    /// How fast the acceleration itself comes on and goes off, m/s³: the target speed is an
    /// S-curve, as a driver eases onto the pedal and off it (without it, the step from rest
    /// to the whole acceleration rocks the machine on its tyres and on the 30° slope unloads
    /// the uphill front tyre for a moment).
    #[serde(default = "default_jerk")]
    pub jerk_m_s3: f64,
    /// Final articulation, degrees, a magnitude: `turn` gives the direction.
    pub articulation_deg: f64,
    /// When the articulation ramp starts, s.
    pub turn_start_s: f64,
    /// Articulation rate limit, degrees/s.
    #[serde(default = "default_articulation_rate")]
    pub articulation_rate_deg_s: f64,
    #[serde(default)]
    pub turn: Turn,
    /// Length of the run, s.
    pub duration_s: f64,
}

fn default_accel() -> f64 {
    1.5
}

fn default_jerk() -> f64 {
    3.0
}

impl DriveTurn {
    /// When the S-curve first reaches the cruise speed, s.
    pub fn cruise_from_s(&self) -> f64 {
        let peak = self
            .accel_m_s2
            .min((self.speed_m_s * self.jerk_m_s3).sqrt());
        self.speed_m_s / peak + peak / self.jerk_m_s3
    }
}

/// The speed at `t_s` of an S-curve from rest to `speed`: the acceleration rising at `jerk` to
/// `accel` (to less, if the speed is reached first), held, and falling at `jerk` to zero as the
/// speed arrives.
pub fn s_curve_speed(t_s: f64, speed: f64, accel: f64, jerk: f64) -> f64 {
    let t = t_s.max(0.0);
    // The ramp's own time, and the acceleration it reaches.
    let peak = accel.min((speed * jerk).sqrt());
    let ramp = peak / jerk;
    // The same as DriveTurn::cruise_from_s.
    let end = speed / peak + ramp;
    if t >= end {
        speed
    } else if t <= ramp {
        0.5 * jerk * t * t
    } else if t >= end - ramp {
        speed - 0.5 * jerk * (end - t).powi(2)
    } else {
        0.5 * peak * ramp + peak * (t - ramp)
    }
}

fn default_articulation_rate() -> f64 {
    10.0
}

/// Parked on a plane whose tilt about the machine's long axis (x) grows slowly, from the
/// terrain's `slope_deg` after `settle_s`, until `max_tilt_deg` (the step loop stops half a
/// second after the machine tips).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TiltTable {
    /// Tilt rate, degrees/s (≤ 0.25 near lift-off per ISO 16333 / SAE J2180).
    #[serde(default = "default_tilt_rate")]
    pub rate_deg_s: f64,
    /// Tilt at which the run ends if nothing lifted, degrees.
    pub max_tilt_deg: f64,
    /// Fixed articulation, degrees, signed (+ left).
    #[serde(default)]
    pub articulation_deg: f64,
    /// Time at the starting tilt before tilting begins, s.
    #[serde(default = "default_settle")]
    pub settle_s: f64,
}

fn default_tilt_rate() -> f64 {
    0.25
}

fn default_settle() -> f64 {
    2.0
}

/// Constant articulation, speed ramped slowly (quasi-steady) from rest until lift-off or
/// `max_speed_m_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteadyCircle {
    /// Fixed articulation, degrees, signed (+ left), not zero.
    pub articulation_deg: f64,
    /// Speed ramp, m/s², small enough to stay quasi-steady.
    #[serde(default = "default_speed_ramp")]
    pub speed_ramp_m_s2: f64,
    pub max_speed_m_s: f64,
    /// Time at rest before the ramp, s.
    #[serde(default = "default_settle")]
    pub settle_s: f64,
}

fn default_speed_ramp() -> f64 {
    0.05
}

/// Stand still with the articulation straight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Park {
    pub duration_s: f64,
    #[serde(default = "default_brakes")]
    pub brakes: bool,
}

fn default_brakes() -> bool {
    true
}

impl Manoeuvre {
    /// The `type` tag as written in the file.
    pub fn type_name(&self) -> &'static str {
        match self {
            Self::DriveTurn(_) => "drive_turn",
            Self::TiltTable(_) => "tilt_table",
            Self::SteadyCircle(_) => "steady_circle",
            Self::Park(_) => "park",
        }
    }

    /// Length of the run on `terrain`, s: a tilt table tilts from the terrain's slope to
    /// `max_tilt_deg`, a steady circle ramps to `max_speed_m_s`, the others say how long.
    pub fn duration_s(&self, terrain: &TerrainConfig) -> f64 {
        match self {
            Self::DriveTurn(m) => m.duration_s,
            Self::TiltTable(m) => {
                m.settle_s + (m.max_tilt_deg - terrain.slope_deg()).max(0.0) / m.rate_deg_s
            }
            Self::SteadyCircle(m) => m.settle_s + m.max_speed_m_s / m.speed_ramp_m_s2,
            Self::Park(m) => m.duration_s,
        }
    }

    /// Forward speed target at time `t_s`, m/s (along +x).
    pub fn target_speed_m_s(&self, t_s: f64) -> f64 {
        match self {
            Self::DriveTurn(m) => s_curve_speed(t_s, m.speed_m_s, m.accel_m_s2, m.jerk_m_s3),
            Self::SteadyCircle(m) => {
                (m.speed_ramp_m_s2 * (t_s - m.settle_s).max(0.0)).min(m.max_speed_m_s)
            }
            Self::TiltTable(_) | Self::Park(_) => 0.0,
        }
    }

    /// Articulation target at time `t_s`, radians, positive left. A drive_turn's direction
    /// depends on which side of `terrain` is uphill; its ramp is rate-limited from 0 at
    /// `turn_start_s`.
    pub fn target_articulation_rad(&self, t_s: f64, terrain: &TerrainConfig) -> f64 {
        let uphill: Side = terrain.uphill_side();
        let deg = match self {
            Self::DriveTurn(m) => {
                let sign = match m.turn {
                    Turn::Uphill => uphill.sign(),
                    Turn::Downhill => -uphill.sign(),
                };
                let ramp = m.articulation_rate_deg_s * (t_s - m.turn_start_s).max(0.0);
                sign * ramp.min(m.articulation_deg)
            }
            Self::TiltTable(m) => m.articulation_deg,
            Self::SteadyCircle(m) => m.articulation_deg,
            Self::Park(_) => 0.0,
        };
        deg.to_radians()
    }

    /// Ground tilt about x at time `t_s`, radians, rising toward the uphill side: the terrain's
    /// slope, except on a tilt table where it grows from there at `rate_deg_s` after `settle_s`
    /// up to `max_tilt_deg`.
    pub fn ground_tilt_rad(&self, t_s: f64, terrain: &TerrainConfig) -> f64 {
        let slope_deg = terrain.slope_deg();
        let deg = match self {
            Self::TiltTable(m) => {
                let grown = slope_deg + m.rate_deg_s * (t_s - m.settle_s).max(0.0);
                grown.min(m.max_tilt_deg.max(slope_deg))
            }
            _ => slope_deg,
        };
        deg.to_radians()
    }

    /// Whether the wheel brakes are on at `t_s`: parked with brakes, or on the tilt table.
    pub fn brakes_applied(&self, _t_s: f64) -> bool {
        match self {
            Self::Park(m) => m.brakes,
            Self::TiltTable(_) => true,
            Self::DriveTurn(_) | Self::SteadyCircle(_) => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::sections::PlaneTerrain;

    fn plane(slope_deg: f64, uphill_side: Side) -> TerrainConfig {
        TerrainConfig::Plane(PlaneTerrain {
            slope_deg,
            uphill_side,
            ..PlaneTerrain::default()
        })
    }

    fn drive_turn() -> Manoeuvre {
        Manoeuvre::DriveTurn(DriveTurn {
            speed_m_s: 9.0,
            accel_m_s2: 1.5,
            jerk_m_s3: 3.0,
            articulation_deg: 30.0,
            turn_start_s: 8.0,
            articulation_rate_deg_s: 10.0,
            turn: Turn::Uphill,
            duration_s: 16.0,
        })
    }

    #[test]
    fn drive_turn_speed_ramps_then_holds() {
        let m = drive_turn();
        // The S-curve: 0.5 s of jerk at 3 m/s³ to 1.5 m/s², held, 0.5 s of jerk off; at 9 m/s
        // from 6.5 s.
        assert_eq!(m.target_speed_m_s(-1.0), 0.0);
        assert!((m.target_speed_m_s(0.5) - 0.375).abs() < 1e-12);
        assert!((m.target_speed_m_s(2.0) - (0.375 + 1.5 * 1.5)).abs() < 1e-12);
        assert!((m.target_speed_m_s(6.25) - (9.0 - 1.5 * 0.25 * 0.25)).abs() < 1e-12);
        assert_eq!(m.target_speed_m_s(6.5), 9.0);
        assert_eq!(m.target_speed_m_s(15.0), 9.0);
        let Manoeuvre::DriveTurn(d) = &m else {
            unreachable!()
        };
        assert!((d.cruise_from_s() - 6.5).abs() < 1e-12);
        // A speed too low for the whole acceleration: a triangle of jerk, smooth at both ends.
        let (v, a, j): (f64, f64, f64) = (0.3, 1.5, 3.0);
        let peak = (v * j).sqrt();
        let end = v / peak + peak / j;
        assert!((s_curve_speed(0.5 * end, v, a, j) - 0.5 * v).abs() < 1e-12);
        assert_eq!(s_curve_speed(end, v, a, j), v);
    }

    #[test]
    fn drive_turn_articulation_is_rate_limited_and_signed_by_slope() {
        let m = drive_turn();
        let deg = |t, side| {
            m.target_articulation_rad(t, &plane(30.0, side))
                .to_degrees()
        };
        assert_eq!(deg(7.9, Side::Left), 0.0);
        assert!((deg(9.5, Side::Left) - 15.0).abs() < 1e-9);
        assert!((deg(20.0, Side::Left) - 30.0).abs() < 1e-9);
        // Uphill on the right: turning uphill is turning right.
        assert!((deg(20.0, Side::Right) + 30.0).abs() < 1e-9);
        let Manoeuvre::DriveTurn(mut d) = m else {
            unreachable!()
        };
        d.turn = Turn::Downhill;
        let down = Manoeuvre::DriveTurn(d);
        assert!(down.target_articulation_rad(20.0, &plane(30.0, Side::Left)) < 0.0);
    }

    #[test]
    fn tilt_table_grows_from_the_slope_after_settling() {
        let m = Manoeuvre::TiltTable(TiltTable {
            rate_deg_s: 0.25,
            max_tilt_deg: 45.0,
            articulation_deg: 0.0,
            settle_s: 2.0,
        });
        let deg = |t| m.ground_tilt_rad(t, &plane(30.0, Side::Left)).to_degrees();
        assert!((m.duration_s(&plane(30.0, Side::Left)) - 62.0).abs() < 1e-9);
        assert!((deg(1.0) - 30.0).abs() < 1e-9);
        assert!((deg(6.0) - 31.0).abs() < 1e-9);
        assert!((deg(1000.0) - 45.0).abs() < 1e-9);
        assert!(m.brakes_applied(0.0));
        assert_eq!(m.target_speed_m_s(10.0), 0.0);
    }

    #[test]
    fn steady_circle_ramps_speed_after_settling() {
        let m = Manoeuvre::SteadyCircle(SteadyCircle {
            articulation_deg: -20.0,
            speed_ramp_m_s2: 0.05,
            max_speed_m_s: 8.0,
            settle_s: 2.0,
        });
        assert_eq!(m.target_speed_m_s(1.0), 0.0);
        assert!((m.target_speed_m_s(12.0) - 0.5).abs() < 1e-12);
        assert_eq!(m.target_speed_m_s(1.0e4), 8.0);
        let flat = plane(0.0, Side::Left);
        assert!((m.duration_s(&flat) - 162.0).abs() < 1e-9);
        assert!((m.target_articulation_rad(0.0, &flat).to_degrees() + 20.0).abs() < 1e-9);
    }
}
