//! The anti-rollover control structure (`[controller] type = "anti_rollover"`): four parts an
//! engineer of a levelling machine recognises, with the feedback law in the middle chosen as a
//! PID or a fuzzy rule base.
//!
//! Every part speaks the same unit: a differential length offset (m) on the rear and front
//! cylinder pairs about their lengths at the first tick, positive raising the downhill side
//! (the downhill cylinder of a pair extends by the offset, the uphill one retracts by it). The
//! bogies follow their front legs ([`Command::level_bogies`]). Per pair:
//!
//! ```text
//! offset = levelling (per frame)  +  stability (shared)  +  anticipation (shared)
//!          |                         |                       |
//!          roll toward a target,     the weakest edge on     the lateral acceleration
//!          bounded so a stroke       each side, in angle:    the turn will bring, from
//!          reserve is kept           never tips uphill       speed and curvature
//! ```
//!
//! and the sum clipped to the stroke. Beside the cylinders, the speed limit (the paper's SPEED):
//! the speed at which the turn's lateral acceleration leaves the weakest edge its least angle.
//!
//! - **Levelling** integrates each frame's downhill lean against gravity toward
//!   `levelling.target_lean_deg`, at `levelling.gain_per_s` metres of offset per second per
//!   radian. Its offset is bounded so every cylinder keeps `levelling.reserve_m` of stroke at
//!   both ends: on a slope steeper than the legs can level, it stops at the lean the legs reach
//!   with that reserve instead of at the stroke end, and the reserve is left for the turn.
//!   The lean against gravity is taken as the lean against the ground plus the slope across
//!   the machine, `asin(sin θ cos ψ)` with ψ the heading's angle off the contour.
//! - **The sides** are the slope's at each instant ([`Observation::uphill_side`]). When a turn
//!   carries the heading across the fall line they change places, and every offset changes
//!   sign with them, so each cylinder's target stays where it was.
//! - **Stability** acts on the support polygon's weakest edge on each side as the bounded angle
//!   γ = atan2(d, h) (never d/h's singularity): the error is `max(0, γ* − γ_downhill) −
//!   max(0, γ* − γ_uphill)` with γ* = `gamma_target_deg`, positive when the downhill edge is
//!   the weak one (raise the downhill side), negative when the uphill one is (lower it), zero
//!   while both edges keep γ*. The law turns the error into a rate of the stability offset:
//!   `pid` as `kp e + ki ∫e + kd de/dt` (m/s per rad), `fuzzy` as `ku · FIS(ke e, kec de/dt)`.
//!   While the error is zero the offset returns to zero with the time constant `release_s`.
//! - **Anticipation** is a feed-forward of the lateral acceleration toward the downhill side the
//!   turn will bring, `a = v² (κ + horizon_s · dκ/dt)` with κ the measured path curvature
//!   (positive toward the uphill side: its inertial force then points downhill), at
//!   `gain_m_per_g` metres of offset per g.
//! - **Speed limiting** (`speed_limit.enabled`): brakes only where the measured dynamics need
//!   it. The weakest edge on the outer side of the turn is extrapolated from its angle γ and
//!   its filtered rate γ̇ over `speed_limit.horizon_s` plus the time the drive needs to shed
//!   the speed at `speed_limit.decel_m_s2`: `γ_pred = γ + T min(γ̇, 0)`. While `γ_pred` stays
//!   above `speed_limit.gamma_min_deg` there is no limit, however sharp the turn: the edge's
//!   angle already carries the turn's lateral acceleration, the slope across the machine as the
//!   heading turns and the levelling. Below it, the lateral acceleration that would take the
//!   edge back, `Δa = g cos θ (tan γ_min − tan γ_pred)`, is shed by slowing on the present
//!   curvature κ: `v = sqrt(v_now² − Δa / |κ|)`, never below `speed_limit.min_speed_m_s`.
//!   (The quasi-static capacity, `g cos θ (tan γ − tan γ_min)` against `v² κ`, asked for
//!   brakes the dynamics did not need: a turn toward the uphill side turns the machine off
//!   the contour and takes slope away as it loads the edge.)

mod config;
#[cfg(test)]
mod tests;

pub use config::{
    AntiRolloverConfig, AnticipationConfig, FuzzyLawConfig, Law, LevellingConfig, PidLawConfig,
    SpeedLimitConfig,
};

