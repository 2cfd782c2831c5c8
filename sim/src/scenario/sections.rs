//! The scenario's sections other than the manoeuvre: terrain, controller, timing, output and
//! rollover detection. Defaults live in the `Default` impls and `default_*` functions here.

use std::path::PathBuf;

use chassis_model::Side;
use serde::{Deserialize, Serialize};

/// The ground. The contour runs along world x, world z is up; the slope rises toward
/// `uphill_side` of a machine facing +x: `"left"` (+y, the default) or `"right"` (−y).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum TerrainConfig {
    /// An infinite inclined plane.
    Plane(PlaneTerrain),
    /// Heights over an inclined plane, from a file or a seeded generator.
    Heightfield(HeightfieldTerrain),
}

impl Default for TerrainConfig {
    fn default() -> Self {
        Self::Plane(PlaneTerrain::default())
    }
}

impl TerrainConfig {
    pub fn slope_deg(&self) -> f64 {
        match self {
            Self::Plane(p) => p.slope_deg,
            Self::Heightfield(h) => h.slope_deg,
        }
    }

    pub fn friction(&self) -> f64 {
        match self {
            Self::Plane(p) => p.friction,
            Self::Heightfield(h) => h.friction,
        }
    }

    pub fn uphill_side(&self) -> Side {
        match self {
            Self::Plane(p) => p.uphill_side,
            Self::Heightfield(h) => h.uphill_side,
        }
    }

    /// The height file the ground is read from, if it is.
    pub fn height_file(&self) -> Option<&std::path::Path> {
        match self {
            Self::Heightfield(HeightfieldTerrain {
                source: HeightfieldSource::File(path),
                ..
            }) => Some(path),
            _ => None,
        }
    }
}

pub(crate) fn default_slope_deg() -> f64 {
    30.0
}

pub(crate) fn default_friction() -> f64 {
    0.8
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneTerrain {
    /// Slope angle, degrees, 0..=45.
    #[serde(default = "default_slope_deg")]
    pub slope_deg: f64,
    /// Tyre-ground friction coefficient.
    #[serde(default = "default_friction")]
    pub friction: f64,
    #[serde(default)]
    pub uphill_side: Side,
}

impl Default for PlaneTerrain {
    fn default() -> Self {
        Self {
            slope_deg: default_slope_deg(),
            friction: default_friction(),
            uphill_side: Side::Left,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeightfieldTerrain {
    #[serde(default = "default_slope_deg")]
    pub slope_deg: f64,
    #[serde(default = "default_friction")]
    pub friction: f64,
    #[serde(default)]
    pub uphill_side: Side,
    /// Where the heights (metres, relative to the inclined plane) come from.
    pub source: HeightfieldSource,
    /// Extent along x (the contour) and y, metres, centred on the start.
    pub size_m: [f64; 2],
    /// Number of height samples along x and y (at least 2 each).
    pub cells: [u32; 2],
}

/// `source = { file = "path" }` or `source = { generator = { ... } }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum HeightfieldSource {
    /// A height file, resolved relative to the scenario file (absolute after loading).
    File(PathBuf),
    Generator(RoughnessGenerator),
}

/// Gaussian random roughness with the given RMS height and correlation length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoughnessGenerator {
    /// Defaults to the scenario's `seed` (filled in when loading, so it is printed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    pub rms_height_m: f64,
    pub correlation_length_m: f64,
}

/// The controller that drives the cylinders: `none`, `pid` or `fuzzy`, from the controllers crate.
pub use controllers::ControllerConfig;

/// The physics and control clocks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Timing {
    /// Physics step, s. Default 1/400 s: it divides the 10 ms control and log periods (4 steps
    /// each), and halving it moves the validation answers by less than the convergence
    /// criterion (docs/performance.md).
    pub dt_s: f64,
    /// The engine's solver iterations per step, which are substeps in rapier (TGS-soft).
    /// Default 1: the cost of a step is almost all per substep, and more sweeps within one
    /// substep buy the same accuracy for less (docs/performance.md).
    pub solver_iterations: u32,
    /// Projected Gauss-Seidel sweeps over the constraints in each substep. Default 12: the
    /// joints' sag under the parked load (their anchors' separation) stays under a millimetre;
    /// with 4 it reaches 1.9 mm at the downhill bogie's hinge, with 8 1.1 mm (docs/performance.md).
    pub pgs_iterations: u32,
    /// Controller period, s; a whole number of physics steps.
    pub control_period_s: f64,
    /// Time before t = 0 in which the machine, placed a millimetre above the ground, lands and
    /// settles on its tyres as its manoeuvre starts (on its brakes, or held by the drive at zero
    /// speed) with every cylinder holding. Nothing is logged, the controller is not called and no
    /// event counts; the scenario's clock starts after it.
    pub settle_s: f64,
}

impl Default for Timing {
    fn default() -> Self {
        Self {
            dt_s: 0.0025,
            solver_iterations: 1,
            pgs_iterations: 12,
            control_period_s: 0.01,
            // The landing's tyre bounce dies out in about 0.3 s (ζ ≈ 0.3 at 16 Hz).
            settle_s: 0.5,
        }
    }
}

/// What is recorded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Output {
    /// Logging period, s; a whole number of physics steps.
    pub log_period_s: f64,
    /// Period of the 3D frames in a viewer recording (`run --rrd/--spawn/--connect`), s; rounded
    /// to a whole number of logged steps, at least one. The time series keep `log_period_s`.
    pub visual_period_s: f64,
}

impl Default for Output {
    fn default() -> Self {
        Self {
            log_period_s: 0.01,
            visual_period_s: 0.02,
        }
    }
}

/// How lift-off and rollover are detected (the ground truth the stability indices predict).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Rollover {
    /// Roll relative to the slope beyond which the machine counts as rolled over, degrees.
    pub roll_limit_deg: f64,
    /// A wheel whose normal force is below this is unloaded, N.
    pub liftoff_threshold_n: f64,
    /// A wheel must stay unloaded this long to count as lifted off, s.
    pub liftoff_debounce_s: f64,
    /// Cut-off of the first-order low-pass filter on the CM accelerations that enter the
    /// indices' effective force m·(g − a), Hz; 0 for none. A wheel landing puts single-step
    /// spikes of several g into a frame's CM acceleration, which the quasi-static index would
    /// read as an instant of rollover; the manoeuvre itself (turn-in, roll, load transfer) is
    /// slower than 2 Hz.
    pub accel_filter_hz: f64,
    /// How long a run goes on after a rollover, s: the start of the fall stays in the record,
    /// the tumbling does not.
    pub grace_s: f64,
}

impl Rollover {
    /// The metrics' configuration for `chassis` under these criteria.
    pub fn metrics_config(
        &self,
        chassis: &chassis_model::Chassis,
    ) -> crate::metrics::MetricsConfig {
        crate::metrics::MetricsConfig::new(
            chassis,
            self.liftoff_threshold_n,
            self.liftoff_debounce_s,
            self.roll_limit_deg,
        )
    }
}

impl Default for Rollover {
    fn default() -> Self {
        Self {
            roll_limit_deg: 45.0,
            liftoff_threshold_n: 50.0,
            liftoff_debounce_s: 0.05,
            accel_filter_hz: 5.0,
            grace_s: 0.5,
        }
    }
}
