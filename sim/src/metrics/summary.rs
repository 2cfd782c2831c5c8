//! The run summary (`summary.json`): extremes with their times, events, saturation counts.
//!
//! [`Summary::observe`] takes every logged step; the fields after `wheel_unloaded_fraction` are
//! the caller's to fill. Absent values are `None`, written as JSON `null`. Non-finite values
//! (an index of a force along the axis is +∞) never become an extreme.

use super::{LiftoffEvent, Metrics, RolloverEvent};
use chassis_model::CylinderId;
use serde::{Deserialize, Serialize};

/// How often one cylinder hit each limit, counted in logged steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct SaturationCount {
    pub force: u64,
    pub speed: u64,
    pub stroke: u64,
}

/// Per cylinder, named and ordered as [`CylinderId::ALL`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct SaturationCounts {
    pub rear_left: SaturationCount,
    pub rear_right: SaturationCount,
    pub front_left: SaturationCount,
    pub front_right: SaturationCount,
    pub bogie_left: SaturationCount,
    pub bogie_right: SaturationCount,
}

impl SaturationCounts {
    pub fn get(&self, id: CylinderId) -> &SaturationCount {
        [
            &self.rear_left,
            &self.rear_right,
            &self.front_left,
            &self.front_right,
            &self.bogie_left,
            &self.bogie_right,
        ][id.index()]
    }

    pub fn get_mut(&mut self, id: CylinderId) -> &mut SaturationCount {
        match id.index() {
            0 => &mut self.rear_left,
            1 => &mut self.rear_right,
            2 => &mut self.front_left,
            3 => &mut self.front_right,
            4 => &mut self.bogie_left,
            _ => &mut self.bogie_right,
        }
    }
}

/// How the run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Completed,
    Failed,
}

