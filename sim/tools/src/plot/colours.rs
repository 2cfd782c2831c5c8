//! The plots' colours: the lines' palette, the paper's bands, the marks of the turn, of the heading
//! leaving the contour and of a rollover.

use plotters::style::RGBColor;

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

pub(super) const TURN_COLOUR: RGBColor = RGBColor(90, 90, 90);

pub(super) const OFF_CONTOUR_COLOUR: RGBColor = RGBColor(120, 60, 160);

pub(super) const ROLLOVER_COLOUR: RGBColor = RGBColor(200, 0, 0);
