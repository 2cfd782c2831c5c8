//! Progress while cases run: a bar with an ETA on a terminal, one line per case otherwise.

use super::Sweep;
use super::record::{CaseRecord, CaseStatus};
use crate::progress::ProgressView;

pub use crate::progress::Progress;

/// The progress view of a sweep, saying how many cases were found finished before.
pub(super) fn view(mode: Progress, total: usize, skipped: usize) -> ProgressView {
    if skipped > 0 && mode != Progress::Quiet {
        eprintln!("{skipped} cases already finished in the output folder: skipped");
    }
    ProgressView::new(mode, total, "cases")
}

/// A finished case shown.
pub(super) fn finished(view: &ProgressView, sweep: &Sweep, r: &CaseRecord) {
    view.finished(&describe(sweep, r), r.wall_s);
}

/// `case 12 speed=6.5 articulation=10: min_index 0.132, rolled over`.
pub fn describe(sweep: &Sweep, r: &CaseRecord) -> String {
    let params: Vec<String> = r
        .case
        .params
        .iter()
        .map(|(k, v)| format!("{}={v}", short_name(k)))
        .collect();
    let figure = sweep
        .map
        .as_ref()
        .map_or("min_index", |m| m.figure.as_str());
    let outcome = match r.status {
        CaseStatus::Ok => format!(
            "{figure} {}, {}",
            r.figure(figure)
                .map_or_else(|| "none".to_owned(), |v| format!("{v:.3}")),
            if r.rollover == Some(true) {
                "rolled over"
            } else {
                "no rollover"
            }
        ),
        CaseStatus::Failed => format!("FAILED: {}", r.error.as_deref().unwrap_or("diverged")),
        CaseStatus::Error => format!("ERROR: {}", r.error.as_deref().unwrap_or("")),
    };
    format!("case {} {}: {outcome}", r.case.id, params.join(" "))
}

/// The last segment of a dotted key.
fn short_name(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}
