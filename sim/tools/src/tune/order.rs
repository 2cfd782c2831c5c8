//! The candidates: the rows grouped by the values of the `--by` axes, each checked to have the
//! first one's training cases, summarised and ordered by the objective.

use super::read::Row;
use super::{Candidate, Decided, INDEX_TOLERANCE, TuneError, label};
use std::collections::HashMap;
use std::path::Path;

/// The rows grouped into candidates (in the order they first appear), each checked to have the
/// first candidate's training cases.
pub(super) fn candidates(
    path: &Path,
    by: &[String],
    training_axes: &[String],
    sampled: bool,
    rows: &[Row],
) -> Result<Vec<Candidate>, TuneError> {
    let mut groups: Vec<(&[String], Vec<&Row>)> = Vec::new();
    let mut seen: HashMap<&[String], usize> = HashMap::new();
    for r in rows {
        let i = *seen.entry(&r.candidate).or_insert_with(|| {
            groups.push((&r.candidate, Vec::new()));
            groups.len() - 1
        });
        groups[i].1.push(r);
    }
    let Some((first, first_rows)) = groups.first() else {
        return Err(TuneError::NoCandidates {
            path: path.to_path_buf(),
        });
    };
    let mut case_names = training_axes.to_vec();
    if sampled {
        case_names.push("sample".into());
    }
    let sorted_cases = |rows: &[&Row]| {
        let mut cases: Vec<Vec<String>> = rows.iter().map(|r| r.case.clone()).collect();
        cases.sort();
        cases
    };
    let reference = sorted_cases(first_rows);
    let mut out = Vec::with_capacity(groups.len());
    for (order, (values, group)) in groups.iter().enumerate() {
        let describe = |v: &[String]| label(by, v);
        if group.len() != first_rows.len() {
            return Err(TuneError::UnequalCases {
                path: path.to_path_buf(),
                candidate: describe(values),
                cases: group.len(),
                reference: describe(first),
                expected: first_rows.len(),
            });
        }
        let cases = sorted_cases(group);
        if let Some(twice) = cases.windows(2).find(|w| w[0] == w[1]) {
            return Err(TuneError::Malformed {
                path: path.to_path_buf(),
                message: format!(
                    "candidate {} has training case {} twice",
                    describe(values),
                    label(&case_names, &twice[0])
                ),
            });
        }
        if let Some((theirs, ours)) = reference.iter().zip(&cases).find(|(a, b)| a != b) {
            // Both sorted, the first difference is the smaller case of the two, which the
            // other candidate lacks.
            let (lacking, having, case) = if theirs < ours {
                (values, first, theirs)
            } else {
                (first, values, ours)
            };
            return Err(TuneError::DifferentCases {
                path: path.to_path_buf(),
                candidate: describe(lacking),
                reference: describe(having),
                case: label(&case_names, case),
            });
        }
        out.push(summarise(values, order, group, sampled));
    }
    Ok(out)
}

fn summarise(values: &[String], order: usize, rows: &[&Row], sampled: bool) -> Candidate {
    let ran: Vec<&&Row> = rows.iter().filter(|r| r.ok).collect();
    let least_index = ran
        .iter()
        .filter_map(|r| r.index)
        .min_by(|a, b| a.total_cmp(b));
    let speeds = worst_draw_speeds(&ran, sampled);
    Candidate {
        values: values.to_vec(),
        order,
        cases: rows.len(),
        failed: rows.len() - ran.len(),
        rollovers: ran.iter().filter(|r| r.rollover).count(),
        least_index,
        mean_speed_given_up_m_s: mean(&speeds),
        decided_by: Decided::Top,
    }
}

