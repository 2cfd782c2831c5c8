//! The paper comparison's markdown: the paper's numbers beside this model's, the figures, and
//! what the differences mean. Every measured value in the text is taken from the runs (or from
//! the shipped chassis, for its statics and strokes) when the report is written.

use super::discussion::discussion;
use super::reference;
use super::statics::{StaticRow, statics};
use super::{CaseRun, Figure, Reading, find};
use std::fmt::Write as _;

fn f3(v: Option<f64>) -> String {
    v.map_or_else(|| "–".to_owned(), |v| format!("{v:.3}"))
}

fn rolled(r: &CaseRun) -> String {
    match r.summary.rollover_time_s {
        Some(t) => format!("rolls over at {t:.2} s"),
        None => "stays upright".to_owned(),
    }
}

/// One reading's cell: the outcome, the least-stable edge, the speed given up and the cylinders'
/// length range.
fn reading_cell(s: &sim::metrics::Summary) -> String {
    let cm = |v: Option<f64>| v.map_or_else(|| "–".to_owned(), |v| format!("{:.1}", v * 100.0));
    let outcome = match s.rollover_time_s {
        Some(t) => format!("rolls over at {t:.2} s"),
        None => "stays upright".to_owned(),
    };
    format!(
        "{outcome}; least edge index {}; speed given up {} m/s; cylinders {}..{} cm",
        f3(s.min_index_polygon),
        s.speed_given_up_m_s
            .map_or_else(|| "–".to_owned(), |v| format!("{v:.2}")),
        cm(s.min_cylinder_length_m),
        cm(s.max_cylinder_length_m)
    )
}

/// The paper's 9 m/s cases in both readings of its speeds, the open loop and the anti-rollover
/// structure with each law.
fn both_readings(w: &mut String, readings: &[(Reading, sim::metrics::Summary)]) {
    let _ = writeln!(
        w,
        "## Both readings of the paper's speeds\n\n\
         The paper's speeds cannot be this machine's in m/s (its quasi-static bound on the slope \
         is under 3 m/s, below); read as km/h they are speeds it can take. Each 9 m/s case is \
         run as printed and read as km/h (2.5 m/s), left alone and under the anti-rollover \
         structure (`scenarios/paper/*_structure_*.toml`: levelling with a stroke reserve, the \
         weakest edges, turn anticipation and speed limiting, as tuned in `docs/control`). The \
         least edge index is the loaded support polygon's, before any rollover. Where the \
         structure keeps the machine upright it does so by slowing it for the turn: the speed \
         given up is the largest shortfall below the manoeuvre's speed after the turn starts.\n"
    );
    let _ = writeln!(
        w,
        "| case | paper | as printed: 9 m/s | read as km/h: 2.5 m/s |\n|---|---|---|---|"
    );
    let cell = |art: u32, kmh: bool, law: &str| {
        readings
            .iter()
            .find(|(r, _)| r.articulation_deg == art && r.kmh == kmh && r.law == law)
            .map(|(_, s)| reading_cell(s))
    };
    for art in [30, 25] {
        for law in ["none", "pid", "fuzzy"] {
            let Some(kmh) = cell(art, true, law) else {
                continue;
            };
            let (what, paper, printed) = if law == "none" {
                let paper = if art == 30 {
                    "rolls over"
                } else {
                    "rolls over, min index ≈ −0.2"
                };
                // The open loop as printed is the first table's.
                ("open loop".to_owned(), paper.to_owned(), None)
            } else {
                let name = if law == "pid" { "PID" } else { "fuzzy" };
                let paper_min = reference::controlled_min_index(art).map_or("–", |r| r.said);
                (
                    format!("structure, {name} law"),
                    format!("{name} control stays upright, min index {paper_min}"),
                    cell(art, false, law),
                )
            };
            let printed = printed.unwrap_or_else(|| "see the table above".to_owned());
            let _ = writeln!(w, "| {art}°, {what} | {paper} | {printed} | {kmh} |");
        }
    }
    w.push('\n');
}

/// The report: the introduction, the numbers side by side, both readings of the paper's
/// speeds, the figures, and where and why this model differs.
pub(super) fn markdown(
    runs: &[CaseRun],
    readings: &[(Reading, sim::metrics::Summary)],
    figures: &[Figure],
) -> String {
    let statics = statics();
    let mut m = String::new();
    introduction(&mut m, runs);
    side_by_side(&mut m, runs, &statics);
    both_readings(&mut m, readings);
    figure_list(&mut m, figures);
    m.push_str(&discussion(runs, &statics));
    m
}

/// The scenarios' values, sorted and each once: `30` or `25 or 30`.
fn either(mut v: Vec<f64>) -> String {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(" or ")
}

/// The title and where the numbers come from, with the scenarios' own slope and turn, so the
/// text follows the files.
fn introduction(w: &mut String, runs: &[CaseRun]) {
    let slope = either(runs.iter().map(|r| r.slope_deg).collect());
    let rate = either(
        runs.iter()
            .filter_map(|r| r.articulation_rate_deg_s)
            .collect(),
    );
    let start = either(runs.iter().filter_map(|r| r.turn_start_s).collect());
    let _ = writeln!(
        w,
        "# The paper's manoeuvres in this model\n\n\
         Generated by `chassis-sim report paper --out docs/paper` from `scenarios/paper/` (the \
         shipped chassis `assets/chassis/forest_6wl.toml`, full load, a {slope}° slope rising \
         to the left, the waist ramped at {rate}°/s from t = {start} s toward the uphill side). \
         The paper's numbers come from its Adams/Simulink model (Cheng, Wang, Liu and Huang); \
         ours from this Rapier model of the same machine, with the values the paper leaves out \
         assumed as the chassis file documents. Do not edit by hand: run the command again.\n"
    );
}