/// The `summary.json` of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The least index about the paper's downhill tilt axis (2-6 when the right side is
    /// downhill; whole machine, front and rear group) while the heading is within 45° of the
    /// contour (until `off_contour_time_s`), and of the least stable edge of the loaded polygon
    /// over the whole run, before any rollover, over the logged steps at
    /// which the CM stood above that axis (see [`chassis_model::stability::EdgeStability::measures_tipping`]).
    pub min_index: Option<f64>,
    pub min_index_time_s: Option<f64>,
    pub min_index_front: Option<f64>,
    pub min_index_front_time_s: Option<f64>,
    pub min_index_rear: Option<f64>,
    pub min_index_rear_time_s: Option<f64>,
    pub min_index_polygon: Option<f64>,
    pub min_index_polygon_time_s: Option<f64>,
    /// The polygon edge of that least index, as its tyre numbers (`6-4`: from tyre 6 to 4).
    #[serde(default)]
    pub min_index_polygon_edge: Option<String>,
    /// Largest |LTR| (whole machine or either group) before any rollover.
    pub max_abs_ltr: Option<f64>,
    pub first_liftoff_s: Option<f64>,
    pub first_liftoff_tyre: Option<u8>,
    pub liftoff_events: Vec<LiftoffEvent>,
    pub rollover: bool,
    pub rollover_time_s: Option<f64>,
    /// `roll_limit:front_frame`, `roll_limit:rear_frame` or `body_contact:<body>`.
    pub rollover_cause: Option<String>,
    /// Largest |force| of any cylinder before any rollover.
    pub max_cylinder_force_n: Option<f64>,
    /// Which cylinder, as [`CylinderId::name`].
    #[serde(default)]
    pub max_cylinder_force_cylinder: Option<String>,
    /// Largest |articulation| (the waist's steering angle) before any rollover, degrees.
    pub max_abs_articulation_deg: Option<f64>,
    /// The range of every cylinder's length before any rollover, m.
    #[serde(default)]
    pub min_cylinder_length_m: Option<f64>,
    #[serde(default)]
    pub max_cylinder_length_m: Option<f64>,
    /// The least stroke any cylinder had left to its nearer end while driving steadily: before
    /// a drive_turn's turn starts (the whole run, before any rollover, for other manoeuvres), m.
    #[serde(default)]
    pub min_stroke_reserve_m: Option<f64>,
    /// A drive_turn's largest shortfall of the speed below the manoeuvre's own speed from the
    /// turn's start until any rollover, m/s: what a speed limit gave up (with the drive's own
    /// lag at the turn). `None` for other manoeuvres.
    #[serde(default)]
    pub speed_given_up_m_s: Option<f64>,
    /// The least forward speed from t = 0 until any rollover or spin-out, m/s: below zero, the
    /// machine ran backwards.
    #[serde(default)]
    pub min_speed_m_s: Option<f64>,
    /// The most the speed exceeded its target until any rollover or spin-out, m/s: the target the drive
    /// follows (the manoeuvre's after any controller's limit, falling no faster than the
    /// drive's deceleration limit).
    #[serde(default)]
    pub max_overspeed_m_s: Option<f64>,
    /// When, commanded forward, the machine was first stopped and held on its brakes for
    /// [`STALL_HELD_S`] (hill-hold: the drive at its relief could not move it), s.
    #[serde(default)]
    pub stalled_time_s: Option<f64>,
    /// When the speed first exceeded its target by more than the runaway margin
    /// ([`runaway_margin_m_s`]), s.
    #[serde(default)]
    pub runaway_time_s: Option<f64>,
    /// The time any loaded wheel spun (its tread faster than its centre over the ground along
    /// its heading by more than [`slip_margin_m_s`]) or slid (slower by more than it), s, until
    /// any rollover.
    #[serde(default)]
    pub wheel_spin_s: Option<f64>,
    #[serde(default)]
    pub wheel_slide_s: Option<f64>,
    /// The largest speed at which the rear axle slid sideways until any rollover, m/s, and when
    /// it first passed [`SPIN_OUT_M_S`]: the machine spun out (lost its tyres' lateral grip and
    /// slid across the slope; its forward speed, along a frame turned across its path, then
    /// means little).
    #[serde(default)]
    pub max_sideslip_m_s: Option<f64>,
    #[serde(default)]
    pub spin_out_time_s: Option<f64>,
    /// The first logged time the rear frame's heading was more than 45° off the slope's
    /// contour ([`super::OFF_CONTOUR_RAD`]), before any rollover: from about then the sides of
    /// the machine are no longer the slope's sides, and the paper's index follows the side
    /// that faces down the slope at each instant.
    #[serde(default)]
    pub off_contour_time_s: Option<f64>,
    /// A drive_turn's largest |speed − target| from 1 s after it first reaches its speed
    /// until any rollover, m/s.
    #[serde(default)]
    pub max_speed_error_m_s: Option<f64>,
    /// A park's creep: how far the whole CM moved from the first logged step to the last, over
    /// the time between, m/s.
    #[serde(default)]
    pub creep_m_s: Option<f64>,
    /// The brakes' and the motors' torque on the six wheels together at the last logged step
    /// before any rollover, N·m, positive turning them forward: parked on a slope, what holds
    /// the machine (m·g·sin α·r facing up it, its negative facing down).
    #[serde(default)]
    pub final_wheel_torque_n_m: Option<f64>,
    #[serde(skip)]
    creep_from: Option<(f64, nalgebra::Vector3<f64>)>,
    pub saturation_counts: SaturationCounts,
    /// Logged steps observed.
    pub steps: u64,
    /// Fraction of logged steps on which at least one wheel was below the lift-off threshold.
    pub wheel_unloaded_fraction: Option<f64>,
    /// Per tyre (1..6 in order), the fraction of logged steps on which it was below the
    /// lift-off threshold: which wheel the figure above is about.
    #[serde(default)]
    pub tyre_unloaded_fraction: Vec<f64>,
    #[serde(skip)]
    unloaded_steps: u64,
    #[serde(skip)]
    tyre_unloaded_steps: [u64; 6],
    // Filled by the caller.
    pub steps_per_s: Option<f64>,
    pub realtime_factor: Option<f64>,
    /// `failed` until the caller says otherwise, so an unfinished run never reads as complete.
    pub status: Status,
    pub failure: Option<String>,
    /// Tilt table: the table angle at which the uphill side's load falls below 1 % of the weight.
    pub tilt_liftoff_deg: Option<f64>,
    /// Tilt table: the table angle at which gravity's line through the CM leaves the polygon of
    /// the six contacts (the static polygon index reaches 0), measured on the deformed machine:
    /// the physics' tan φ = d/h.
    pub tilt_tip_deg: Option<f64>,
    pub circle_liftoff_speed_m_s: Option<f64>,
    /// The time series' [`super::ResultHasher`] value, 16 hex digits.
    pub result_hash: Option<String>,
}

