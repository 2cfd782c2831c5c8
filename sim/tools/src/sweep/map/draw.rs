//! The drawing: a panel per facet (the cells in their colours, their values, the contour and the
//! boundary) and one legend beside them, through the plot module's PNG and SVG backends.

use super::contour::{Side, boundary, contour};
use super::outcome::outcomes;
use super::scale::{NO_DATA, ROLLED_LATE, ROLLED_SOON, UPRIGHT_HIGH, UPRIGHT_LOW, mix};
use super::{Cell, Grid, Outcome, Scale};
use crate::plot::{self, FONT, Figure, PlotError, use_font};
use crate::sweep::{CaseRecord, Sweep};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::collections::BTreeMap;
use std::path::Path;

const PANEL_W: u32 = 520;
const PANEL_H: u32 = 500;
const TITLE_H: u32 = 50;
const LEGEND_W: u32 = 300;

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

#[cfg(test)]
mod tests {
    use super::*;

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
