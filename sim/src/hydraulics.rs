//! The hydraulic cylinder model of the actuator stage: one [`Cylinder`] per leg cylinder, stepped
//! every physics step.
//!
//! The chain, in the order a step applies it:
//!
//! 1. **Command** ([`CylinderCommand`], held between control ticks) → desired rod speed. A length
//!    target goes through a proportional servo, `v = servo_gain_per_s · (target − length)`.
//! 2. **Flow limit**: the desired speed is clamped to what the pump can feed, `Q / A_piston`
//!    extending and `Q / A_annulus` retracting (a fully open spool).
//! 3. **Valve lag**: the spool follows the clamped command with a first-order lag of time constant
//!    `valve_time_constant_s` (about 30 ms for a proportional valve), integrated exactly for the
//!    step (`x += (u − x)(1 − e^(−dt/τ))`), so the result does not depend on dt.
//! 4. **Stroke end stops**: within `end_band_m` of either end the speed toward that end is tapered
//!    linearly to zero at the end (an end-of-stroke cushion); past the end it is zero.
//! 5. **Force limits**: the cylinder can push at most `p · A_piston` and pull at most
//!    `p · A_annulus`. They are handed to the physics as bounds on a stiff velocity-servo joint
//!    motor whose target is the speed from step 4. [`CylinderCommand::Hold`] is a zero speed at
//!    full force: a closed valve holds its load.
//!
//! The physics then reports the rod's length, rate and force ([`Cylinder::observe`]); the length
//! feeds the next step's servo and the force sets the force-saturation flag.
//!
//! Sign conventions: positive speed extends the rod; positive force pushes (tends to extend).
//!
//! Not modelled: the pressure-flow characteristic (the force available while moving fast is the
//! stall force here), oil compressibility (the physics motor's stiffness stands in for it),
//! leakage, and relief-valve dynamics.
//!
//! ```
//! use sim::hydraulics::{Cylinder, CylinderCommand, CylinderSpec, Measurement};
//!
//! let spec = CylinderSpec::paper(0.55, 0.65);
//! let mut cyl = Cylinder::new(spec, 0.60).expect("valid spec");
//! let out = cyl.step(&CylinderCommand::Rate { m_s: 0.05 }, 0.0025);
//! assert!(out.target_speed_m_s > 0.0 && out.target_speed_m_s < 0.05); // the valve lags
//! // ... the physics moves the rod, then reports back:
//! cyl.observe(Measurement { length_m: 0.6001, rate_m_s: 0.004, force_n: 1.2e4 });
//! let bound = out.symmetric_max_force_n(cyl.state().force_n);
//! assert_eq!(bound, out.max_push_n);
//! ```

use serde::{Deserialize, Serialize};

/// A command to one cylinder, held by the actuator stage between control ticks: the
/// controllers' own type, so a controller's output reaches the valve unchanged.
pub use controllers::CylinderCommand;

/// The fixed description of one cylinder and its supply. Validate with [`CylinderSpec::validate`]
/// (done by [`Cylinder::new`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderSpec {
    /// Piston (bore) diameter, m.
    pub bore_m: f64,
    /// Rod diameter, m.
    pub rod_m: f64,
    /// Supply (relief) pressure, Pa.
    pub supply_pressure_pa: f64,
    /// Pump flow available to this cylinder, m³/s.
    pub pump_flow_m3_s: f64,
    /// First-order lag of the valve, s. Zero disables the lag.
    pub valve_time_constant_s: f64,
    /// Pin-to-pin length fully retracted, m.
    pub min_length_m: f64,
    /// Pin-to-pin length fully extended, m.
    pub max_length_m: f64,
    /// Proportional gain of the length servo, 1/s (speed = gain · length error).
    pub servo_gain_per_s: f64,
    /// Width of the cushion band at each stroke end, m.
    pub end_band_m: f64,
}

/// Problems found by [`CylinderSpec::validate`], one line each.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid cylinder spec: {}", .problems.join("; "))]
pub struct CylinderSpecError {
    pub problems: Vec<String>,
}

