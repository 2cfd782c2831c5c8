//! What a time plot's panel shows, as plain data: its lines, reference bands and events, and
//! the style and place of the marks derived from them.

use super::colours::{OFF_CONTOUR_COLOUR, ROLLOVER_COLOUR, TURN_COLOUR};
use super::range::AxisRange;
use plotters::style::RGBColor;

/// A line's stroke.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dash {
    Solid,
    Dashed,
    Dotted,
}

/// One line: its legend label, colour, stroke and points (t, value). A line that ends in a
/// rollover is marked there, with the time.
#[derive(Debug, Clone)]
pub struct Line {
    pub label: String,
    pub colour: RGBColor,
    pub dash: Dash,
    pub width: u32,
    pub points: Vec<(f64, f64)>,
    pub rollover_s: Option<f64>,
}

/// A shaded horizontal band of reference values (the paper's), labelled in the plot and the
/// legend.
#[derive(Debug, Clone)]
pub struct Band {
    pub lo: f64,
    pub hi: f64,
    pub label: String,
}

/// A moment marked across the whole panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// The waist starts to turn.
    TurnStart,
    /// A run's heading leaves the slope's contour by more than 45°: from there the paper's
    /// index no longer names the tyres the machine tips about.
    OffContour,
    /// The panel's run rolls over (when every line is that one run's).
    Rollover,
}

/// A vertical line at `t_s`, labelled at the top.
#[derive(Debug, Clone)]
pub struct Event {
    pub t_s: f64,
    pub kind: EventKind,
    pub label: String,
}

/// One panel of a time plot: title, axis labels, ranges, lines, reference bands, events.
#[derive(Debug, Clone)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_range: (f64, f64),
    pub y_range: AxisRange,
    pub lines: Vec<Line>,
    pub bands: Vec<Band>,
    pub events: Vec<Event>,
    /// A horizontal line at zero (the index's critical value).
    pub zero_line: bool,
}

pub(super) fn event_style(kind: EventKind) -> (RGBColor, Dash) {
    match kind {
        EventKind::TurnStart => (TURN_COLOUR, Dash::Dashed),
        EventKind::OffContour => (OFF_CONTOUR_COLOUR, Dash::Dashed),
        EventKind::Rollover => (ROLLOVER_COLOUR, Dash::Dotted),
    }
}

/// Where each line's rollover is marked (its last point up to the rollover, held within the
/// range), the line's colour and the time.
pub(super) fn rollover_marks(p: &Panel) -> Vec<((f64, f64), RGBColor, f64)> {
    let y = p.y_range;
    p.lines
        .iter()
        .filter_map(|line| {
            let t = line.rollover_s?;
            let &(_, v) = line
                .points
                .iter()
                .rev()
                .find(|(pt, v)| *pt <= t && v.is_finite())?;
            Some(((t, v.clamp(y.lo, y.hi)), line.colour, t))
        })
        .collect()
}
