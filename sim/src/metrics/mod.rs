//! The metrics stage: stability measures, lift-off and rollover detection and the run summary,
//! computed from one logged step's plain data (no physics engine types).
//!
//! The step loop fills a [`Sample`] once per logged step and hands it to
//! [`MetricsState::step`], which evaluates the [`Metrics`] row (pure: [`evaluate`]), runs the
//! lift-off and rollover detectors and updates the [`Summary`]. The row then goes to the
//! recorder (`record::TimeseriesWriter`) and to the manoeuvre's own detectors
//! ([`ManoeuvreDetector`]: the tilt table's lift-off and tip, the steady circle's lift-off). The
//! summary owns the list of its numeric figures ([`FIGURES`], [`figure`]), which `[expect]`
//! tables bound and sweeps tabulate.
//!
//! Measures, all with `chassis_model::stability`:
//! - the paper's index about the downhill tilt axis (`Chassis::tilt_axis`, tyres 2–6 when the
//!   right side is downhill; the side facing down the slope at each instant,
//!   [`Sample::downhill`]) for the whole machine and for each frame's group, each with its own
//!   effective force f = m·(g − a);
//! - the least stable edge of the support polygon of the loaded contacts (load at or above the
//!   lift-off threshold), whole machine. With only two loaded contacts, or all loaded contacts
//!   within 5 cm of one line, the polygon has collapsed to the line through the two extreme ones; the index is
//!   taken about that line with "inside" towards the centroid of all six contacts (where the
//!   polygon was), so it reads how far past that line the machine is falling. With fewer than two
//!   it is absent (NaN in the log);
//! - the load transfer ratio overall and per frame, the wheel loads, and each frame's roll and
//!   pitch relative to the slope ([`Attitude`]).

mod attitude;
mod detect;
mod hash;
mod manoeuvre;
mod summary;

pub use attitude::Attitude;
pub use detect::{LiftoffDetector, LiftoffEvent, RolloverCause, RolloverDetector, RolloverEvent};
pub use hash::ResultHasher;
pub use manoeuvre::{ManoeuvreDetector, TILT_RUN_ON_S, Watch, side_load_n};
pub(crate) use summary::with_numeric_figures;
pub use summary::{
    DriveObservation, FIGURES, SPIN_OUT_M_S, STALL_HELD_S, SaturationCount, SaturationCounts,
    Status, Summary, figure, runaway_margin_m_s, slip_margin_m_s,
};

use crate::hydraulics::Saturation;
use chassis_model::stability::{self, EdgeStability};
use chassis_model::{Chassis, FrameId, Side, Tyre};
use nalgebra::{Point3, UnitQuaternion, Vector3};

/// What the metrics need from the chassis and the scenario, fixed for a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricsConfig {
    /// The paper's tilt axis when the right side is downhill.
    pub tilt_axis_right_downhill: [Tyre; 2],
    /// The same when the left side is downhill.
    pub tilt_axis_left_downhill: [Tyre; 2],
    /// A wheel whose normal load is below this is unloaded, N.
    pub liftoff_threshold_n: f64,
    /// A wheel must stay unloaded this long to count as lifted off, s.
    pub liftoff_debounce_s: f64,
    /// Roll relative to the slope beyond which the machine has rolled over, rad.
    pub roll_limit_rad: f64,
}

impl MetricsConfig {
    /// The chassis' tilt axes with the lift-off and rollover criteria (a scenario's
    /// `[rollover]` table: `scenario::Rollover::metrics_config`).
    pub fn new(
        chassis: &Chassis,
        liftoff_threshold_n: f64,
        liftoff_debounce_s: f64,
        roll_limit_deg: f64,
    ) -> Self {
        Self {
            tilt_axis_right_downhill: chassis.tilt_axis(Side::Right),
            tilt_axis_left_downhill: chassis.tilt_axis(Side::Left),
            liftoff_threshold_n,
            liftoff_debounce_s,
            roll_limit_rad: roll_limit_deg.to_radians(),
        }
    }

    pub fn tilt_axis(&self, downhill: Side) -> [Tyre; 2] {
        match downhill {
            Side::Right => self.tilt_axis_right_downhill,
            Side::Left => self.tilt_axis_left_downhill,
        }
    }
}

