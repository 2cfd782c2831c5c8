//! The hydrostatic wheel drive: one variable pump feeding the six wheel motors in parallel,
//! stepped every physics step.
//!
//! Parallel motors share one pressure difference Δp, so each gives the same torque
//! `T = D·Δp` (D the motor's displacement per radian) and every wheel finds its own speed: in an
//! articulated turn the outer wheels roll faster than the inner ones, and on the straight no
//! wheel is wound up against another. The chain, per step:
//!
//! 0. **The speed followed** (`follow`): the target, falling no faster than the deceleration
//!    limit (the pump's displacement control slews its flow down at a bounded rate).
//! 1. **Speed controller**: the pump's flow is set from the target machine speed v* and the
//!    measured one v: `Q = 6·D/r · (v* + K·(v* − v) + K_i·∫(v* − v)dt) + C·Δp`, within the
//!    pump's largest flow. The last term is the pump's load compensation: it adds the flow the
//!    motors leak at the pressure through a 0.5 s low pass (C their leakage; the oil column's
//!    ringing, faster, is left to the leakage to damp), so the speed does not sag as the
//!    slope's load comes and goes (without it the leakage is 45 % of the flow at 2 m/s and
//!    15 MPa, and the integral alone, at 1 /s, let the speed run from 1.97 to 3.36 m/s in the
//!    9 km/h turn). The integral stops while the relief valve is open in the direction of the
//!    error and while the machine is held on its brakes (`set_held`), so a stall does not wind
//!    it up. Where v exceeds v* the flow falls below what the motors swallow and they pump
//!    against it: the drive brakes, in either direction, up to the relief. Braked (parked),
//!    the pump is at zero flow.
//! 2. **Pressure**: the lines' oil (volume V, bulk modulus β) takes the difference between the
//!    pump's flow and what the motors swallow, less the motors' leakage:
//!    `dΔp/dt = β/V · (Q − D·Σω − C·Δp)`, integrated once per step with the wheel speeds of the
//!    last step; the relief valves hold `|Δp|` at or below the relief setting, which is the
//!    motors' torque limit.
//! 3. **Torque**: `T = D·Δp` on every wheel about its axle, the reaction on its carrier.
//! 4. **Anti-spin valves** (flow dividers): a wheel that leaves the ground would otherwise take
//!    the whole pump flow and spin up while the others stop pulling, or, braking, stop and let
//!    the others roll on. Each motor's valve throttles its motor once its wheel leaves the
//!    machine's speed `v / r` by more than `slip · v / r` in the direction its torque drives it
//!    (faster while driving, slower while braking): its torque falls linearly to zero over a
//!    further `slip · v / r`, so a lifted wheel turns with the machine and the others keep
//!    their torque. Each valve's spool follows that throttle with a first-order lag (without
//!    one, the throttle, a steep function of the wheel's speed at low machine speeds, acted
//!    within a step on the wheel's 0.55 kg·m² and made the step size part of the answer).
//!
//! The leakage is also the drive's damping: the machine's inertia against the oil's stiffness
//! is a spring-mass pair (about 3 Hz), damped only by what the oil loses.
//!
//! ```
//! use sim::drive::{DriveSpec, HydrostaticDrive};
//! let spec = DriveSpec::shipped(0.26);
//! let mut drive = HydrostaticDrive::new(spec).expect("valid");
//! // Standing still with the machine asked to move: the pump fills the lines, pressure rises.
//! let torques = drive.step(Some(1.0), 0.0, &[0.0; 6], 0.0025);
//! assert!(torques.iter().all(|&t| t > 0.0));
//! ```

use super::lag_fraction;
use serde::{Deserialize, Serialize};

