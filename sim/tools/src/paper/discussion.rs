//! The report's closing section, where and why this model differs from the paper, written from
//! the runs: every measured value in it comes from them (or from the shipped chassis, for its
//! statics and strokes), and the sentences that depend on the outcome (which runs roll over)
//! follow it.

use super::figures::INDEX_LIMITS;
use super::reference;
use super::statics::StaticRow;
use super::{CaseRun, PLOT_STEP_S, find};
use chassis_model::{Chassis, CylinderId, LegKind};
use std::fmt::Write as _;

/// The paper's quasi-static bound on level ground, m/s (its section 3).
const PAPER_LEVEL_BOUND_M_S: f64 = 8.3;
/// A cylinder this close to a stroke end is at it, m.
const AT_END_M: f64 = 0.002;

/// `a..b` of the values, or the one value, with `digits` decimals; `None` when there are none.
fn span(values: impl IntoIterator<Item = f64>, digits: usize) -> Option<String> {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    if lo > hi {
        return None;
    }
    let (a, b) = (format!("{lo:.digits$}"), format!("{hi:.digits$}"));
    Some(if a == b { a } else { format!("{a}..{b}") })
}

pub(super) fn discussion(runs: &[CaseRun], statics: &[StaticRow]) -> String {
    let mut s = String::from("## Where and why they differ\n\n");
    open_loop(&mut s, runs, statics);
    control(&mut s, runs, statics);
    minima(&mut s, runs);
    cylinders(&mut s, runs);
    let starts = span(runs.iter().filter_map(|r| r.turn_start_s), 1).unwrap_or_default();
    let _ = writeln!(
        s,
        "- The paper's time profile (when the turn starts, how fast the waist turns) is not \
         given; ours is written in each scenario file (the turn starts at {starts} s)."
    );
    s
}

fn open_loop(s: &mut String, runs: &[CaseRun], statics: &[StaticRow]) {
    let open: Vec<&CaseRun> = runs.iter().filter(|r| r.case.control == "none").collect();
    let rolled: Vec<&&CaseRun> = open
        .iter()
        .filter(|r| r.summary.rollover_time_s.is_some())
        .collect();
    let lead = if !open.is_empty() && rolled.len() == open.len() {
        let slowest = open
            .iter()
            .min_by_key(|r| (r.case.speed_m_s, r.case.articulation_deg));
        match slowest {
            Some(r) => format!(
                "**Every open-loop case rolls over here, even {} m/s at {}°**",
                r.case.speed_m_s, r.case.articulation_deg
            ),
            None => String::new(),
        }
    } else {
        let upright: Vec<String> = open
            .iter()
            .filter(|r| r.summary.rollover_time_s.is_none())
            .map(|r| format!("{} m/s at {}°", r.case.speed_m_s, r.case.articulation_deg))
            .collect();
        format!(
            "**{} of the {} open-loop cases roll over here** (upright: {})",
            rolled.len(),
            open.len(),
            upright.join(", ")
        )
    };
    let slope = span(statics.iter().filter_map(|r| r.slope_m_s), 2).unwrap_or_default();
    let level = span(statics.iter().filter_map(|r| r.level_m_s), 2).unwrap_or_default();
    let radius = span(statics.iter().filter_map(|r| r.cm_radius_m), 1).unwrap_or_default();
    // The radius at which the chassis' own bound would be the paper's 8.3 m/s: v² ∝ r.
    let needed = span(
        statics
            .iter()
            .filter_map(|r| Some(r.cm_radius_m? * (PAPER_LEVEL_BOUND_M_S / r.level_m_s?).powi(2))),
        1,
    )
    .unwrap_or_default();
    let _ = writeln!(
        s,
        "- {lead}; the paper's machine survives up to 7 m/s at 30° and 8 m/s at 25°. The \
         difference is already in the statics, before any dynamics: this chassis' quasi-static \
         bound on the 30° slope is {slope} m/s (table above, and `chassis-sim static`), and on \
         level ground {level} m/s, against the paper's own {PAPER_LEVEL_BOUND_M_S} m/s. The \
         paper does not give the wheelbase, the CM heights, the mass split or the turning radius \
         its {PAPER_LEVEL_BOUND_M_S} m/s implies; with the assumed values of the chassis file \
         the CM turns on a radius of {radius} m at 25..30° articulation; with this chassis' \
         heights and track the paper's {PAPER_LEVEL_BOUND_M_S} m/s would need {needed} m."
    );
    for art in [30, 25] {
        let times: Vec<String> = open
            .iter()
            .filter(|r| r.case.articulation_deg == art)
            .map(|r| match r.summary.rollover_time_s {
                Some(t) => format!("{t:.2} s at {} m/s", r.case.speed_m_s),
                None => format!("none at {} m/s", r.case.speed_m_s),
            })
            .collect();
        if !times.is_empty() {
            let _ = writeln!(s, "  Rollovers left alone at {art}°: {}.", times.join(", "));
        }
    }
}