/// One tyre in a logged step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreSample {
    /// The contact point, world. For a wheel in the air: its lowest point along −n (where it
    /// would touch), so the tilt axis stays defined.
    pub contact_m: Point3<f64>,
    /// Normal load from the contact impulses over the step, N; 0 in the air.
    pub load_n: f64,
    /// The wheel centre's speed over the ground along the wheel's heading, m/s.
    pub ground_speed_m_s: f64,
    /// Its tread's speed (spin times radius) less that: positive spinning, negative sliding,
    /// m/s. (Sideways the bogies' forward wheels scrub in every turn, about their rear ones:
    /// that is the bogie's geometry, not a loss of grip, and is not counted.)
    pub slip_m_s: f64,
}

/// A group of bodies (the whole machine, or one frame with everything it carries).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroupSample {
    pub mass_kg: f64,
    /// Centre of mass, world.
    pub cm_m: Point3<f64>,
    /// Acceleration of the centre of mass, world.
    pub cm_accel_m_s2: Vector3<f64>,
}

/// One frame's rigid-body state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSample {
    pub world_from_frame: UnitQuaternion<f64>,
    /// Angular velocity, world.
    pub angular_velocity_rad_s: Vector3<f64>,
}

/// One cylinder after the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderSample {
    pub length_m: f64,
    /// Positive extending.
    pub rate_m_s: f64,
    /// The oil's force, positive pushing.
    pub force_n: f64,
    /// The stroke ends' force, positive pushing.
    pub stop_force_n: f64,
    pub saturation: Saturation,
}

/// Everything the metrics read from one logged step. Arrays are in model order: tyres
/// 1..6 ([`Tyre::ALL`]), cylinders [`chassis_model::CylinderId::ALL`].
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub time_s: f64,
    /// Unit ground normal, world.
    pub ground_normal: Vector3<f64>,
    pub gravity_m_s2: Vector3<f64>,
    /// The side of the rear frame facing down the slope now ([`downhill_side_now`]): the
    /// scenario's downhill side until a turn carries the heading across the fall line.
    pub downhill: Side,
    pub tyres: [TyreSample; 6],
    pub whole: GroupSample,
    pub front: GroupSample,
    pub rear: GroupSample,
    pub front_frame: FrameSample,
    pub rear_frame: FrameSample,
    /// Forward speed, m/s.
    pub speed_m_s: f64,
    /// The rear axle's speed across the rear frame's heading, in the ground plane, m/s: zero
    /// while its tyres hold it (an articulated machine's rear axle runs along its own frame),
    /// large once the machine slides sideways (spins out).
    pub sideslip_m_s: f64,
    /// Waist yaw, positive front frame to the left.
    pub articulation_rad: f64,
    pub cylinders: [CylinderSample; 6],
    /// The name of a non-wheel body touching the ground, if any.
    pub body_ground_contact: Option<String>,
}

/// The least stable edge of the loaded support polygon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolygonStability {
    /// The edge from tyre `from` to tyre `to`.
    pub from: Tyre,
    pub to: Tyre,
    pub edge: EdgeStability,
    /// How many contacts carried load.
    pub loaded: usize,
}

/// One logged step's measures: the row of the time series.
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    pub time_s: f64,
    /// About the downhill tilt axis, whole machine.
    pub index_whole: EdgeStability,
    /// About the downhill tilt axis, the front frame's group (its CM, mass and acceleration).
    pub index_front: EdgeStability,
    pub index_rear: EdgeStability,
    /// `None` with fewer than two loaded contacts.
    pub polygon: Option<PolygonStability>,
    /// The polygon of all six contacts, loaded or not, under gravity alone (the CM's
    /// acceleration left out): the geometric measure a tilt table reads, free of the
    /// acceleration's noise and of which tyre happens to be below the lift-off threshold.
    pub polygon_static: Option<PolygonStability>,
    /// `None` when nothing carries load.
    pub ltr: Option<f64>,
    pub ltr_front: Option<f64>,
    pub ltr_rear: Option<f64>,
    pub load_n: [f64; 6],
    /// Load below the lift-off threshold.
    pub unloaded: [bool; 6],
    pub front: Attitude,
    pub rear: Attitude,
    /// Whole machine.
    pub cm_m: Point3<f64>,
    pub cm_accel_m_s2: Vector3<f64>,
    pub speed_m_s: f64,
    pub articulation_rad: f64,
    /// How far the rear frame's heading is off the slope's contour, 0..π/2 rad (0 on flat
    /// ground): past [`OFF_CONTOUR_RAD`] the sides of the machine are no longer its uphill and
    /// downhill sides in the sense the paper's index assumes.
    pub heading_off_contour_rad: f64,
    pub cylinders: [CylinderSample; 6],
    pub body_ground_contact: bool,
}