/// The speed given up per training case: with Monte-Carlo draws, each case's largest over its
/// draws (the worst draw, the sample being the last of a case's values), in the cases' first
/// order.
fn worst_draw_speeds(ran: &[&&Row], sampled: bool) -> Vec<f64> {
    if !sampled {
        return ran.iter().filter_map(|r| r.speed).collect();
    }
    let mut worst: Vec<(&[String], f64)> = Vec::new();
    for r in ran {
        let (Some(speed), Some((_, case))) = (r.speed, r.case.split_last()) else {
            continue;
        };
        match worst.iter_mut().find(|(c, _)| *c == case) {
            Some((_, w)) => *w = w.max(speed),
            None => worst.push((case, speed)),
        }
    }
    worst.into_iter().map(|(_, w)| w).collect()
}

/// Sort best first by the objective and say what decided each place. The tolerance is applied
/// by numbering groups of near-equal indices first, so every sort is by a total order.
pub(super) fn order(candidates: &mut Vec<Candidate>) {
    use std::cmp::Ordering;
    // Larger first, none last.
    let larger = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(x), Some(y)) => y.total_cmp(&x),
        (a, b) => b.is_some().cmp(&a.is_some()),
    };
    // Smaller first, none last.
    let smaller = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(x), Some(y)) => x.total_cmp(&y),
        (a, b) => b.is_some().cmp(&a.is_some()),
    };
    candidates.sort_by(|a, b| {
        (a.failed, a.rollovers)
            .cmp(&(b.failed, b.rollovers))
            .then(larger(a.least_index, b.least_index))
            .then(a.order.cmp(&b.order))
    });
    let groups = index_groups(candidates);
    let mut keyed: Vec<(usize, Candidate)> = groups.into_iter().zip(candidates.drain(..)).collect();
    keyed.sort_by(|(ga, a), (gb, b)| {
        ga.cmp(gb)
            .then(smaller(
                a.mean_speed_given_up_m_s,
                b.mean_speed_given_up_m_s,
            ))
            .then(a.order.cmp(&b.order))
    });
    let mut above: Option<(usize, &Candidate)> = None;
    let mut decided = Vec::with_capacity(keyed.len());
    for (g, c) in &keyed {
        decided.push(match above {
            None => Decided::Top,
            Some((_, a)) if a.failed != c.failed => Decided::FailedCases,
            Some((_, a)) if a.rollovers != c.rollovers => Decided::Rollovers,
            Some((ga, _)) if ga != *g => Decided::LeastIndex,
            Some((_, a))
                if smaller(a.mean_speed_given_up_m_s, c.mean_speed_given_up_m_s)
                    != Ordering::Equal =>
            {
                Decided::SpeedGivenUp
            }
            Some(_) => Decided::Order,
        });
        above = Some((*g, c));
    }
    candidates.extend(keyed.into_iter().zip(decided).map(|((_, mut c), d)| {
        c.decided_by = d;
        c
    }));
}

/// For candidates sorted by failed cases, rollovers and least index (largest first), the number
/// of each one's group: the same failed cases and rollovers, and an index within
/// [`INDEX_TOLERANCE`] of the group's first (no index: a group of its own kind).
fn index_groups(sorted: &[Candidate]) -> Vec<usize> {
    let mut groups = Vec::with_capacity(sorted.len());
    let mut first: Option<&Candidate> = None;
    for c in sorted {
        let joins = first.is_some_and(|f| {
            (f.failed, f.rollovers) == (c.failed, c.rollovers)
                && match (f.least_index, c.least_index) {
                    (Some(top), Some(x)) => top - x <= INDEX_TOLERANCE,
                    (None, None) => true,
                    _ => false,
                }
        });
        if !joins {
            first = Some(c);
        }
        groups.push(groups.last().map_or(0, |g| g + usize::from(!joins)));
    }
    groups
}

/// The mean, `None` of nothing. Where the sum overflows (figures near the largest float) each
/// value is divided first, so finite figures give a finite mean.
fn mean(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let n = values.len() as f64;
    let sum: f64 = values.iter().sum();
    Some(if sum.is_finite() {
        sum / n
    } else {
        values.iter().map(|v| v / n).sum()
    })
}