use crate::Controller;
use crate::boundary::{
    Command, CylinderCommand, CylinderId, LegKind, NUM_CYLINDERS, Observation, Side,
};
use crate::error::ControllerError;
use crate::fuzzy::Fis;
use crate::pid::{Pid, PidGains};
use chassis_model::GRAVITY_M_S2;

/// The cylinder pairs the structure drives; the bogies follow the front legs.
const GROUPS: [LegKind; 2] = [LegKind::Rear, LegKind::Front];

/// A path straighter than this is no turn the speed limit could ease, 1/m (a 100 m radius):
/// the articulation's hundredths of a degree while driving straight give curvatures of 1e-4,
/// and on them the lateral acceleration braking removes is nothing against an edge's deficit.
const TURNING_1_M: f64 = 0.01;

/// How near its stroke end a cylinder may be driven, m.
const STROKE_END_M: f64 = 0.002;

/// The feedback law of the stability part, built from its configuration.
#[derive(Debug, Clone)]
enum LawState {
    None,
    Pid(Pid),
    Fuzzy {
        fis: Fis,
        ke: f64,
        kec: f64,
        ku: f64,
    },
}

/// The structure's memory; [`Controller::reset`] restores the default.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct State {
    /// Lengths and swings at the first tick: the neutral of every offset.
    neutral_m: Option<[f64; NUM_CYLINDERS]>,
    neutral_swing_rad: Option<[f64; NUM_CYLINDERS]>,
    /// Levelling offset per group in [`GROUPS`] order, m.
    levelling_m: [f64; 2],
    stability_m: f64,
    /// The offset commanded per group at the last tick, m.
    offsets_m: [f64; 2],
    previous_error: Option<f64>,
    error_rate: f64,
    previous_curvature: Option<f64>,
    /// The speed limit of the last tick, m/s.
    speed_limit_m_s: Option<f64>,
    curvature_rate: f64,
    /// The edges' angles at the last tick and their filtered rates, `[downhill, uphill]`.
    previous_gamma: [Option<f64>; 2],
    gamma_rate: [f64; 2],
    /// The uphill side of the last tick: every offset is kept in the sense of the sides, so
    /// when a turn carries the heading across the fall line they change sign with them.
    uphill_side: Option<Side>,
}

/// What the last tick computed, for the time series.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Last {
    gamma_deg: [f64; 2],
    error_rad: f64,
    error_rate: f64,
    levelling_m: [f64; 2],
    stability_m: f64,
    anticipation_m: f64,
    /// Lateral acceleration toward the downhill side the turn will bring, m/s².
    lateral_m_s2: f64,
    speed_limit_m_s: f64,
}

impl Default for Last {
    fn default() -> Self {
        Last {
            gamma_deg: [f64::NAN; 2],
            error_rad: f64::NAN,
            error_rate: f64::NAN,
            levelling_m: [f64::NAN; 2],
            stability_m: f64::NAN,
            anticipation_m: f64::NAN,
            lateral_m_s2: f64::NAN,
            speed_limit_m_s: f64::NAN,
        }
    }
}

/// What turn anticipation found at this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Turn {
    /// The path curvature extrapolated over the horizon, 1/m.
    curvature_pred: f64,
    /// +1 when the uphill side is the left, -1 when it is the right.
    toward_uphill: f64,
    /// The lateral acceleration toward the downhill side the turn will bring, m/s².
    lateral_m_s2: f64,
    /// The anticipation's offset, m.
    offset_m: f64,
}

/// A rate `(now − previous) / dt` through a first-order filter of time constant `tf_s`; the
/// rate unchanged on the first tick or without time.
fn filtered_rate(previous: Option<f64>, now: f64, rate: f64, tf_s: f64, dt: f64) -> f64 {
    match previous {
        Some(p) if dt > 0.0 => rate + dt / (tf_s + dt) * ((now - p) / dt - rate),
        _ => rate,
    }
}

/// The anti-rollover structure with its law.
#[derive(Debug, Clone)]
pub struct AntiRolloverController {
    config: AntiRolloverConfig,
    law: LawState,
    state: State,
    last: Last,
}

