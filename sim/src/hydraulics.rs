//! The hydraulic cylinder model of the actuator stage: one [`Cylinder`] per leg cylinder, stepped
//! every physics step. A cylinder has no bodies of its own: it is a force element between its
//! base B and its rod end C, whose force comes from the oil in its chambers.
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
//! 5. **Oil**: the flow the valve passes, `u·A`, fills one chamber and drains the other. The oil
//!    is compressible, so the cylinder is a spring between the piston and the oil: its force is
//!    `F = k · (λ − L) − c · L̇`, where L is the pin-to-pin length, λ the length at which the
//!    chambers' oil would be at its current mass uncompressed by the load (it moves at the valve's
//!    speed, `dλ/dt = u`), and `k = β·(A_p²/V_p + A_a²/V_a)` the stiffness of the two oil columns
//!    (β the effective bulk modulus of oil and hoses, V each chamber's volume with its hose).
//!    `c` is the seals' and valve's viscous damping. A closed valve (`u = 0`) keeps λ: the oil
//!    holds the load, sagging only by its compression.
//! 6. **Relief limits**: the chambers' pressure cannot exceed the supply's relief setting, so the
//!    force lies in `[−p·A_annulus, p·A_piston]` (pull, push). The engine applies the spring as an
//!    implicit joint motor bounded by the limit of the direction it is loaded in; when the force
//!    reaches a limit the relief valve vents the excess, so λ follows the rod
//!    ([`Cylinder::observe`]) and no pressure is stored beyond the limit.
//!
//! The physics then reports the rod's length and rate ([`Cylinder::observe`]); the length
//! feeds the next step's servo, and the force is evaluated from the same law the engine applied.
//!
//! Sign conventions: positive speed extends the rod; positive force pushes (tends to extend).
//!
//! Not modelled: the pressure-flow characteristic of the valve (the speed is the flow limit's
//! at any load up to the relief limit), leakage, and relief-valve dynamics.
//!
//! ```
//! use sim::hydraulics::{Cylinder, CylinderCommand, CylinderSpec, Measurement};
//!
//! let spec = CylinderSpec::paper(0.55, 0.65);
//! let mut cyl = Cylinder::new(spec, 0.60).expect("valid spec");
//! let out = cyl.step(&CylinderCommand::Rate { m_s: 0.05 }, 0.0025);
//! assert!(out.valve_speed_m_s > 0.0 && out.valve_speed_m_s < 0.05); // the valve lags
//! assert!(out.rest_length_m > 0.60);
//! // ... the physics moves the rod against the oil spring, then reports back what it did:
//! cyl.observe(Measurement { length_m: 0.60, rate_m_s: 0.0, force_n: 1.0e3, stop_force_n: 0.0 });
//! assert!(cyl.state().force_n > 0.0); // the oil is compressed: it pushes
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
    /// Effective bulk modulus of the oil with its hoses, Pa.
    pub bulk_modulus_pa: f64,
    /// Oil volume of each chamber's hose and valve port, m³.
    pub hose_volume_m3: f64,
    /// Oil left in each chamber at its stroke end (the cushion's and port's), m³.
    pub dead_volume_m3: f64,
    /// Viscous damping of the seals and the valve, N·s/m.
    pub damping_n_s_m: f64,
}

/// Problems found by [`CylinderSpec::validate`], each at its field's name.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid cylinder spec: {}", chassis_model::error::inline_list(.problems))]
pub struct CylinderSpecError {
    pub problems: Vec<chassis_model::Problem>,
}

