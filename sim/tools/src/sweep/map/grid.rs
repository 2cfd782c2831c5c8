//! The records over the map's two numeric axes, one facet per combination of the other axes:
//! the view the map and the summary's table share.

use crate::sweep::Sweep;
use crate::sweep::record::{CaseRecord, CaseStatus};
use std::collections::BTreeMap;

/// The records over two numeric axes, one facet per combination of the other axes.
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    pub x_name: String,
    pub y_name: String,
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    pub x_labels: Vec<String>,
    pub y_labels: Vec<String>,
    pub figure: String,
    pub critical: f64,
    pub facets: Vec<Facet>,
}

#[derive(Debug, Clone)]
pub(crate) struct Facet {
    /// `controller=pid` (empty when there is one facet).
    pub label: String,
    /// `cells[iy][ix]`.
    pub cells: Vec<Vec<Cell>>,
}

/// One grid point of one facet: its samples.
#[derive(Debug, Clone, Default)]
pub(crate) struct Cell {
    /// The figure's mean over the samples that have it.
    pub value: Option<f64>,
    pub samples: usize,
    pub finished: usize,
    pub rolled: usize,
    /// Failed or error.
    pub broken: usize,
}

impl Grid {
    /// The map's axes (the `[map]` table, or the first two numeric axes of more than one
    /// value); `None` when there are no two such axes.
    pub fn of(sweep: &Sweep, records: &BTreeMap<usize, CaseRecord>) -> Option<Self> {
        let (ix, iy) = match &sweep.map {
            Some(m) => (sweep.axis(&m.x)?.0, sweep.axis(&m.y)?.0),
            None => {
                let mut numeric = sweep
                    .axes
                    .iter()
                    .enumerate()
                    .filter(|(_, a)| a.numbers.is_some() && a.values.len() > 1)
                    .map(|(i, _)| i);
                (numeric.next()?, numeric.next()?)
            }
        };
        let (figure, critical) = sweep
            .map
            .as_ref()
            .map_or(("min_index".to_owned(), 0.0), |m| {
                (m.figure.clone(), m.critical)
            });
        let (ax, ay) = (&sweep.axes[ix], &sweep.axes[iy]);
        let others: Vec<usize> = (0..sweep.axes.len())
            .filter(|&i| i != ix && i != iy)
            .collect();
        let facet_count: usize = others.iter().map(|&i| sweep.axes[i].values.len()).product();
        let samples = sweep.monte_carlo.as_ref().map_or(1, |m| m.samples as usize);
        let blank = vec![vec![Cell::default(); ax.values.len()]; ay.values.len()];
        let mut facets: Vec<Facet> = (0..facet_count)
            .map(|f| {
                let mut rest = f;
                let mut parts = Vec::new();
                for &i in others.iter().rev() {
                    let a = &sweep.axes[i];
                    parts.push(format!("{}={}", a.name, a.labels[rest % a.values.len()]));
                    rest /= a.values.len();
                }
                parts.reverse();
                Facet {
                    label: parts.join(", "),
                    cells: blank.clone(),
                }
            })
            .collect();
        for facet in &mut facets {
            for row in &mut facet.cells {
                for c in row {
                    c.samples = samples;
                }
            }
        }
        let mut sums =
            vec![vec![vec![(0.0, 0usize); ax.values.len()]; ay.values.len()]; facet_count];
        for r in records.values() {
            let p = &r.case.point;
            let f = others
                .iter()
                .fold(0, |acc, &i| acc * sweep.axes[i].values.len() + p[i]);
            let cell = &mut facets[f].cells[p[iy]][p[ix]];
            cell.finished += 1;
            if r.status != CaseStatus::Ok {
                cell.broken += 1;
                continue;
            }
            if r.rollover == Some(true) {
                cell.rolled += 1;
            }
            if let Some(v) = r.figure(&figure) {
                let s = &mut sums[f][p[iy]][p[ix]];
                s.0 += v;
                s.1 += 1;
            }
        }
        for (facet, sums) in facets.iter_mut().zip(&sums) {
            for (row, srow) in facet.cells.iter_mut().zip(sums) {
                for (c, &(sum, n)) in row.iter_mut().zip(srow) {
                    c.value = (n > 0).then(|| sum / n as f64);
                }
            }
        }
        Some(Self {
            x_name: ax.name.clone(),
            y_name: ay.name.clone(),
            xs: ax.numbers.clone()?,
            ys: ay.numbers.clone()?,
            x_labels: ax.labels.clone(),
            y_labels: ay.labels.clone(),
            figure,
            critical,
            facets,
        })
    }
}
