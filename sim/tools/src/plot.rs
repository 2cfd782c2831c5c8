//! Plotting: a figure is drawn once, by code generic over plotters' backends ([`Figure`]), and
//! written twice ([`write`]): a PNG through the bitmap backend and an SVG beside it through the
//! svg backend. The paper comparison's time plots are [`TimePlot`]s (ranges from the data with a
//! stated clip, reference bands, the turn start and the rollovers marked, the legend beside the
//! plot); the sweep's stability map implements [`Figure`] too. Text is laid out through ab_glyph
//! with a TrueType font read at run time ([`use_font`]): the system's DejaVu or Liberation sans,
//! or any file the user names, so no font library is needed and none is shipped (the SVG names
//! the family, `sans-serif`).

use plotters::coord::{ReverseCoordTranslate, Shift};
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

pub use plotters::style::RGBColor;

/// The font's family name as plotters knows it once registered.
pub const FONT: &str = "sans-serif";

/// Why a plot could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error(
        "no TrueType font found for the plots (looked for {}); name one with --font FILE",
        FONT_CANDIDATES.join(", ")
    )]
    NoFont,
    #[error("{}: cannot read the font", path.display())]
    ReadFont {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: not a TrueType font", path.display())]
    NotAFont { path: PathBuf },
    /// What plotters reported (its errors carry no cause to chain).
    #[error("{}{message}", path.as_ref().map(|p| format!("{}: ", p.display())).unwrap_or_default())]
    Draw {
        path: Option<PathBuf>,
        message: String,
    },
    #[error("{}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A file error before the path is known; [`PlotError::at`] names it.
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

impl PlotError {
    /// The message with its causes, `outer: cause: ...` (as the command line prints it).
    pub fn with_causes(&self) -> String {
        let mut text = self.to_string();
        let mut cause = std::error::Error::source(self);
        while let Some(c) = cause {
            text.push_str(&format!(": {c}"));
            cause = c.source();
        }
        text
    }

    /// A drawing error of plotters', as its debug text.
    pub fn draw<E: std::fmt::Debug>(e: E) -> Self {
        Self::Draw {
            path: None,
            message: format!("{e:?}"),
        }
    }

    /// The error with the file it concerns (a drawing error too).
    pub fn at(self, file: &Path) -> Self {
        match self {
            Self::Draw {
                path: None,
                message,
            } => Self::Draw {
                path: Some(file.to_path_buf()),
                message,
            },
            e => e.file(file),
        }
    }

    /// A file error with the file it concerns.
    pub fn file(self, file: &Path) -> Self {
        match self {
            Self::Io(source) => Self::Write {
                path: file.to_path_buf(),
                source,
            },
            e => e,
        }
    }
}

/// Where a sans-serif TrueType font usually is (Debian/Ubuntu, Fedora, Arch, macOS, Windows).
const FONT_CANDIDATES: [&str; 7] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/liberation-sans/LiberationSans-Regular.ttf",
    "/Library/Fonts/Arial.ttf",
    "C:\\Windows\\Fonts\\arial.ttf",
];

static REGISTERED: OnceLock<PathBuf> = OnceLock::new();

/// Register the plots' font: `path`, or the first of the usual system fonts that exists.
/// Returns the file used. Only the first call registers; later calls report that file.
pub fn use_font(path: Option<&Path>) -> Result<PathBuf, PlotError> {
    if let Some(done) = REGISTERED.get() {
        return Ok(done.clone());
    }
    let file = match path {
        Some(p) => p.to_path_buf(),
        None => FONT_CANDIDATES
            .iter()
            .map(PathBuf::from)
            .find(|p| p.is_file())
            .ok_or(PlotError::NoFont)?,
    };
    let bytes = std::fs::read(&file).map_err(|source| PlotError::ReadFont {
        path: file.clone(),
        source,
    })?;
    // plotters keeps the font for the life of the program.
    let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
    plotters::style::register_font(FONT, FontStyle::Normal, bytes)
        .map_err(|_| PlotError::NotAFont { path: file.clone() })?;
    Ok(REGISTERED.get_or_init(|| file).clone())
}

