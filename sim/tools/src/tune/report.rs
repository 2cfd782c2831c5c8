//! What the ranking prints and writes: the table for a terminal, `tune.md`, `tune.csv` and the
//! JSON, each stating the objective.

use super::{Candidate, INDEX_FIGURE, INDEX_TOLERANCE, Ranking, SPEED_FIGURE, TuneError, label};
use serde_json::json;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The objective in words, one line per criterion, as the output files state it.
pub fn objective(speed_column: bool) -> [String; 3] {
    [
        "fewest rolled-over cases; a candidate with a case that did not run to the end \
         (status not ok) ranks after every candidate without"
            .to_owned(),
        format!(
            "largest least-stable-edge index: the least `{INDEX_FIGURE}` over the cases \
             (larger is better; within {INDEX_TOLERANCE} of the best of their group a tie)"
        ),
        if speed_column {
            format!(
                "least speed given up: the mean `{SPEED_FIGURE}` over the cases, each case's \
                 worst Monte-Carlo draw where there are draws (m/s)"
            )
        } else {
            format!(
                "least speed given up: absent, results.csv has no `{SPEED_FIGURE}` column \
                 (ties stay ties)"
            )
        },
    ]
}

/// Whether column `j` of the table's `n` holds a number (the least index and the speed).
fn numeric_column(n: usize) -> impl Fn(usize) -> bool {
    move |j| j + 3 == n || j + 2 == n
}

/// Beyond this magnitude a figure is shown in exponent form: `1e308` to four decimals would be
/// a column of 309 digits.
const FIXED_BELOW: f64 = 1e6;

/// A figure to the decimals the tables show, `–` where there is none; in exponent form past
/// [`FIXED_BELOW`].
fn shown(v: Option<f64>, decimals: usize) -> String {
    v.map_or_else(
        || "–".to_owned(),
        |v| {
            if v.abs() < FIXED_BELOW {
                format!("{v:.decimals$}")
            } else {
                format!("{v:.decimals$e}")
            }
        },
    )
}

/// Longest a number is written out in digits in `tune.csv`; a longer one (`1e308`, `1e-300`)
/// is written in exponent form, as exact.
const EXACT_DIGITS: usize = 24;

/// The shortest text that reads back as `v`: as Rust prints it, or in exponent form where that
/// would be longer than [`EXACT_DIGITS`].
fn exact(v: f64) -> String {
    let plain = v.to_string();
    if plain.len() <= EXACT_DIGITS {
        plain
    } else {
        format!("{v:e}")
    }
}

impl Candidate {
    /// `0/6`, or `0/6, 1 failed`.
    pub fn rollovers_text(&self) -> String {
        if self.failed > 0 {
            format!("{}/{}, {} failed", self.rollovers, self.cases, self.failed)
        } else {
            format!("{}/{}", self.rollovers, self.cases)
        }
    }
}

impl Ranking {
    /// The best candidate (there is always one: a table with no case is an error).
    pub fn best(&self) -> Option<&Candidate> {
        self.candidates.first()
    }

    /// `controller.kp=2, controller.kd=0.1`.
    pub fn label(&self, c: &Candidate) -> String {
        label(&self.by, &c.values)
    }

    fn what(&self) -> String {
        let training = if self.training_axes.is_empty() {
            "no other axis".to_owned()
        } else {
            self.training_axes.join(" × ")
        };
        format!(
            "{} candidates of {}, each over the same {} training cases ({training})",
            self.candidates.len(),
            self.by.join(" × "),
            self.cases_per_candidate
        )
    }

