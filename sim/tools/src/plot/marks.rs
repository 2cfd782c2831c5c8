//! What is drawn inside a panel's plot area besides the lines' own paths: the paths in their
//! strokes, the reference bands, the event lines, where lines leave the range, the rollovers.

use super::clip::Exit;
use super::colours::{PAPER_SHADE, ROLLOVER_COLOUR};
use super::error::PlotError;
use super::panel::{Dash, Panel, event_style, rollover_marks};
use plotters::prelude::*;

pub(super) type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

pub(super) fn draw_path<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    points: Vec<(f64, f64)>,
    dash: Dash,
    style: ShapeStyle,
) -> Result<(), PlotError> {
    match dash {
        Dash::Solid => chart
            .draw_series(LineSeries::new(points, style))
            .map(|_| ()),
        Dash::Dashed => chart
            .draw_series(DashedLineSeries::new(points, 9, 5, style))
            .map(|_| ()),
        Dash::Dotted => chart
            .draw_series(DashedLineSeries::new(points, 2, 4, style))
            .map(|_| ()),
    }
    .map_err(PlotError::draw)
}

pub(super) fn draw_bands<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &Panel,
) -> Result<(), PlotError> {
    let (x0, x1) = p.x_range;
    for b in &p.bands {
        let (lo, hi) = (b.lo.max(p.y_range.lo), b.hi.min(p.y_range.hi));
        if lo > hi {
            continue;
        }
        chart
            .draw_series([
                Rectangle::new([(x0, lo), (x1, hi)], PAPER_SHADE.mix(0.45).filled()),
                Rectangle::new([(x0, lo), (x1, hi)], PAPER_SHADE.stroke_width(1)),
            ])
            .map_err(PlotError::draw)?;
    }
    Ok(())
}

pub(super) fn draw_events<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &Panel,
) -> Result<(), PlotError> {
    let y = p.y_range;
    for e in &p.events {
        if e.t_s < p.x_range.0 || e.t_s > p.x_range.1 {
            continue;
        }
        let (colour, dash) = event_style(e.kind);
        draw_path(
            chart,
            vec![(e.t_s, y.lo), (e.t_s, y.hi)],
            dash,
            colour.stroke_width(2),
        )?;
    }
    Ok(())
}

/// A triangle pointing out of the range where a line leaves it.
pub(super) fn draw_exits<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &Panel,
    exits: &[(Exit, RGBColor)],
) -> Result<(), PlotError> {
    let y = p.y_range;
    for (e, colour) in exits {
        let (at, tri) = if e.above {
            ((e.t, y.hi), vec![(0, -1), (-6, 9), (6, 9)])
        } else {
            ((e.t, y.lo), vec![(0, 1), (-6, -9), (6, -9)])
        };
        chart
            .draw_series([EmptyElement::at(at)
                + Polygon::new(tri.clone(), colour.filled())
                + PathElement::new(closed(tri), BLACK.stroke_width(1))])
            .map_err(PlotError::draw)?;
    }
    Ok(())
}

fn closed(mut v: Vec<(i32, i32)>) -> Vec<(i32, i32)> {
    if let Some(&first) = v.first() {
        v.push(first);
    }
    v
}

/// Each line's rollover: a cross at its last point before the rollover.
pub(super) fn draw_rollovers<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &Panel,
) -> Result<(), PlotError> {
    for (at, _, _) in rollover_marks(p) {
        chart
            .draw_series([EmptyElement::at(at)
                + Circle::new((0, 0), 7, WHITE.filled())
                + Cross::new((0, 0), 5, ROLLOVER_COLOUR.stroke_width(3))])
            .map_err(PlotError::draw)?;
    }
    Ok(())
}