/// The fixed description of the drive.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSpec {
    /// The tyres' rolling radius, m.
    pub wheel_radius_m: f64,
    /// One motor's displacement per radian, m³/rad.
    pub motor_displacement_m3_rad: f64,
    /// The relief setting of the drive circuit, Pa (torque limit = displacement × this).
    pub relief_pressure_pa: f64,
    /// Oil volume of the lines and motors between pump and motors, m³.
    pub line_volume_m3: f64,
    /// Effective bulk modulus of the oil with its hoses, Pa.
    pub bulk_modulus_pa: f64,
    /// The motors' leakage, m³/s per Pa of pressure difference (all six together).
    pub leakage_m3_s_pa: f64,
    /// The pump's largest flow, m³/s.
    pub max_pump_flow_m3_s: f64,
    /// Proportional gain of the speed controller, per unit speed error.
    pub speed_gain: f64,
    /// Integral gain of the speed controller, 1/s: the error's integral (m) times this adds to
    /// the flow's speed, so the machine holds its target speed whatever the leakage and the
    /// wheels' spread in a turn.
    pub speed_integral_per_s: f64,
    /// The anti-spin valves' slip allowance: a wheel faster than `(1 + slip)·v/r` is throttled.
    pub anti_spin_slip: f64,
    /// The speed the pump follows falls no faster than this, m/s².
    pub max_decel_m_s2: f64,
    /// The anti-spin valves' time constant, s: how fast a valve's spool follows the throttle
    /// its wheel's speed asks for.
    pub anti_spin_response_s: f64,
}

/// Below this machine speed the anti-spin valves act as if it were this fast, m/s: starting
/// from rest, a wheel may turn before the machine moves.
const ANTI_SPIN_MIN_SPEED_M_S: f64 = 0.2;

/// Problems found by [`DriveSpec::validate`], each at its field's name.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid drive: {}", chassis_model::error::inline_list(.problems))]
pub struct DriveSpecError {
    pub problems: Vec<chassis_model::Problem>,
}

impl DriveSpec {
    /// The shipped chassis' drive (see its `[drive]` section), for a tyre of `wheel_radius_m`.
    pub fn shipped(wheel_radius_m: f64) -> Self {
        Self {
            wheel_radius_m,
            motor_displacement_m3_rad: 1000.0 / 35.0e6,
            relief_pressure_pa: 35.0e6,
            line_volume_m3: 2.0e-3,
            bulk_modulus_pa: 1.0e9,
            leakage_m3_s_pa: 4.0e-11,
            max_pump_flow_m3_s: 200.0e-3 / 60.0,
            speed_gain: 5.0,
            speed_integral_per_s: 8.0,
            anti_spin_slip: 0.3,
            max_decel_m_s2: 1.5,
            anti_spin_response_s: 0.01,
        }
    }

    /// The drive of a chassis description.
    pub fn from_chassis(chassis: &chassis_model::Chassis) -> Self {
        let d = &chassis.description().drive;
        Self {
            wheel_radius_m: chassis.wheel_radius(),
            motor_displacement_m3_rad: d.motor_displacement_cc_rev * 1e-6
                / (2.0 * std::f64::consts::PI),
            relief_pressure_pa: d.relief_pressure_pa,
            line_volume_m3: d.line_volume_l / 1000.0,
            bulk_modulus_pa: d.bulk_modulus_pa,
            leakage_m3_s_pa: d.leakage_l_min_mpa / 1000.0 / 60.0 / 1.0e6,
            max_pump_flow_m3_s: d.max_pump_flow_l_min / 1000.0 / 60.0,
            speed_gain: d.speed_gain,
            speed_integral_per_s: d.speed_integral_per_s,
            anti_spin_slip: d.anti_spin_slip,
            max_decel_m_s2: d.max_decel_m_s2,
            anti_spin_response_s: d.anti_spin_response_s,
        }
    }

    /// The torque limit of each wheel, N·m.
    pub fn max_torque_n_m(&self) -> f64 {
        self.motor_displacement_m3_rad * self.relief_pressure_pa
    }

    /// Every problem with the spec, each at its field's name (the one way specs are checked:
    /// [`chassis_model::Checks`]).
    pub fn validate(&self) -> Result<(), DriveSpecError> {
        let mut c = chassis_model::Checks::new();
        for (key, v) in [
            ("wheel_radius_m", self.wheel_radius_m),
            ("motor_displacement_m3_rad", self.motor_displacement_m3_rad),
            ("relief_pressure_pa", self.relief_pressure_pa),
            ("line_volume_m3", self.line_volume_m3),
            ("bulk_modulus_pa", self.bulk_modulus_pa),
            ("max_pump_flow_m3_s", self.max_pump_flow_m3_s),
            ("max_decel_m_s2", self.max_decel_m_s2),
        ] {
            c.positive(key, v);
        }
        for (key, v) in [
            ("leakage_m3_s_pa", self.leakage_m3_s_pa),
            ("speed_gain", self.speed_gain),
            ("speed_integral_per_s", self.speed_integral_per_s),
            ("anti_spin_slip", self.anti_spin_slip),
            ("anti_spin_response_s", self.anti_spin_response_s),
        ] {
            c.non_negative(key, v);
        }
        c.into_result()
            .map_err(|problems| DriveSpecError { problems })
    }
}

