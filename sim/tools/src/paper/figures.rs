//! The paper's figures drawn from the runs: the whole machine's index over time for each speed
//! (Figs 4 and 5), the index of the whole machine and of each frame left alone and under each
//! controller (Figs 8 and 10), and the cylinder lengths under control (Figs 9 and 11). Every
//! value range comes from the data; the index is clipped at [`INDEX_LIMITS`], stated on the
//! figure where it is. Every panel marks the turn start and the rollovers, and shades the
//! paper's values ([`super::reference`]).

use super::reference::{self, Reported};
use super::{CaseRun, Figure, find};
use crate::plot::{
    self, AxisRange, Band, Dash, Event, EventKind, Line, PALETTE, Panel, PlotError, TimePlot,
};
use chassis_model::{CylinderId, LegKind, Side};
use std::path::Path;

/// The index axis' label.
pub(super) const INDEX_LABEL: &str = "stability index d/h (-)";
/// The index is drawn within these, and clipped (saying so) where it goes beyond: |d/h| > 1
/// puts the CM more than 45° off the vertical through the tilt axis, which happens only as the
/// machine goes over, where d/h runs off toward ±∞.
pub(super) const INDEX_LIMITS: (f64, f64) = (-1.0, 1.0);
/// Space above and below the data, a fraction of their span.
const MARGIN: f64 = 0.05;
const TIME_LABEL: &str = "time (s)";
const WIDTH: u32 = 1150;

/// How a controller's line is drawn: PID wide and solid, fuzzy narrower, dashed and on top, so
/// both show where they overlap.
fn controller_line(control: &str) -> (String, plot::RGBColor, Dash, u32) {
    match control {
        "pid" => ("PID".into(), PALETTE[0], Dash::Solid, 4),
        "fuzzy" => ("fuzzy".into(), PALETTE[1], Dash::Dashed, 2),
        _ => ("uncontrolled".into(), PALETTE[6], Dash::Solid, 2),
    }
}

fn band(r: &Reported, what: &str) -> Band {
    Band {
        lo: r.lo,
        hi: r.hi,
        label: r.band_label(what),
    }
}

/// The turn starts of the runs shown (one line when they agree, as in the paper's cases).
fn turn_events(runs: &[&CaseRun]) -> Vec<Event> {
    let mut starts: Vec<f64> = runs.iter().filter_map(|r| r.turn_start_s).collect();
    starts.sort_by(f64::total_cmp);
    starts.dedup();
    starts
        .into_iter()
        .map(|t| Event {
            t_s: t,
            kind: EventKind::TurnStart,
            label: format!("turn starts {t:.1} s"),
        })
        .collect()
}

/// The turn starts and where each run's heading leaves the contour by 45° (one line per
/// tenth of a second), in that order.
fn turn_and_contour_events(runs: &[&CaseRun]) -> Vec<Event> {
    let mut events = turn_events(runs);
    let mut off: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.summary.off_contour_time_s)
        .collect();
    off.sort_by(f64::total_cmp);
    off.dedup_by(|a, b| (*a - *b).abs() < 0.1);
    events.extend(off.into_iter().map(|t| Event {
        t_s: t,
        kind: EventKind::OffContour,
        label: format!("off the contour {t:.1} s"),
    }));
    events
}

fn time_range(runs: &[&CaseRun]) -> (f64, f64) {
    let end = runs.iter().map(|r| r.duration_s).fold(0.0, f64::max);
    (0.0, if end > 0.0 { end } else { 1.0 })
}

/// One range for all `panels`, from their lines and bands.
fn shared_range(panels: &[Panel], limits: (f64, f64)) -> AxisRange {
    let values = panels.iter().flat_map(|p| {
        p.lines
            .iter()
            .flat_map(|l| l.points.iter().map(|q| q.1))
            .chain(p.bands.iter().flat_map(|b| [b.lo, b.hi]))
    });
    AxisRange::of_data(values.collect::<Vec<_>>(), MARGIN, limits)
}

/// One range for all `panels`, so they compare; each says how far its own data go beyond it.
fn with_range(mut panels: Vec<Panel>, limits: (f64, f64)) -> Vec<Panel> {
    let range = shared_range(&panels, limits);
    for p in &mut panels {
        let own = shared_range(std::slice::from_ref(p), limits);
        p.y_range = AxisRange {
            below: own.below,
            above: own.above,
            ..range
        };
    }
    panels
}

/// A legend label with the run's rollover, if it has one.
fn with_rollover(label: String, r: &CaseRun) -> String {
    match r.summary.rollover_time_s {
        Some(t) => format!("{label}, rolls over {t:.2} s"),
        None => format!("{label}, upright"),
    }
}

