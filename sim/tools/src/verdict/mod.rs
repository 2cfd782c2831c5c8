//! A run's summary in words: what `chassis-sim run` prints.
//!
//! The verdict first (upright, rolled over and why, or failed and why), then the figures an
//! engineer reads next, each with its time and where on the machine: the least stable index and
//! its edge, the first lift-off (any, downhill, after the turn starts) by tyre, side and place,
//! the peak cylinder force against its rating, the cylinders' lengths and reserve, the
//! articulation, the speed given up in the turn, the run's speed and the files
//! written. `summary.json` keeps every figure at full precision; this is its reading.

use std::fmt::Write as _;
use std::path::PathBuf;

use chassis_model::{Chassis, Side, Tyre, WheelMount};
use sim::metrics::{LiftoffEvent, Status, Summary};
use sim::scenario::{Manoeuvre, Scenario};

/// What the summary is read against: the scenario and chassis of the run, and its files.
#[derive(Debug)]
pub struct Context<'a> {
    pub scenario: &'a Scenario,
    pub chassis: &'a Chassis,
    /// Where the scenario came from, as the user named it.
    pub source: &'a str,
    /// The files the run wrote, as the user would open them.
    pub files: Vec<PathBuf>,
}

/// The summary of one run as text, one figure a line, ending in a newline.
pub fn describe(summary: &Summary, cx: &Context<'_>) -> String {
    let s = cx.scenario;
    let mut rows = Rows::default();
    let _ = writeln!(rows.text, "{}: {}", s.name, cx.source);
    let _ = writeln!(rows.text, "{}", verdict_line(summary, s));
    stability(&mut rows, summary, cx);
    liftoffs(&mut rows, summary, s);
    cylinders(&mut rows, summary, cx.chassis);
    motion(&mut rows, summary);
    drive(&mut rows, summary);
    manoeuvre_figures(&mut rows, summary);
    run_figures(&mut rows, summary, &cx.files);
    rows.text
}

/// The text so far, a figure a line under the verdict.
#[derive(Debug, Default)]
struct Rows {
    text: String,
}

impl Rows {
    /// `  label                    value`: the labels in one column.
    fn row(&mut self, label: &str, value: String) {
        let _ = writeln!(self.text, "  {label:<24} {value}");
    }
}

/// The least stable index of the whole machine, with its tilt axis, and of the support
/// polygon, with its edge.
fn stability(rows: &mut Rows, summary: &Summary, cx: &Context<'_>) {
    let downhill = cx.scenario.terrain.uphill_side().opposite();
    if let Some(i) = summary.min_index {
        let [a, b] = cx.chassis.tilt_axis(downhill).map(|t| t.number);
        let until = summary.off_contour_time_s.map_or(String::new(), |t| {
            format!(", on the contour (until {t:.2} s)")
        });
        rows.row(
            "least stable index",
            format!(
                "{i:.3} (γ = {:.1}°) at {}, whole machine about the {a}-{b} axis{until}",
                i.atan().to_degrees(),
                time(summary.min_index_time_s),
            ),
        );
    }
    if let Some(i) = summary.min_index_polygon {
        let edge = summary
            .min_index_polygon_edge
            .as_deref()
            .map_or(String::new(), |e| format!(", edge {e}"));
        rows.row(
            "least polygon index",
            format!(
                "{i:.3} (γ = {:.1}°) at {}{edge}",
                i.atan().to_degrees(),
                time(summary.min_index_polygon_time_s)
            ),
        );
    }
}

/// The first lift-off, the first downhill and the first after the turn starts, and how long
/// each tyre was unloaded.
fn liftoffs(rows: &mut Rows, summary: &Summary, s: &Scenario) {
    let uphill = s.terrain.uphill_side();
    let downhill = uphill.opposite();
    let events = &summary.liftoff_events;
    rows.row("first lift-off", liftoff(first(events, |_| true), uphill));
    rows.row(
        "first downhill lift-off",
        liftoff(first(events, |e| tyre(e).side == downhill), uphill),
    );
    if let Manoeuvre::DriveTurn(d) = &s.manoeuvre {
        rows.row(
            "first after turn start",
            format!(
                "{} (the turn starts at {:.2} s)",
                liftoff(first(events, |e| e.time_s >= d.turn_start_s), uphill),
                d.turn_start_s
            ),
        );
    }
    let unloaded: Vec<String> = Tyre::ALL
        .iter()
        .zip(&summary.tyre_unloaded_fraction)
        .filter(|&(_, &f)| f >= 0.005)
        .map(|(t, f)| format!("tyre {} {:.0} %", t.number, 100.0 * f))
        .collect();
    if !unloaded.is_empty() {
        rows.row("time unloaded", unloaded.join(", "));
    }
}