/// Calls `$then!` with the summary's numeric figures: the fields an `[expect]` table may bound,
/// a sweep tabulates and the convergence check compares, in that order. The one list of them.
macro_rules! with_numeric_figures {
    ($then:ident) => {
        $then!(
            min_index,
            min_index_time_s,
            min_index_front,
            min_index_rear,
            min_index_polygon,
            max_abs_ltr,
            first_liftoff_s,
            first_liftoff_tyre,
            rollover_time_s,
            max_cylinder_force_n,
            max_abs_articulation_deg,
            min_cylinder_length_m,
            max_cylinder_length_m,
            min_stroke_reserve_m,
            speed_given_up_m_s,
            min_speed_m_s,
            max_overspeed_m_s,
            stalled_time_s,
            runaway_time_s,
            wheel_spin_s,
            wheel_slide_s,
            max_sideslip_m_s,
            spin_out_time_s,
            off_contour_time_s,
            max_speed_error_m_s,
            creep_m_s,
            final_wheel_torque_n_m,
            wheel_unloaded_fraction,
            tilt_liftoff_deg,
            tilt_tip_deg,
            circle_liftoff_speed_m_s,
        );
    };
}
pub(crate) use with_numeric_figures;

macro_rules! numeric_figures {
    ($($name:ident),* $(,)?) => {
        /// The summary's numeric figures, by field name, in the order they are checked and
        /// tabulated.
        pub const FIGURES: &[&str] = &[$(stringify!($name)),*];

        /// The summary's value of a numeric figure (`None` for an unknown name).
        pub fn figure(summary: &Summary, name: &str) -> Option<Option<f64>> {
            match name {
                $(stringify!($name) => Some(summary.$name.map(f64::from)),)*
                _ => None,
            }
        }
    };
}
with_numeric_figures!(numeric_figures);

impl Default for Summary {
    fn default() -> Self {
        Self::new()
    }
}

/// How long a machine commanded forward must have been held on its brakes to count as stalled,
/// s: shorter holds are hill starts.
pub const STALL_HELD_S: f64 = 1.0;

/// The runaway margin: a speed more than this over its target `target_m_s` is a runaway, m/s:
/// 10 % of the target, and never under 0.1 m/s.
pub fn runaway_margin_m_s(target_m_s: f64) -> f64 {
    (0.1 * target_m_s.abs()).max(0.1)
}

/// A loaded wheel spins or slides once its tread speed leaves its centre's speed over the
/// ground along its heading by more than this, m/s: 10 % of that speed, and never under
/// 0.1 m/s.
pub fn slip_margin_m_s(ground_m_s: f64) -> f64 {
    (0.1 * ground_m_s.abs()).max(0.1)
}

/// A rear axle sliding sideways faster than this has spun out, m/s: while its tyres hold it
/// runs along its frame (in the paper's turns read as km/h under 0.6 m/s of give at the end of
/// the circle), and a machine that has lost them slides across the slope at metres a second
/// (from 0.3 to 1 m/s within half a second, then on to 2-7 m/s).
pub const SPIN_OUT_M_S: f64 = 1.0;

/// What the drive did over one logged step, for [`Summary::observe_drive`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveObservation {
    pub time_s: f64,
    pub speed_m_s: f64,
    /// The rear axle's sideways speed, m/s.
    pub sideslip_m_s: f64,
    /// The speed target the drive follows; `None` parked.
    pub target_m_s: Option<f64>,
    /// How long the machine has been held on its brakes while commanded forward, s (0: not).
    pub held_forward_s: f64,
    /// Per tyre: loaded and spinning, loaded and sliding.
    pub spinning: [bool; 6],
    pub sliding: [bool; 6],
    /// A drive_turn 1 s or more past first reaching its speed: its speed error counts.
    pub speed_settled: bool,
    /// A park: its creep is measured.
    pub parked_manoeuvre: bool,
    /// The whole CM, world, m.
    pub cm_m: nalgebra::Vector3<f64>,
    /// The brakes' and the motors' torque on the six wheels together, N·m, positive forward.
    pub wheel_torque_n_m: f64,
}