/// A drawing that can go to any plotters backend, so the PNG and the SVG are the same picture.
pub trait Figure {
    /// Width and height, px.
    fn size(&self) -> (u32, u32);
    /// Draw onto `root` (the whole canvas, `size()`).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// The SVG written beside a PNG: the same name, `.svg`.
pub fn svg_beside(png: &Path) -> PathBuf {
    png.with_extension("svg")
}

/// Write `figure` as the PNG `path` and as the SVG beside it ([`svg_beside`]), each file
/// replaced atomically. Returns the two paths, PNG first. Registers the usual font if none is.
pub fn write(path: &Path, figure: &impl Figure) -> Result<[PathBuf; 2], PlotError> {
    use_font(None)?;
    let size = figure.size();
    sim::record::replace_file(path, |tmp| {
        let root = BitMapBackend::new(tmp, size).into_drawing_area();
        figure.draw(&root)?;
        root.present().map_err(PlotError::draw)
    })
    .map_err(|e| e.at(path))?;
    let svg = svg_beside(path);
    sim::record::replace_file(&svg, |tmp| {
        let root = SVGBackend::new(tmp, size).into_drawing_area();
        figure.draw(&root)?;
        root.present().map_err(PlotError::draw)
    })
    .map_err(|e| e.at(&svg))?;
    Ok([path.to_path_buf(), svg])
}

/// The colours of lines, in order (a colour-blind-safe set: Okabe and Ito's).
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermilion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(80, 80, 80),    // dark grey
];

/// The shade of the paper's reference bands.
pub const PAPER_SHADE: RGBColor = RGBColor(240, 200, 60);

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

/// A value axis' range and, where the data go beyond it, how far: a clipped range is stated
/// on the figure, and where a line leaves it is marked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisRange {
    pub lo: f64,
    pub hi: f64,
    /// The least value, when it is below `lo` (clipped there).
    pub below: Option<f64>,
    /// The greatest value, when it is above `hi` (clipped there).
    pub above: Option<f64>,
}

impl AxisRange {
    /// The data's range (non-finite values left out) widened by `margin` of its span on each
    /// side, then held within `limits`: where the data go beyond a limit the range ends there
    /// and records the extreme value. No data: `limits`, or (0, 1) if they are unbounded.
    pub fn of_data(values: impl IntoIterator<Item = f64>, margin: f64, limits: (f64, f64)) -> Self {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.into_iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if lo > hi {
            let fallback = |l: f64, d: f64| if l.is_finite() { l } else { d };
            return Self {
                lo: fallback(limits.0, 0.0),
                hi: fallback(limits.1, 1.0),
                below: None,
                above: None,
            };
        }
        let (below, above) = ((lo < limits.0).then_some(lo), (hi > limits.1).then_some(hi));
        let (lo, hi) = (lo.max(limits.0), hi.min(limits.1));
        // A flat line still gets a visible range around it.
        let m = if hi > lo {
            (hi - lo) * margin
        } else {
            lo.abs().max(1.0) * 0.05
        };
        Self {
            lo: if below.is_some() { limits.0 } else { lo - m },
            hi: if above.is_some() { limits.1 } else { hi + m },
            below,
            above,
        }
    }

    /// Whether the data go beyond the range.
    pub fn clipped(&self) -> bool {
        self.below.is_some() || self.above.is_some()
    }
}

/// Where a line leaves the value range: its time and whether through the top.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exit {
    pub t: f64,
    pub above: bool,
}

/// The parts of a polyline within `lo..=hi`, cut where it crosses either end (the crossing
/// interpolated), and where it leaves the range. A non-finite value breaks the line.
pub fn clip_polyline(points: &[(f64, f64)], lo: f64, hi: f64) -> (Vec<Vec<(f64, f64)>>, Vec<Exit>) {
    let inside = |v: f64| (lo..=hi).contains(&v);
    let cross = |a: (f64, f64), b: (f64, f64), level: f64| {
        let f = (level - a.1) / (b.1 - a.1);
        (a.0 + f * (b.0 - a.0), level)
    };
    let mut parts: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut exits = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    for &p in points {
        if !p.1.is_finite() {
            parts.extend((!current.is_empty()).then(|| std::mem::take(&mut current)));
            prev = None;
            continue;
        }
        match prev {
            None if inside(p.1) => current.push(p),
            None => {}
            Some(a) => match (inside(a.1), inside(p.1)) {
                (true, true) => current.push(p),
                (true, false) => {
                    let above = p.1 > hi;
                    let c = cross(a, p, if above { hi } else { lo });
                    current.push(c);
                    parts.push(std::mem::take(&mut current));
                    exits.push(Exit { t: c.0, above });
                }
                (false, true) => {
                    current.push(cross(a, p, if a.1 > hi { hi } else { lo }));
                    current.push(p);
                }
                (false, false) if (a.1 > hi) != (p.1 > hi) => {
                    // Through the whole range in one step.
                    let (enter, leave) = if a.1 > hi { (hi, lo) } else { (lo, hi) };
                    let (c0, c1) = (cross(a, p, enter), cross(a, p, leave));
                    parts.push(vec![c0, c1]);
                    exits.push(Exit {
                        t: c1.0,
                        above: p.1 > hi,
                    });
                }
                (false, false) => {}
            },
        }
        prev = Some(p);
    }
    parts.extend((!current.is_empty()).then_some(current));
    (parts, exits)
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

/// Panels one above the other, each with its legend to the right of the plot.
#[derive(Debug, Clone)]
pub struct TimePlot {
    pub width: u32,
    pub panel_height: u32,
    pub panels: Vec<Panel>,
}

/// The legend's width beside each panel, px.
const LEGEND_W: u32 = 300;
const TURN_COLOUR: RGBColor = RGBColor(90, 90, 90);
const ROLLOVER_COLOUR: RGBColor = RGBColor(200, 0, 0);

impl Figure for TimePlot {
    fn size(&self) -> (u32, u32) {
        (self.width, self.panel_height * self.panels.len() as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE).map_err(PlotError::draw)?;
        let areas = root.split_evenly((self.panels.len().max(1), 1));
        for (area, panel) in areas.iter().zip(&self.panels) {
            let (plot_area, legend_area) = area.split_horizontally(self.width - LEGEND_W);
            draw_panel(&plot_area, panel)?;
            draw_legend(&legend_area, panel)?;
        }
        Ok(())
    }
}

/// Tick labels with as many decimals as the span needs, and no "-0.00".
fn tick(span: f64) -> impl Fn(&f64) -> String {
    let decimals = if span < 2.0 {
        2
    } else if span < 20.0 {
        1
    } else {
        0
    };
    move |v: &f64| {
        let s = format!("{v:.decimals$}");
        if s.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            s.trim_start_matches('-').to_owned()
        } else {
            s
        }
    }
}

