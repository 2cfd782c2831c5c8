//! The paper comparison's time plots: panels one above the other, each drawn in layers (grid,
//! bands, events, the lines cut to the range, marks, then the labels) with its legend beside.

use super::clip::clip_polyline;
use super::error::PlotError;
use super::figure::Figure;
use super::font::FONT;
use super::labels::{Taken, label_bands, label_clip, label_events, label_rollovers};
use super::legend::draw_legend;
use super::marks::{draw_bands, draw_events, draw_exits, draw_path, draw_rollovers};
use super::panel::{Dash, Panel};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Panels one above the other, each with its legend to the right of the plot.
#[derive(Debug, Clone)]
pub struct TimePlot {
    pub width: u32,
    pub panel_height: u32,
    pub panels: Vec<Panel>,
}

/// The legend's width beside each panel, px.
const LEGEND_W: u32 = 300;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::{AxisRange, Band, Event, EventKind, Line, PALETTE, write};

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
