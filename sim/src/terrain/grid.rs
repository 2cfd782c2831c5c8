//! A regular grid of heights over the slope plane, and the surface rapier builds from it.

use super::TerrainError;
use crate::scenario::{MAX_HEIGHTFIELD_SAMPLES, MAX_TERRAIN_HEIGHT_M, MAX_TERRAIN_SIZE_M};

/// Heights (metres, along the slope normal) sampled on a regular grid in the slope frame.
///
/// Sample `(i, k)` sits at slope-frame `x = −size_x/2 + i·dx`, `y = −size_y/2 + k·dy` with
/// `dx = size_x/(nx − 1)`, `dy = size_y/(ny − 1)`: the grid is centred on the origin. Heights are
/// stored row by row, row `k` (increasing y) after row `k − 1`, as in the height file.
#[derive(Debug, Clone, PartialEq)]
pub struct HeightGrid {
    samples: [usize; 2],
    size_m: [f64; 2],
    heights: Vec<f64>,
    /// Lowest and highest height, kept with the heights: the vertical query needs them each call.
    range: (f64, f64),
}

impl HeightGrid {
    /// A grid of `samples = [nx, ny]` heights spanning `size_m = [x, y]`, heights row by row.
    /// Needs at least 2 samples each way, positive finite sizes and finite heights.
    pub fn new(
        samples: [usize; 2],
        size_m: [f64; 2],
        heights: Vec<f64>,
    ) -> Result<Self, TerrainError> {
        check_shape(samples, size_m)?;
        let expected = samples[0] * samples[1];
        if heights.len() != expected {
            return Err(TerrainError::Invalid(format!(
                "{} heights given for a grid of {} × {} = {expected} samples",
                heights.len(),
                samples[0],
                samples[1]
            )));
        }
        if let Some(n) = heights.iter().position(|h| !h.is_finite()) {
            return Err(TerrainError::Invalid(format!(
                "height {} (row {}, column {}) is not finite",
                heights[n],
                n / samples[0],
                n % samples[0]
            )));
        }
        if let Some(n) = heights.iter().position(|h| h.abs() > MAX_TERRAIN_HEIGHT_M) {
            return Err(TerrainError::Invalid(format!(
                "height {} m (row {}, column {}) is more than {MAX_TERRAIN_HEIGHT_M} m off the slope plane",
                crate::scenario::number(heights[n]),
                n / samples[0],
                n % samples[0]
            )));
        }
        let range = heights
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &h| {
                (lo.min(h), hi.max(h))
            });
        Ok(Self {
            samples,
            size_m,
            heights,
            range,
        })
    }

    /// `[nx, ny]`: samples along x and y.
    pub fn samples(&self) -> [usize; 2] {
        self.samples
    }

    /// `[x, y]` extent, m.
    pub fn size_m(&self) -> [f64; 2] {
        self.size_m
    }

    /// `[dx, dy]` sample spacing, m.
    pub fn spacing_m(&self) -> [f64; 2] {
        [
            self.size_m[0] / (self.samples[0] - 1) as f64,
            self.size_m[1] / (self.samples[1] - 1) as f64,
        ]
    }

    /// All heights, row by row (row `k` at increasing y).
    pub fn heights(&self) -> &[f64] {
        &self.heights
    }

    /// The height of sample `i` (along x) of row `k` (along y).
    pub fn height(&self, i: usize, k: usize) -> f64 {
        self.heights[k * self.samples[0] + i]
    }

    /// Lowest and highest sample.
    pub fn min_max(&self) -> (f64, f64) {
        self.range
    }

    /// Whether slope-frame `(x, y)` lies over the grid (edges included).
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x.abs() <= 0.5 * self.size_m[0] && y.abs() <= 0.5 * self.size_m[1]
    }

    /// The surface height at slope-frame `(x, y)`, interpolated on the same two triangles per
    /// cell that rapier's heightfield uses (see [`Self::parry_row_col`]); `None` off the grid.
    pub fn height_at(&self, x: f64, y: f64) -> Option<f64> {
        if !self.contains(x, y) {
            return None;
        }
        // Work in the heightfield's local axes: column j along local x = x, row r along
        // local z = −y (the collider is turned by +90° about x, see `ground.rs`).
        let [dx, dy] = self.spacing_m();
        let [nx, ny] = self.samples;
        let gx = (x + 0.5 * self.size_m[0]) / dx;
        let gz = (-y + 0.5 * self.size_m[1]) / dy;
        let j = (gx.floor().max(0.0) as usize).min(nx - 2);
        let r = (gz.floor().max(0.0) as usize).min(ny - 2);
        let s = gx - j as f64;
        let t = gz - r as f64;
        let h = |r: usize, j: usize| self.height(j, ny - 1 - r);
        let (y00, y10, y01, y11) = (h(r, j), h(r + 1, j), h(r, j + 1), h(r + 1, j + 1));
        // parry3d 0.31 `HeightField::triangles_at` without ZIGZAG_SUBDIVISION: triangles
        // (p00, p10, p01) and (p10, p11, p01), split along the diagonal s + t = 1.
        Some(if s + t <= 1.0 {
            y00 + s * (y01 - y00) + t * (y10 - y00)
        } else {
            y11 + (1.0 - s) * (y10 - y11) + (1.0 - t) * (y01 - y11)
        })
    }

    /// The heights in rapier's layout: `(nrows, ncols, column-major data)` with row `r` along
    /// the heightfield's local z (= −y of the slope frame) and column `j` along its local x.
    pub fn parry_row_col(&self) -> (usize, usize, Vec<f32>) {
        let [nx, ny] = self.samples;
        let mut data = Vec::with_capacity(nx * ny);
        for j in 0..nx {
            for r in 0..ny {
                data.push(self.height(j, ny - 1 - r) as f32);
            }
        }
        (ny, nx, data)
    }

    /// The same grid with `offset` added to every height.
    pub(crate) fn shifted(mut self, offset: f64) -> Self {
        for h in &mut self.heights {
            *h += offset;
        }
        self.range = (self.range.0 + offset, self.range.1 + offset);
        self
    }
}

/// The checks every grid shape passes, whatever the heights' source.
pub(crate) fn check_shape(samples: [usize; 2], size_m: [f64; 2]) -> Result<(), TerrainError> {
    if samples[0] < 2 || samples[1] < 2 {
        return Err(TerrainError::Invalid(format!(
            "a grid needs at least 2 × 2 samples, not {} × {}",
            samples[0], samples[1]
        )));
    }
    let total = (samples[0] as u64).saturating_mul(samples[1] as u64);
    if total > MAX_HEIGHTFIELD_SAMPLES {
        return Err(TerrainError::Invalid(format!(
            "{total} samples exceed the limit of {MAX_HEIGHTFIELD_SAMPLES}"
        )));
    }
    if !size_m.iter().all(|s| s.is_finite() && *s > 0.0) {
        return Err(TerrainError::Invalid(format!(
            "the size {} m × {} m must be positive and finite",
            size_m[0], size_m[1]
        )));
    }
    if size_m.iter().any(|s| *s > MAX_TERRAIN_SIZE_M) {
        return Err(TerrainError::Invalid(format!(
            "the size {} m × {} m is more than {MAX_TERRAIN_SIZE_M} m across",
            crate::scenario::number(size_m[0]),
            crate::scenario::number(size_m[1])
        )));
    }
    Ok(())
}
