//! The stability map: the figure over two axes as a heat map, one panel per combination of the
//! other axes, with the critical contour (marching squares over the grid points) and the
//! rollover cases crossed out.

use super::CaseRecord;
use super::Sweep;
use super::results::{Cell, Grid};
use crate::plot::{FONT, PlotError, use_font};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

const PANEL_W: u32 = 520;
const PANEL_H: u32 = 440;
const COLOURBAR_W: u32 = 110;
const NO_DATA: RGBColor = RGBColor(200, 200, 200);

/// Draw the map into `path` (replaced atomically). `Ok(false)` when the sweep has no two numeric
/// axes; `Err` says why it could not be drawn (no font, say).
pub(crate) fn draw(
    sweep: &Sweep,
    records: &BTreeMap<usize, CaseRecord>,
    font: Option<&Path>,
    path: &Path,
) -> Result<bool, PlotError> {
    let Some(grid) = Grid::of(sweep, records) else {
        return Ok(false);
    };
    use_font(font)?;
    let n = grid.facets.len();
    let cols = n.min(3);
    let rows = n.div_ceil(cols);
    let (w, h) = (
        PANEL_W * cols as u32 + COLOURBAR_W,
        PANEL_H * rows as u32 + 50,
    );
    sim::record::replace_file(path, |tmp| {
        let root = BitMapBackend::new(tmp, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(PlotError::draw)?;
        let (title, body) = root.split_vertically(50);
        title
            .draw(&Text::new(
                format!("{}: {}", sweep.name, grid.figure),
                (12, 14),
                (FONT, 22).into_font(),
            ))
            .map_err(PlotError::draw)?;
        let (panels, bar) = body.split_horizontally(PANEL_W * cols as u32);
        let scale = Scale::of(&grid);
        for (area, facet) in panels.split_evenly((rows, cols)).iter().zip(&grid.facets) {
            panel(area, &grid, &facet.label, &facet.cells, &scale)?;
        }
        colour_bar(&bar, &grid, &scale)?;
        root.present().map_err(PlotError::draw)
    })
    .map_err(|e| e.file(path))?;
    Ok(true)
}

/// A diverging colour scale centred on the critical value: red below, blue above. Its span is
/// the 90th percentile of the distances from the critical value, so a few wild values (the
/// paper's index passes through ±∞ when the CM comes level with the tilt axis) do not wash out
/// the rest; values beyond it take the end colours.
struct Scale {
    critical: f64,
    span: f64,
    clipped: bool,
}

impl Scale {
    fn of(grid: &Grid) -> Self {
        let mut d: Vec<f64> = grid
            .facets
            .iter()
            .flat_map(|f| f.cells.iter().flatten())
            .filter_map(|c| c.value)
            .map(|v| (v - grid.critical).abs())
            .collect();
        d.sort_by(f64::total_cmp);
        let span = d
            .get((d.len() * 9 / 10).min(d.len().saturating_sub(1)))
            .copied()
            .unwrap_or(0.0);
        let span = if span > 0.0 { span } else { 1.0 };
        Self {
            critical: grid.critical,
            span,
            clipped: d.last().is_some_and(|&m| m > span),
        }
    }

    fn colour(&self, v: f64) -> RGBColor {
        let t = ((v - self.critical) / self.span).clamp(-1.0, 1.0);
        let mix = |a: u8, b: u8, f: f64| (f64::from(a) + (f64::from(b) - f64::from(a)) * f) as u8;
        let white = (247, 247, 247);
        let (r, g, b) = if t < 0.0 {
            (178, 24, 43) // below critical
        } else {
            (33, 102, 172) // above critical
        };
        let f = t.abs();
        RGBColor(mix(white.0, r, f), mix(white.1, g, f), mix(white.2, b, f))
    }
}

/// Cell edges: halfway between grid points, half a step beyond the ends.
fn edges(v: &[f64]) -> Vec<f64> {
    if v.len() == 1 {
        return vec![v[0] - 0.5, v[0] + 0.5];
    }
    let mut e = vec![v[0] - (v[1] - v[0]) / 2.0];
    e.extend(v.windows(2).map(|w| (w[0] + w[1]) / 2.0));
    let n = v.len();
    e.push(v[n - 1] + (v[n - 1] - v[n - 2]) / 2.0);
    e
}

fn panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    grid: &Grid,
    label: &str,
    cells: &[Vec<Cell>],
    scale: &Scale,
) -> Result<(), PlotError> {
    let (xe, ye) = (edges(&grid.xs), edges(&grid.ys));
    let (x0, x1) = (xe[0].min(xe[xe.len() - 1]), xe[0].max(xe[xe.len() - 1]));
    let (y0, y1) = (ye[0].min(ye[ye.len() - 1]), ye[0].max(ye[ye.len() - 1]));
    let mut chart = ChartBuilder::on(area)
        .caption(label, (FONT, 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(PlotError::draw)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(grid.x_name.as_str())
        .y_desc(grid.y_name.as_str())
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(PlotError::draw)?;
    let mut rects = Vec::new();
    for (iy, row) in cells.iter().enumerate() {
        for (ix, c) in row.iter().enumerate() {
            let colour = c.value.map_or(NO_DATA, |v| scale.colour(v));
            rects.push(Rectangle::new(
                [(xe[ix], ye[iy]), (xe[ix + 1], ye[iy + 1])],
                colour.filled(),
            ));
        }
    }
    chart.draw_series(rects).map_err(PlotError::draw)?;
    // The critical contour through the grid points.
    let segments = contour(&grid.xs, &grid.ys, cells, grid.critical);
    chart
        .draw_series(
            segments
                .into_iter()
                .map(|(a, b)| PathElement::new(vec![a, b], BLACK.stroke_width(3))),
        )
        .map_err(PlotError::draw)?;
    // Rollovers crossed out (thicker the larger the share of samples), and broken cases marked.
    for (iy, row) in cells.iter().enumerate() {
        for (ix, c) in row.iter().enumerate() {
            let (cx, cy) = (grid.xs[ix], grid.ys[iy]);
            let (dx, dy) = (
                (xe[ix + 1] - xe[ix]).abs() * 0.28,
                (ye[iy + 1] - ye[iy]).abs() * 0.28,
            );
            if c.rolled > 0 {
                let width = if c.rolled == c.finished { 2 } else { 1 };
                let style = RGBColor(40, 40, 40).stroke_width(width);
                chart
                    .draw_series([
                        PathElement::new(vec![(cx - dx, cy - dy), (cx + dx, cy + dy)], style),
                        PathElement::new(vec![(cx - dx, cy + dy), (cx + dx, cy - dy)], style),
                    ])
                    .map_err(PlotError::draw)?;
            }
            if c.broken > 0 {
                chart
                    .draw_series([Text::new(
                        "!",
                        (cx, cy),
                        (FONT, 20).into_font().color(&BLACK),
                    )])
                    .map_err(PlotError::draw)?;
            }
        }
    }
    Ok(())
}

fn colour_bar(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    grid: &Grid,
    scale: &Scale,
) -> Result<(), PlotError> {
    let (lo, hi) = (scale.critical - scale.span, scale.critical + scale.span);
    let mut chart = ChartBuilder::on(area)
        .margin_top(40)
        .margin_bottom(60)
        .margin_right(10)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(PlotError::draw)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(if scale.clipped {
            format!("{} (beyond: end colours)", grid.figure)
        } else {
            grid.figure.clone()
        })
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 13))
        .draw()
        .map_err(PlotError::draw)?;
    let steps = 64;
    chart
        .draw_series((0..steps).map(|i| {
            let a = lo + (hi - lo) * f64::from(i) / f64::from(steps);
            let b = lo + (hi - lo) * f64::from(i + 1) / f64::from(steps);
            Rectangle::new([(0.0, a), (1.0, b)], scale.colour((a + b) / 2.0).filled())
        }))
        .map_err(PlotError::draw)?;
    chart
        .draw_series([PathElement::new(
            vec![(0.0, scale.critical), (1.0, scale.critical)],
            BLACK.stroke_width(3),
        )])
        .map_err(PlotError::draw)?;
    Ok(())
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