/// The table of the paper's numbers beside this model's: the open loop, the controlled runs,
/// the cylinder lengths and the quasi-static bounds.
fn side_by_side(w: &mut String, runs: &[CaseRun], statics: &[StaticRow]) {
    let _ = writeln!(w, "## The numbers side by side\n");
    let _ = writeln!(w, "| case | paper | this model |\n|---|---|---|");
    open_loop_rows(w, runs);
    controlled_rows(w, runs);
    cylinder_row(w, runs);
    statics_rows(w, statics);
}

/// Each open-loop case: the paper's outcome, ours and the least indices.
fn open_loop_rows(w: &mut String, runs: &[CaseRun]) {
    for art in [30, 25] {
        let speeds: &[u32] = if art == 30 { &[5, 6, 7, 8, 9] } else { &[8, 9] };
        for &v in speeds {
            let Some(r) = find(runs, art, v, "none") else {
                continue;
            };
            let paper = match (art, v) {
                (30, 5..=7) => "stable",
                (30, 8) => "critical",
                (30, _) => "rolls over",
                (25, 8) => "stable",
                _ => "rolls over, min index ≈ −0.2 (Fig. 5's text)",
            };
            let _ = writeln!(
                w,
                "| {art}°, {v} m/s, open loop | {paper} | {}; min index {} (front {}, rear {}) |",
                rolled(r),
                f3(r.summary.min_index),
                f3(r.summary.min_index_front),
                f3(r.summary.min_index_rear)
            );
        }
    }
}

/// Each 9 m/s case under PID and fuzzy control: the outcome, how much later than the open
/// loop it rolls over, the least index.
fn controlled_rows(w: &mut String, runs: &[CaseRun]) {
    for art in [25, 30] {
        let paper_min = reference::controlled_min_index(art).map_or("–", |r| r.said);
        for control in ["pid", "fuzzy"] {
            let Some(r) = find(runs, art, 9, control) else {
                continue;
            };
            let delay = find(runs, art, 9, "none")
                .and_then(|o| Some(r.summary.rollover_time_s? - o.summary.rollover_time_s?))
                .map_or_else(String::new, |d| format!(", {d:.1} s later than open loop"));
            let _ = writeln!(
                w,
                "| {art}°, 9 m/s, {} | stays upright, min index {paper_min} | {}{delay}; min index {} |",
                if control == "pid" { "PID" } else { "fuzzy" },
                rolled(r),
                f3(r.summary.min_index)
            );
        }
    }
}

/// The cylinders' length ranges under control, the paper's and ours.
fn cylinder_row(w: &mut String, runs: &[CaseRun]) {
    let ranges: Vec<String> = ["pid", "fuzzy"]
        .iter()
        .flat_map(|c| [25, 30].map(|a| (a, *c)))
        .filter_map(|(a, c)| {
            let r = find(runs, a, 9, c)?;
            let (lo, hi) = r.cylinder_range_cm()?;
            Some(format!("{a}° {c}: {lo:.1}..{hi:.1}"))
        })
        .collect();
    let paper_ranges: Vec<String> = [25, 30]
        .iter()
        .filter_map(|&a| {
            let [inner, outer] = reference::cylinder_ranges_cm(a)?;
            Some(format!("{a}°: {}, {}", inner.said, outer.said))
        })
        .collect();
    let _ = writeln!(
        w,
        "| cylinder lengths under control, cm | {} | {} (up to the rollover) |",
        paper_ranges.join("; "),
        ranges.join("; ")
    );
}

/// The quasi-static bounds, on level ground (the paper's) and with the slope's gravity.
fn statics_rows(w: &mut String, statics: &[StaticRow]) {
    let at_angle = |speed: fn(&StaticRow) -> Option<f64>| -> Vec<String> {
        statics
            .iter()
            .filter_map(|r| {
                Some(format!(
                    "{:.2} m/s at {:.0}°",
                    speed(r)?,
                    r.articulation_deg
                ))
            })
            .collect()
    };
    let level = at_angle(|r| r.level_m_s);
    let slope = at_angle(|r| r.slope_m_s);
    let _ = writeln!(
        w,
        "| quasi-static bound m·v²/r·h = m·g·l, level ground | 8.3 m/s | {} |\n\
         | the same with the 30° slope's gravity, least over the support polygon | – | {} |\n",
        level.join(", "),
        slope.join(", ")
    );
}

/// Each figure with its caption and a link to its SVG.
fn figure_list(w: &mut String, figures: &[Figure]) {
    let _ = writeln!(
        w,
        "## Figures\n\nEach figure is written twice, as the PNG shown here and as an SVG beside \
         it (the same name, `.svg`: scalable, for print).\n"
    );
    for f in figures {
        let svg = crate::plot::svg_beside(std::path::Path::new(&f.file));
        let _ = writeln!(
            w,
            "![{}]({})\n\n{} ([SVG]({}))\n",
            f.file,
            f.file,
            f.caption,
            svg.display()
        );
    }
}
