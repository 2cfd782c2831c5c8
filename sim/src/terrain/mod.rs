//! The ground: the slope plane, the optional relief over it, pure queries on both, and the
//! collider that puts it in the rapier world.
//!
//! Frames. World z is up and the contour runs along world x. The slope frame has x along the
//! contour, y across the slope in the plane and z along the slope normal; `world_from_slope`
//! ([`Terrain::ground_frame`]) is a rotation about world x by `tilt = ±slope`: `+slope` when the
//! ground rises toward +y (`uphill_side = left`), `−slope` when it rises toward −y (`right`). On
//! the plane the ground height is `z = tan(tilt)·y`: `+tan(slope)·y` for left, `−tan(slope)·y`
//! for right. A heightfield's heights are measured along the slope normal and shifted so the
//! surface passes through the world origin, like the plane's.
//!
//! ```
//! use chassis_model::Side;
//! use sim::terrain::Terrain;
//!
//! let t = Terrain::plane(30.0, Side::Left, 0.8)?;
//! let rise = 30f64.to_radians().tan();
//! assert!((t.height_at(0.0, 1.0) - rise).abs() < 1e-12);
//! assert!(t.normal().y < 0.0); // the normal leans away from the uphill side
//! # Ok::<(), sim::terrain::TerrainError>(())
//! ```

mod file;
mod generator;
mod grid;
mod ground;
#[cfg(test)]
mod tests;

use chassis_model::Side;
use nalgebra::{Point3, UnitQuaternion, Vector3};

use crate::scenario::{self, HeightfieldSource};

pub use file::{parse_height_text, read_height_file, to_height_text};
pub use generator::generate_roughness;
pub use grid::HeightGrid;
pub use ground::{FRICTION_COMBINE_RULE, PLANE_HALF_EXTENTS_M, insert_ground};

/// Why a terrain could not be built. Height-file errors name the file and the line.
#[derive(Debug, thiserror::Error)]
pub enum TerrainError {
    #[error("{file}: cannot read the height file")]
    Read {
        file: String,
        #[source]
        source: std::io::Error,
    },
    /// `line` is 1-based; 0 for an empty file.
    #[error("{file}:{line}: {message}")]
    Parse {
        file: String,
        line: usize,
        message: String,
    },
    /// The file is well formed but disagrees with the scenario's `size_m` or `cells`.
    #[error("{file}: {message}")]
    Mismatch { file: String, message: String },
    #[error("terrain: {0}")]
    Invalid(String),
}

impl TerrainError {
    /// The problem alone, without the file or the `terrain:` it is prefixed with.
    pub fn problem(&self) -> String {
        match self {
            Self::Invalid(message) => message.clone(),
            other => other.to_string(),
        }
    }
}

/// The slope and what lies on it: frozen once built, every query pure and deterministic.
#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    slope_rad: f64,
    uphill_side: Side,
    friction: f64,
    /// Heights along the slope normal, already shifted so the surface passes through the origin.
    relief: Option<HeightGrid>,
    relief_offset_m: f64,
}

impl Terrain {
    /// An inclined plane through the origin. `slope_deg` in `0..90`, friction finite and ≥ 0.
    pub fn plane(slope_deg: f64, uphill_side: Side, friction: f64) -> Result<Self, TerrainError> {
        if !(slope_deg.is_finite() && (0.0..90.0).contains(&slope_deg)) {
            return Err(TerrainError::Invalid(format!(
                "slope_deg = {slope_deg} must be in 0..90"
            )));
        }
        if !(friction.is_finite() && friction >= 0.0) {
            return Err(TerrainError::Invalid(format!(
                "friction = {friction} must be finite and not negative"
            )));
        }
        Ok(Self {
            slope_rad: slope_deg.to_radians(),
            uphill_side,
            friction,
            relief: None,
            relief_offset_m: 0.0,
        })
    }

    /// The plane with `grid` laid over it (heights along the normal, grid centred on the origin).
    /// All heights are shifted by the same amount so the surface passes through the origin.
    pub fn heightfield(
        slope_deg: f64,
        uphill_side: Side,
        friction: f64,
        grid: HeightGrid,
    ) -> Result<Self, TerrainError> {
        let mut t = Self::plane(slope_deg, uphill_side, friction)?;
        // The grid is centred on the origin, so it always covers it.
        let at_origin = grid.height_at(0.0, 0.0).unwrap_or(0.0);
        t.relief = Some(grid.shifted(-at_origin));
        t.relief_offset_m = -at_origin;
        Ok(t)
    }

    /// From the scenario's `[terrain]` section. A generator without its own seed takes
    /// `scenario_seed` (loading a scenario fills it in already). A height file must agree with
    /// the section's `size_m` and `cells`.
    pub fn from_section(
        section: &scenario::TerrainConfig,
        scenario_seed: u64,
    ) -> Result<Self, TerrainError> {
        let h = match section {
            scenario::TerrainConfig::Plane(p) => {
                return Self::plane(p.slope_deg, p.uphill_side, p.friction);
            }
            scenario::TerrainConfig::Heightfield(h) => h,
        };
        let samples = h.cells.map(|n| n as usize);
        let grid = match &h.source {
            HeightfieldSource::File(path) => {
                let grid = read_height_file(path)?;
                check_file_matches(&grid, samples, h.size_m, &path.display().to_string())?;
                grid
            }
            HeightfieldSource::Generator(g) => generate_roughness(
                g.seed.unwrap_or(scenario_seed),
                g.rms_height_m,
                g.correlation_length_m,
                samples,
                h.size_m,
            )?,
        };
        Self::heightfield(h.slope_deg, h.uphill_side, h.friction, grid)
    }

