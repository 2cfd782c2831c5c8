//! The panel's text labels, placed last and each clear of those before it: the clip, the
//! events, the rollovers' times and the bands.

use super::error::PlotError;
use super::font::FONT;
use super::marks::Chart;
use super::panel::{Panel, event_style, rollover_marks};
use plotters::coord::ReverseCoordTranslate;
use plotters::prelude::*;

/// Pixel boxes `(x0, y0, x1, y1)` already taken by labels, so later ones go elsewhere.
pub(super) type Taken = Vec<(i32, i32, i32, i32)>;

fn overlaps(a: (i32, i32, i32, i32), b: (i32, i32, i32, i32)) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// How many of the panel's line points fall inside a pixel box.
fn points_in<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    p: &Panel,
    r: (i32, i32, i32, i32),
) -> usize {
    p.lines
        .iter()
        .flat_map(|l| l.points.iter())
        .filter(|q| q.1.is_finite())
        .map(|q| chart.backend_coord(q))
        .filter(|&(x, y)| x >= r.0 && x <= r.2 && y >= r.1 && y <= r.3)
        .count()
}

/// A label on a white box at pixel `(x, y)` (its top left), recorded in `taken`.
fn boxed<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    taken: &mut Taken,
    text: &str,
    colour: RGBColor,
    top_left: (i32, i32),
) -> Result<(), PlotError> {
    let font = (FONT, 12).into_font();
    let (w, h) = text_size(chart, text)?;
    let (x, y) = top_left;
    let Some(at) = chart.as_coord_spec().reverse_translate((x, y)) else {
        return Ok(());
    };
    chart
        .draw_series([EmptyElement::at(at)
            + Rectangle::new([(-3, -2), (w + 3, h + 2)], WHITE.mix(0.85).filled())
            + Text::new(text.to_owned(), (0, 0), font.color(&colour))])
        .map_err(PlotError::draw)?;
    taken.push((x - 3, y - 2, x + w + 3, y + h + 2));
    Ok(())
}

fn text_size<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    text: &str,
) -> Result<(i32, i32), PlotError> {
    let font: TextStyle = (FONT, 12).into_font().into();
    let (w, h) = chart
        .plotting_area()
        .estimate_text_size(text, &font)
        .map_err(PlotError::draw)?;
    Ok((w as i32, h as i32))
}

/// Each band's label just above it, where the fewest line points and no other label are.
pub(super) fn label_bands<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &Panel,
    taken: &mut Taken,
) -> Result<(), PlotError> {
    let (x0, x1) = p.x_range;
    for b in &p.bands {
        if b.hi < p.y_range.lo || b.lo > p.y_range.hi {
            continue;
        }
        let (w, h) = text_size(chart, &b.label)?;
        let top = chart.backend_coord(&(x0, b.hi.min(p.y_range.hi))).1 - h - 3;
        let below = chart.backend_coord(&(x0, b.lo.max(p.y_range.lo))).1 + 3;
        let mut best: Option<(usize, (i32, i32))> = None;
        for y in [top, below] {
            for k in 0..8 {
                let x = chart
                    .backend_coord(&(x0 + (x1 - x0) * (0.01 + 0.12 * f64::from(k)), 0.0))
                    .0;
                let r = (x - 3, y - 2, x + w + 3, y + h + 2);
                if taken.iter().any(|&t| overlaps(t, r)) || r.2 > chart.backend_coord(&(x1, 0.0)).0
                {
                    continue;
                }
                let n = points_in(chart, p, r);
                if best.is_none_or(|(m, _)| n < m) {
                    best = Some((n, (x, y)));
                }
            }
        }
        if let Some((_, at)) = best {
            boxed(chart, taken, &b.label, RGBColor(120, 90, 0), at)?;
        }
    }
    Ok(())
}

/// Each event's label at the top, left of its line, below any label it would overlap.
pub(super) fn label_events<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &Panel,
    taken: &mut Taken,
) -> Result<(), PlotError> {
    for e in &p.events {
        if e.t_s < p.x_range.0 || e.t_s > p.x_range.1 {
            continue;
        }
        let (w, h) = text_size(chart, &e.label)?;
        let (px, py) = chart.backend_coord(&(e.t_s, p.y_range.hi));
        let (x, mut y) = (px - w - 6, py + 5);
        while taken
            .iter()
            .any(|&t| overlaps(t, (x - 3, y - 2, x + w + 3, y + h + 2)))
        {
            y += h + 5;
        }
        boxed(chart, taken, &e.label, event_style(e.kind).0, (x, y))?;
    }
    Ok(())
}

/// The clip stated at the clipped edge, at the left.
pub(super) fn label_clip<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &Panel,
    taken: &mut Taken,
) -> Result<(), PlotError> {
    let y = p.y_range;
    let left = chart.backend_coord(&(p.x_range.0, y.hi)).0 + 8;
    if let Some(v) = y.above {
        let text = format!("▲ clipped at {} (the data reach {})", short(y.hi), short(v));
        let top = chart.backend_coord(&(p.x_range.0, y.hi)).1 + 5;
        boxed(chart, taken, &text, BLACK, (left, top))?;
    }
    if let Some(v) = y.below {
        let text = format!("▼ clipped at {} (the data reach {})", short(y.lo), short(v));
        let (_, h) = text_size(chart, &text)?;
        let bottom = chart.backend_coord(&(p.x_range.0, y.lo)).1 - 5 - h;
        boxed(chart, taken, &text, BLACK, (left, bottom))?;
    }
    Ok(())
}

/// A number in as few digits as reads well: 3 significant ones.
fn short(v: f64) -> String {
    let digits = if v.abs() >= 100.0 {
        0
    } else if v.abs() >= 10.0 {
        1
    } else {
        2
    };
    format!("{v:.digits$}")
}

/// Each rollover's time beside its cross, right of it or, where that is taken, below.
pub(super) fn label_rollovers<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &Panel,
    taken: &mut Taken,
) -> Result<(), PlotError> {
    for (at, colour, t) in rollover_marks(p) {
        let text = format!("{t:.2} s");
        let (w, h) = text_size(chart, &text)?;
        let (px, py) = chart.backend_coord(&at);
        let right = chart.backend_coord(&(p.x_range.1, at.1)).0;
        let x = if px + 10 + w + 3 <= right {
            px + 10
        } else {
            px - 10 - w
        };
        let mut y = py - h / 2;
        let mut step = 0;
        while taken
            .iter()
            .any(|&r| overlaps(r, (x - 3, y - 2, x + w + 3, y + h + 2)))
            && step < 8
        {
            y += h + 4;
            step += 1;
        }
        boxed(chart, taken, &text, colour, (x, y))?;
    }
    Ok(())
}