/// A heading more than this off the contour has left it (the summary's `off_contour_time_s`,
/// marked in the figures), rad: 45°.
pub const OFF_CONTOUR_RAD: f64 = std::f64::consts::FRAC_PI_4;

/// `v` projected into the ground plane of unit normal `n`.
pub fn in_ground_plane(v: &Vector3<f64>, n: &Vector3<f64>) -> Vector3<f64> {
    v - n * n.dot(v)
}

/// The slope's fall line in the ground plane of normal `n`, unit; `None` on level ground.
fn fall_line(gravity: &Vector3<f64>, n: &Vector3<f64>) -> Option<Vector3<f64>> {
    in_ground_plane(gravity, n).try_normalize(1e-9)
}

/// How far the frame `world_from_frame`'s heading (its x in the ground plane) is off the
/// contour of the slope, 0..π/2 rad; 0 on level ground.
pub fn heading_off_contour_rad(
    world_from_frame: &UnitQuaternion<f64>,
    gravity: &Vector3<f64>,
    n: &Vector3<f64>,
) -> f64 {
    let x = world_from_frame * Vector3::x();
    match (
        fall_line(gravity, n),
        in_ground_plane(&x, n).try_normalize(1e-9),
    ) {
        (Some(fall), Some(heading)) => heading.dot(&fall).abs().min(1.0).asin(),
        _ => 0.0,
    }
}

/// The side of the frame `world_from_frame` that faces down the slope now: the one its
/// lateral axis points to along the fall line. `fallback` on level ground or while the
/// frame faces straight up or down the fall line.
pub fn downhill_side_now(
    world_from_frame: &UnitQuaternion<f64>,
    gravity: &Vector3<f64>,
    n: &Vector3<f64>,
    fallback: Side,
) -> Side {
    let left = world_from_frame * Vector3::y();
    match fall_line(gravity, n).map(|fall| left.dot(&fall)) {
        Some(d) if d > 1e-9 => Side::Left,
        Some(d) if d < -1e-9 => Side::Right,
        _ => fallback,
    }
}

/// The measures of one step. Pure.
pub fn evaluate(config: &MetricsConfig, s: &Sample) -> Metrics {
    let contacts = s.tyres.map(|t| t.contact_m);
    let load_n = s.tyres.map(|t| t.load_n);
    let [p, q] = config.tilt_axis(s.downhill).map(|t| contacts[t.index()]);
    let inside = centroid(&contacts);
    let about_axis = |g: &GroupSample| {
        let f = stability::effective_force(g.mass_kg, &s.gravity_m_s2, &g.cm_accel_m_s2);
        stability::edge_stability(&p, &q, &inside, &g.cm_m, &f)
    };
    let unloaded = load_n.map(|f| f < config.liftoff_threshold_n);
    let n = &s.ground_normal;
    let effective =
        stability::effective_force(s.whole.mass_kg, &s.gravity_m_s2, &s.whole.cm_accel_m_s2);
    Metrics {
        time_s: s.time_s,
        index_whole: about_axis(&s.whole),
        index_front: about_axis(&s.front),
        index_rear: about_axis(&s.rear),
        polygon: loaded_polygon(s, &contacts, &unloaded, &effective),
        polygon_static: loaded_polygon(
            s,
            &contacts,
            &[false; 6],
            &(s.whole.mass_kg * s.gravity_m_s2),
        ),
        ltr: ltr(&load_n, |_| true),
        ltr_front: ltr(&load_n, |t| t.frame() == FrameId::Front),
        ltr_rear: ltr(&load_n, |t| t.frame() == FrameId::Rear),
        load_n,
        unloaded,
        front: frame_attitude(&s.front_frame, n),
        rear: frame_attitude(&s.rear_frame, n),
        cm_m: s.whole.cm_m,
        cm_accel_m_s2: s.whole.cm_accel_m_s2,
        speed_m_s: s.speed_m_s,
        articulation_rad: s.articulation_rad,
        heading_off_contour_rad: heading_off_contour_rad(
            &s.rear_frame.world_from_frame,
            &s.gravity_m_s2,
            n,
        ),
        cylinders: s.cylinders,
        body_ground_contact: s.body_ground_contact.is_some(),
    }
}