impl CylinderSpec {
    /// The paper's cylinder (bore 80 mm, rod 55 mm) on a 14 MPa, 30 L/min supply, with a 30 ms
    /// valve, a 5 /s servo (overdamped with that valve, see [`CylinderSpec::validate`]), 5 mm
    /// cushions, and the oil of the shipped chassis (0.8 GPa, 0.25 L of hose and 0.02 L of dead
    /// volume per chamber, 20 kN·s/m). The stroke depends on the leg's mounting, so it is a
    /// parameter.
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
            bulk_modulus_pa: 0.8e9,
            hose_volume_m3: 0.25e-3,
            dead_volume_m3: 0.02e-3,
            damping_n_s_m: 2.0e4,
        }
    }

    /// The cylinder of one leg of a chassis: bore, rod, supply, flow, valve, servo, cushions
    /// and oil from its description (`[hydraulics]`), the stroke from the leg's mounting
    /// triangle.
    pub fn from_chassis(chassis: &chassis_model::Chassis, kind: chassis_model::LegKind) -> Self {
        let h = &chassis.description().hydraulics;
        let (min_length_m, max_length_m) = chassis.mechanism(kind).stroke_limits();
        Self {
            bore_m: h.bore_m,
            rod_m: h.rod_m,
            supply_pressure_pa: h.supply_pressure_pa,
            pump_flow_m3_s: h.pump_flow_l_min / 1000.0 / 60.0,
            valve_time_constant_s: h.valve_time_constant_s,
            min_length_m,
            max_length_m,
            servo_gain_per_s: h.servo_gain_per_s,
            end_band_m: h.end_band_m,
            bulk_modulus_pa: h.bulk_modulus_pa,
            hose_volume_m3: h.hose_volume_l / 1000.0,
            dead_volume_m3: h.dead_volume_l / 1000.0,
            damping_n_s_m: h.damping_n_s_m,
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

    /// The oil columns' stiffness at a length, N/m: `β·(A_p²/V_p + A_a²/V_a)`, each chamber's
    /// volume its swept part plus its dead and hose volumes. Stiffest at the stroke ends, where
    /// one chamber holds only its dead and hose oil.
    pub fn oil_stiffness_n_m(&self, length_m: f64) -> f64 {
        let stroke = self.max_length_m - self.min_length_m;
        let extended = (length_m - self.min_length_m).clamp(0.0, stroke);
        let (ap, aa) = (self.piston_area_m2(), self.annulus_area_m2());
        let piston_side = ap * extended + self.dead_volume_m3 + self.hose_volume_m3;
        let rod_side = aa * (stroke - extended) + self.dead_volume_m3 + self.hose_volume_m3;
        self.bulk_modulus_pa * (ap * ap / piston_side + aa * aa / rod_side)
    }

    /// Every problem with the spec, each at its field's name. Besides signs and ordering, the
    /// servo gain K and valve lag τ must satisfy K·τ ≤ 1/4: the loop `τ·s² + s + K` is then
    /// overdamped, so a length target is approached without overshoot.
    pub fn validate(&self) -> Result<(), CylinderSpecError> {
        let mut c = chassis_model::Checks::new();
        for (key, v) in [
            ("bore_m", self.bore_m),
            ("rod_m", self.rod_m),
            ("supply_pressure_pa", self.supply_pressure_pa),
            ("pump_flow_m3_s", self.pump_flow_m3_s),
            ("min_length_m", self.min_length_m),
            ("max_length_m", self.max_length_m),
            ("servo_gain_per_s", self.servo_gain_per_s),
            ("bulk_modulus_pa", self.bulk_modulus_pa),
        ] {
            c.positive(key, v);
        }
        for (key, v) in [
            ("valve_time_constant_s", self.valve_time_constant_s),
            ("hose_volume_m3", self.hose_volume_m3),
            ("damping_n_s_m", self.damping_n_s_m),
        ] {
            c.non_negative(key, v);
        }
        if !(self.dead_volume_m3.is_finite() && self.dead_volume_m3 + self.hose_volume_m3 > 0.0) {
            c.fail(
                "dead_volume_m3",
                format!(
                    "with hose_volume_m3 must be positive (a chamber never holds no oil), got {} \
                     + {}",
                    self.dead_volume_m3, self.hose_volume_m3
                ),
            );
        }
        if self.rod_m >= self.bore_m {
            c.fail(
                "rod_m",
                format!(
                    "{} must be smaller than bore_m ({})",
                    self.rod_m, self.bore_m
                ),
            );
        }
        if self.min_length_m >= self.max_length_m {
            c.fail(
                "min_length_m",
                format!(
                    "{} must be smaller than max_length_m ({})",
                    self.min_length_m, self.max_length_m
                ),
            );
        }
        let half_stroke = 0.5 * (self.max_length_m - self.min_length_m);
        if !(self.end_band_m.is_finite() && self.end_band_m >= 0.0 && self.end_band_m < half_stroke)
        {
            c.fail(
                "end_band_m",
                format!(
                    "{} must be >= 0 and less than half the stroke ({half_stroke})",
                    self.end_band_m
                ),
            );
        }
        let tau = self.valve_time_constant_s;
        if self.servo_gain_per_s * tau > 0.25 {
            c.fail(
                "servo_gain_per_s",
                format!(
                    "times valve_time_constant_s is {}, above 0.25: the length servo would \
                     overshoot",
                    self.servo_gain_per_s * tau
                ),
            );
        }
        c.into_result()
            .map_err(|problems| CylinderSpecError { problems })
    }
}

/// What the physics reports about the rod after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    pub length_m: f64,
    /// Positive when extending.
    pub rate_m_s: f64,
    /// The force the oil passed through the rod (the engine's spring), N, positive pushing.
    pub force_n: f64,
    /// The force the stroke ends' mechanical stops passed, N, positive pushing: the cylinder's
    /// steel, not its oil, so no relief valve bounds it.
    pub stop_force_n: f64,
}