impl AntiRolloverController {
    /// Builds the structure; the fuzzy law needs its rule base, loaded (two inputs, e and ec;
    /// one output).
    pub fn new(config: AntiRolloverConfig, fis: Option<Fis>) -> Result<Self, ControllerError> {
        let problems = config.problems("controller");
        if !problems.is_empty() {
            return Err(ControllerError::Invalid(problems));
        }
        let law = match (config.law, fis) {
            (Law::Fuzzy, Some(fis)) => {
                config::check_rule_base(&fis)?;
                LawState::Fuzzy {
                    fis,
                    ke: config.fuzzy.ke,
                    kec: config.fuzzy.kec,
                    ku: config.fuzzy.ku_m_s,
                }
            }
            (Law::Fuzzy, None) => return Err(config::missing_rule_base()),
            (Law::None, _) => LawState::None,
            (Law::Pid, _) => LawState::Pid(Pid::new(PidGains {
                kp: config.pid.kp,
                ki: config.pid.ki,
                kd: config.pid.kd,
                derivative_filter_s: config.pid.derivative_filter_s,
                output_min: -config.pid.max_rate_m_s,
                output_max: config.pid.max_rate_m_s,
                rate_limit_per_s: f64::INFINITY,
            })),
        };
        Ok(AntiRolloverController {
            config,
            law,
            state: State::default(),
            last: Last::default(),
        })
    }

    pub fn config(&self) -> &AntiRolloverConfig {
        &self.config
    }

    /// The stability error: positive when the downhill edge is below the target angle.
    fn error_rad(&self, obs: &Observation) -> f64 {
        let target = self.config.gamma_target_deg.to_radians();
        let deficit = |gamma: f64| (target - gamma).max(0.0);
        deficit(obs.edge_gamma_downhill_rad) - deficit(obs.edge_gamma_uphill_rad)
    }

    /// The law's rate of the stability offset for error `e` and its rate `ec`.
    fn law_rate_m_s(&mut self, e: f64, ec: f64, dt: f64) -> f64 {
        match &mut self.law {
            LawState::None => 0.0,
            // The error as the negated measurement, so the derivative acts on it.
            LawState::Pid(pid) => pid.update(0.0, -e, dt).output,
            LawState::Fuzzy { fis, ke, kec, ku } => match fis.eval(&[*ke * e, *kec * ec]) {
                Ok(u) => *ku * u[0],
                Err(_) => 0.0,
            },
        }
    }

    /// How far each group's offset may go each way, m: `(down, up)` with `down <= 0 <= up`,
    /// the room left in the pair's two cylinders from their neutral lengths, minus `reserve_m`.
    fn room_m(
        obs: &Observation,
        neutral: &[f64; NUM_CYLINDERS],
        g: LegKind,
        reserve_m: f64,
    ) -> (f64, f64) {
        let downhill = CylinderId::new(g, obs.downhill_side()).index();
        let uphill = CylinderId::new(g, obs.uphill_side).index();
        let (lo, hi) = (obs.cylinder_min_length_m, obs.cylinder_max_length_m);
        // A positive offset extends the downhill cylinder and retracts the uphill one.
        let up = (hi[downhill] - neutral[downhill]).min(neutral[uphill] - lo[uphill]) - reserve_m;
        let down = (neutral[downhill] - lo[downhill]).min(hi[uphill] - neutral[uphill]) - reserve_m;
        (-down.max(0.0), up.max(0.0))
    }

    /// Whether group `g`'s offset may grow in the direction `sign` (+1: raising the downhill
    /// side): false when any cylinder it moves has come within `reserve_m` of the stroke end it
    /// moves toward, or, for one that started closer than that, has reached where it started.
    /// A bogie cylinder moves opposite to its front leg ([`Command::level_bogies`]), so the front
    /// group's room includes its bogies' strokes.
    fn may_move(
        obs: &Observation,
        neutral: &[f64; NUM_CYLINDERS],
        g: LegKind,
        sign: f64,
        reserve_m: f64,
    ) -> bool {
        let (down, up) = (obs.downhill_side(), obs.uphill_side);
        let movers = [
            (CylinderId::new(g, down), sign),
            (CylinderId::new(g, up), -sign),
            (CylinderId::new(LegKind::Bogie, down), -sign),
            (CylinderId::new(LegKind::Bogie, up), sign),
        ];
        let moved = if g == LegKind::Front { 4 } else { 2 };
        movers[..moved].iter().all(|&(id, dir)| {
            let i = id.index();
            let (lo, hi) = (obs.cylinder_min_length_m[i], obs.cylinder_max_length_m[i]);
            let room = |l: f64| if dir > 0.0 { hi - l } else { l - lo };
            room(obs.cylinder_length_m[i]) > reserve_m.min(room(neutral[i]))
        })
    }

