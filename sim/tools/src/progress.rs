//! Progress while a batch runs (sweep cases, checked scenarios, the paper's cases): a bar with an
//! ETA on a terminal, one line per finished item otherwise (a batch job's log).

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::Instant;

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// A bar with an ETA on a terminal, plain lines otherwise.
    Auto,
    /// One plain line per finished item, on standard error.
    Lines,
    /// Nothing.
    Quiet,
}

/// The progress shown while items run, on standard error.
#[derive(Debug)]
pub struct ProgressView {
    bar: Option<indicatif::ProgressBar>,
    lines: bool,
    total: usize,
    started: Instant,
    finished: Mutex<usize>,
}

impl ProgressView {
    /// `total` items to come, counted as `unit` (`cases`, `scenarios`) on the bar.
    pub fn new(mode: Progress, total: usize, unit: &str) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = (mode == Progress::Auto && terminal).then(|| {
            let bar = indicatif::ProgressBar::new(total as u64);
            let style = indicatif::ProgressStyle::with_template(&format!(
                "{{bar:40}} {{pos}}/{{len}} {unit}  {{elapsed}} elapsed, ETA {{eta}}  {{msg}}"
            ))
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
            bar.set_style(style);
            bar
        });
        let lines = mode == Progress::Lines || (mode == Progress::Auto && !terminal);
        Self {
            bar,
            lines,
            total,
            started: Instant::now(),
            finished: Mutex::new(0),
        }
    }

    /// One item finished: `what` it showed, in `wall_s` seconds.
    pub fn finished(&self, what: &str, wall_s: f64) {
        let mut n = self
            .finished
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        *n += 1;
        if let Some(bar) = &self.bar {
            bar.set_message(what.to_string());
            bar.inc(1);
        } else if self.lines {
            let elapsed = self.started.elapsed().as_secs_f64();
            let eta = elapsed / *n as f64 * (self.total.saturating_sub(*n)) as f64;
            eprintln!(
                "[{:>w$}/{}] {what}  ({wall_s:.1} s; ETA {})",
                *n,
                self.total,
                clock(eta),
                w = self.total.to_string().len()
            );
        }
    }

    /// Every item finished: the bar cleared.
    pub fn done(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

fn clock(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, s / 60 % 60)
    } else {
        format!("{}m{:02}s", s / 60, s % 60)
    }
}