fn control(s: &mut String, runs: &[CaseRun], statics: &[StaticRow]) {
    let mut delays = Vec::new();
    let mut upright = Vec::new();
    let mut count = 0;
    for art in [25, 30] {
        for c in ["pid", "fuzzy"] {
            let Some(r) = find(runs, art, 9, c) else {
                continue;
            };
            count += 1;
            match (
                r.summary.rollover_time_s,
                find(runs, art, 9, "none").and_then(|o| o.summary.rollover_time_s),
            ) {
                (Some(t), Some(o)) => delays.push(t - o),
                (None, _) => upright.push(format!("{c} at {art}°")),
                _ => {}
            }
        }
    }
    if count == 0 {
        return;
    }
    let fastest = statics
        .iter()
        .filter_map(|r| r.slope_m_s)
        .fold(0.0, f64::max);
    let ratio = if fastest > 0.0 {
        format!(
            ", but a 9 m/s turn is {:.1} times this model's quasi-static speed on the slope or \
             more, beyond what levelling the frames by a few degrees can recover",
            9.0 / fastest
        )
    } else {
        String::new()
    };
    let pairs: Vec<String> = [25, 30]
        .iter()
        .filter_map(|&art| {
            let p = find(runs, art, 9, "pid")?.summary.rollover_time_s?;
            let f = find(runs, art, 9, "fuzzy")?.summary.rollover_time_s?;
            Some(format!("{:+.2} s at {art}°", f - p))
        })
        .collect();
    let paper = [25, 30]
        .iter()
        .filter_map(|&a| reference::controlled_min_index(a).map(|r| r.hi.to_string()))
        .collect::<Vec<_>>()
        .join(", ");
    if upright.is_empty() {
        let _ = writeln!(
            s,
            "- **Control delays the rollover, it does not prevent it.** PID and fuzzy levelling \
             keep the machine up {} s longer than open loop at 9 m/s (table above){ratio}. The \
             paper's positive minimum indices ({paper}) describe a machine within its stability \
             margin; its comparison of fuzzy against PID (2-3 % better) is not meaningful here \
             while both roll over (fuzzy's rollover against PID's: {}).",
            span(delays, 1).unwrap_or_default(),
            pairs.join(", ")
        );
    } else {
        let _ = writeln!(
            s,
            "- **Control keeps {} of the {count} controlled runs upright** ({}); the paper's \
             minimum indices under control are {paper}.",
            upright.len(),
            upright.join(", ")
        );
    }
}

