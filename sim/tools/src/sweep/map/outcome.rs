//! What became of each cell's cases: rolled over (most of them), upright, broken or not run.

use super::Grid;
use crate::sweep::Sweep;
use crate::sweep::record::{CaseRecord, CaseStatus};
use std::collections::BTreeMap;

/// What became of one cell's cases.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Outcome {
    /// No case finished yet.
    NotRun,
    /// Every finished case diverged or could not run.
    Broken,
    /// Most of its cases rolled over: the mean time of their rollovers, s, and the share.
    RolledOver { time_s: f64, share: f64 },
    /// Most stayed upright: the least value of the map's figure over those, and the share
    /// that rolled over.
    Upright { least: Option<f64>, share: f64 },
}

/// The cases of one cell that ran to the end: their rollover times and the upright ones'
/// figures.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct CellRuns {
    pub rollover_times_s: Vec<f64>,
    /// Cases that rolled over but have no rollover time.
    pub rolled_untimed: usize,
    pub upright_values: Vec<f64>,
    pub upright_without_value: usize,
    pub broken: usize,
}

impl CellRuns {
    /// Rolled over when more than half of the cases that ran to the end did.
    pub fn outcome(&self) -> Outcome {
        let rolled = self.rollover_times_s.len() + self.rolled_untimed;
        let upright = self.upright_values.len() + self.upright_without_value;
        let ok = rolled + upright;
        if ok == 0 {
            return if self.broken > 0 {
                Outcome::Broken
            } else {
                Outcome::NotRun
            };
        }
        let share = rolled as f64 / ok as f64;
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        if 2 * rolled > ok && !self.rollover_times_s.is_empty() {
            Outcome::RolledOver {
                time_s: mean(&self.rollover_times_s),
                share,
            }
        } else {
            Outcome::Upright {
                least: self.upright_values.iter().copied().reduce(f64::min),
                share,
            }
        }
    }
}

/// Each facet's outcomes, `[facet][iy][ix]`, from the records.
pub(super) fn outcomes(
    sweep: &Sweep,
    grid: &Grid,
    records: &BTreeMap<usize, CaseRecord>,
) -> Vec<Vec<Vec<Outcome>>> {
    let at = |name: &str| sweep.axes.iter().position(|a| a.name == name);
    let (Some(ix), Some(iy)) = (at(&grid.x_name), at(&grid.y_name)) else {
        return Vec::new();
    };
    let others: Vec<usize> = (0..sweep.axes.len())
        .filter(|&i| i != ix && i != iy)
        .collect();
    let mut runs =
        vec![vec![vec![CellRuns::default(); grid.xs.len()]; grid.ys.len()]; grid.facets.len()];
    for r in records.values() {
        let p = &r.case.point;
        // The facet's number as `Grid::of` counts them: the other axes, the last fastest.
        let f = others
            .iter()
            .fold(0, |acc, &i| acc * sweep.axes[i].values.len() + p[i]);
        let Some(cell) = runs
            .get_mut(f)
            .and_then(|rows| rows.get_mut(p[iy]))
            .and_then(|row| row.get_mut(p[ix]))
        else {
            continue;
        };
        match (r.status, r.rollover) {
            (CaseStatus::Ok, Some(true)) => match r.figure("rollover_time_s") {
                Some(t) => cell.rollover_times_s.push(t),
                None => cell.rolled_untimed += 1,
            },
            (CaseStatus::Ok, _) => match r.figure(&grid.figure) {
                Some(v) => cell.upright_values.push(v),
                None => cell.upright_without_value += 1,
            },
            _ => cell.broken += 1,
        }
    }
    runs.iter()
        .map(|rows| {
            rows.iter()
                .map(|row| row.iter().map(CellRuns::outcome).collect())
                .collect()
        })
        .collect()
}

/// An upright cell (least index 0.1, no sample rolled over) and a rolled-over one (every sample,
/// at 12 s), for the map's tests.
#[cfg(test)]
pub(super) mod samples {
    use super::Outcome;

    pub const U: Outcome = Outcome::Upright {
        least: Some(0.1),
        share: 0.0,
    };
    pub const R: Outcome = Outcome::RolledOver {
        time_s: 12.0,
        share: 1.0,
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cell_is_rolled_over_when_most_of_its_cases_are_coloured_by_their_time() {
        let runs = CellRuns {
            rollover_times_s: vec![12.0, 14.0],
            upright_values: vec![0.05],
            ..CellRuns::default()
        };
        assert_eq!(
            runs.outcome(),
            Outcome::RolledOver {
                time_s: 13.0,
                share: 2.0 / 3.0
            }
        );
        let runs = CellRuns {
            rollover_times_s: vec![12.0],
            upright_values: vec![0.05, -0.02],
            ..CellRuns::default()
        };
        assert_eq!(
            runs.outcome(),
            Outcome::Upright {
                least: Some(-0.02),
                share: 1.0 / 3.0
            },
            "upright: the least index of the upright cases"
        );
        let broken = CellRuns {
            broken: 1,
            ..CellRuns::default()
        };
        assert_eq!(broken.outcome(), Outcome::Broken);
        assert_eq!(CellRuns::default().outcome(), Outcome::NotRun);
    }
}
