//! The lines drawn over the map's cells: the boundary between rolled-over and upright cells, and
//! the figure's critical contour through the grid points (marching squares).

use super::{Cell, Outcome};

/// A side of a cell shared by a rolled-over and an upright cell: `Right { ix, iy }` is the
/// side between `(ix, iy)` and `(ix + 1, iy)`, `Above { ix, iy }` between `(ix, iy)` and
/// `(ix, iy + 1)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Side {
    Right { ix: usize, iy: usize },
    Above { ix: usize, iy: usize },
}

/// The boundary between rolled-over and upright cells, `cells[iy][ix]`: every side they share.
/// Cells not run or broken are on neither side.
pub(crate) fn boundary(cells: &[Vec<Outcome>]) -> Vec<Side> {
    let rolled = |o: &Outcome| match o {
        Outcome::RolledOver { .. } => Some(true),
        Outcome::Upright { .. } => Some(false),
        Outcome::NotRun | Outcome::Broken => None,
    };
    let differ =
        |a: &Outcome, b: &Outcome| matches!((rolled(a), rolled(b)), (Some(x), Some(y)) if x != y);
    let mut out = Vec::new();
    for (iy, row) in cells.iter().enumerate() {
        for (ix, c) in row.iter().enumerate() {
            if row.get(ix + 1).is_some_and(|n| differ(c, n)) {
                out.push(Side::Right { ix, iy });
            }
            if cells
                .get(iy + 1)
                .and_then(|r| r.get(ix))
                .is_some_and(|n| differ(c, n))
            {
                out.push(Side::Above { ix, iy });
            }
        }
    }
    out
}

/// Marching squares: the segments where the field through the grid points crosses `level`.
/// A square with a point of no value is skipped; a saddle is split by the mean of its corners.
pub(crate) fn contour(
    xs: &[f64],
    ys: &[f64],
    cells: &[Vec<Cell>],
    level: f64,
) -> Vec<((f64, f64), (f64, f64))> {
    let mut out = Vec::new();
    for iy in 0..ys.len().saturating_sub(1) {
        for ix in 0..xs.len().saturating_sub(1) {
            // Corners counter-clockwise from the lower left.
            let corners = [(ix, iy), (ix + 1, iy), (ix + 1, iy + 1), (ix, iy + 1)];
            let Some(v) = corners
                .iter()
                .map(|&(i, j)| cells[j][i].value)
                .collect::<Option<Vec<f64>>>()
            else {
                continue;
            };
            let p: Vec<(f64, f64)> = corners.iter().map(|&(i, j)| (xs[i], ys[j])).collect();
            // Where each edge (k, k+1) crosses the level.
            let cut = |k: usize| {
                let (a, b) = (k, (k + 1) % 4);
                let (va, vb) = (v[a], v[b]);
                if (va > level) == (vb > level) {
                    return None;
                }
                let t = (level - va) / (vb - va);
                Some((
                    p[a].0 + t * (p[b].0 - p[a].0),
                    p[a].1 + t * (p[b].1 - p[a].1),
                ))
            };
            let cuts: Vec<(usize, (f64, f64))> =
                (0..4).filter_map(|k| cut(k).map(|q| (k, q))).collect();
            match cuts.len() {
                2 => out.push((cuts[0].1, cuts[1].1)),
                4 => {
                    // Saddle: pair the edges so the mean's side stays connected.
                    let mean = v.iter().sum::<f64>() / 4.0;
                    if (mean > level) == (v[0] > level) {
                        // Corners 0 and 2 joined through the middle: 1 and 3 cut off.
                        out.push((cuts[0].1, cuts[1].1));
                        out.push((cuts[2].1, cuts[3].1));
                    } else {
                        out.push((cuts[3].1, cuts[0].1));
                        out.push((cuts[1].1, cuts[2].1));
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::sweep::map::outcome::samples::{R, U};

    #[test]
    fn the_boundary_is_every_side_a_rolled_over_cell_shares_with_an_upright_one() {
        // cells[iy][ix]; row 0 at the bottom.
        let cells = vec![vec![U, U, R], vec![U, R, R]];
        assert_eq!(
            boundary(&cells),
            vec![
                Side::Right { ix: 1, iy: 0 },
                Side::Above { ix: 1, iy: 0 },
                Side::Right { ix: 0, iy: 1 },
            ]
        );
        // A cell not run (or broken) is on neither side.
        let cells = vec![vec![U, U, R], vec![U, Outcome::NotRun, Outcome::Broken]];
        assert_eq!(boundary(&cells), vec![Side::Right { ix: 1, iy: 0 }]);
        assert!(boundary(&[vec![U, U], vec![U, U]]).is_empty());
    }
}