fn minima(s: &mut String, runs: &[CaseRun]) {
    let ours = find(runs, 25, 9, "none").and_then(|r| r.summary.min_index);
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for r in runs {
        for channel in ["index_whole", "index_front", "index_rear"] {
            for (_, v) in r.until_rollover(channel) {
                if v.is_finite() {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
    }
    let beyond = if lo < INDEX_LIMITS.0 || hi > INDEX_LIMITS.1 {
        format!(
            " In the plotted series (every {PLOT_STEP_S} s) the indices reach {lo:.2} and {hi:.2} \
             before the rollover, as the machine goes over (d/h runs off toward ±∞ as the CM passes over the tilt axis); the figures \
             clip the index axis at {}..{} and say so where they do.",
            INDEX_LIMITS.0, INDEX_LIMITS.1
        )
    } else {
        String::new()
    };
    let _ = writeln!(
        s,
        "- **The minimum indices** are taken up to the rollover (past it the index of a machine \
         on its side describes nothing). The paper's {} at 25° and 9 m/s, a case that rolls \
         over in both models, compares with our {}.{beyond}",
        reference::OPEN_LOOP_9MS_MIN_INDEX.text,
        ours.map_or_else(|| "–".to_owned(), |v| format!("{v:.3}"))
    );
}

/// When, in run `r`, every cylinder that reaches a stroke end before the turn and stays there
/// until it has got there, and how many do.
fn held_at_ends(r: &CaseRun, chassis: &Chassis) -> Option<(usize, f64)> {
    let turn = r.turn_start_s?;
    let mut held = 0;
    let mut by = 0.0f64;
    for id in CylinderId::ALL {
        let (short, long) = chassis.mechanism(id.kind).stroke_limits();
        let points = r.until_rollover(&format!("cyl_{}_length_m", id.name()));
        let before: Vec<&(f64, f64)> = points.iter().filter(|(t, _)| *t <= turn).collect();
        for end in [short, long] {
            let at = |l: f64| (l - end).abs() <= AT_END_M;
            let Some(first) = before.iter().position(|(_, l)| at(*l)) else {
                continue;
            };
            if before[first..].iter().all(|(_, l)| at(*l)) {
                held += 1;
                by = by.max(before[first].0);
            }
        }
    }
    Some((held, by))
}

fn cylinders(s: &mut String, runs: &[CaseRun]) {
    let controlled: Vec<&CaseRun> = runs.iter().filter(|r| r.case.control != "none").collect();
    let ranges: Vec<(f64, f64)> = controlled
        .iter()
        .filter_map(|r| r.cylinder_range_cm())
        .collect();
    let Some(&(lo0, hi0)) = ranges.first() else {
        return;
    };
    let same = ranges
        .iter()
        .all(|&(lo, hi)| (lo - lo0).abs() < 0.05 && (hi - hi0).abs() < 0.05);
    let lo = ranges.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    let hi = ranges.iter().map(|r| r.1).fold(f64::NEG_INFINITY, f64::max);
    let paper = [25, 30]
        .iter()
        .filter_map(|&a| reference::cylinder_ranges_cm(a))
        .flatten()
        .collect::<Vec<_>>();
    let paper_span = span(paper.iter().flat_map(|r| [r.lo, r.hi]), 1).unwrap_or_default();
    let mut text = format!(
        "- **Cylinder lengths** under control span {lo:.1}..{hi:.1} cm{}, against the paper's \
         {paper_span} cm",
        if same && ranges.len() > 1 {
            format!(", the same in all {} controlled runs", ranges.len())
        } else {
            String::new()
        }
    );
    if let Ok(chassis) = Chassis::default_asset() {
        let strokes: Vec<String> = LegKind::ALL
            .iter()
            .map(|&k| {
                let (a, b) = chassis.mechanism(k).stroke_limits();
                let name = match k {
                    LegKind::Rear => "rear",
                    LegKind::Front => "front",
                    LegKind::Bogie => "bogie",
                };
                format!("{name} {:.1}..{:.1} cm", a * 100.0, b * 100.0)
            })
            .collect();
        let held: Vec<(usize, f64)> = controlled
            .iter()
            .filter_map(|r| held_at_ends(r, &chassis))
            .collect();
        let count = span(held.iter().map(|h| h.0 as f64), 0).unwrap_or_default();
        let by = held.iter().map(|h| h.1).fold(0.0, f64::max);
        let turn = span(controlled.iter().filter_map(|r| r.turn_start_s), 1).unwrap_or_default();
        if held.iter().any(|h| h.0 > 0) {
            let _ = write!(
                text,
                ": by {by:.1} s the controllers have driven {count} of the six cylinders to a \
                 stroke end (chassis file: {}), where they stay until the turn at {turn} s \
                 (the flat stretches of Figs 9 and 11), levelling the frames on the slope as far \
                 as the legs allow; in the turn those have no travel left in the direction that \
                 would help",
                strokes.join(", ")
            );
        } else {
            let _ = write!(text, " (strokes, chassis file: {})", strokes.join(", "));
        }
    }
    let _ = writeln!(
        s,
        "{text}. The paper's ranges depend on its mounting points and its controller's \
         authority, neither given; ours are assumed."
    );
}
