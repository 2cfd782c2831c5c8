//! The stability map: each cell of the grid over two axes coloured by its outcome, one panel
//! per combination of the other axes. A cell whose cases rolled over is red, darker the sooner
//! they went (the time of the rollover); an upright cell is blue, darker the larger its least
//! index (the map's figure). The boundary between rolled-over and upright cells is drawn; the
//! figure's critical contour (marching squares over the upright cells' points) is dashed. One
//! legend beside the panels states both colour scales. Written as `map.png` and `map.svg`
//! beside it, from the same drawing.

use super::CaseRecord;
use super::Sweep;
use super::record::CaseStatus;
use super::results::{Cell, Grid};
use crate::plot::{self, FONT, Figure, PlotError, use_font};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::collections::BTreeMap;
use std::path::Path;

const PANEL_W: u32 = 520;
const PANEL_H: u32 = 500;
const TITLE_H: u32 = 50;
const LEGEND_W: u32 = 300;
const NO_DATA: RGBColor = RGBColor(215, 215, 215);

/// Draw the map into `path` and the SVG beside it (each replaced atomically). `Ok(false)` when
/// the sweep has no two numeric axes; `Err` says why it could not be drawn (no font, say).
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
    let outcomes = outcomes(sweep, &grid, records);
    let map = Map {
        title: format!("{}: outcome of each case", sweep.name),
        scale: Scale::of(&outcomes),
        grid,
        outcomes,
    };
    plot::write(path, &map)?;
    Ok(true)
}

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
fn outcomes(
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

/// The two colour scales, each over its cells' values in every facet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Scale {
    /// Least and greatest rollover time, s.
    pub time_s: (f64, f64),
    /// Least and greatest least index of the upright cells.
    pub least: (f64, f64),
}

/// Red from the soonest rollover (dark) to the latest (light).
const ROLLED_SOON: (u8, u8, u8) = (127, 0, 0);
const ROLLED_LATE: (u8, u8, u8) = (252, 174, 145);
/// Blue from the least index (light) to the greatest (dark).
const UPRIGHT_LOW: (u8, u8, u8) = (222, 235, 247);
const UPRIGHT_HIGH: (u8, u8, u8) = (8, 69, 148);

fn mix(a: (u8, u8, u8), b: (u8, u8, u8), f: f64) -> RGBColor {
    let m = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * f).round() as u8;
    RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
}

fn fraction(v: f64, (lo, hi): (f64, f64)) -> f64 {
    if hi > lo {
        ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        0.5
    }
}