/// The peak cylinder force against the thrust rating, and the cylinders' lengths with the
/// least stroke left.
fn cylinders(rows: &mut Rows, summary: &Summary, chassis: &Chassis) {
    if let Some(f) = summary.max_cylinder_force_n {
        let rating = chassis.ratings().max_push_n;
        let which = summary
            .max_cylinder_force_cylinder
            .as_deref()
            .map_or(String::new(), |c| format!(" ({})", c.replace('_', " ")));
        rows.row(
            "peak cylinder force",
            format!(
                "{:.1} kN{which}, {:.0} % of the {:.0} kN thrust rating",
                f / 1e3,
                100.0 * f / rating,
                rating / 1e3
            ),
        );
    }
    if let (Some(lo), Some(hi)) = (summary.min_cylinder_length_m, summary.max_cylinder_length_m) {
        let reserve = summary.min_stroke_reserve_m.map_or(String::new(), |r| {
            format!(
                ", least stroke left while driving straight {:.1} mm",
                r * 1e3
            )
        });
        rows.row(
            "cylinder lengths",
            format!("{:.1}..{:.1} cm{reserve}", lo * 100.0, hi * 100.0),
        );
    }
}

/// The largest articulation and the speed given up in the turn.
fn motion(rows: &mut Rows, summary: &Summary) {
    if let Some(a) = summary.max_abs_articulation_deg {
        rows.row("largest articulation", format!("{a:.1}°"));
    }
    if let Some(v) = summary.speed_given_up_m_s {
        rows.row(
            "speed given up",
            format!("{v:.2} m/s below the manoeuvre's speed at most, after the turn starts"),
        );
    }
}

/// What the drive and the brakes did: the least speed (below zero, the machine ran backwards),
/// a spin-out, a stall held on the brakes, a runaway past the target, the time wheels spun or slid, and a
/// park's creep.
fn drive(rows: &mut Rows, summary: &Summary) {
    if let Some(v) = summary.min_speed_m_s {
        let mut text = format!("{v:.2} m/s least");
        if let Some(over) = summary.max_overspeed_m_s.filter(|o| *o > 0.0) {
            let _ = write!(text, ", {over:.2} m/s over its target at most");
        }
        // A standing machine rocks by a few mm/s on its tyres: that is not running backwards.
        if v < -0.01 {
            text.push_str(" (below zero: it ran backwards)");
        }
        rows.row("forward speed", text);
    }
    if let Some(t) = summary.off_contour_time_s {
        rows.row(
            "off the contour",
            format!(
                "at {t:.2} s the heading was 45° off the contour: from then the polygon index \
                 is the measure, the machine tipping about whichever edge the turn loads"
            ),
        );
    }
    if let (Some(t), Some(v)) = (summary.spin_out_time_s, summary.max_sideslip_m_s) {
        rows.row(
            "spun out",
            format!("at {t:.2} s: the rear axle slid sideways, at up to {v:.1} m/s"),
        );
    }
    match (summary.stalled_time_s, summary.runaway_time_s) {
        (None, None) => {}
        (stalled, runaway) => {
            let mut parts = Vec::new();
            if let Some(t) = stalled {
                parts.push(format!("stalled at {t:.2} s, held on its brakes"));
            }
            if let Some(t) = runaway {
                parts.push(format!(
                    "ran away at {t:.2} s (faster than its target by more than 10 %)"
                ));
            }
            rows.row("drive", parts.join("; "));
        }
    }
    let spin = summary.wheel_spin_s.unwrap_or(0.0);
    let slide = summary.wheel_slide_s.unwrap_or(0.0);
    if spin > 0.0 || slide > 0.0 {
        rows.row(
            "wheels spun, slid",
            format!(
                "{spin:.2} s, {slide:.2} s (a loaded wheel off its rolling speed by over 10 %)"
            ),
        );
    }
    if let Some(c) = summary.creep_m_s {
        rows.row(
            "creep",
            if c < 0.01 {
                format!("{:.3} mm/s", c * 1e3)
            } else {
                format!("{c:.2} m/s: sliding, not held")
            },
        );
    }
}

