//! The plots' TrueType font, read at run time: the file the user names or the first of the
//! usual system fonts, registered with plotters once under one family name.

use super::error::PlotError;
use plotters::style::FontStyle;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The font's family name as plotters knows it once registered.
pub const FONT: &str = "sans-serif";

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
            .ok_or(PlotError::NoFont {
                looked_for: &FONT_CANDIDATES,
            })?,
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
