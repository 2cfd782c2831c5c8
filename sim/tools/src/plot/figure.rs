//! A figure drawn once and written twice: a PNG through the bitmap backend and an SVG beside
//! it through the svg backend, each file replaced atomically.

use super::error::PlotError;
use super::font::use_font;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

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