fn index_panel(title: String, lines: Vec<Line>, bands: Vec<Band>, runs: &[&CaseRun]) -> Panel {
    Panel {
        title,
        x_label: TIME_LABEL.into(),
        y_label: INDEX_LABEL.into(),
        x_range: time_range(runs),
        y_range: AxisRange::of_data([], MARGIN, INDEX_LIMITS),
        lines,
        bands,
        events: turn_and_contour_events(runs),
        zero_line: true,
    }
}

/// What a caption adds about the figure's marks: the clip, if any.
fn clip_note(panels: &[Panel]) -> String {
    let Some(r) = panels.first().map(|p| p.y_range) else {
        return String::new();
    };
    let mut parts = Vec::new();
    if let Some(v) = r.above {
        parts.push(format!("clipped at {:.2} (the data reach {v:.2})", r.hi));
    }
    if let Some(v) = r.below {
        parts.push(format!("clipped at {:.2} (the data reach {v:.2})", r.lo));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!(
            " The index axis is {}, as the machine goes over; a triangle marks where a line \
             leaves it.",
            parts.join(" and ")
        )
    }
}

fn write(out: &Path, file: &str, plot: &TimePlot) -> Result<(), PlotError> {
    plot::write(&out.join(file), plot).map(|_| ())
}

/// Draw every figure into `out` (a PNG and an SVG each); returns them in the report's order.
pub(super) fn draw_all(runs: &[CaseRun], out: &Path) -> Result<Vec<Figure>, PlotError> {
    let mut figures = Vec::new();
    for (art, speeds, fig) in [(30, &[5, 6, 7, 8, 9][..], 4), (25, &[8, 9][..], 5)] {
        figures.push(speeds_figure(runs, out, art, speeds, fig)?);
    }
    for (art, fig) in [(25, 8), (30, 10)] {
        figures.push(frames_figure(runs, out, art, fig)?);
    }
    for (art, fig) in [(25, 9), (30, 11)] {
        figures.push(cylinders_figure(runs, out, art, fig)?);
    }
    Ok(figures.into_iter().flatten().collect())
}

/// Figs 4 and 5: the whole machine's index, open loop, one line per speed.
fn speeds_figure(
    runs: &[CaseRun],
    out: &Path,
    art: u32,
    speeds: &[u32],
    fig: u32,
) -> Result<Option<Figure>, PlotError> {
    let shown: Vec<&CaseRun> = speeds
        .iter()
        .filter_map(|&v| find(runs, art, v, "none"))
        .collect();
    if shown.is_empty() {
        return Ok(None);
    }
    let lines = shown
        .iter()
        .enumerate()
        .map(|(i, r)| Line {
            label: with_rollover(format!("{} m/s", r.case.speed_m_s), r),
            colour: PALETTE[i % PALETTE.len()],
            dash: Dash::Solid,
            width: 2,
            points: r.until_rollover("index_whole"),
            rollover_s: r.summary.rollover_time_s,
        })
        .collect();
    let bands = vec![band(&reference::OPEN_LOOP_9MS_MIN_INDEX, "least at 9 m/s")];
    let panels = with_range(
        vec![index_panel(
            format!("Whole machine, {art}° articulation, left alone (paper Fig. {fig})"),
            lines,
            bands,
            &shown,
        )],
        INDEX_LIMITS,
    );
    let file = format!("fig{fig}_index_{art}deg.png");
    write(
        out,
        &file,
        &TimePlot {
            width: WIDTH,
            panel_height: 460,
            panels: panels.clone(),
        },
    )?;
    Ok(Some(Figure {
        file,
        caption: format!(
            "The whole machine's index over time at {art}° articulation for each speed, no \
             control. Each line ends at its rollover (× with its time); the dashed line is the \
             turn start; the shaded band is the paper's least index at 9 m/s.{}",
            clip_note(&panels)
        ),
    }))
}