/// The drive's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveState {
    /// Pressure difference across the motors, Pa (positive drives forward).
    pub pressure_pa: f64,
    /// The pump's flow in the last step, m³/s.
    pub pump_flow_m3_s: f64,
    /// The relief valve was open in the last step.
    pub at_relief: bool,
    /// The speed controller's integral of the speed error, m.
    pub speed_error_m: f64,
    /// The machine is held on its brakes: the integral is kept as it is.
    pub held: bool,
    /// The speed the pump follows, m/s: the target, falling no faster than the deceleration
    /// limit; `None` parked.
    pub followed_m_s: Option<f64>,
    /// How far each motor's anti-spin valve is open (1 fully, 0 closed), tyre order.
    pub anti_spin_open: [f64; 6],
    /// The pressure the load compensation acts on: the pressure through a low pass, Pa.
    pub compensated_pa: f64,
}

impl Default for DriveState {
    fn default() -> Self {
        Self {
            pressure_pa: 0.0,
            pump_flow_m3_s: 0.0,
            at_relief: false,
            speed_error_m: 0.0,
            held: false,
            followed_m_s: None,
            anti_spin_open: [1.0; 6],
            compensated_pa: 0.0,
        }
    }
}

/// The time constant of the low pass on the pressure the pump's load compensation acts on, s:
/// the slope's load as the heading swings (seconds) is compensated, the oil column's ringing
/// (a third of a second) is left to the leakage to damp.
const LOAD_COMPENSATION_S: f64 = 0.5;

/// The hydrostatic drive: its spec and its state.
#[derive(Debug, Clone, PartialEq)]
pub struct HydrostaticDrive {
    spec: DriveSpec,
    state: DriveState,
}

impl HydrostaticDrive {
    pub fn new(spec: DriveSpec) -> Result<Self, DriveSpecError> {
        spec.validate()?;
        Ok(Self {
            spec,
            state: DriveState::default(),
        })
    }

    pub fn spec(&self) -> &DriveSpec {
        &self.spec
    }

    pub fn state(&self) -> &DriveState {
        &self.state
    }

    /// Whether the machine is held on its brakes (the speed controller's integral stops).
    pub fn set_held(&mut self, held: bool) {
        self.state.held = held;
    }

    /// The speed the pump will follow this step for the target `target_speed_m_s` (`None`:
    /// parked): the target, or, where it falls faster than the deceleration limit, the last
    /// speed followed less that limit's worth; from a stop or from parked, the machine's speed
    /// `speed_m_s`.
    pub fn follow(
        &mut self,
        target_speed_m_s: Option<f64>,
        speed_m_s: f64,
        dt_s: f64,
    ) -> Option<f64> {
        let followed = target_speed_m_s.map(|v| {
            let from = self.state.followed_m_s.unwrap_or(speed_m_s.max(v));
            v.max(from - self.spec.max_decel_m_s2 * dt_s)
        });
        self.state.followed_m_s = followed;
        followed
    }