/// Keep the first occurrence of the least finite value; true when `value` is the new one.
fn track_min(value: f64, time_s: f64, min: &mut Option<f64>, at: &mut Option<f64>) -> bool {
    let smaller = value.is_finite() && min.is_none_or(|m| value < m);
    if smaller {
        *min = Some(value);
        *at = Some(time_s);
    }
    smaller
}

/// Keep the least finite value.
fn track_least(value: f64, min: &mut Option<f64>) {
    if value.is_finite() && min.is_none_or(|m| value < m) {
        *min = Some(value);
    }
}

/// Keep the largest finite value; true when `value` is the new one.
fn track_max(value: f64, max: &mut Option<f64>) -> bool {
    let larger = value.is_finite() && max.is_none_or(|m| value > m);
    if larger {
        *max = Some(value);
    }
    larger
}

/// `t` rounded to the decimals of `period_s` (0.01 s: two), so a time logged at step 846 of a
/// 0.01 s log reads 8.46, not the 8.459999999999999 the sum of steps gives.
fn round_to_period(t: f64, period_s: f64) -> f64 {
    let decimals = (0..=9)
        .find(|&d| {
            let scaled = period_s * 10f64.powi(d);
            (scaled - scaled.round()).abs() < 1e-9 * scaled.max(1.0)
        })
        .unwrap_or(9);
    let scale = 10f64.powi(decimals);
    (t * scale).round() / scale
}

impl Summary {
    pub fn new() -> Self {
        Self {
            min_index: None,
            min_index_time_s: None,
            min_index_front: None,
            min_index_front_time_s: None,
            min_index_rear: None,
            min_index_rear_time_s: None,
            min_index_polygon: None,
            min_index_polygon_time_s: None,
            min_index_polygon_edge: None,
            max_abs_ltr: None,
            first_liftoff_s: None,
            first_liftoff_tyre: None,
            liftoff_events: Vec::new(),
            rollover: false,
            rollover_time_s: None,
            rollover_cause: None,
            max_cylinder_force_n: None,
            max_cylinder_force_cylinder: None,
            max_abs_articulation_deg: None,
            min_cylinder_length_m: None,
            max_cylinder_length_m: None,
            min_stroke_reserve_m: None,
            speed_given_up_m_s: None,
            min_speed_m_s: None,
            max_overspeed_m_s: None,
            stalled_time_s: None,
            runaway_time_s: None,
            wheel_spin_s: None,
            wheel_slide_s: None,
            max_sideslip_m_s: None,
            spin_out_time_s: None,
            off_contour_time_s: None,
            max_speed_error_m_s: None,
            creep_m_s: None,
            final_wheel_torque_n_m: None,
            creep_from: None,
            saturation_counts: SaturationCounts::default(),
            steps: 0,
            wheel_unloaded_fraction: None,
            tyre_unloaded_fraction: Vec::new(),
            unloaded_steps: 0,
            tyre_unloaded_steps: [0; 6],
            steps_per_s: None,
            realtime_factor: None,
            status: Status::Failed,
            failure: Some("the run did not finish".to_string()),
            tilt_liftoff_deg: None,
            tilt_tip_deg: None,
            circle_liftoff_speed_m_s: None,
            result_hash: None,
        }
    }