/// Figs 8 and 10: the index of the whole machine and of each frame at 9 m/s, left alone and
/// under each controller.
fn frames_figure(
    runs: &[CaseRun],
    out: &Path,
    art: u32,
    fig: u32,
) -> Result<Option<Figure>, PlotError> {
    let shown: Vec<&CaseRun> = ["none", "pid", "fuzzy"]
        .iter()
        .filter_map(|c| find(runs, art, 9, c))
        .collect();
    if shown.is_empty() {
        return Ok(None);
    }
    let mut panels = Vec::new();
    for (channel, what) in [
        ("index_whole", "Whole machine"),
        ("index_front", "Front frame"),
        ("index_rear", "Rear frame"),
    ] {
        let lines = shown
            .iter()
            .map(|r| {
                let (label, colour, dash, width) = controller_line(r.case.control);
                Line {
                    label: with_rollover(label, r),
                    colour,
                    dash,
                    width,
                    points: r.until_rollover(channel),
                    rollover_s: r.summary.rollover_time_s,
                }
            })
            .collect();
        // The paper's numbers are the whole machine's.
        let bands = if channel == "index_whole" {
            let mut b = vec![band(
                &reference::OPEN_LOOP_9MS_MIN_INDEX,
                "least, no control",
            )];
            b.extend(reference::controlled_min_index(art).map(|r| band(&r, "least, control")));
            b
        } else {
            Vec::new()
        };
        panels.push(index_panel(
            format!("{what}, {art}° at 9 m/s (paper Fig. {fig})"),
            lines,
            bands,
            &shown,
        ));
    }
    let panels = with_range(panels, INDEX_LIMITS);
    let file = format!("fig{fig}_frames_{art}deg.png");
    write(
        out,
        &file,
        &TimePlot {
            width: WIDTH,
            panel_height: 360,
            panels: panels.clone(),
        },
    )?;
    Ok(Some(Figure {
        file,
        caption: format!(
            "The index of the whole machine and of each frame at {art}° and 9 m/s, left alone, \
             under PID (wide) and under fuzzy control (dashed, drawn over PID). Each line ends \
             at its run's rollover (× with its time); the dashed grey line is the turn start; \
             the shaded bands are the paper's least indices (whole machine).{}",
            clip_note(&panels)
        ),
    }))
}

/// Figs 9 and 11: the six cylinders' lengths under PID and under fuzzy control, with the
/// paper's inner and outer ranges.
fn cylinders_figure(
    runs: &[CaseRun],
    out: &Path,
    art: u32,
    fig: u32,
) -> Result<Option<Figure>, PlotError> {
    let mut panels = Vec::new();
    for control in ["pid", "fuzzy"] {
        let Some(r) = find(runs, art, 9, control) else {
            continue;
        };
        let lines = CylinderId::ALL
            .iter()
            .map(|id| {
                let colour = match id.kind {
                    LegKind::Rear => PALETTE[0],
                    LegKind::Front => PALETTE[1],
                    LegKind::Bogie => PALETTE[2],
                };
                // The paper's machine turns toward the uphill side, the left: its inner side.
                let (side, dash) = match id.side {
                    Side::Left => ("left, inner", Dash::Solid),
                    Side::Right => ("right, outer", Dash::Dashed),
                };
                Line {
                    label: format!("{} {side}", leg_name(id.kind)),
                    colour,
                    dash,
                    width: 2,
                    points: r
                        .until_rollover(&format!("cyl_{}_length_m", id.name()))
                        .into_iter()
                        .map(|(t, l)| (t, l * 100.0))
                        .collect(),
                    rollover_s: None,
                }
            })
            .collect();
        let bands = reference::cylinder_ranges_cm(art)
            .map(|rs| rs.iter().map(|r| band(r, "controlled")).collect())
            .unwrap_or_default();
        let mut events = turn_and_contour_events(&[r]);
        events.extend(r.summary.rollover_time_s.map(|t| Event {
            t_s: t,
            kind: EventKind::Rollover,
            label: format!("rolls over {t:.2} s"),
        }));
        panels.push(Panel {
            title: format!(
                "Cylinder lengths, {art}° at 9 m/s, {} control (paper Fig. {fig})",
                controller_line(control).0
            ),
            x_label: TIME_LABEL.into(),
            y_label: "cylinder length (cm)".into(),
            x_range: time_range(&[r]),
            y_range: AxisRange::of_data([], MARGIN, (f64::NEG_INFINITY, f64::INFINITY)),
            lines,
            bands,
            events,
            zero_line: false,
        });
    }
    if panels.is_empty() {
        return Ok(None);
    }
    let panels = with_range(panels, (f64::NEG_INFINITY, f64::INFINITY));
    let file = format!("fig{fig}_cylinders_{art}deg.png");
    write(
        out,
        &file,
        &TimePlot {
            width: WIDTH,
            panel_height: 380,
            panels,
        },
    )?;
    Ok(Some(Figure {
        file,
        caption: format!(
            "The six cylinders' lengths at {art}° and 9 m/s under PID and under fuzzy control, \
             up to the rollover (dotted red line, with its time): the left legs' (the turn's \
             inside, uphill) solid, the right legs' dashed; the shaded bands are the paper's \
             inner and outer ranges."
        ),
    }))
}

fn leg_name(kind: LegKind) -> &'static str {
    match kind {
        LegKind::Rear => "rear",
        LegKind::Front => "front",
        LegKind::Bogie => "bogie",
    }
}