    /// One step: the pump set for `target_speed_m_s` (`None`: braked, zero flow) against the
    /// measured machine speed, the pressure moved by the flows, the torque on each wheel (N·m,
    /// positive forward, in tyre order) returned. `wheel_rad_s` are the spins of the last step,
    /// forward positive.
    pub fn step(
        &mut self,
        target_speed_m_s: Option<f64>,
        speed_m_s: f64,
        wheel_rad_s: &[f64; 6],
        dt_s: f64,
    ) -> [f64; 6] {
        let s = &self.spec;
        let per_speed = 6.0 * s.motor_displacement_m3_rad / s.wheel_radius_m;
        let mut integral = self.state.speed_error_m;
        let pump = match target_speed_m_s {
            Some(v) => {
                let error = v - speed_m_s;
                // Compensating the pressure's slow part only: the leakage at the oil column's
                // own frequency (about 3 Hz) is the drive's damping, and taking that away too
                // left the pump and the machine's inertia an undamped pair.
                let lag = lag_fraction(dt_s, LOAD_COMPENSATION_S);
                self.state.compensated_pa +=
                    (self.state.pressure_pa - self.state.compensated_pa) * lag;
                let compensation = s.leakage_m3_s_pa * self.state.compensated_pa;
                let flow = |i: f64| {
                    per_speed * (v + s.speed_gain * error + s.speed_integral_per_s * i)
                        + compensation
                };
                // Commanded forward, the pump never drives the machine backwards, whatever its
                // integral says: its flow falls no lower than what the motors leak at the
                // present pressure braking them (standing on a descent, that little reverse flow is
                // what holds the machine still; at zero flow the leakage let it roll down at
                // 0.4 m/s).
                let leak = s.leakage_m3_s_pa * self.state.pressure_pa;
                let (lo, hi) = if v >= 0.0 {
                    (leak.min(0.0), s.max_pump_flow_m3_s)
                } else {
                    (-s.max_pump_flow_m3_s, leak.max(0.0))
                };
                let next = integral + error * dt_s;
                // Anti-windup: the integral grows only while the pump has flow to give for it,
                // the relief does not already hold the pressure the error asks for more of,
                // and the machine is not held on its brakes.
                let relieved =
                    self.state.at_relief && error.signum() == self.state.pressure_pa.signum();
                let shrinks = next.abs() < integral.abs();
                if !self.state.held && (((lo..=hi).contains(&flow(next)) && !relieved) || shrinks) {
                    integral = next;
                }
                flow(integral).clamp(lo, hi)
            }
            None => {
                integral = 0.0;
                0.0
            }
        };
        let motors: f64 = s.motor_displacement_m3_rad * wheel_rad_s.iter().sum::<f64>();
        // The leakage term implicitly, so a large leakage cannot flip the pressure's sign.
        let c = s.bulk_modulus_pa / s.line_volume_m3 * dt_s;
        let p = (self.state.pressure_pa + c * (pump - motors)) / (1.0 + c * s.leakage_m3_s_pa);
        let p = if p.is_finite() { p } else { 0.0 };
        let relief = s.relief_pressure_pa;
        self.state = DriveState {
            pressure_pa: p.clamp(-relief, relief),
            pump_flow_m3_s: pump,
            at_relief: p.abs() >= relief,
            speed_error_m: integral,
            held: self.state.held,
            followed_m_s: self.state.followed_m_s,
            anti_spin_open: self.state.anti_spin_open,
            compensated_pa: self.state.compensated_pa,
        };
        let torque = self.torque_n_m();
        let reference = speed_m_s.abs().max(ANTI_SPIN_MIN_SPEED_M_S) / s.wheel_radius_m;
        let band = s.anti_spin_slip * reference;
        let rolling = speed_m_s / s.wheel_radius_m;
        let follow = lag_fraction(dt_s, s.anti_spin_response_s);
        let mut out = [0.0; 6];
        for (i, &w) in wheel_rad_s.iter().enumerate() {
            // How far the wheel has left the machine's speed in the direction this torque
            // drives it: past the slip allowance the valve throttles the motor, to nothing one
            // more allowance further on. The valve's spool moves there with its lag.
            let ahead = (w - rolling) * torque.signum();
            let over = ahead - band;
            let open = if over > 0.0 && band > 0.0 {
                (1.0 - over / band).max(0.0)
            } else {
                1.0
            };
            let valve = &mut self.state.anti_spin_open[i];
            *valve += (open - *valve) * follow;
            out[i] = torque * *valve;
        }
        out
    }

