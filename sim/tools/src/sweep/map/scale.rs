//! The map's two colour scales: red for the cells that rolled over (darker the sooner), blue for
//! the upright ones (darker the larger their least index), grey where there is no outcome.

use super::Outcome;
use plotters::style::RGBColor;

/// Cells not run, or whose every case failed.
pub(super) const NO_DATA: RGBColor = RGBColor(215, 215, 215);

/// The two colour scales, each over its cells' values in every facet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Scale {
    /// Least and greatest rollover time, s.
    pub time_s: (f64, f64),
    /// Least and greatest least index of the upright cells.
    pub least: (f64, f64),
}

/// Red from the soonest rollover (dark) to the latest (light).
pub(super) const ROLLED_SOON: (u8, u8, u8) = (127, 0, 0);
pub(super) const ROLLED_LATE: (u8, u8, u8) = (252, 174, 145);
/// Blue from the least index (light) to the greatest (dark).
pub(super) const UPRIGHT_LOW: (u8, u8, u8) = (222, 235, 247);
pub(super) const UPRIGHT_HIGH: (u8, u8, u8) = (8, 69, 148);

/// The colour a fraction `f` of the way from `a` to `b`.
pub(super) fn mix(a: (u8, u8, u8), b: (u8, u8, u8), f: f64) -> RGBColor {
    let m = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * f).round() as u8;
    RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
}

/// Where `v` lies between `lo` and `hi`, from 0 to 1 (the middle when they are one value).
fn fraction(v: f64, (lo, hi): (f64, f64)) -> f64 {
    if hi > lo {
        ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        0.5
    }
}

impl Scale {
    /// The scales over the outcomes of every facet.
    pub(super) fn of(outcomes: &[Vec<Vec<Outcome>>]) -> Self {
        let mut time = (f64::INFINITY, f64::NEG_INFINITY);
        let mut least = (f64::INFINITY, f64::NEG_INFINITY);
        for o in outcomes.iter().flatten().flatten() {
            match *o {
                Outcome::RolledOver { time_s, .. } => {
                    time = (time.0.min(time_s), time.1.max(time_s));
                }
                Outcome::Upright { least: Some(v), .. } => {
                    least = (least.0.min(v), least.1.max(v));
                }
                _ => {}
            }
        }
        let or = |r: (f64, f64), d: (f64, f64)| if r.0 <= r.1 { r } else { d };
        Self {
            time_s: or(time, (0.0, 1.0)),
            least: or(least, (0.0, 1.0)),
        }
    }

    /// The cell's colour: its outcome's scale at its value.
    pub(crate) fn colour(&self, o: Outcome) -> RGBColor {
        match o {
            Outcome::RolledOver { time_s, .. } => {
                mix(ROLLED_SOON, ROLLED_LATE, fraction(time_s, self.time_s))
            }
            Outcome::Upright { least: Some(v), .. } => {
                mix(UPRIGHT_LOW, UPRIGHT_HIGH, fraction(v, self.least))
            }
            Outcome::Upright { least: None, .. } => mix(UPRIGHT_LOW, UPRIGHT_HIGH, 0.0),
            Outcome::NotRun | Outcome::Broken => NO_DATA,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::sweep::map::outcome::samples::{R, U};

    #[test]
    fn rolled_over_cells_are_red_darker_the_sooner_upright_ones_blue_darker_the_safer() {
        let scale = Scale {
            time_s: (11.0, 15.0),
            least: (-0.02, 0.16),
        };
        let ink = |c: RGBColor| u32::from(c.0) + u32::from(c.1) + u32::from(c.2);
        let rolled = |t| {
            scale.colour(Outcome::RolledOver {
                time_s: t,
                share: 1.0,
            })
        };
        let upright = |v| {
            scale.colour(Outcome::Upright {
                least: Some(v),
                share: 0.0,
            })
        };
        for t in [11.0, 13.0, 15.0] {
            let c = rolled(t);
            assert!(c.0 > c.2 && c.0 > c.1, "red at {t} s: {c:?}");
        }
        for v in [-0.02, 0.07, 0.16] {
            let c = upright(v);
            assert!(c.2 > c.0 && c.2 > c.1, "blue at {v}: {c:?}");
        }
        assert!(ink(rolled(11.0)) < ink(rolled(15.0)), "the soonest darkest");
        assert!(
            ink(upright(0.16)) < ink(upright(-0.02)),
            "the safest darkest"
        );
        assert_eq!(scale.colour(Outcome::NotRun), NO_DATA);
        // The scales span the cells' values, each over its own outcome.
        let s = Scale::of(&[vec![vec![
            R,
            U,
            Outcome::RolledOver {
                time_s: 14.0,
                share: 1.0,
            },
        ]]]);
        assert_eq!(s.time_s, (12.0, 14.0));
        assert_eq!(s.least, (0.1, 0.1));
    }
}
