//! Progress while cases run: a bar with an ETA on a terminal, one line per case otherwise.

use super::Sweep;
use super::record::{CaseRecord, CaseStatus};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::Instant;

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// A bar with an ETA on a terminal, plain lines otherwise.
    Auto,
    /// One plain line per finished case, on standard error.
    Lines,
    /// Nothing.
    Quiet,
}

/// The progress shown while cases run.
pub(super) struct ProgressView {
    bar: Option<indicatif::ProgressBar>,
    lines: bool,
    total: usize,
    started: Instant,
    finished: Mutex<usize>,
}

impl ProgressView {
    pub(super) fn new(mode: Progress, total: usize, skipped: usize) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = (mode == Progress::Auto && terminal).then(|| {
            let bar = indicatif::ProgressBar::new(total as u64);
            let style = indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} cases  {elapsed} elapsed, ETA {eta}  {msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
            bar.set_style(style);
            bar
        });
        let lines = mode == Progress::Lines || (mode == Progress::Auto && !terminal);
        if skipped > 0 && mode != Progress::Quiet {
            eprintln!("{skipped} cases already finished in the output folder: skipped");
        }
        Self {
            bar,
            lines,
            total,
            started: Instant::now(),
            finished: Mutex::new(0),
        }
    }

    pub(super) fn finished(&self, sweep: &Sweep, r: &CaseRecord) {
        let mut n = self
            .finished
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        *n += 1;
        let what = describe(sweep, r);
        if let Some(bar) = &self.bar {
            bar.set_message(what);
            bar.inc(1);
        } else if self.lines {
            let elapsed = self.started.elapsed().as_secs_f64();
            let eta = elapsed / *n as f64 * (self.total - *n) as f64;
            eprintln!(
                "[{:>w$}/{}] {what}  ({:.1} s; ETA {})",
                *n,
                self.total,
                r.wall_s,
                clock(eta),
                w = self.total.to_string().len()
            );
        }
    }

    pub(super) fn done(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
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

fn clock(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, s / 60 % 60)
    } else {
        format!("{}m{:02}s", s / 60, s % 60)
    }
}
