//! A value axis' range from the data, held within stated limits: how far the data go beyond
//! them is kept, so the figure can say where it is clipped.

/// A value axis' range and, where the data go beyond it, how far: a clipped range is stated
/// on the figure, and where a line leaves it is marked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisRange {
    pub lo: f64,
    pub hi: f64,
    /// The least value, when it is below `lo` (clipped there).
    pub below: Option<f64>,
    /// The greatest value, when it is above `hi` (clipped there).
    pub above: Option<f64>,
}

impl AxisRange {
    /// The data's range (non-finite values left out) widened by `margin` of its span on each
    /// side, then held within `limits`: where the data go beyond a limit the range ends there
    /// and records the extreme value. No data: `limits`, or (0, 1) if they are unbounded.
    pub fn of_data(values: impl IntoIterator<Item = f64>, margin: f64, limits: (f64, f64)) -> Self {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.into_iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if lo > hi {
            let fallback = |l: f64, d: f64| if l.is_finite() { l } else { d };
            return Self {
                lo: fallback(limits.0, 0.0),
                hi: fallback(limits.1, 1.0),
                below: None,
                above: None,
            };
        }
        let (below, above) = ((lo < limits.0).then_some(lo), (hi > limits.1).then_some(hi));
        let (lo, hi) = (lo.max(limits.0), hi.min(limits.1));
        // A flat line still gets a visible range around it.
        let m = if hi > lo {
            (hi - lo) * margin
        } else {
            lo.abs().max(1.0) * 0.05
        };
        Self {
            lo: if below.is_some() { limits.0 } else { lo - m },
            hi: if above.is_some() { limits.1 } else { hi + m },
            below,
            above,
        }
    }

    /// Whether the data go beyond the range.
    pub fn clipped(&self) -> bool {
        self.below.is_some() || self.above.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_is_the_datas_with_a_margin() {
        let r = AxisRange::of_data([0.2, 1.0, 0.6], 0.05, (-1.0, 1.5));
        assert!(
            (r.lo - 0.16).abs() < 1e-12 && (r.hi - 1.04).abs() < 1e-12,
            "{r:?}"
        );
        assert!(!r.clipped());
        // Non-finite values (the log's NaN) are left out; a flat line still gets a range.
        let flat = AxisRange::of_data([2.0, f64::NAN, 2.0], 0.05, (-9.0, 9.0));
        assert!(flat.lo < 2.0 && flat.hi > 2.0, "{flat:?}");
    }

    #[test]
    fn a_range_beyond_its_limits_is_clipped_there_and_says_how_far_the_data_go() {
        // The index near a rollover: -0.5 .. 3.3 drawn within -1 .. 1.
        let r = AxisRange::of_data([-0.5, 0.2, 3.3], 0.05, (-1.0, 1.0));
        assert_eq!(r.hi, 1.0, "ends at the limit, no margin beyond it");
        assert_eq!(r.above, Some(3.3));
        assert_eq!(r.below, None);
        assert!((r.lo - (-0.5 - 0.05 * 1.5)).abs() < 1e-12, "{r:?}");
        assert!(r.clipped());
        let low = AxisRange::of_data([-4.0, 0.1], 0.05, (-1.0, 1.0));
        assert_eq!((low.lo, low.below), (-1.0, Some(-4.0)));
    }
}