    /// The motors' torque before the anti-spin valves, N·m.
    pub fn torque_n_m(&self) -> f64 {
        self.spec.motor_displacement_m3_rad * self.state.pressure_pa
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.0025;

    fn drive() -> HydrostaticDrive {
        HydrostaticDrive::new(DriveSpec::shipped(0.26)).expect("valid")
    }

    /// A machine of inertia `j` per wheel (kg·m², the machine's mass reflected to its six
    /// axles) rolling without slip: every wheel at the machine's speed.
    fn roll(d: &mut HydrostaticDrive, target: Option<f64>, v0: f64, seconds: f64, j: f64) -> f64 {
        let r = d.spec().wheel_radius_m;
        let mut v = v0;
        for _ in 0..(seconds / DT).round() as usize {
            let t = d.step(target, v, &[v / r; 6], DT);
            v += t[0] / j * r * DT;
        }
        v
    }

    #[test]
    fn the_shipped_motors_give_the_assumed_torque_at_the_relief_setting() {
        let s = DriveSpec::shipped(0.26);
        assert!(
            (s.max_torque_n_m() - 1000.0).abs() < 1e-6,
            "{}",
            s.max_torque_n_m()
        );
        let chassis = chassis_model::Chassis::default_asset().expect("shipped chassis");
        let c = DriveSpec::from_chassis(&chassis);
        assert!(
            (c.max_torque_n_m() - 1000.0).abs() < 1.0,
            "{}",
            c.max_torque_n_m()
        );
        assert_eq!(c.validate(), Ok(()));
    }

    /// The pump's flow sets the machine's speed: from rest it reaches the target and stays
    /// there, the pressure then only what the leakage costs.
    #[test]
    fn the_speed_controller_brings_the_machine_to_its_target_speed() {
        let mut d = drive();
        // 960 kg on six 0.26 m wheels: 10.8 kg·m² per axle.
        let j = 960.0 * 0.26 * 0.26 / 6.0;
        let v = roll(&mut d, Some(2.0), 0.0, 10.0, j);
        assert!((v - 2.0).abs() < 0.02, "{v} m/s");
        assert!(
            d.state().pressure_pa.abs() < 1.0e5,
            "{} Pa",
            d.state().pressure_pa
        );
    }

    /// Braked, the pump stops: the motors pump against it and the relief valve holds the
    /// pressure at its setting, so the machine stops with each wheel's full torque and no more.
    #[test]
    fn braking_stops_the_machine_at_the_torque_limit() {
        let mut d = drive();
        let j = 960.0 * 0.26 * 0.26 / 6.0;
        let r = d.spec().wheel_radius_m;
        let mut v = 6.0;
        let mut peak = 0.0_f64;
        for _ in 0..(3.0 / DT) as usize {
            let t = d.step(None, v, &[v / r; 6], DT);
            peak = peak.max(t[0].abs());
            v += t[0] / j * r * DT;
        }
        assert!(v.abs() < 0.05, "{v} m/s after 3 s");
        assert!(
            (peak - d.spec().max_torque_n_m()).abs() < 1e-6,
            "{peak} N·m"
        );
    }

    /// The wheels share one pressure: with one wheel turning faster (an outer wheel in a turn)
    /// each still gets the same torque.
    #[test]
    fn parallel_motors_give_every_wheel_the_same_torque() {
        let mut d = drive();
        let mut spins = [7.7; 6];
        spins[1] = 8.8;
        spins[4] = 6.9;
        let mut t = [0.0; 6];
        for _ in 0..20 {
            t = d.step(Some(2.0), 1.9, &spins, DT);
        }
        assert!(t[0] > 0.0);
        assert!(t.iter().all(|x| *x == t[0]), "{t:?}");
    }

    /// A lifted wheel that spins past the machine's speed is throttled by its anti-spin valve;
    /// the others keep their torque.
    #[test]
    fn a_spinning_wheel_loses_its_torque_the_others_keep_theirs() {
        let mut d = drive();
        let v = 2.0;
        let r = d.spec().wheel_radius_m;
        let mut spins = [v / r; 6];
        spins[0] = 2.0 * v / r;
        let mut t = [0.0; 6];
        // Long enough for the valve's lag.
        for _ in 0..100 {
            t = d.step(Some(2.5), v, &spins, DT);
        }
        assert!(t[0].abs() < 1e-3 * t[1], "{t:?}");
        assert!(t[1] > 0.0 && t[1..].iter().all(|x| *x == t[1]), "{t:?}");
        // Just past the slip allowance it is throttled, not cut.
        spins[0] = (1.0 + 1.5 * d.spec().anti_spin_slip) * v / r;
        let t = d.step(Some(2.5), v, &spins, DT);
        assert!(t[0] > 0.0 && t[0] < t[1], "{t:?}");
    }

    #[test]
    fn invalid_specs_name_every_problem() {
        let mut s = DriveSpec::shipped(0.26);
        s.line_volume_m3 = 0.0;
        s.leakage_m3_s_pa = -1.0;
        let err = s.validate().expect_err("invalid");
        assert_eq!(err.problems.len(), 2, "{err}");
        assert!(HydrostaticDrive::new(s).is_err());
    }
}