fn centroid(points: &[Point3<f64>]) -> Point3<f64> {
    let sum: Vector3<f64> = points.iter().map(|p| p.coords).sum();
    Point3::from(sum / points.len() as f64)
}

fn frame_attitude(f: &FrameSample, n: &Vector3<f64>) -> Attitude {
    Attitude::relative_to_ground(&f.world_from_frame, &f.angular_velocity_rad_s, n)
}

/// LTR over the tyres `keep` selects.
fn ltr(load_n: &[f64; 6], keep: impl Fn(Tyre) -> bool) -> Option<f64> {
    let (loads, sides): (Vec<f64>, Vec<Side>) = Tyre::ALL
        .iter()
        .filter(|&&t| keep(t))
        .map(|t| (load_n[t.index()], t.side))
        .unzip();
    stability::load_transfer_ratio(&loads, &sides)
}

/// The least stable edge of the loaded contacts' polygon (see the module docs for the
/// collapsed cases).
fn loaded_polygon(
    s: &Sample,
    contacts: &[Point3<f64>; 6],
    unloaded: &[bool; 6],
    force: &Vector3<f64>,
) -> Option<PolygonStability> {
    let tyres: Vec<Tyre> = Tyre::ALL
        .into_iter()
        .filter(|t| !unloaded[t.index()])
        .collect();
    let points: Vec<Point3<f64>> = tyres.iter().map(|t| contacts[t.index()]).collect();
    let hull = stability::support_polygon(&points, &s.ground_normal);
    let (a, b, edge) = match hull.len() {
        0 | 1 => return None,
        _ if hull.len() == 2 || sliver(&points, &hull, &s.ground_normal).is_some() => {
            let (a, b) = sliver(&points, &hull, &s.ground_normal).unwrap_or((hull[0], hull[1]));
            let inside = centroid(contacts);
            let e =
                stability::edge_stability(&points[a], &points[b], &inside, &s.whole.cm_m, force);
            (a, b, e)
        }
        _ => stability::min_polygon_stability(&points, &hull, &s.whole.cm_m, force)?,
    };
    Some(PolygonStability {
        from: tyres[a],
        to: tyres[b],
        edge,
        loaded: tyres.len(),
    })
}

/// The weakest edge on each side of the machine, as the angles γ (rad) the controller sees
/// ([`controllers::Observation::edge_gamma_downhill_rad`]): the polygon of all six tyres'
/// contact points, loaded or not, so the signal does not jump as a tyre's load crosses the
/// lift-off threshold, under the whole machine's weight and inertial force. An edge faces down
/// the slope when its outward normal in the ground plane points to the downhill side of the
/// rear frame. `(downhill, uphill)`; `π` for a side no edge faces.
pub fn side_edges_rad(s: &Sample) -> (f64, f64) {
    let points = s.tyres.map(|t| t.contact_m);
    let n = &s.ground_normal;
    let flat = |v: Vector3<f64>| in_ground_plane(&v, n);
    let lateral = s.rear_frame.world_from_frame * Vector3::y();
    let downhill = flat(lateral) * s.downhill.sign();
    let mut out = (std::f64::consts::PI, std::f64::consts::PI);
    let hull = stability::support_polygon(&points, n);
    if hull.len() < 3 {
        return out;
    }
    let force =
        stability::effective_force(s.whole.mass_kg, &s.gravity_m_s2, &s.whole.cm_accel_m_s2);
    let inside = centroid(&hull.iter().map(|&i| points[i]).collect::<Vec<_>>());
    for (a, b, e) in stability::polygon_stability(&points, &hull, &s.whole.cm_m, &force) {
        let along = flat(points[b] - points[a]);
        let mut outward = n.cross(&along);
        if outward.dot(&(points[a] - inside)) < 0.0 {
            outward = -outward;
        }
        let side = if outward.dot(&downhill) >= 0.0 {
            &mut out.0
        } else {
            &mut out.1
        };
        *side = side.min(e.angle_rad);
    }
    out
}

