//! The stability map: each cell of the grid over two axes coloured by its outcome, one panel
//! per combination of the other axes. A cell whose cases rolled over is red, darker the sooner
//! they went (the time of the rollover); an upright cell is blue, darker the larger its least
//! index (the map's figure). The boundary between rolled-over and upright cells is drawn; the
//! figure's critical contour (marching squares over the upright cells' points) is dashed. One
//! legend beside the panels states both colour scales. Written as `map.png` and `map.svg`
//! beside it, from the same drawing.
//!
//! One file per idea: the records over the map's axes ([`grid`]), what became of each cell
//! ([`outcome`]), the colour scales ([`scale`]), the lines drawn over the cells ([`contour`]:
//! the boundary and the critical contour) and the drawing itself ([`draw`]). The summary reads
//! the grid from here; nothing here reads the summary.

mod contour;
mod draw;
mod grid;
mod outcome;
mod scale;

#[cfg(test)]
pub(crate) use contour::contour;
pub(crate) use draw::draw;
pub(crate) use grid::{Cell, Facet, Grid};
use outcome::Outcome;
use scale::Scale;