    /// Header and rows of the table printed and written to markdown.
    fn cells(&self) -> (Vec<String>, Vec<Vec<String>>) {
        let mut header = vec!["rank".to_owned()];
        header.extend(self.by.iter().cloned());
        header.extend(
            [
                "rollovers/cases",
                "least index",
                "speed given up m/s",
                "decided by",
            ]
            .map(str::to_owned),
        );
        let rows = self
            .candidates
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let mut row = vec![if i == 0 {
                    "1 best".to_owned()
                } else {
                    (i + 1).to_string()
                }];
                row.extend(c.values.iter().cloned());
                row.push(c.rollovers_text());
                row.push(shown(c.least_index, 4));
                row.push(shown(c.mean_speed_given_up_m_s, 3));
                row.push(c.decided_by.as_str().to_owned());
                row
            })
            .collect();
        (header, rows)
    }

    /// The ranking as a table for a terminal.
    pub fn table(&self) -> String {
        let mut s = String::new();
        if let Some(name) = &self.sweep {
            let _ = write!(s, "{name}: ");
        }
        let _ = writeln!(s, "{}", self.what());
        let _ = writeln!(
            s,
            "objective, each criterion deciding only where those above it tie:"
        );
        for (i, line) in objective(self.speed_column).iter().enumerate() {
            let _ = writeln!(s, "  {}. {line}", i + 1);
        }
        let _ = writeln!(s);
        let (header, rows) = self.cells();
        let widths: Vec<usize> = (0..header.len())
            .map(|j| {
                rows.iter()
                    .map(|r| r[j].chars().count())
                    .chain([header[j].chars().count()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let numeric = numeric_column(header.len());
        for r in std::iter::once(&header).chain(&rows) {
            let cells: Vec<String> = r
                .iter()
                .enumerate()
                .map(|(j, t)| {
                    let pad = widths[j] - t.chars().count();
                    if numeric(j) {
                        format!("{}{t}", " ".repeat(pad))
                    } else {
                        format!("{t}{}", " ".repeat(pad))
                    }
                })
                .collect();
            let _ = writeln!(s, "{}", cells.join("  ").trim_end());
        }
        if let Some(b) = self.best() {
            let _ = writeln!(s, "\nbest: {}", self.label(b));
        }
        s
    }

    /// `tune.md`: what was ranked, the objective and the table.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = match &self.sweep {
            Some(name) => writeln!(s, "# Tuning: {name}\n"),
            None => writeln!(s, "# Tuning\n"),
        };
        let _ = writeln!(s, "From `{}`: {}.\n", self.results.display(), self.what());
        let _ = writeln!(
            s,
            "The objective, each criterion deciding only where those above it tie (candidates \
             still tied keep the sweep's order):\n"
        );
        for (i, line) in objective(self.speed_column).iter().enumerate() {
            let _ = writeln!(s, "{}. {line}", i + 1);
        }
        let _ = writeln!(s);
        let (header, rows) = self.cells();
        let _ = writeln!(s, "| {} |", header.join(" | "));
        let n = header.len();
        let numeric = numeric_column(n);
        let align: Vec<&str> = (0..n)
            .map(|j| if numeric(j) { "---:" } else { "---" })
            .collect();
        let _ = writeln!(s, "|{}|", align.join("|"));
        for (i, r) in rows.iter().enumerate() {
            let mut r = r.clone();
            if i == 0 {
                r = r
                    .into_iter()
                    .map(|c| if c.is_empty() { c } else { format!("**{c}**") })
                    .collect();
            }
            let _ = writeln!(s, "| {} |", r.join(" | "));
        }
        if let Some(b) = self.best() {
            let _ = writeln!(s, "\nBest: **{}**.", self.label(b));
        }
        s
    }

    /// `tune.csv`: one row per candidate, best first; numbers printed shortest-exact ([`exact`]).
    pub fn csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut header = vec!["rank".to_owned()];
        header.extend(self.by.iter().cloned());
        header.extend(
            [
                "cases",
                "failed",
                "rollovers",
                "least_min_index_polygon",
                "mean_speed_given_up_m_s",
                "decided_by",
                "best",
            ]
            .map(str::to_owned),
        );
        // Writing into a Vec cannot fail.
        let _ = w.write_record(&header);
        let number = |v: Option<f64>| v.map(exact).unwrap_or_default();
        for (i, c) in self.candidates.iter().enumerate() {
            let mut row = vec![(i + 1).to_string()];
            row.extend(c.values.iter().cloned());
            row.extend([
                c.cases.to_string(),
                c.failed.to_string(),
                c.rollovers.to_string(),
                number(c.least_index),
                number(c.mean_speed_given_up_m_s),
                c.decided_by.as_str().to_owned(),
                (i == 0).to_string(),
            ]);
            let _ = w.write_record(&row);
        }
        String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
    }

    /// The ranking as JSON, with the files it was written to.
    pub fn to_json(&self, files: &[PathBuf]) -> serde_json::Value {
        let candidates: Vec<serde_json::Value> = self
            .candidates
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let values: serde_json::Map<String, serde_json::Value> = self
                    .by
                    .iter()
                    .zip(&c.values)
                    .map(|(n, v)| (n.clone(), json!(v)))
                    .collect();
                json!({
                    "rank": i + 1,
                    "best": i == 0,
                    "values": values,
                    "cases": c.cases,
                    "failed": c.failed,
                    "rollovers": c.rollovers,
                    "least_min_index_polygon": c.least_index,
                    "mean_speed_given_up_m_s": c.mean_speed_given_up_m_s,
                    "decided_by": c.decided_by.as_str(),
                })
            })
            .collect();
        json!({
            "results": self.results.display().to_string(),
            "sweep": self.sweep,
            "by": self.by,
            "training_axes": self.training_axes,
            "cases_per_candidate": self.cases_per_candidate,
            "objective": objective(self.speed_column),
            "speed_column": self.speed_column,
            "index_tolerance": INDEX_TOLERANCE,
            "candidates": candidates,
            "files": files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        })
    }

    /// Write `PREFIX.csv` and `PREFIX.md` (each replaced whole); the paths written.
    pub fn write_files(&self, prefix: &Path) -> Result<Vec<PathBuf>, TuneError> {
        let with = |ext: &str| {
            let mut name = prefix.as_os_str().to_owned();
            name.push(".");
            name.push(ext);
            PathBuf::from(name)
        };
        let mut files = Vec::new();
        for (path, text) in [(with("csv"), self.csv()), (with("md"), self.markdown())] {
            sim::record::write_atomically(&path, text.as_bytes()).map_err(|source| {
                TuneError::Write {
                    path: path.clone(),
                    source,
                }
            })?;
            files.push(path);
        }
        Ok(files)
    }
}