/// What the tilt table and the steady circle measure, where the manoeuvre is one of them.
fn manoeuvre_figures(rows: &mut Rows, summary: &Summary) {
    if let Some(d) = summary.tilt_liftoff_deg {
        rows.row("tilt table lift-off", format!("{d:.2}°"));
    }
    if let Some(d) = summary.tilt_tip_deg {
        rows.row("tilt table tip", format!("{d:.2}°"));
    }
    if let Some(v) = summary.circle_liftoff_speed_m_s {
        rows.row("circle lift-off speed", format!("{v:.2} m/s"));
    }
}

/// How fast the run went and the files it wrote (none: a run kept in memory).
fn run_figures(rows: &mut Rows, summary: &Summary, files: &[PathBuf]) {
    if let (Some(rt), Some(sps)) = (summary.realtime_factor, summary.steps_per_s) {
        rows.row(
            "speed",
            format!(
                "{rt:.1}× real time ({sps:.0} steps/s, {} steps)",
                summary.steps
            ),
        );
    }
    if !files.is_empty() {
        let files: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
        rows.row("files", files.join(", "));
    }
}

/// The first line: the run's outcome and its cause.
fn verdict_line(summary: &Summary, s: &Scenario) -> String {
    if summary.status == Status::Failed {
        return format!(
            "FAILED: {}",
            summary
                .failure
                .as_deref()
                .unwrap_or("the run did not finish")
        );
    }
    match (summary.rollover, summary.rollover_time_s) {
        (true, Some(t)) => {
            let cause = summary.rollover_cause.as_deref().unwrap_or_default();
            let why = match cause.split_once(':') {
                Some(("roll_limit", frame)) => format!(
                    "the {} rolled past {:.0}° from the slope",
                    frame.replace('_', " "),
                    s.rollover.roll_limit_deg
                ),
                Some(("body_contact", body)) => {
                    format!("the {} touched the ground", body.replace('_', " "))
                }
                _ => cause.to_string(),
            };
            format!("ROLLED OVER at {t:.2} s: {why}")
        }
        _ => format!(
            "UPRIGHT: no rollover in {:.2} s",
            s.manoeuvre.duration_s(&s.terrain)
        ),
    }
}

fn time(t: Option<f64>) -> String {
    t.map_or_else(|| "-".to_string(), |t| format!("{t:.2} s"))
}

fn tyre(e: &LiftoffEvent) -> Tyre {
    Tyre::ALL[usize::from(e.tyre.clamp(1, 6) - 1)]
}

/// The earliest lift-off that `keep` keeps (events are confirmed in step order, not onset order).
fn first(events: &[LiftoffEvent], keep: impl Fn(&LiftoffEvent) -> bool) -> Option<&LiftoffEvent> {
    events
        .iter()
        .filter(|e| keep(e))
        .min_by(|a, b| a.time_s.total_cmp(&b.time_s))
}

/// `tyre 1 (left front, uphill) at 0.35 s`, or `none`.
fn liftoff(e: Option<&LiftoffEvent>, uphill: Side) -> String {
    let Some(e) = e else {
        return "none".to_string();
    };
    let t = tyre(e);
    let place = match t.mount {
        WheelMount::BogieFront => "front",
        WheelMount::BogieRear => "middle",
        WheelMount::RearLeg => "rear",
    };
    let slope = if t.side == uphill {
        "uphill"
    } else {
        "downhill"
    };
    format!(
        "tyre {} ({} {place}, {slope}) at {:.2} s",
        t.number,
        t.side.name(),
        e.time_s
    )
}

#[cfg(test)]
mod tests;