impl CylinderSpec {
    /// The paper's cylinder (bore 80 mm, rod 55 mm) on a 14 MPa, 30 L/min supply, with a 30 ms
    /// valve, a 5 /s servo (overdamped with that valve, see [`CylinderSpec::validate`]) and 5 mm
    /// cushions. The stroke depends on the leg's mounting, so it is a parameter.
    pub fn paper(min_length_m: f64, max_length_m: f64) -> Self {
        Self {
            bore_m: 0.080,
            rod_m: 0.055,
            supply_pressure_pa: 14.0e6,
            pump_flow_m3_s: 30.0e-3 / 60.0,
            valve_time_constant_s: 0.030,
            min_length_m,
            max_length_m,
            servo_gain_per_s: 5.0,
            end_band_m: 0.005,
        }
    }

    /// The cylinder of one leg of a chassis: bore, rod, supply and flow from its description,
    /// the stroke from the leg's mounting triangle, valve and servo as in [`CylinderSpec::paper`].
    pub fn from_chassis(chassis: &chassis_model::Chassis, kind: chassis_model::LegKind) -> Self {
        let h = &chassis.description().hydraulics;
        let (min_length_m, max_length_m) = chassis.mechanism(kind).stroke_limits();
        Self {
            bore_m: h.bore_m,
            rod_m: h.rod_m,
            supply_pressure_pa: h.supply_pressure_pa,
            pump_flow_m3_s: h.pump_flow_l_min / 1000.0 / 60.0,
            min_length_m,
            max_length_m,
            ..Self::paper(min_length_m, max_length_m)
        }
    }

    pub fn piston_area_m2(&self) -> f64 {
        std::f64::consts::FRAC_PI_4 * self.bore_m * self.bore_m
    }

    pub fn annulus_area_m2(&self) -> f64 {
        std::f64::consts::FRAC_PI_4 * (self.bore_m * self.bore_m - self.rod_m * self.rod_m)
    }

    /// Stall push force, N.
    pub fn max_push_n(&self) -> f64 {
        self.supply_pressure_pa * self.piston_area_m2()
    }

    /// Stall pull force, N.
    pub fn max_pull_n(&self) -> f64 {
        self.supply_pressure_pa * self.annulus_area_m2()
    }

    /// Free extending speed with the whole pump flow on the piston side, m/s.
    pub fn max_extend_speed_m_s(&self) -> f64 {
        self.pump_flow_m3_s / self.piston_area_m2()
    }

    /// Free retracting speed with the whole pump flow on the annulus side, m/s.
    pub fn max_retract_speed_m_s(&self) -> f64 {
        self.pump_flow_m3_s / self.annulus_area_m2()
    }

    /// Every problem with the spec. Besides signs and ordering, the servo gain K and valve lag τ
    /// must satisfy K·τ ≤ 1/4: the loop `τ·s² + s + K` is then overdamped, so a length target is
    /// approached without overshoot.
    pub fn validate(&self) -> Result<(), CylinderSpecError> {
        let mut problems = Vec::new();
        let mut positive = |name: &str, v: f64| {
            if !(v.is_finite() && v > 0.0) {
                problems.push(format!("{name} must be a positive number, got {v}"));
            }
        };
        positive("bore_m", self.bore_m);
        positive("rod_m", self.rod_m);
        positive("supply_pressure_pa", self.supply_pressure_pa);
        positive("pump_flow_m3_s", self.pump_flow_m3_s);
        positive("min_length_m", self.min_length_m);
        positive("max_length_m", self.max_length_m);
        positive("servo_gain_per_s", self.servo_gain_per_s);
        let tau = self.valve_time_constant_s;
        if !(tau.is_finite() && tau >= 0.0) {
            problems.push(format!("valve_time_constant_s must be >= 0, got {tau}"));
        }
        if self.rod_m >= self.bore_m {
            problems.push(format!(
                "rod_m ({}) must be smaller than bore_m ({})",
                self.rod_m, self.bore_m
            ));
        }
        if self.min_length_m >= self.max_length_m {
            problems.push(format!(
                "min_length_m ({}) must be smaller than max_length_m ({})",
                self.min_length_m, self.max_length_m
            ));
        }
        let half_stroke = 0.5 * (self.max_length_m - self.min_length_m);
        if !(self.end_band_m.is_finite() && self.end_band_m >= 0.0 && self.end_band_m < half_stroke)
        {
            problems.push(format!(
                "end_band_m ({}) must be >= 0 and less than half the stroke ({half_stroke})",
                self.end_band_m
            ));
        }
        if self.servo_gain_per_s * tau > 0.25 {
            problems.push(format!(
                "servo_gain_per_s · valve_time_constant_s = {} exceeds 0.25: the length servo \
                 would overshoot",
                self.servo_gain_per_s * tau
            ));
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(CylinderSpecError { problems })
        }
    }
}