/// A polygon narrower than this across its longest diagonal has collapsed to a line: the three
/// downhill contacts of a machine tipping on its side are never exactly collinear, and the
/// "inside" of a sliver's edges says nothing about which way the machine falls.
const SLIVER_WIDTH_M: f64 = 0.05;

/// The two extreme hull points, if every loaded contact lies within [`SLIVER_WIDTH_M`] of the
/// line through them.
fn sliver(points: &[Point3<f64>], hull: &[usize], normal: &Vector3<f64>) -> Option<(usize, usize)> {
    let flat = |v: Vector3<f64>| in_ground_plane(&v, normal);
    let mut best = (hull[0], hull[1], 0.0);
    for (i, &a) in hull.iter().enumerate() {
        for &b in &hull[i + 1..] {
            let len = flat(points[b] - points[a]).norm();
            if len > best.2 {
                best = (a, b, len);
            }
        }
    }
    let (a, b, len) = best;
    if len <= 0.0 {
        return None;
    }
    let u = flat(points[b] - points[a]) / len;
    let width = points
        .iter()
        .map(|p| {
            let r = flat(p - points[a]);
            (r - u * u.dot(&r)).norm()
        })
        .fold(0.0, f64::max);
    (width < SLIVER_WIDTH_M).then_some((a, b))
}

/// What one logged step produced.
#[derive(Debug, Clone, PartialEq)]
pub struct StepOutcome {
    pub metrics: Metrics,
    /// Lift-offs confirmed on this step, in tyre order.
    pub liftoffs: Vec<LiftoffEvent>,
    /// The rollover, on the step it happens.
    pub rollover: Option<RolloverEvent>,
}

/// Everything the metrics stage carries from step to step: the detectors and the summary.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricsState {
    liftoff: LiftoffDetector,
    rollover: RolloverDetector,
    summary: Summary,
}

impl MetricsState {
    pub fn new(config: &MetricsConfig) -> Self {
        Self {
            liftoff: LiftoffDetector::new(config.liftoff_threshold_n, config.liftoff_debounce_s),
            rollover: RolloverDetector::new(config.roll_limit_rad),
            summary: Summary::new(),
        }
    }

    /// Back to the start of a run.
    pub fn reset(&mut self, config: &MetricsConfig) {
        *self = Self::new(config);
    }

    /// Evaluate one logged step, run the detectors and update the summary.
    pub fn step(&mut self, config: &MetricsConfig, sample: &Sample) -> StepOutcome {
        let metrics = evaluate(config, sample);
        let liftoffs = self.liftoff.update(metrics.time_s, &metrics.load_n);
        let rollover = self.rollover.update(
            metrics.time_s,
            metrics.front.roll_rad,
            metrics.rear.roll_rad,
            sample.body_ground_contact.as_deref(),
        );
        self.summary.observe(&metrics, &liftoffs, rollover.as_ref());
        StepOutcome {
            metrics,
            liftoffs,
            rollover,
        }
    }

    pub fn summary(&self) -> &Summary {
        &self.summary
    }

    /// For the caller's fields (status, speed, the tilt-table and circle results).
    pub fn summary_mut(&mut self) -> &mut Summary {
        &mut self.summary
    }

    pub fn into_summary(self) -> Summary {
        self.summary
    }

    /// The rollover, once it has happened.
    pub fn rollover(&self) -> Option<&RolloverEvent> {
        self.rollover.event()
    }
}

#[cfg(test)]
pub(crate) mod tests;
