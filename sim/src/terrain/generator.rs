//! Seeded Gaussian roughness: white Gaussian noise smoothed by a Gaussian filter.
//!
//! The target is a zero-mean Gaussian random surface with covariance
//! `C(r) = σ² · exp(−r²/ℓ²)`: `σ` is the RMS height and `ℓ` the correlation length, the distance
//! at which the correlation has fallen to 1/e. Filtering white noise with the kernel
//! `g(r) = exp(−2r²/ℓ²)` gives exactly that shape, because a Gaussian convolved with itself is a
//! Gaussian of twice the variance. The kernel is separable, so the grid is filtered along x, then
//! along y, over a noise grid padded by the kernel radius (2ℓ, where `g` is e⁻⁸) so the edges
//! are as random as the middle. Finally the sample mean is removed and the heights are scaled so
//! the sample RMS is exactly `σ`.
//!
//! Determinism: the noise comes from SplitMix64 ([`crate::stable`]) seeded with `seed`, drawn in a fixed order, and
//! the arithmetic runs in a fixed order, so the same seed gives the same bits on every run on a
//! given platform. (Box–Muller and the kernel use `ln`, `cos`, `exp` from the platform's maths
//! library, which is the one thing that could differ between platforms.)

use super::{HeightGrid, TerrainError, grid::check_shape};
use crate::stable::SplitMix64;

/// Most multiply-adds the filter may need (about a few seconds); a correlation length that spans
/// more samples than this allows asks for a coarser grid.
const MAX_FILTER_WORK: f64 = 4e9;

/// Gaussian roughness on a grid of `samples = [nx, ny]` spanning `size_m = [x, y]` (see
/// [`HeightGrid`]), zero sample mean and sample RMS exactly `rms_height_m`.
pub fn generate_roughness(
    seed: u64,
    rms_height_m: f64,
    correlation_length_m: f64,
    samples: [usize; 2],
    size_m: [f64; 2],
) -> Result<HeightGrid, TerrainError> {
    check_shape(samples, size_m)?;
    if !(rms_height_m.is_finite() && rms_height_m >= 0.0) {
        return Err(TerrainError::Invalid(format!(
            "rms_height_m = {rms_height_m} must be finite and not negative"
        )));
    }
    if !(correlation_length_m.is_finite() && correlation_length_m > 0.0) {
        return Err(TerrainError::Invalid(format!(
            "correlation_length_m = {correlation_length_m} must be finite and positive"
        )));
    }
    let [nx, ny] = samples;
    let dx = size_m[0] / (nx - 1) as f64;
    let dy = size_m[1] / (ny - 1) as f64;
    // Kernel taps each way: the centre and `radius` on each side, out to 2ℓ.
    let taps = |spacing_m: f64| 2.0 * (2.0 * correlation_length_m / spacing_m).ceil() + 1.0;
    let (tx, ty) = (taps(dx), taps(dy));
    let work = (nx as f64 + tx) * (ny as f64 + ty) * (1.0 + tx) + (ny * nx) as f64 * ty;
    if work > MAX_FILTER_WORK {
        return Err(TerrainError::Invalid(format!(
            "correlation_length_m = {correlation_length_m} m spans {tx} × {ty} samples of this \
             grid: too much filtering work ({work:.1e} operations); use a coarser grid or a \
             shorter correlation length"
        )));
    }
    let kx = kernel(correlation_length_m, dx);
    let ky = kernel(correlation_length_m, dy);
    let (px, py) = (nx + kx.len() - 1, ny + ky.len() - 1);

    let mut rng = SplitMix64(seed);
    let noise: Vec<f64> = (0..px * py).map(|_| rng.gaussian()).collect();
    // Along x: py rows of nx.
    let mut along_x = Vec::with_capacity(py * nx);
    for row in noise.chunks(px) {
        for i in 0..nx {
            along_x.push(dot(&kx, row[i..].iter().copied()));
        }
    }
    // Along y: ny rows of nx.
    let mut heights = Vec::with_capacity(ny * nx);
    for k in 0..ny {
        for i in 0..nx {
            heights.push(dot(&ky, (k..).map(|kk| along_x[kk * nx + i])));
        }
    }
    normalise(&mut heights, rms_height_m)?;
    HeightGrid::new(samples, size_m, heights)
}

/// Kernel weights `exp(−2r²/ℓ²)` at the sample offsets within ±2ℓ (at least the centre tap).
fn kernel(correlation_length_m: f64, spacing_m: f64) -> Vec<f64> {
    // Small enough by the caller's work check.
    let radius = (2.0 * correlation_length_m / spacing_m).ceil() as i64;
    (-radius..=radius)
        .map(|m| {
            let r = m as f64 * spacing_m;
            (-2.0 * r * r / (correlation_length_m * correlation_length_m)).exp()
        })
        .collect()
}

fn dot(weights: &[f64], values: impl Iterator<Item = f64>) -> f64 {
    weights.iter().zip(values).map(|(w, v)| w * v).sum()
}

/// Remove the sample mean, then scale to the requested sample RMS.
fn normalise(heights: &mut [f64], rms_height_m: f64) -> Result<(), TerrainError> {
    let n = heights.len() as f64;
    let mean = heights.iter().sum::<f64>() / n;
    for h in heights.iter_mut() {
        *h -= mean;
    }
    if rms_height_m == 0.0 {
        heights.fill(0.0);
        return Ok(());
    }
    let rms = (heights.iter().map(|h| h * h).sum::<f64>() / n).sqrt();
    if !(rms > 0.0 && rms.is_finite()) {
        return Err(TerrainError::Invalid(format!(
            "the filtered noise has RMS {rms}: cannot scale it to {rms_height_m} m"
        )));
    }
    let scale = rms_height_m / rms;
    for h in heights.iter_mut() {
        *h *= scale;
    }
    Ok(())
}