/// What the physics reports about the rod after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    pub length_m: f64,
    /// Positive when extending.
    pub rate_m_s: f64,
    /// Positive when pushing.
    pub force_n: f64,
}

/// Which limit bit during the last step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Saturation {
    /// The measured force reached the push or pull limit.
    pub force: bool,
    /// The desired speed exceeded the pump flow limit and was clamped.
    pub speed: bool,
    /// An end-stop cushion cut the speed, or the rod is at or past a stroke end.
    pub stroke: bool,
}

/// The cylinder's state, everything that changes during a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderState {
    /// The speed the valve spool currently passes (after the lag), m/s.
    pub valve_speed_m_s: f64,
    /// Last measured length, m.
    pub length_m: f64,
    /// Last measured rate, m/s.
    pub rate_m_s: f64,
    /// Last measured force, N (positive push).
    pub force_n: f64,
    pub saturation: Saturation,
}

impl CylinderState {
    /// At rest at `length_m`, valve closed.
    pub fn at_rest(length_m: f64) -> Self {
        Self {
            valve_speed_m_s: 0.0,
            length_m,
            rate_m_s: 0.0,
            force_n: 0.0,
            saturation: Saturation::default(),
        }
    }
}

/// What one step hands to the physics engine for this cylinder's joint motor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorOutput {
    /// Velocity-servo target for the prismatic joint, m/s (positive extends).
    pub target_speed_m_s: f64,
    /// Largest force the motor may push with, N (≥ 0).
    pub max_push_n: f64,
    /// Largest force the motor may pull with, N (≥ 0, a magnitude).
    pub max_pull_n: f64,
    /// The desired speed before the flow limit, lag and end stops, m/s (for logging).
    pub desired_speed_m_s: f64,
    /// Speed and stroke flags of this step (force is set by [`Cylinder::observe`]).
    pub saturation: Saturation,
}

/// Forces below this fraction of the pull limit count as "no load" for
/// [`symmetric_force_bound_n`].
pub const FORCE_SIGN_DEADBAND_FRACTION: f64 = 0.01;

/// The one bound to give an engine whose motor force limit is symmetric (rapier's
/// `motor_max_force`), from the asymmetric push/pull limits.
///
/// The limit that applies is that of the direction the cylinder is loaded in, which is the sign
/// of the force it exerts, not of its motion (lowering a load is retracting while pushing). So:
/// the sign of the last measured force picks push (> 0) or pull (< 0). Near zero force (within
/// [`FORCE_SIGN_DEADBAND_FRACTION`] of the pull limit) the sign is unknown: the direction of the
/// target speed picks it, and with no motion either the smaller (pull) bound is used, which is
/// conservative. A load that reverses sign is over-bounded for at most one step.
pub fn symmetric_force_bound_n(
    max_push_n: f64,
    max_pull_n: f64,
    last_force_n: f64,
    target_speed_m_s: f64,
) -> f64 {
    let deadband = FORCE_SIGN_DEADBAND_FRACTION * max_pull_n;
    if last_force_n > deadband {
        max_push_n
    } else if last_force_n < -deadband {
        max_pull_n
    } else if target_speed_m_s > 0.0 {
        max_push_n
    } else if target_speed_m_s < 0.0 {
        max_pull_n
    } else {
        max_push_n.min(max_pull_n)
    }
}