    /// Take one logged step and what the detectors reported on it.
    pub fn observe(
        &mut self,
        m: &Metrics,
        liftoffs: &[LiftoffEvent],
        rollover: Option<&RolloverEvent>,
    ) {
        let t = m.time_s;
        // The extremes stop at the rollover: past it the machine lies on its side, the index (tan
        // of a tip angle beyond 90°) no longer describes its stability and the tumbling's loads
        // are no cylinder's or tyre's working loads. Before it, for the index minima,
        // a sample counts only where the index measures tipping about its axis (the CM above
        // it): a machine lifted off the downhill edge and tipping uphill otherwise reports the
        // singularity of d/h as h crosses zero (indices of −90 to −3900 were seen).
        if !self.rollover {
            let minima = [
                (
                    &m.index_whole,
                    &mut self.min_index,
                    &mut self.min_index_time_s,
                ),
                (
                    &m.index_front,
                    &mut self.min_index_front,
                    &mut self.min_index_front_time_s,
                ),
                (
                    &m.index_rear,
                    &mut self.min_index_rear,
                    &mut self.min_index_rear_time_s,
                ),
            ];
            if m.heading_off_contour_rad > super::OFF_CONTOUR_RAD
                && self.off_contour_time_s.is_none()
            {
                self.off_contour_time_s = Some(t);
            }
            // The paper's index names the downhill tyres of a machine along the contour; once
            // the heading has left it the machine tips about whichever edge the turn loads, and
            // the polygon's least edge (below) is the measure.
            let on_contour = self.off_contour_time_s.is_none();
            for (edge, min, at) in minima {
                if on_contour && edge.measures_tipping() {
                    track_min(edge.index, t, min, at);
                }
            }
            if let Some(p) = m.polygon.as_ref().filter(|p| p.edge.measures_tipping())
                && track_min(
                    p.edge.index,
                    t,
                    &mut self.min_index_polygon,
                    &mut self.min_index_polygon_time_s,
                )
            {
                self.min_index_polygon_edge = Some(format!("{}-{}", p.from.number, p.to.number));
            }
            track_max(
                m.articulation_rad.to_degrees().abs(),
                &mut self.max_abs_articulation_deg,
            );
            for ltr in [m.ltr, m.ltr_front, m.ltr_rear].into_iter().flatten() {
                track_max(ltr.abs(), &mut self.max_abs_ltr);
            }
            for (id, c) in CylinderId::ALL.into_iter().zip(&m.cylinders) {
                if track_max(c.force_n.abs(), &mut self.max_cylinder_force_n) {
                    self.max_cylinder_force_cylinder = Some(id.name().to_string());
                }
            }
        }
        for e in liftoffs {
            // Events come in step order, but an earlier onset may be confirmed later.
            if self.first_liftoff_s.is_none_or(|first| e.time_s < first) {
                self.first_liftoff_s = Some(e.time_s);
                self.first_liftoff_tyre = Some(e.tyre);
            }
            self.liftoff_events.push(*e);
        }
        if let (Some(r), false) = (rollover, self.rollover) {
            self.rollover = true;
            self.rollover_time_s = Some(r.time_s);
            self.rollover_cause = Some(r.cause.code());
        }
        for (id, c) in CylinderId::ALL.into_iter().zip(&m.cylinders) {
            let count = self.saturation_counts.get_mut(id);
            count.force += u64::from(c.saturation.force);
            count.speed += u64::from(c.saturation.speed);
            count.stroke += u64::from(c.saturation.stroke);
        }
        self.steps += 1;
        self.unloaded_steps += u64::from(m.unloaded.iter().any(|&u| u));
        self.wheel_unloaded_fraction = Some(self.unloaded_steps as f64 / self.steps as f64);
        for (n, &u) in self.tyre_unloaded_steps.iter_mut().zip(&m.unloaded) {
            *n += u64::from(u);
        }
        let steps = self.steps as f64;
        self.tyre_unloaded_fraction = self
            .tyre_unloaded_steps
            .iter()
            .map(|&n| n as f64 / steps)
            .collect();
    }

