//! Plotting: PNG files through plotters' bitmap backend, for the paper comparison's line plots
//! ([`draw`]) and the sweep's stability map. Text is drawn through ab_glyph with a TrueType font
//! read at run time ([`use_font`]): the system's DejaVu or Liberation sans, or any file the user
//! names, so no font library is needed and none is shipped.

use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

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

/// One line: a label, a colour index and its points (t, value).
#[derive(Debug, Clone)]
pub struct Line {
    pub label: String,
    pub colour: usize,
    pub dashed: bool,
    pub points: Vec<(f64, f64)>,
}

/// One panel: title, axis labels, ranges, lines.
#[derive(Debug, Clone)]
pub struct Panel {
    pub title: String,
    pub y_label: String,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub lines: Vec<Line>,
    /// A horizontal reference line (the index's zero).
    pub zero_line: bool,
    /// Where the legend goes: the corner the lines leave free.
    pub legend: SeriesLabelPosition,
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Draw `panels` one above the other into a PNG of `width` pixels.
pub fn draw(path: &Path, width: u32, panel_height: u32, panels: &[Panel]) -> Result<(), PlotError> {
    use_font(None)?;
    let height = panel_height * panels.len() as u32;
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(PlotError::draw)?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, panel) in areas.iter().zip(panels) {
        draw_panel(area, panel).map_err(|e| e.at(path))?;
    }
    root.present().map_err(|e| PlotError::draw(e).at(path))
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    p: &Panel,
) -> Result<(), PlotError> {
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, 20))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(60)
        .build_cartesian_2d(p.x_range.0..p.x_range.1, p.y_range.0..p.y_range.1)
        .map_err(PlotError::draw)?;
    chart
        .configure_mesh()
        .x_desc("time, s")
        .y_desc(&p.y_label)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(PlotError::draw)?;
    if p.zero_line {
        chart
            .draw_series(LineSeries::new(
                [(p.x_range.0, 0.0), (p.x_range.1, 0.0)],
                BLACK.stroke_width(1),
            ))
            .map_err(PlotError::draw)?;
    }
    for line in &p.lines {
        let colour = COLOURS[line.colour % COLOURS.len()];
        let style = colour.stroke_width(2);
        let clipped = line
            .points
            .iter()
            .map(|&(t, v)| (t, v.clamp(p.y_range.0, p.y_range.1)));
        let series = if line.dashed {
            chart.draw_series(DashedLineSeries::new(clipped, 8, 5, style))
        } else {
            chart.draw_series(LineSeries::new(clipped, style))
        }
        .map_err(PlotError::draw)?;
        series.label(line.label.clone()).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 22, y)], colour.stroke_width(2))
        });
    }
    chart
        .configure_series_labels()
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(p.legend.clone())
        .draw()
        .map_err(PlotError::draw)?;
    Ok(())
}