/// Which limit bit during the last step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Saturation {
    /// The force reached the push or pull (relief) limit.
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
    /// λ: the length at which the oil would carry no load, m.
    pub rest_length_m: f64,
    /// Last measured length, m.
    pub length_m: f64,
    /// Last measured rate, m/s.
    pub rate_m_s: f64,
    /// The oil's force after the last step, N (positive push).
    pub force_n: f64,
    /// The stroke ends' force after the last step, N (positive push).
    pub stop_force_n: f64,
    pub saturation: Saturation,
}

impl CylinderState {
    /// At rest at `length_m`, valve closed, the oil carrying no load.
    pub fn at_rest(length_m: f64) -> Self {
        Self {
            valve_speed_m_s: 0.0,
            rest_length_m: length_m,
            length_m,
            rate_m_s: 0.0,
            force_n: 0.0,
            stop_force_n: 0.0,
            saturation: Saturation::default(),
        }
    }
}

/// What one step hands to the physics engine for this cylinder: a spring between B and C, with
/// the bound of the direction it is loaded in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorOutput {
    /// λ at the end of the step, m: the spring's rest length.
    pub rest_length_m: f64,
    /// The oil's stiffness at the measured length, N/m.
    pub stiffness_n_m: f64,
    /// N·s/m.
    pub damping_n_s_m: f64,
    /// Largest force the cylinder may push with, N (≥ 0).
    pub max_push_n: f64,
    /// Largest force it may pull with, N (≥ 0, a magnitude).
    pub max_pull_n: f64,
    /// The speed the valve passes this step, m/s.
    pub valve_speed_m_s: f64,
    /// The desired speed before the flow limit, lag and end stops, m/s (for logging).
    pub desired_speed_m_s: f64,
    /// Speed and stroke flags of this step (force is set by [`Cylinder::observe`]).
    pub saturation: Saturation,
}

impl ActuatorOutput {
    /// The one force bound to give an engine whose motor bound is symmetric (rapier's
    /// `motor_max_force`): that of the direction the oil spring is loaded in at `length_m`
    /// (push when compressed, pull when stretched). A load that reverses during the step is
    /// bounded by the other direction's limit for that step.
    pub fn force_bound_n(&self, length_m: f64) -> f64 {
        if self.rest_length_m >= length_m {
            self.max_push_n
        } else {
            self.max_pull_n
        }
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

    /// One physics step of `dt_s`: the valve's speed moves λ; the spring for the engine.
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
        let speed = end_stop_limited(spec, state.length_m, state.valve_speed_m_s);
        state.rest_length_m += speed * dt_s;
        let at_end = state.length_m <= spec.min_length_m || state.length_m >= spec.max_length_m;
        let saturation = Saturation {
            force: state.saturation.force,
            speed: clamped != desired,
            stroke: speed != state.valve_speed_m_s || at_end,
        };
        state.saturation = saturation;
        ActuatorOutput {
            rest_length_m: state.rest_length_m,
            stiffness_n_m: spec.oil_stiffness_n_m(state.length_m),
            damping_n_s_m: spec.damping_n_s_m,
            max_push_n: spec.max_push_n(),
            max_pull_n: spec.max_pull_n(),
            valve_speed_m_s: speed,
            desired_speed_m_s: desired,
            saturation,
        }
    }