    /// Take the actuators of one logged step: every cylinder's length and stroke limits, whether
    /// the machine is driving steadily (before the turn), and the speed's shortfall below the
    /// manoeuvre's speed where it counts. Nothing is taken after a rollover.
    pub fn observe_actuators(
        &mut self,
        lengths_m: &[f64; 6],
        strokes_m: &[(f64, f64); 6],
        steady: bool,
        speed_shortfall_m_s: Option<f64>,
    ) {
        if self.rollover {
            return;
        }
        for (&l, &(lo, hi)) in lengths_m.iter().zip(strokes_m) {
            track_least(l, &mut self.min_cylinder_length_m);
            track_max(l, &mut self.max_cylinder_length_m);
            if steady {
                track_least((l - lo).min(hi - l), &mut self.min_stroke_reserve_m);
            }
        }
        if let Some(short) = speed_shortfall_m_s {
            track_max(short.max(0.0), &mut self.speed_given_up_m_s);
        }
    }

    /// What the drive did over one logged step of `period_s` ending at `time_s`: the speed
    /// against `target_m_s`, whether the machine is held on its brakes while commanded
    /// forward (`held_s`: for how long), and each loaded wheel's spin or slide.
    pub fn observe_drive(&mut self, d: &DriveObservation, period_s: f64) {
        if self.rollover {
            return;
        }
        track_max(d.sideslip_m_s.abs(), &mut self.max_sideslip_m_s);
        if d.sideslip_m_s.abs() > SPIN_OUT_M_S && self.spin_out_time_s.is_none() {
            self.spin_out_time_s = Some(d.time_s);
        }
        // Once spun out the frame's forward speed, along a frame turned across the machine's
        // path, no longer says how the drive holds the machine.
        let spun = self.spin_out_time_s.is_some();
        if !spun {
            track_least(d.speed_m_s, &mut self.min_speed_m_s);
        }
        if let (false, Some(target)) = (spun, d.target_m_s) {
            let over = d.speed_m_s - target;
            track_max(over, &mut self.max_overspeed_m_s);
            if over > runaway_margin_m_s(target) && self.runaway_time_s.is_none() {
                self.runaway_time_s = Some(d.time_s);
            }
        }
        if d.held_forward_s >= STALL_HELD_S && self.stalled_time_s.is_none() {
            self.stalled_time_s = Some(d.time_s - d.held_forward_s);
        }
        let spin = d.spinning.iter().any(|&s| s);
        let slide = d.sliding.iter().any(|&s| s);
        *self.wheel_spin_s.get_or_insert(0.0) += if spin { period_s } else { 0.0 };
        *self.wheel_slide_s.get_or_insert(0.0) += if slide { period_s } else { 0.0 };
        if let (true, Some(target)) = (d.speed_settled, d.target_m_s) {
            track_max((d.speed_m_s - target).abs(), &mut self.max_speed_error_m_s);
        }
        if d.parked_manoeuvre {
            match self.creep_from {
                None => self.creep_from = Some((d.time_s, d.cm_m)),
                Some((t0, cm0)) if d.time_s > t0 => {
                    self.creep_m_s = Some((d.cm_m - cm0).norm() / (d.time_s - t0));
                }
                Some(_) => {}
            }
        }
        self.final_wheel_torque_n_m = Some(d.wheel_torque_n_m);
    }

    /// Every time in the summary rounded to the decimals of the log period `period_s`.
    pub fn round_times(&mut self, period_s: f64) {
        let round = |t: &mut Option<f64>| *t = t.map(|t| round_to_period(t, period_s));
        for t in [
            &mut self.min_index_time_s,
            &mut self.min_index_front_time_s,
            &mut self.min_index_rear_time_s,
            &mut self.min_index_polygon_time_s,
            &mut self.first_liftoff_s,
            &mut self.rollover_time_s,
            &mut self.stalled_time_s,
            &mut self.runaway_time_s,
            &mut self.wheel_spin_s,
            &mut self.wheel_slide_s,
            &mut self.spin_out_time_s,
        ] {
            round(t);
        }
        for e in &mut self.liftoff_events {
            e.time_s = round_to_period(e.time_s, period_s);
            e.confirmed_s = round_to_period(e.confirmed_s, period_s);
        }
    }

    /// The run finished: status `completed`, no failure.
    pub fn complete(&mut self) {
        self.status = Status::Completed;
        self.failure = None;
    }

    /// The run failed with `message`.
    pub fn fail(&mut self, message: impl Into<String>) {
        self.status = Status::Failed;
        self.failure = Some(message.into());
    }
}