    /// The limit falls at once but rises no faster than `speed_limit.rise_m_s2`, so a machine
    /// slowed for a turn is not sent off again the moment its edge recovers; once no limit is
    /// wanted and the slewed one is 1 m/s above the speed, or the path is straight again
    /// (`straight`: there is no turn left to be slowed for), there is none. (Without the
    /// second, a limit set by the rocking of a start from rest was never let go: the machine
    /// followed it up at its rate, never 1 m/s below it.)
    fn slewed_limit(
        &self,
        wanted: Option<f64>,
        speed_m_s: f64,
        straight: bool,
        dt: f64,
    ) -> Option<f64> {
        let Some(previous) = self.state.speed_limit_m_s else {
            return wanted;
        };
        let risen = previous + self.config.speed_limit.rise_m_s2 * dt;
        match wanted {
            Some(w) => Some(w.min(risen)),
            None if straight || risen > speed_m_s.max(0.0) + 1.0 => None,
            None => Some(risen),
        }
    }

    /// The edges' angles and their filtered rates, `[downhill, uphill]`, for the speed limit.
    fn track_edges(&mut self, obs: &Observation, dt: f64) {
        let gammas = [obs.edge_gamma_downhill_rad, obs.edge_gamma_uphill_rad];
        let tf = self.config.speed_limit.rate_filter_s;
        for (k, &gamma) in gammas.iter().enumerate() {
            // A side no edge faces (π) has no rate.
            let previous = self.state.previous_gamma[k].filter(|_| gamma < 3.0);
            self.state.gamma_rate[k] =
                filtered_rate(previous, gamma, self.state.gamma_rate[k], tf, dt);
            self.state.previous_gamma[k] = Some(gamma).filter(|g| *g < 3.0);
        }
    }

    /// The speed the turn allows, or `None` while it needs no braking: the outer edge's angle
    /// extrapolated from its rate over the horizon and the time the drive takes to shed the
    /// speed; below `gamma_min_deg`, the speed whose lateral acceleration on the present path
    /// is smaller by what would take the edge back to it.
    fn speed_limit_m_s(&self, obs: &Observation, turn: &Turn, kappa: f64) -> Option<f64> {
        let c = &self.config.speed_limit;
        if !c.enabled || kappa < TURNING_1_M {
            return None;
        }
        // The edge on the outer side of the turn: its inertial force points away from the
        // turn's centre, down the slope for a turn toward the uphill side.
        let outward_down = turn.curvature_pred * turn.toward_uphill > 0.0;
        let k = if outward_down { 0 } else { 1 };
        let gamma = [obs.edge_gamma_downhill_rad, obs.edge_gamma_uphill_rad][k];
        let max = 80f64.to_radians();
        let tan = |a: f64| a.clamp(-max, max).tan();
        let v = obs.speed_m_s.max(0.0);
        let g_n = GRAVITY_M_S2 * obs.slope_rad.cos();
        let falling = self.state.gamma_rate[k].min(0.0);
        let gamma_min = c.gamma_min_deg.to_radians();
        // The limit for an edge that falls over `ahead_s`: the lateral acceleration to take
        // out, shed by slowing on this curvature.
        let limit_over = |ahead_s: f64| {
            let predicted = gamma + ahead_s * falling;
            let excess = g_n * (tan(gamma_min) - tan(predicted));
            (excess > 0.0).then(|| (v * v - excess / kappa).max(0.0).sqrt())
        };
        let first = limit_over(c.horizon_s)?;
        // Braking takes time, over which the edge goes on falling.
        let limit = limit_over(c.horizon_s + (v - first) / c.decel_m_s2).unwrap_or(first);
        Some(limit.max(c.min_speed_m_s))
    }

    /// The slope across the machine, rad: the whole slope along the contour, none facing up or
    /// down the fall line.
    fn cross_slope_rad(obs: &Observation) -> f64 {
        let off = obs.heading_off_contour_rad;
        let off = if off.is_finite() { off } else { 0.0 };
        (obs.slope_rad.sin() * off.cos()).clamp(-1.0, 1.0).asin()
    }