    pub fn slope_rad(&self) -> f64 {
        self.slope_rad
    }

    pub fn uphill_side(&self) -> Side {
        self.uphill_side
    }

    /// The ground's friction coefficient (see [`FRICTION_COMBINE_RULE`]).
    pub fn friction(&self) -> f64 {
        self.friction
    }

    /// The relief over the plane, if any (heights as placed, after the shift to the origin).
    pub fn relief(&self) -> Option<&HeightGrid> {
        self.relief.as_ref()
    }

    /// What was added to every given height so the surface passes through the origin, m.
    pub fn relief_offset_m(&self) -> f64 {
        self.relief_offset_m
    }

    /// The rotation about world x from the slope frame to the world: `+slope` for left.
    pub fn tilt_rad(&self) -> f64 {
        self.uphill_side.sign() * self.slope_rad
    }

    /// `world_from_slope`: slope frame x along the contour (= world x), z along the normal.
    pub fn ground_frame(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), self.tilt_rad())
    }

    /// The slope plane's unit normal in the world, `(0, −sin tilt, cos tilt)`.
    pub fn normal(&self) -> Vector3<f64> {
        let (s, c) = self.tilt_rad().sin_cos();
        Vector3::new(0.0, -s, c)
    }

    /// The ground height (world z) under world `(x, y)`, relief included.
    ///
    /// Over a heightfield this is where the vertical through `(x, y)` meets the same triangles
    /// the collider uses; off the field's extent it is the slope plane (where the collider has
    /// no ground: see [`Self::covers`]). It assumes the relief never overhangs the vertical,
    /// that is its slope across the contour stays below `cot(slope)` (1.73 at 30°).
    pub fn height_at(&self, x: f64, y: f64) -> f64 {
        let (s, c) = self.tilt_rad().sin_cos();
        match &self.relief {
            None => y * s / c,
            Some(grid) => {
                let v = self.slope_y_below(grid, x, y);
                v * s + grid.height_at(x, v).unwrap_or(0.0) * c
            }
        }
    }

    /// The ground point vertically below (or above) world point `p`.
    pub fn surface_point_below(&self, p: &Point3<f64>) -> Point3<f64> {
        Point3::new(p.x, p.y, self.height_at(p.x, p.y))
    }

    /// Whether the collider has ground under world `(x, y)`: always on the plane (within its
    /// 400 m square), only over the grid's extent for a heightfield.
    pub fn covers(&self, x: f64, y: f64) -> bool {
        match &self.relief {
            None => {
                let half = f64::from(PLANE_HALF_EXTENTS_M[0]);
                x.abs() <= half && (y / self.tilt_rad().cos()).abs() <= half
            }
            Some(grid) => grid.contains(x, self.slope_y_below(grid, x, y)),
        }
    }

    /// The slope-frame y of the surface point on the vertical through world `(x, y)`: the root
    /// of `f(v) = v·cos − r(x, v)·sin − y`, found by bisection between the bounds the relief's
    /// height range allows (f ≤ 0 at the lower, ≥ 0 at the upper).
    fn slope_y_below(&self, grid: &HeightGrid, x: f64, y: f64) -> f64 {
        let (s, c) = self.tilt_rad().sin_cos();
        let (lo, hi) = grid.min_max();
        let (w_lo, w_hi) = (lo.min(0.0), hi.max(0.0));
        let a = (y + s * w_lo) / c;
        let b = (y + s * w_hi) / c;
        let (mut a, mut b) = (a.min(b), a.max(b));
        let f = |v: f64| v * c - grid.height_at(x, v).unwrap_or(0.0) * s - y;
        // 80 halvings take any bracket to below f64 resolution; stop early when it is there.
        for _ in 0..80 {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                break;
            }
            if f(m) <= 0.0 {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    }
}

fn check_file_matches(
    grid: &HeightGrid,
    samples: [usize; 2],
    size_m: [f64; 2],
    file: &str,
) -> Result<(), TerrainError> {
    let mismatch = |message: String| TerrainError::Mismatch {
        file: file.to_owned(),
        message,
    };
    if grid.samples() != samples {
        let [fx, fy] = grid.samples();
        return Err(mismatch(format!(
            "the file has {fx} × {fy} samples, the scenario's terrain.cells is [{}, {}]",
            samples[0], samples[1]
        )));
    }
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
    let [fx, fy] = grid.size_m();
    if !(close(fx, size_m[0]) && close(fy, size_m[1])) {
        return Err(mismatch(format!(
            "the file spans {fx} m × {fy} m, the scenario's terrain.size_m is [{}, {}]",
            size_m[0], size_m[1]
        )));
    }
    Ok(())
}