fn draw_path<DB: DrawingBackend>(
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

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> Result<(), PlotError> {
    let (x0, x1) = p.x_range;
    let y = p.y_range;
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, 18))
        .margin(10)
        .margin_right(16)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y.lo..y.hi)
        .map_err(PlotError::draw)?;
    let y_tick = tick(y.hi - y.lo);
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&y_tick)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .bold_line_style(RGBColor(225, 225, 225))
        .light_line_style(RGBColor(244, 244, 244))
        .draw()
        .map_err(PlotError::draw)?;
    draw_bands(&mut chart, p)?;
    if p.zero_line && y.lo < 0.0 && y.hi > 0.0 {
        draw_path(
            &mut chart,
            vec![(x0, 0.0), (x1, 0.0)],
            Dash::Solid,
            BLACK.stroke_width(1),
        )?;
    }
    draw_events(&mut chart, p)?;
    let mut exits = Vec::new();
    for line in &p.lines {
        let style = line.colour.stroke_width(line.width);
        let (parts, out) = clip_polyline(&line.points, y.lo, y.hi);
        for part in parts {
            draw_path(&mut chart, part, line.dash, style)?;
        }
        exits.extend(out.into_iter().map(|e| (e, line.colour)));
    }
    draw_exits(&mut chart, p, &exits)?;
    draw_rollovers(&mut chart, p)?;
    // Labels last, each clear of the ones before it.
    let mut taken = Taken::new();
    label_clip(&mut chart, p, &mut taken)?;
    label_events(&mut chart, p, &mut taken)?;
    label_rollovers(&mut chart, p, &mut taken)?;
    label_bands(&mut chart, p, &mut taken)?;
    Ok(())
}

