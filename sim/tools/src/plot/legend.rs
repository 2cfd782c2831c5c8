//! The legend beside a panel's plot: every line, band and kind of mark the panel shows.

use super::colours::{PAPER_SHADE, ROLLOVER_COLOUR};
use super::error::PlotError;
use super::font::FONT;
use super::panel::{Dash, EventKind, Panel, event_style};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The legend beside the plot: every line, band and kind of mark the panel shows.
pub(super) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> Result<(), PlotError> {
    let font = (FONT, 13).into_font().color(&BLACK);
    let mut y = 40;
    let row = 20;
    let text_x = 44;
    let sample = |y: i32| vec![(6, y), (36, y)];
    let draw = |e: Result<(), _>| e.map_err(PlotError::draw);
    for line in &p.lines {
        let style = line.colour.stroke_width(line.width);
        match line.dash {
            Dash::Solid => draw(area.draw(&PathElement::new(sample(y), style)))?,
            Dash::Dashed | Dash::Dotted => {
                let (on, off) = if line.dash == Dash::Dashed {
                    (9, 5)
                } else {
                    (2, 4)
                };
                let mut x = 6;
                while x < 36 {
                    draw(area.draw(&PathElement::new(
                        vec![(x, y), ((x + on).min(36), y)],
                        style,
                    )))?;
                    x += on + off;
                }
            }
        }
        draw(area.draw(&Text::new(
            line.label.clone(),
            (text_x, y - 7),
            font.clone(),
        )))?;
        y += row;
    }
    for b in &p.bands {
        draw(area.draw(&Rectangle::new(
            [(6, y - 6), (36, y + 6)],
            PAPER_SHADE.mix(0.45).filled(),
        )))?;
        draw(area.draw(&Rectangle::new(
            [(6, y - 6), (36, y + 6)],
            PAPER_SHADE.stroke_width(1),
        )))?;
        draw(area.draw(&Text::new(b.label.clone(), (text_x, y - 7), font.clone())))?;
        y += row;
    }
    let mut kinds: Vec<EventKind> = p.events.iter().map(|e| e.kind).collect();
    kinds.dedup();
    for kind in kinds {
        let (colour, dash) = event_style(kind);
        let text = match kind {
            EventKind::TurnStart => "the waist starts to turn",
            EventKind::OffContour => "the heading leaves the contour by 45°",
            EventKind::Rollover => "the run rolls over",
        };
        let (on, off) = if dash == Dash::Dashed { (6, 3) } else { (2, 3) };
        let mut v = y - 9;
        while v < y + 9 {
            let seg = vec![(21, v), (21, (v + on).min(y + 9))];
            draw(area.draw(&PathElement::new(seg, colour.stroke_width(2))))?;
            v += on + off;
        }
        draw(area.draw(&Text::new(text, (text_x, y - 7), font.clone())))?;
        y += row;
    }
    if p.lines.iter().any(|l| l.rollover_s.is_some()) {
        draw(area.draw(&Cross::new((21, y), 5, ROLLOVER_COLOUR.stroke_width(3))))?;
        draw(area.draw(&Text::new(
            "rollover (its time beside)",
            (text_x, y - 7),
            font.clone(),
        )))?;
        y += row;
    }
    if p.y_range.clipped() {
        draw(area.draw(&Polygon::new(
            vec![(21, y - 7), (15, y + 5), (27, y + 5)],
            BLACK.filled(),
        )))?;
        draw(area.draw(&Text::new(
            "a line leaves the range",
            (text_x, y - 7),
            font.clone(),
        )))?;
    }
    Ok(())
}