impl ActuatorOutput {
    /// [`symmetric_force_bound_n`] for this output.
    pub fn symmetric_max_force_n(&self, last_force_n: f64) -> f64 {
        symmetric_force_bound_n(
            self.max_push_n,
            self.max_pull_n,
            last_force_n,
            self.target_speed_m_s,
        )
    }
}

/// One cylinder: its frozen spec and its state.
#[derive(Debug, Clone, PartialEq)]
pub struct Cylinder {
    spec: CylinderSpec,
    state: CylinderState,
}

impl Cylinder {
    /// A cylinder at rest at `initial_length_m` with its valve closed.
    pub fn new(spec: CylinderSpec, initial_length_m: f64) -> Result<Self, CylinderSpecError> {
        spec.validate()?;
        Ok(Self {
            spec,
            state: CylinderState::at_rest(initial_length_m),
        })
    }

    pub fn spec(&self) -> &CylinderSpec {
        &self.spec
    }

    pub fn state(&self) -> &CylinderState {
        &self.state
    }

    /// Back to rest at `length_m`.
    pub fn reset(&mut self, length_m: f64) {
        self.state = CylinderState::at_rest(length_m);
    }

    /// One physics step of `dt_s`: the motor target and force bounds for the engine.
    pub fn step(&mut self, command: &CylinderCommand, dt_s: f64) -> ActuatorOutput {
        let spec = &self.spec;
        let state = &mut self.state;
        let desired = desired_speed_m_s(spec, state.length_m, command);
        let clamped = desired.clamp(-spec.max_retract_speed_m_s(), spec.max_extend_speed_m_s());
        state.valve_speed_m_s = lag(
            state.valve_speed_m_s,
            clamped,
            dt_s,
            spec.valve_time_constant_s,
        );
        let target = end_stop_limited(spec, state.length_m, state.valve_speed_m_s);
        let at_end = state.length_m <= spec.min_length_m || state.length_m >= spec.max_length_m;
        let saturation = Saturation {
            force: state.saturation.force,
            speed: clamped != desired,
            stroke: target != state.valve_speed_m_s || at_end,
        };
        state.saturation = saturation;
        ActuatorOutput {
            target_speed_m_s: target,
            max_push_n: spec.max_push_n(),
            max_pull_n: spec.max_pull_n(),
            desired_speed_m_s: desired,
            saturation,
        }
    }

    /// Take the physics' report after a step; sets the force-saturation flag.
    pub fn observe(&mut self, m: Measurement) {
        // The engine clamps the force at the bound, so "at the limit" needs a small tolerance.
        const AT_LIMIT: f64 = 0.999;
        let s = &mut self.state;
        s.length_m = m.length_m;
        s.rate_m_s = m.rate_m_s;
        s.force_n = m.force_n;
        s.saturation.force = m.force_n >= AT_LIMIT * self.spec.max_push_n()
            || -m.force_n >= AT_LIMIT * self.spec.max_pull_n();
    }
}

fn desired_speed_m_s(spec: &CylinderSpec, length_m: f64, command: &CylinderCommand) -> f64 {
    let v = match *command {
        CylinderCommand::Hold => 0.0,
        CylinderCommand::Rate { m_s } => m_s,
        CylinderCommand::Length { target_m } => spec.servo_gain_per_s * (target_m - length_m),
        // A swing target needs the mounting triangle, which the actuator stage resolves into a
        // length before it gets here (`resolve_swing`); unresolved, the valve stays closed.
        CylinderCommand::Swing { .. } => 0.0,
    };
    // A non-finite command is a controller bug; a closed valve is the safe reading of it.
    if v.is_finite() { v } else { 0.0 }
}