    /// Take the physics' report after a step, and let the relief valve vent the oil the limits
    /// do not allow it to hold: λ then follows the rod at the limit's compression.
    pub fn observe(&mut self, m: Measurement) {
        let spec = &self.spec;
        let s = &mut self.state;
        s.length_m = m.length_m;
        s.rate_m_s = m.rate_m_s;
        let k = spec.oil_stiffness_n_m(m.length_m);
        let (push, pull) = (spec.max_push_n(), spec.max_pull_n());
        let spring = k * (s.rest_length_m - m.length_m);
        if spring > push {
            s.rest_length_m = m.length_m + push / k;
        } else if spring < -pull {
            s.rest_length_m = m.length_m - pull / k;
        }
        s.force_n = m.force_n;
        s.stop_force_n = m.stop_force_n;
        // The bound is met to the engine's rounding, so "at the limit" needs a small tolerance.
        const AT_LIMIT: f64 = 0.999;
        s.saturation.force = s.force_n >= AT_LIMIT * push || -s.force_n >= AT_LIMIT * pull;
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

    /// An ideal plant without load: the rod follows the oil, moving at the valve's speed.
    fn run(
        cyl: &mut Cylinder,
        cmd: CylinderCommand,
        seconds: f64,
        mut each: impl FnMut(f64, &ActuatorOutput, f64),
    ) {
        let n = (seconds / DT).round() as usize;
        for i in 0..n {
            let out = cyl.step(&cmd, DT);
            let length = out.rest_length_m;
            cyl.observe(Measurement {
                length_m: length,
                rate_m_s: out.valve_speed_m_s,
                force_n: 0.0,
                stop_force_n: 0.0,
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
            // The valve, servo and cushions the chassis file states are the paper cylinder's.
            let paper = CylinderSpec::paper(spec.min_length_m, spec.max_length_m);
            assert_eq!(
                [
                    spec.valve_time_constant_s,
                    spec.servo_gain_per_s,
                    spec.end_band_m
                ],
                [
                    paper.valve_time_constant_s,
                    paper.servo_gain_per_s,
                    paper.end_band_m
                ]
            );
            assert!((spec.max_push_n() - r.max_push_n).abs() < 1e-6);
            assert!((spec.max_pull_n() - r.max_pull_n).abs() < 1e-6);
            assert!((spec.max_retract_speed_m_s() - r.max_retract_speed_m_s).abs() < 1e-12);
            assert_eq!(spec.validate(), Ok(()));
        }
    }

    #[test]
    fn the_valve_servo_and_cushions_are_the_chassis_files() {
        let mut desc = chassis_model::Chassis::default_asset()
            .expect("shipped chassis")
            .description()
            .clone();
        desc.hydraulics.valve_time_constant_s = 0.05;
        desc.hydraulics.servo_gain_per_s = 4.0;
        desc.hydraulics.end_band_m = 0.002;
        let chassis =
            chassis_model::Chassis::from_description(desc, "slower valve").expect("valid");
        let spec = CylinderSpec::from_chassis(&chassis, chassis_model::LegKind::Rear);
        assert_eq!(
            [
                spec.valve_time_constant_s,
                spec.servo_gain_per_s,
                spec.end_band_m
            ],
            [0.05, 4.0, 0.002]
        );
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
                        assert!((out.valve_speed_m_s - expected).abs() < 1e-9, "t={t}");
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
        assert!((out.valve_speed_m_s - s.max_extend_speed_m_s()).abs() < 1e-4);

        cyl.reset(0.60);
        run(
            &mut cyl,
            CylinderCommand::Rate { m_s: -1.0 },
            0.3,
            |_, out, _| last = Some(*out),
        );
        let out = last.expect("ran");
        assert!(out.saturation.speed);
        assert!((out.valve_speed_m_s + s.max_retract_speed_m_s()).abs() < 1e-4);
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
        assert_eq!(out.valve_speed_m_s, 0.0);
        assert!(out.saturation.stroke);
        // Moving away from the stop is allowed.
        let out = cyl.step(&CylinderCommand::Rate { m_s: -0.05 }, DT);
        assert!(out.valve_speed_m_s <= 0.0);
    }

    #[test]
    fn invalid_specs_list_every_problem() {
        let mut s = spec();
        s.rod_m = 0.09;
        s.min_length_m = 0.8;
        s.servo_gain_per_s = 50.0;
        s.dead_volume_m3 = 0.0;
        s.hose_volume_m3 = 0.0;
        let err = s.validate().expect_err("invalid");
        let keys: Vec<&str> = err.problems.iter().map(|p| p.key.as_str()).collect();
        assert_eq!(
            keys,
            [
                "dead_volume_m3",
                "rod_m",
                "min_length_m",
                "end_band_m",
                "servo_gain_per_s"
            ],
            "{err}"
        );
        assert!(Cylinder::new(s, 0.6).is_err());
        let mut s = spec();
        s.bore_m = f64::NAN;
        assert!(s.validate().is_err());
    }

    #[test]
    fn non_finite_command_closes_the_valve() {
        let mut cyl = Cylinder::new(spec(), 0.6).expect("valid");
        let out = cyl.step(&CylinderCommand::Rate { m_s: f64::NAN }, DT);
        assert_eq!(out.valve_speed_m_s, 0.0);
    }

    #[test]
    fn the_oil_stiffness_is_the_two_columns_in_parallel_stiffest_at_the_ends() {
        let s = spec();
        let (ap, aa) = (s.piston_area_m2(), s.annulus_area_m2());
        let mid = 0.5 * (s.min_length_m + s.max_length_m);
        let half = 0.5 * (s.max_length_m - s.min_length_m);
        let (vp, va) = (
            ap * half + s.dead_volume_m3 + s.hose_volume_m3,
            aa * half + s.dead_volume_m3 + s.hose_volume_m3,
        );
        let expected = s.bulk_modulus_pa * (ap * ap / vp + aa * aa / va);
        assert!((s.oil_stiffness_n_m(mid) - expected).abs() < 1e-6 * expected);
        // Of order 1e7 N/m, as an 80 mm bore with its hoses should be (β·A²/V).
        assert!((3.0e7..2.0e8).contains(&expected), "{expected}");
        assert!(s.oil_stiffness_n_m(s.max_length_m) > s.oil_stiffness_n_m(mid));
        assert!(s.oil_stiffness_n_m(s.min_length_m) > s.oil_stiffness_n_m(mid));
    }

    #[test]
    fn a_closed_valve_keeps_its_oil() {
        let s = spec();
        let mut cyl = Cylinder::new(s, 0.60).expect("valid");
        let out = cyl.step(&CylinderCommand::Hold, DT);
        assert_eq!(out.valve_speed_m_s, 0.0);
        assert_eq!(out.rest_length_m, 0.60);
        assert_eq!(out.saturation, Saturation::default());
        // Loaded by 20 kN the rod sinks by F/k, under a millimetre, and λ stays: nothing leaks.
        let sag = 2.0e4 / s.oil_stiffness_n_m(0.60);
        assert!(sag < 1.0e-3, "{sag} m");
        for _ in 0..400 {
            cyl.observe(Measurement {
                length_m: 0.60 - sag,
                rate_m_s: 0.0,
                force_n: 2.0e4,
                stop_force_n: 0.0,
            });
            cyl.step(&CylinderCommand::Hold, DT);
        }
        assert_eq!(cyl.state().rest_length_m, 0.60);
        assert!(!cyl.state().saturation.force);
    }

    #[test]
    fn the_relief_valves_vent_what_the_limits_do_not_hold() {
        let s = spec();
        let mut cyl = Cylinder::new(s, 0.60).expect("valid");
        let k = s.oil_stiffness_n_m(0.59);
        // Pushed in by 1 cm: k·0.01 is far above the push limit; the engine's spring was bound
        // at the limit.
        cyl.observe(Measurement {
            length_m: 0.59,
            rate_m_s: 0.0,
            force_n: s.max_push_n(),
            stop_force_n: 0.0,
        });
        assert!(cyl.state().saturation.force);
        // The relief vented the oil: λ sits where the limit's compression is.
        let rest = cyl.state().rest_length_m;
        assert!((k * (rest - 0.59) - s.max_push_n()).abs() < 1e-6 * s.max_push_n());
        // Pulled out by 2 cm from there: bound by the (smaller) pull limit.
        let out = cyl.step(&CylinderCommand::Hold, DT);
        assert_eq!(out.force_bound_n(rest + 0.02), s.max_pull_n());
        assert_eq!(out.force_bound_n(rest - 0.02), s.max_push_n());
        assert!(s.max_push_n() > 1.8 * s.max_pull_n());
        cyl.observe(Measurement {
            length_m: rest + 0.02,
            rate_m_s: 0.0,
            force_n: -s.max_pull_n(),
            stop_force_n: 0.0,
        });
        let k2 = s.oil_stiffness_n_m(rest + 0.02);
        let vented = cyl.state().rest_length_m;
        assert!((k2 * (rest + 0.02 - vented) - s.max_pull_n()).abs() < 1e-6 * s.max_pull_n());
        assert!(cyl.state().saturation.force);
    }
}