impl Scale {
    fn of(outcomes: &[Vec<Vec<Outcome>>]) -> Self {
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

/// An axis or figure name as a label with its unit: `speed_m_s` → `speed (m/s)`.
pub(crate) fn human(name: &str) -> String {
    const UNITS: [(&str, &str); 10] = [
        ("_deg_s", "°/s"),
        ("_m_s2", "m/s²"),
        ("_m_s", "m/s"),
        ("_deg", "°"),
        ("_rad", "rad"),
        ("_kg", "kg"),
        ("_n", "N"),
        ("_s", "s"),
        ("_m", "m"),
        ("_pa", "Pa"),
    ];
    let name = name.rsplit('.').next().unwrap_or(name);
    if name == "min_index" {
        return "least index d/h (-)".to_owned();
    }
    for (suffix, unit) in UNITS {
        if let Some(stem) = name.strip_suffix(suffix) {
            return format!("{} ({unit})", stem.replace('_', " "));
        }
    }
    name.replace('_', " ")
}

/// A facet's label in words: `controller=pid` → `PID control`.
fn facet_title(label: &str) -> String {
    label
        .split(", ")
        .map(|part| match part.split_once('=') {
            Some(("controller", "none")) => "no control".to_owned(),
            Some(("controller", "pid")) => "PID control".to_owned(),
            Some(("controller", "fuzzy")) => "fuzzy control".to_owned(),
            Some((k, v)) => format!("{}: {v}", human(k)),
            None => part.to_owned(),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

struct Map {
    title: String,
    grid: Grid,
    outcomes: Vec<Vec<Vec<Outcome>>>,
    scale: Scale,
}

impl Map {
    fn layout(&self) -> (usize, usize) {
        let n = self.grid.facets.len().max(1);
        let cols = n.min(3);
        (n.div_ceil(cols), cols)
    }
}

impl Figure for Map {
    fn size(&self) -> (u32, u32) {
        let (rows, cols) = self.layout();
        (
            PANEL_W * cols as u32 + LEGEND_W,
            PANEL_H * rows as u32 + TITLE_H,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE).map_err(PlotError::draw)?;
        let (rows, cols) = self.layout();
        let (title, body) = root.split_vertically(TITLE_H);
        title
            .draw(&Text::new(
                self.title.clone(),
                (12, 14),
                (FONT, 22).into_font(),
            ))
            .map_err(PlotError::draw)?;
        let (panels, legend) = body.split_horizontally(PANEL_W * cols as u32);
        for ((area, facet), outcomes) in panels
            .split_evenly((rows, cols))
            .iter()
            .zip(&self.grid.facets)
            .zip(&self.outcomes)
        {
            self.panel(area, &facet.label, &facet.cells, outcomes)?;
        }
        self.legend(&legend)
    }
}

impl Map {
    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        label: &str,
        cells: &[Vec<Cell>],
        outcomes: &[Vec<Outcome>],
    ) -> Result<(), PlotError> {
        let grid = &self.grid;
        let (xe, ye) = (edges(&grid.xs), edges(&grid.ys));
        let (x0, x1) = (xe[0].min(xe[xe.len() - 1]), xe[0].max(xe[xe.len() - 1]));
        let (y0, y1) = (ye[0].min(ye[ye.len() - 1]), ye[0].max(ye[ye.len() - 1]));
        let mut chart = ChartBuilder::on(area)
            .caption(facet_title(label), (FONT, 18))
            .margin(10)
            .margin_right(18)
            .x_label_area_size(44)
            .y_label_area_size(54)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(PlotError::draw)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(human(&grid.x_name))
            .y_desc(human(&grid.y_name))
            .x_labels(grid.xs.len())
            .y_labels(grid.ys.len())
            .x_label_formatter(&|v| format!("{v}"))
            .y_label_formatter(&|v| format!("{v}"))
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 15))
            .draw()
            .map_err(PlotError::draw)?;
        let mut rects = Vec::new();
        let mut texts = Vec::new();
        for (iy, row) in outcomes.iter().enumerate() {
            for (ix, &o) in row.iter().enumerate() {
                let colour = self.scale.colour(o);
                rects.push(Rectangle::new(
                    [(xe[ix], ye[iy]), (xe[ix + 1], ye[iy + 1])],
                    colour.filled(),
                ));
                let text = match o {
                    Outcome::RolledOver { time_s, share } if share < 1.0 => {
                        format!("{time_s:.1} ({:.0}%)", share * 100.0)
                    }
                    Outcome::RolledOver { time_s, .. } => format!("{time_s:.1}"),
                    Outcome::Upright {
                        least: Some(v),
                        share,
                    } if share > 0.0 => {
                        format!("{v:.3} ({:.0}%)", share * 100.0)
                    }
                    Outcome::Upright { least: Some(v), .. } => format!("{v:.3}"),
                    _ => String::new(),
                };
                let cell = &cells[iy][ix];
                let text = if cell.broken > 0 {
                    format!("{text}!")
                } else {
                    text
                };
                // Dark text on light cells, white on dark.
                let light = u32::from(colour.0) + u32::from(colour.1) + u32::from(colour.2) > 400;
                let ink = if light { BLACK } else { WHITE };
                let font = (FONT, 11)
                    .into_font()
                    .color(&ink)
                    .pos(Pos::new(HPos::Center, VPos::Center));
                texts.push(Text::new(text, (grid.xs[ix], grid.ys[iy]), font));
            }
        }
        chart.draw_series(rects).map_err(PlotError::draw)?;
        chart.draw_series(texts).map_err(PlotError::draw)?;
        // The figure's critical contour over the upright cells only (a rolled-over case's
        // least index describes the machine going over).
        let upright: Vec<Vec<Cell>> = cells
            .iter()
            .zip(outcomes)
            .map(|(row, orow)| {
                row.iter()
                    .zip(orow)
                    .map(|(c, o)| match o {
                        Outcome::Upright { least, .. } => Cell {
                            value: *least,
                            ..c.clone()
                        },
                        _ => Cell {
                            value: None,
                            ..c.clone()
                        },
                    })
                    .collect()
            })
            .collect();
        for (a, b) in contour(&grid.xs, &grid.ys, &upright, grid.critical) {
            chart
                .draw_series(DashedLineSeries::new(
                    [a, b],
                    6,
                    4,
                    RGBColor(20, 20, 20).stroke_width(2),
                ))
                .map_err(PlotError::draw)?;
        }
        let sides = boundary(outcomes).into_iter().map(|s| {
            let points = match s {
                Side::Right { ix, iy } => vec![(xe[ix + 1], ye[iy]), (xe[ix + 1], ye[iy + 1])],
                Side::Above { ix, iy } => vec![(xe[ix], ye[iy + 1]), (xe[ix + 1], ye[iy + 1])],
            };
            PathElement::new(points, BLACK.stroke_width(4))
        });
        chart.draw_series(sides).map_err(PlotError::draw)?;
        Ok(())
    }

    /// Both colour scales and the marks, beside the panels.
    fn legend<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let d = |r: Result<(), _>| r.map_err(PlotError::draw);
        let font = (FONT, 13).into_font().color(&BLACK);
        let bold = (FONT, 14).into_font().color(&BLACK);
        let (bar_x, bar_w, bar_h) = (20, 28, 100);
        let mut y = 30;
        let bars = [
            (
                "rolled over:",
                "time of the rollover (s)".to_owned(),
                self.scale.time_s,
                ROLLED_SOON,
                ROLLED_LATE,
                1,
            ),
            (
                "upright:",
                human(&self.grid.figure),
                self.scale.least,
                UPRIGHT_LOW,
                UPRIGHT_HIGH,
                3,
            ),
        ];
        for (head, what, (lo, hi), from, to, digits) in bars {
            d(area.draw(&Text::new(head, (bar_x, y), bold.clone())))?;
            d(area.draw(&Text::new(what.as_str(), (bar_x, y + 17), font.clone())))?;
            let top = y + 40;
            let steps = 32;
            for i in 0..steps {
                // Greatest value at the top.
                let f = 1.0 - (f64::from(i) + 0.5) / f64::from(steps);
                let y0 = top + i * bar_h / steps;
                let y1 = top + (i + 1) * bar_h / steps;
                d(area.draw(&Rectangle::new(
                    [(bar_x, y0), (bar_x + bar_w, y1 + 1)],
                    mix(from, to, f).filled(),
                )))?;
            }
            d(area.draw(&Rectangle::new(
                [(bar_x, top), (bar_x + bar_w, top + bar_h)],
                BLACK.stroke_width(1),
            )))?;
            for k in 0..=4 {
                let v = hi - (hi - lo) * f64::from(k) / 4.0;
                let ty = top + k * bar_h / 4;
                d(area.draw(&PathElement::new(
                    vec![(bar_x + bar_w, ty), (bar_x + bar_w + 5, ty)],
                    BLACK.stroke_width(1),
                )))?;
                d(area.draw(&Text::new(
                    format!("{v:.digits$}").replace("-0.00", "0.00"),
                    (bar_x + bar_w + 9, ty - 7),
                    font.clone(),
                )))?;
            }
            y = top + bar_h + 28;
        }
        let row = |y: &mut i32, text: String| -> Result<(), PlotError> {
            d(area.draw(&Text::new(text, (bar_x + 44, *y - 7), font.clone())))?;
            *y += 21;
            Ok(())
        };
        d(area.draw(&PathElement::new(
            vec![(bar_x, y), (bar_x + 34, y)],
            BLACK.stroke_width(4),
        )))?;
        row(&mut y, "boundary: rolled over | upright".into())?;
        let mut x = bar_x;
        while x < bar_x + 34 {
            d(area.draw(&PathElement::new(
                vec![(x, y), ((x + 6).min(bar_x + 34), y)],
                RGBColor(20, 20, 20).stroke_width(2),
            )))?;
            x += 10;
        }
        row(
            &mut y,
            format!(
                "{} = {} (upright cells)",
                human(&self.grid.figure).replace(" d/h (-)", ""),
                self.grid.critical
            ),
        )?;
        d(area.draw(&Rectangle::new(
            [(bar_x, y - 8), (bar_x + 34, y + 8)],
            NO_DATA.filled(),
        )))?;
        row(&mut y, "not run, or every case failed".into())?;
        d(area.draw(&Text::new("!", (bar_x + 14, y - 8), bold.clone())))?;
        row(&mut y, "a case diverged or could not run".into())?;
        d(area.draw(&Text::new("(40%)", (bar_x, y - 7), font.clone())))?;
        row(&mut y, "share of samples rolled over".into())?;
        Ok(())
    }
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

    const U: Outcome = Outcome::Upright {
        least: Some(0.1),
        share: 0.0,
    };
    const R: Outcome = Outcome::RolledOver {
        time_s: 12.0,
        share: 1.0,
    };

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

    #[test]
    fn axis_names_become_labels_with_units() {
        assert_eq!(human("speed_m_s"), "speed (m/s)");
        assert_eq!(human("articulation_deg"), "articulation (°)");
        assert_eq!(
            human("manoeuvre.articulation_rate_deg_s"),
            "articulation rate (°/s)"
        );
        assert_eq!(human("min_index"), "least index d/h (-)");
        assert_eq!(human("seed"), "seed");
        assert_eq!(facet_title("controller=pid"), "PID control");
        assert_eq!(
            facet_title("controller=none, slope_deg=30"),
            "no control, slope (°): 30"
        );
    }
}
