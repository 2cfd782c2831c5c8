//! Plotting: a figure is drawn once, by code generic over plotters' backends ([`Figure`]), and
//! written twice ([`write`]): a PNG through the bitmap backend and an SVG beside it through the
//! svg backend. The paper comparison's time plots are [`TimePlot`]s (ranges from the data with a
//! stated clip, reference bands, the turn start and the rollovers marked, the legend beside the
//! plot); the sweep's stability map implements [`Figure`] too. Text is laid out through ab_glyph
//! with a TrueType font read at run time ([`use_font`]): the system's DejaVu or Liberation sans,
//! or any file the user names, so no font library is needed and none is shipped (the SVG names
//! the family, `sans-serif`).
//!
//! One file per part: `error` (why a plot could not be drawn), `font`, `figure` (the trait and
//! the writer), `colours`, `range` (an axis' range and its clip), `clip` (a line cut to the
//! range), `panel` (what a panel shows, as data), `marks` (what is drawn in the plot area),
//! `labels` (the text placed clear of each other), `legend`, `time_plot` (the panels drawn).

mod clip;
mod colours;
mod error;
mod figure;
mod font;
mod labels;
mod legend;
mod marks;
mod panel;
mod range;
mod time_plot;

pub use clip::{Exit, clip_polyline};
pub use colours::{PALETTE, PAPER_SHADE};
pub use error::PlotError;
pub use figure::{Figure, svg_beside, write};
pub use font::{FONT, use_font};
pub use panel::{Band, Dash, Event, EventKind, Line, Panel};
pub use plotters::style::RGBColor;
pub use range::AxisRange;
pub use time_plot::TimePlot;