/// A swing command as the length the mounting triangle gives for it (eqs 7-12), the swing
/// first clipped to the leg's range; every other command unchanged.
pub fn resolve_swing(
    mechanism: &chassis_model::SwingMechanism,
    command: CylinderCommand,
) -> CylinderCommand {
    match command {
        CylinderCommand::Swing { target_rad } if target_rad.is_finite() => {
            let swing = target_rad.clamp(mechanism.swing_min_rad, mechanism.swing_max_rad);
            CylinderCommand::Length {
                target_m: mechanism.length(swing),
            }
        }
        other => other,
    }
}

/// Exact first-order lag over one step (zero time constant: no lag).
fn lag(state: f64, input: f64, dt_s: f64, tau_s: f64) -> f64 {
    if tau_s <= 0.0 {
        return input;
    }
    state + (input - state) * (1.0 - (-dt_s / tau_s).exp())
}

/// The speed allowed toward a stroke end tapers linearly from full at the band's edge to zero at
/// the end; speed away from an end is untouched.
fn end_stop_limited(spec: &CylinderSpec, length_m: f64, speed_m_s: f64) -> f64 {
    let taper = |distance_m: f64| {
        if spec.end_band_m > 0.0 {
            (distance_m / spec.end_band_m).clamp(0.0, 1.0)
        } else if distance_m > 0.0 {
            1.0
        } else {
            0.0
        }
    };
    if speed_m_s > 0.0 {
        let cap = spec.max_extend_speed_m_s() * taper(spec.max_length_m - length_m);
        speed_m_s.min(cap)
    } else if speed_m_s < 0.0 {
        let cap = spec.max_retract_speed_m_s() * taper(length_m - spec.min_length_m);
        speed_m_s.max(-cap)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.0025;

    fn spec() -> CylinderSpec {
        CylinderSpec::paper(0.50, 0.70)
    }

    #[test]
    fn a_swing_target_becomes_the_mounting_triangles_length_within_the_swing_range() {
        let chassis = chassis_model::Chassis::default_asset().expect("shipped chassis");
        let m = chassis.mechanism(chassis_model::LegKind::Bogie);
        let mid = 0.5 * (m.swing_min_rad + m.swing_max_rad);
        assert_eq!(
            resolve_swing(m, CylinderCommand::Swing { target_rad: mid }),
            CylinderCommand::Length {
                target_m: m.length(mid)
            }
        );
        // Past the range: the stroke end that the range limit gives.
        assert_eq!(
            resolve_swing(m, CylinderCommand::Swing { target_rad: 3.0 }),
            CylinderCommand::Length {
                target_m: m.length(m.swing_max_rad)
            }
        );
        // A non-finite target is left alone, and an unresolved swing closes the valve.
        let nan = CylinderCommand::Swing {
            target_rad: f64::NAN,
        };
        assert!(matches!(
            resolve_swing(m, nan),
            CylinderCommand::Swing { .. }
        ));
        assert_eq!(desired_speed_m_s(&spec(), 0.6, &nan), 0.0);
        let rate = CylinderCommand::Rate { m_s: 0.05 };
        assert_eq!(resolve_swing(m, rate), rate);
    }

    /// An ideal plant: the rod moves exactly at the target speed, force given.
    fn run(
        cyl: &mut Cylinder,
        cmd: CylinderCommand,
        seconds: f64,
        mut each: impl FnMut(f64, &ActuatorOutput, f64),
    ) {
        let n = (seconds / DT).round() as usize;
        for i in 0..n {
            let out = cyl.step(&cmd, DT);
            let length = cyl.state().length_m + out.target_speed_m_s * DT;
            cyl.observe(Measurement {
                length_m: length,
                rate_m_s: out.target_speed_m_s,
                force_n: 1.0e4,
            });
            each((i + 1) as f64 * DT, &out, length);
        }
    }

    #[test]
    fn the_shipped_chassis_cylinders_match_the_model_ratings() {
        let chassis = chassis_model::Chassis::default_asset().expect("shipped chassis");
        let r = chassis.ratings();
        for kind in [
            chassis_model::LegKind::Rear,
            chassis_model::LegKind::Front,
            chassis_model::LegKind::Bogie,
        ] {
            let spec = CylinderSpec::from_chassis(&chassis, kind);
            assert!((spec.max_push_n() - r.max_push_n).abs() < 1e-6);
            assert!((spec.max_pull_n() - r.max_pull_n).abs() < 1e-6);
            assert!((spec.max_retract_speed_m_s() - r.max_retract_speed_m_s).abs() < 1e-12);
            assert_eq!(spec.validate(), Ok(()));
        }
    }

    #[test]
    fn areas_forces_and_speeds_match_the_paper() {
        let s = spec();
        assert!((s.piston_area_m2() - 5.027e-3).abs() < 1e-6);
        assert!((s.annulus_area_m2() - 2.651e-3).abs() < 1e-6);
        assert!(
            (s.max_push_n() - 70.4e3).abs() < 0.1e3,
            "{}",
            s.max_push_n()
        );
        assert!(
            (s.max_pull_n() - 37.1e3).abs() < 0.1e3,
            "{}",
            s.max_pull_n()
        );
        assert!((s.max_extend_speed_m_s() - 0.0995).abs() < 5e-4);
        assert!((s.max_retract_speed_m_s() - 0.1886).abs() < 5e-4);
        s.validate().expect("paper spec is valid");
    }

    #[test]
    fn rate_step_follows_first_order_lag() {
        let mut cyl = Cylinder::new(spec(), 0.55).expect("valid");
        let v = 0.05;
        let tau = spec().valve_time_constant_s;
        let mut checked = 0;
        run(
            &mut cyl,
            CylinderCommand::Rate { m_s: v },
            0.2,
            |t, out, _| {
                for probe in [0.01, 0.03, 0.06, 0.15] {
                    if (t - probe).abs() < DT / 2.0 {
                        let expected = v * (1.0 - (-t / tau).exp());
                        assert!((out.target_speed_m_s - expected).abs() < 1e-9, "t={t}");
                        checked += 1;
                    }
                }
                assert!(!out.saturation.speed && !out.saturation.stroke);
            },
        );
        assert_eq!(checked, 4);
    }

    #[test]
    fn speed_saturates_at_different_flow_limits_each_way() {
        let s = spec();
        let mut cyl = Cylinder::new(s, 0.60).expect("valid");
        let mut last = None;
        run(
            &mut cyl,
            CylinderCommand::Rate { m_s: 1.0 },
            0.3,
            |_, out, _| last = Some(*out),
        );
        let out = last.expect("ran");
        assert!(out.saturation.speed);
        assert!((out.target_speed_m_s - s.max_extend_speed_m_s()).abs() < 1e-4);

        cyl.reset(0.60);
        run(
            &mut cyl,
            CylinderCommand::Rate { m_s: -1.0 },
            0.3,
            |_, out, _| last = Some(*out),
        );
        let out = last.expect("ran");
        assert!(out.saturation.speed);
        assert!((out.target_speed_m_s + s.max_retract_speed_m_s()).abs() < 1e-4);
        assert!(s.max_retract_speed_m_s() > 1.8 * s.max_extend_speed_m_s());
    }

    #[test]
    fn length_command_converges_without_overshoot() {
        for (start, target) in [(0.52, 0.66), (0.68, 0.53), (0.60, 0.601)] {
            let mut cyl = Cylinder::new(spec(), start).expect("valid");
            let up = target > start;
            run(
                &mut cyl,
                CylinderCommand::Length { target_m: target },
                5.0,
                |_, _, len| {
                    if up {
                        assert!(len <= target + 1e-12, "overshoot {len} > {target}");
                    } else {
                        assert!(len >= target - 1e-12, "overshoot {len} < {target}");
                    }
                },
            );
            assert!(
                (cyl.state().length_m - target).abs() < 1e-5,
                "{start}->{target}"
            );
        }
    }

    #[test]
    fn length_beyond_the_stroke_stops_at_the_end() {
        let s = spec();
        let mut cyl = Cylinder::new(s, 0.60).expect("valid");
        let mut last = None;
        run(
            &mut cyl,
            CylinderCommand::Length { target_m: 0.90 },
            5.0,
            |_, out, len| {
                assert!(len <= s.max_length_m);
                last = Some(*out);
            },
        );
        assert!((cyl.state().length_m - s.max_length_m).abs() < 1e-4);
        assert!(last.expect("ran").saturation.stroke);

        run(
            &mut cyl,
            CylinderCommand::Rate { m_s: -0.1 },
            5.0,
            |_, _, len| {
                assert!(len >= s.min_length_m);
            },
        );
        assert!((cyl.state().length_m - s.min_length_m).abs() < 1e-4);
    }

    #[test]
    fn no_motion_past_a_stop_even_if_already_beyond_it() {
        let s = spec();
        let mut cyl = Cylinder::new(s, s.max_length_m + 0.01).expect("valid");
        let out = cyl.step(&CylinderCommand::Rate { m_s: 0.05 }, DT);
        assert_eq!(out.target_speed_m_s, 0.0);
        assert!(out.saturation.stroke);
        // Moving away from the stop is allowed.
        let out = cyl.step(&CylinderCommand::Rate { m_s: -0.05 }, DT);
        assert!(out.target_speed_m_s <= 0.0);
    }

    #[test]
    fn hold_is_zero_speed_at_full_force() {
        let s = spec();
        let mut cyl = Cylinder::new(s, 0.6).expect("valid");
        let out = cyl.step(&CylinderCommand::Hold, DT);
        assert_eq!(out.target_speed_m_s, 0.0);
        assert_eq!(out.max_push_n, s.max_push_n());
        assert_eq!(out.max_pull_n, s.max_pull_n());
        assert_eq!(out.saturation, Saturation::default());
    }

    #[test]
    fn symmetric_bound_follows_the_force_sign() {
        let (push, pull) = (70.0e3, 37.0e3);
        assert_eq!(symmetric_force_bound_n(push, pull, 5.0e3, -0.1), push); // lowering a load
        assert_eq!(symmetric_force_bound_n(push, pull, -5.0e3, 0.1), pull);
        assert_eq!(symmetric_force_bound_n(push, pull, 1.0, 0.1), push);
        assert_eq!(symmetric_force_bound_n(push, pull, -1.0, -0.1), pull);
        assert_eq!(symmetric_force_bound_n(push, pull, 0.0, 0.0), pull);
    }

    #[test]
    fn force_flag_set_at_either_limit() {
        let s = spec();
        let mut cyl = Cylinder::new(s, 0.6).expect("valid");
        let m = |f| Measurement {
            length_m: 0.6,
            rate_m_s: 0.0,
            force_n: f,
        };
        cyl.observe(m(0.5 * s.max_push_n()));
        assert!(!cyl.state().saturation.force);
        cyl.observe(m(s.max_push_n()));
        assert!(cyl.state().saturation.force);
        cyl.observe(m(-0.9 * s.max_push_n())); // beyond the pull limit
        assert!(cyl.state().saturation.force);
        cyl.observe(m(-0.5 * s.max_pull_n()));
        assert!(!cyl.state().saturation.force);
    }

    #[test]
    fn invalid_specs_list_every_problem() {
        let mut s = spec();
        s.rod_m = 0.09;
        s.min_length_m = 0.8;
        s.servo_gain_per_s = 50.0;
        let err = s.validate().expect_err("invalid");
        assert_eq!(err.problems.len(), 4, "{err}"); // rod, order, band vs stroke, overshoot
        assert!(Cylinder::new(s, 0.6).is_err());
        let mut s = spec();
        s.bore_m = f64::NAN;
        assert!(s.validate().is_err());
    }

    #[test]
    fn non_finite_command_closes_the_valve() {
        let mut cyl = Cylinder::new(spec(), 0.6).expect("valid");
        let out = cyl.step(&CylinderCommand::Rate { m_s: f64::NAN }, DT);
        assert_eq!(out.target_speed_m_s, 0.0);
    }
}