    /// When the heading has crossed the fall line, the sides have changed places: every offset
    /// changes sign so each cylinder's target stays where it was, and the law starts afresh.
    fn follow_the_sides(&mut self, obs: &Observation) {
        let before = self.state.uphill_side.replace(obs.uphill_side);
        if before.is_none_or(|b| b == obs.uphill_side) {
            return;
        }
        let s = &mut self.state;
        s.levelling_m = s.levelling_m.map(|l| -l);
        s.stability_m = -s.stability_m;
        s.offsets_m = s.offsets_m.map(|o| -o);
        s.previous_error = None;
        s.error_rate = 0.0;
        s.previous_gamma.swap(0, 1);
        s.gamma_rate.swap(0, 1);
        if let LawState::Pid(pid) = &mut self.law {
            pid.reset();
        }
    }

    /// Levelling, per frame: each frame's downhill lean against gravity integrated toward the
    /// target lean, within the room that keeps `levelling.reserve_m` of every stroke.
    fn level_frames(&mut self, obs: &Observation, neutral: &[f64; NUM_CYLINDERS], dt: f64) {
        let lev = self.config.levelling;
        let frames = [obs.rear, obs.front];
        for (k, &g) in GROUPS.iter().enumerate() {
            let (lo, hi) = Self::room_m(obs, neutral, g, lev.reserve_m);
            let lean = frames[k].downhill_lean_rad(obs.uphill_side) + Self::cross_slope_rad(obs);
            let rate = lev.gain_per_s * (lean - lev.target_lean_deg.to_radians());
            let now = self.state.levelling_m[k];
            let next = now + rate * dt;
            let grows = (next - now).signum();
            let next = if Self::may_move(obs, neutral, g, grows, lev.reserve_m) {
                next
            } else {
                now
            };
            self.state.levelling_m[k] = if lev.enabled { next.clamp(lo, hi) } else { 0.0 };
        }
    }

    /// Turn anticipation: the lateral acceleration toward the downhill side the turn will
    /// bring, from the speed and the curvature extrapolated by its filtered rate.
    fn anticipate_turn(&mut self, obs: &Observation, dt: f64) -> Turn {
        let kappa = obs.turn_curvature_1_m;
        self.state.curvature_rate = filtered_rate(
            self.state.previous_curvature,
            kappa,
            self.state.curvature_rate,
            self.config.anticipation.rate_filter_s,
            dt,
        );
        self.state.previous_curvature = Some(kappa);
        let toward_uphill = obs.uphill_side.sign();
        let curvature_pred = kappa + self.config.anticipation.horizon_s * self.state.curvature_rate;
        let v = obs.speed_m_s.max(0.0);
        let lateral_m_s2 = v * v * curvature_pred * toward_uphill;
        Turn {
            curvature_pred,
            toward_uphill,
            lateral_m_s2,
            offset_m: self.config.anticipation.gain_m_per_g * lateral_m_s2 / GRAVITY_M_S2,
        }
    }

    /// The weakest edges: the law's rate for the error `e` integrated into the stability
    /// offset, released toward zero while both edges keep the target, and kept within the room
    /// the other parts (`others`, per group) leave in every pair (its anti-windup).
    fn hold_weakest_edges(
        &mut self,
        obs: &Observation,
        neutral: &[f64; NUM_CYLINDERS],
        e: f64,
        others: [f64; 2],
        dt: f64,
    ) {
        self.state.error_rate = filtered_rate(
            self.state.previous_error,
            e,
            self.state.error_rate,
            self.config.rate_filter_s,
            dt,
        );
        self.state.previous_error = Some(e);
        let rate = self.law_rate_m_s(e, self.state.error_rate, dt);
        let mut stability = self.state.stability_m + rate * dt;
        if e == 0.0 && self.config.release_s > 0.0 {
            stability -= stability * (dt / (self.config.release_s + dt));
        }
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for (g, other) in GROUPS.iter().zip(others) {
            let room = Self::room_m(obs, neutral, *g, 0.0);
            lo = lo.max(room.0 - other);
            hi = hi.min(room.1 - other);
        }
        if lo <= hi {
            stability = stability.clamp(lo, hi);
        }
        self.state.stability_m = stability;
    }

    /// Each group's offset, the other parts' and the stability offset summed, within the
    /// stroke; held where a cylinder it moves (a bogie following its front leg) is at its end.
    fn offsets_within_strokes(
        &mut self,
        obs: &Observation,
        neutral: &[f64; NUM_CYLINDERS],
        others: [f64; 2],
    ) -> [f64; 2] {
        let mut offsets = [0.0; 2];
        for (k, &g) in GROUPS.iter().enumerate() {
            let room = Self::room_m(obs, neutral, g, 0.0);
            let wanted = (others[k] + self.state.stability_m).clamp(room.0, room.1);
            let now = self.state.offsets_m[k];
            let grows = (wanted - now).signum();
            offsets[k] = if Self::may_move(obs, neutral, g, grows, STROKE_END_M) {
                wanted
            } else {
                now
            };
        }
        self.state.offsets_m = offsets;
        offsets
    }