fn draw_bands<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, p: &Panel) -> Result<(), PlotError> {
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

/// Pixel boxes `(x0, y0, x1, y1)` already taken by labels, so later ones go elsewhere.
type Taken = Vec<(i32, i32, i32, i32)>;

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
fn label_bands<DB: DrawingBackend>(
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

fn draw_events<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, p: &Panel) -> Result<(), PlotError> {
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

fn event_style(kind: EventKind) -> (RGBColor, Dash) {
    match kind {
        EventKind::TurnStart => (TURN_COLOUR, Dash::Dashed),
        EventKind::Rollover => (ROLLOVER_COLOUR, Dash::Dotted),
    }
}

/// Each event's label at the top, left of its line, below any label it would overlap.
fn label_events<DB: DrawingBackend>(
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

/// A triangle pointing out of the range where a line leaves it.
fn draw_exits<DB: DrawingBackend>(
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

/// The clip stated at the clipped edge, at the left.
fn label_clip<DB: DrawingBackend>(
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

fn closed(mut v: Vec<(i32, i32)>) -> Vec<(i32, i32)> {
    if let Some(&first) = v.first() {
        v.push(first);
    }
    v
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

/// Each line's rollover: a cross at its last point before the rollover.
fn draw_rollovers<DB: DrawingBackend>(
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

/// Where each line's rollover is marked (its last point up to the rollover, held within the
/// range), the line's colour and the time.
fn rollover_marks(p: &Panel) -> Vec<((f64, f64), RGBColor, f64)> {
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

/// Each rollover's time beside its cross, right of it or, where that is taken, below.
fn label_rollovers<DB: DrawingBackend>(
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

/// The legend beside the plot: every line, band and kind of mark the panel shows.
fn draw_legend<DB: DrawingBackend>(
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_is_the_datas_with_a_margin() {
        let r = AxisRange::of_data([0.2, 1.0, 0.6], 0.05, (-1.0, 1.5));
        assert!(
            (r.lo - 0.16).abs() < 1e-12 && (r.hi - 1.04).abs() < 1e-12,
            "{r:?}"
        );
        assert!(!r.clipped());
        // Non-finite values (the log's NaN) are left out; a flat line still gets a range.
        let flat = AxisRange::of_data([2.0, f64::NAN, 2.0], 0.05, (-9.0, 9.0));
        assert!(flat.lo < 2.0 && flat.hi > 2.0, "{flat:?}");
    }

    #[test]
    fn a_range_beyond_its_limits_is_clipped_there_and_says_how_far_the_data_go() {
        // The index near a rollover: -0.5 .. 3.3 drawn within -1 .. 1.
        let r = AxisRange::of_data([-0.5, 0.2, 3.3], 0.05, (-1.0, 1.0));
        assert_eq!(r.hi, 1.0, "ends at the limit, no margin beyond it");
        assert_eq!(r.above, Some(3.3));
        assert_eq!(r.below, None);
        assert!((r.lo - (-0.5 - 0.05 * 1.5)).abs() < 1e-12, "{r:?}");
        assert!(r.clipped());
        let low = AxisRange::of_data([-4.0, 0.1], 0.05, (-1.0, 1.0));
        assert_eq!((low.lo, low.below), (-1.0, Some(-4.0)));
    }

    #[test]
    fn a_line_is_cut_where_it_leaves_the_range_not_flattened_along_its_edge() {
        let (parts, exits) = clip_polyline(&[(0.0, 0.0), (1.0, 2.0), (2.0, 0.0)], -1.0, 1.0);
        assert_eq!(
            parts,
            vec![vec![(0.0, 0.0), (0.5, 1.0)], vec![(1.5, 1.0), (2.0, 0.0)]]
        );
        assert_eq!(
            exits,
            vec![Exit {
                t: 0.5,
                above: true
            }]
        );
        // Through the whole range in one step, and a NaN breaking the line.
        let (parts, exits) = clip_polyline(
            &[(0.0, 3.0), (1.0, -3.0), (2.0, f64::NAN), (3.0, 0.0)],
            -1.0,
            1.0,
        );
        assert_eq!(parts.len(), 2, "{parts:?}");
        assert_eq!(parts[0], vec![(1.0 / 3.0, 1.0), (2.0 / 3.0, -1.0)]);
        assert_eq!(
            exits,
            vec![Exit {
                t: 2.0 / 3.0,
                above: false
            }]
        );
    }

    fn small_plot() -> TimePlot {
        let line = Line {
            label: "a".into(),
            colour: PALETTE[0],
            dash: Dash::Dashed,
            width: 2,
            points: vec![(0.0, 0.0), (1.0, 2.0), (2.0, 0.5)],
            rollover_s: Some(2.0),
        };
        TimePlot {
            width: 700,
            panel_height: 300,
            panels: vec![Panel {
                title: "t".into(),
                x_label: "time (s)".into(),
                y_label: "y (-)".into(),
                x_range: (0.0, 2.0),
                y_range: AxisRange::of_data([0.0, 2.0, 0.5], 0.05, (-1.0, 1.0)),
                lines: vec![line],
                bands: vec![Band {
                    lo: 0.2,
                    hi: 0.3,
                    label: "paper".into(),
                }],
                events: vec![Event {
                    t_s: 1.0,
                    kind: EventKind::TurnStart,
                    label: "turn".into(),
                }],
                zero_line: true,
            }],
        }
    }

    #[test]
    fn a_figure_is_written_as_a_png_and_an_svg_beside_it() {
        let dir = chassis_tests::scratch("sim_tools_plot_svg");
        let png = dir.join("f.png");
        let written = write(&png, &small_plot()).expect("drawn");
        assert_eq!(written, [png.clone(), dir.join("f.svg")]);
        let bytes = std::fs::read(&png).expect("the PNG");
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "a PNG signature");
        let svg = std::fs::read_to_string(dir.join("f.svg")).expect("the SVG");
        let start = svg.trim_start();
        assert!(
            start.starts_with("<svg") || start.starts_with("<?xml"),
            "an XML start: {}",
            &start[..start.len().min(60)]
        );
        assert!(start.contains("xmlns=\"http://www.w3.org/2000/svg\""));
        assert!(
            svg.trim_end().ends_with("</svg>"),
            "the root element closed"
        );
        // The same drawing: the clip note and the legend's text are in it.
        assert!(svg.contains("clipped at 1.00"), "the clip stated");
        assert!(svg.contains("paper"), "the band's label");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