    /// Speed limiting: the speed at which the anticipated turn leaves the outer edge its least
    /// angle, slewed as it rises again.
    fn limit_speed(&mut self, obs: &Observation, turn: &Turn, dt: f64) -> Option<f64> {
        self.track_edges(obs, dt);
        // The path's curvature, now or as the turn is anticipated, whichever is the sharper.
        let kappa = obs.turn_curvature_1_m.abs().max(turn.curvature_pred.abs());
        let wanted = self.speed_limit_m_s(obs, turn, kappa);
        let limit = self.slewed_limit(wanted, obs.speed_m_s, kappa < TURNING_1_M, dt);
        self.state.speed_limit_m_s = limit;
        limit
    }
}

impl Controller for AntiRolloverController {
    fn update(&mut self, obs: &Observation) -> Command {
        let mut cmd = Command::hold();
        let neutral_swing = *self
            .state
            .neutral_swing_rad
            .get_or_insert(obs.leg_swing_rad);
        cmd.level_bogies(obs, &neutral_swing);
        let neutral = *self.state.neutral_m.get_or_insert(obs.cylinder_length_m);
        let dt = if obs.dt_s.is_finite() && obs.dt_s > 0.0 {
            obs.dt_s
        } else {
            0.0
        };
        let e = self.error_rad(obs);
        if !e.is_finite() || !obs.turn_curvature_1_m.is_finite() || !obs.speed_m_s.is_finite() {
            // Nothing sensible to act on: hold rather than poison the state.
            return cmd;
        }
        self.follow_the_sides(obs);
        self.level_frames(obs, &neutral, dt);
        let turn = self.anticipate_turn(obs, dt);
        let others = self.state.levelling_m.map(|l| l + turn.offset_m);
        self.hold_weakest_edges(obs, &neutral, e, others, dt);
        let offsets = self.offsets_within_strokes(obs, &neutral, others);
        for (k, &g) in GROUPS.iter().enumerate() {
            for (side, sign) in [(obs.downhill_side(), 1.0), (obs.uphill_side, -1.0)] {
                let id = CylinderId::new(g, side);
                let target_m = neutral[id.index()] + sign * offsets[k];
                cmd.set(id, CylinderCommand::Length { target_m });
            }
        }
        cmd.speed_limit_m_s = self.limit_speed(obs, &turn, dt);
        self.last = Last {
            gamma_deg: [obs.edge_gamma_downhill_rad, obs.edge_gamma_uphill_rad]
                .map(f64::to_degrees),
            error_rad: e,
            error_rate: self.state.error_rate,
            levelling_m: self.state.levelling_m,
            stability_m: self.state.stability_m,
            anticipation_m: turn.offset_m,
            lateral_m_s2: turn.lateral_m_s2,
            speed_limit_m_s: cmd.speed_limit_m_s.unwrap_or(f64::NAN),
        };
        cmd
    }

    fn reset(&mut self) {
        self.state = State::default();
        self.last = Last::default();
        if let LawState::Pid(pid) = &mut self.law {
            pid.reset();
        }
    }

    fn name(&self) -> &str {
        match self.config.law {
            Law::Pid => "anti_rollover(pid)",
            Law::Fuzzy => "anti_rollover(fuzzy)",
            Law::None => "anti_rollover(levelling)",
        }
    }

    fn signal_names(&self) -> Vec<String> {
        [
            "gamma_downhill_deg",
            "gamma_uphill_deg",
            "error_rad",
            "error_rate",
            "levelling_rear_m",
            "levelling_front_m",
            "stability_m",
            "anticipation_m",
            "lateral_m_s2",
            "speed_limit_m_s",
        ]
        .iter()
        .map(|n| format!("ar.{n}"))
        .collect()
    }

    fn signal_values(&self) -> Vec<f64> {
        let l = &self.last;
        vec![
            l.gamma_deg[0],
            l.gamma_deg[1],
            l.error_rad,
            l.error_rate,
            l.levelling_m[0],
            l.levelling_m[1],
            l.stability_m,
            l.anticipation_m,
            l.lateral_m_s2,
            l.speed_limit_m_s,
        ]
    }
}
