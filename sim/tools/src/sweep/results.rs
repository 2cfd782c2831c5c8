//! The sweep's result files, made from the case records alone: `results.csv` (its format in
//! [`super::table`]), `summary.md` and `map.png`.

use super::map::{self, Cell, Facet, Grid};
use super::record::{CaseRecord, CaseStatus};
use super::table::{RESULTS_FILE, results_csv};
use super::{Sweep, SweepRunError};
use sim::record::write_atomically;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The markdown summary.
pub const SUMMARY_FILE: &str = "summary.md";
/// The heat map.
pub const MAP_FILE: &str = "map.png";

/// `summary.md`: what was swept, how many cases finished, the figure over the map's axes per
/// facet with rollovers marked, the critical boundary along x for each y, and the failures.
pub fn summary_markdown(
    sweep: &Sweep,
    records: &BTreeMap<usize, CaseRecord>,
    case_count: usize,
    map_file: Option<&str>,
) -> String {
    let mut s = String::new();
    what_was_swept(&mut s, sweep);
    monte_carlo_draws(&mut s, sweep);
    case_counts(&mut s, records, case_count);
    not_finished(&mut s, records, case_count);
    if let Some(grid) = Grid::of(sweep, records) {
        let mc = sweep.monte_carlo.is_some();
        figure_legend(&mut s, &grid, map_file, mc);
        for facet in &grid.facets {
            figure_table(&mut s, &grid, facet, mc);
            critical_boundary(&mut s, &grid, facet);
        }
    }
    broken_cases(&mut s, records);
    s
}

/// The title, the description, the base scenario, the overrides of every case and the axes.
fn what_was_swept(s: &mut String, sweep: &Sweep) {
    let _ = writeln!(s, "# Sweep: {}\n", sweep.name);
    if let Some(d) = &sweep.description {
        let _ = writeln!(s, "{d}\n");
    }
    let _ = writeln!(s, "Base scenario: `{}`.", sweep.base_as_written);
    for o in &sweep.set_as_written {
        let _ = writeln!(s, "Every case: `--set {o}`.");
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "| axis | values |\n|---|---|");
    for a in &sweep.axes {
        let _ = writeln!(s, "| `{}` | {} |", a.key, a.labels.join(", "));
    }
}

/// The Monte-Carlo block, if there is one: the samples, the seed and each draw.
fn monte_carlo_draws(s: &mut String, sweep: &Sweep) {
    let Some(m) = &sweep.monte_carlo else {
        return;
    };
    let _ = writeln!(
        s,
        "\nMonte-Carlo: {} samples per grid point, seed {}, the same draws at every point:",
        m.samples, m.seed
    );
    for (k, d) in &m.vary {
        let _ = writeln!(
            s,
            "- `{k}`: {}",
            serde_json::to_string(d).unwrap_or_default()
        );
    }
}

/// How many cases finished, and how.
fn case_counts(s: &mut String, records: &BTreeMap<usize, CaseRecord>, case_count: usize) {
    let count = |st: CaseStatus| records.values().filter(|r| r.status == st).count();
    let rolled = records
        .values()
        .filter(|r| r.rollover == Some(true))
        .count();
    let _ = writeln!(
        s,
        "\n**{} of {case_count} cases finished**: {} ran to the end ({rolled} of them rolled over), \
         {} diverged, {} could not be run.\n",
        records.len(),
        count(CaseStatus::Ok),
        count(CaseStatus::Failed),
        count(CaseStatus::Error),
    );
}

/// The first 20 cases not finished yet, if any.
fn not_finished(s: &mut String, records: &BTreeMap<usize, CaseRecord>, case_count: usize) {
    if records.len() >= case_count {
        return;
    }
    let missing: Vec<String> = (0..case_count)
        .filter(|id| !records.contains_key(id))
        .take(20)
        .map(|id| id.to_string())
        .collect();
    let _ = writeln!(
        s,
        "Not finished (first {}): {}.\n",
        missing.len(),
        missing.join(", ")
    );
}

/// The map's picture (where it was drawn) and what the tables' cells say.
fn figure_legend(s: &mut String, grid: &Grid, map_file: Option<&str>, mc: bool) {
    if let Some(f) = map_file {
        let _ = writeln!(
            s,
            "![{} over {} and {}]({f})\n",
            grid.figure, grid.x_name, grid.y_name
        );
    }
    let _ = writeln!(
        s,
        "`{}` {}over `{}` (columns) and `{}` (rows). **R**: rolled over{}; \
         `!`: diverged or could not run; `.`: not run yet.\n",
        grid.figure,
        if mc { "(mean over the samples) " } else { "" },
        grid.x_name,
        grid.y_name,
        if mc { " (share of samples)" } else { "" },
    );
}

/// One facet's table of the figure: x along the columns, y down the rows.
fn figure_table(s: &mut String, grid: &Grid, facet: &Facet, mc: bool) {
    if !facet.label.is_empty() {
        let _ = writeln!(s, "### {}\n", facet.label);
    }
    let _ = write!(s, "| {} \\ {} |", grid.y_name, grid.x_name);
    for x in &grid.x_labels {
        let _ = write!(s, " {x} |");
    }
    let _ = write!(s, "\n|---|");
    for _ in &grid.x_labels {
        let _ = write!(s, "---:|");
    }
    let _ = writeln!(s);
    for (iy, row) in facet.cells.iter().enumerate() {
        let _ = write!(s, "| {} |", grid.y_labels[iy]);
        for c in row {
            let _ = write!(s, " {} |", cell_text(c, mc));
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s);
}

/// One facet's critical x for each y: where the figure first falls to the critical value, and
/// the first x that rolled over.
fn critical_boundary(s: &mut String, grid: &Grid, facet: &Facet) {
    let _ = writeln!(
        s,
        "Critical `{}` for each `{}`: where `{}` first falls to {} or below (linear \
         between grid points), and the first `{}` that rolled over:\n",
        grid.x_name, grid.y_name, grid.figure, grid.critical, grid.x_name
    );
    for (iy, row) in facet.cells.iter().enumerate() {
        let crossing = crossing(&grid.xs, row, grid.critical)
            .map_or_else(|| "not reached".to_owned(), |x| format!("{x:.3}"));
        let first_roll = row
            .iter()
            .position(|c| c.rolled > 0)
            .map_or_else(|| "none".to_owned(), |i| grid.x_labels[i].clone());
        let _ = writeln!(
            s,
            "- {} = {}: {crossing}; first rollover at {first_roll}",
            grid.y_name, grid.y_labels[iy]
        );
    }
    let _ = writeln!(s);
}

/// The cases that diverged or could not run, each with its parameters and why.
fn broken_cases(s: &mut String, records: &BTreeMap<usize, CaseRecord>) {
    let broken: Vec<&CaseRecord> = records
        .values()
        .filter(|r| r.status != CaseStatus::Ok)
        .collect();
    if broken.is_empty() {
        return;
    }
    let _ = writeln!(s, "## Cases that did not run to the end\n");
    for r in broken {
        let params: Vec<String> = r
            .case
            .params
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        let _ = writeln!(
            s,
            "- case {} ({}): {}: {}",
            r.case.id,
            params.join(", "),
            r.status.as_str(),
            r.error.as_deref().unwrap_or("").replace('\n', "; ")
        );
    }
}

fn cell_text(c: &Cell, mc: bool) -> String {
    if c.finished == 0 {
        return ".".into();
    }
    let mut t = c
        .value
        .map_or_else(|| "–".to_owned(), |v| format!("{v:.3}"));
    if c.rolled > 0 {
        if mc {
            let _ = write!(t, " R{:.0}%", 100.0 * c.rolled as f64 / c.finished as f64);
        } else {
            t.push_str(" R");
        }
    }
    if c.broken > 0 {
        t.push_str(" !");
    }
    t
}

/// The first x at which the row's value falls to `level` or below, interpolated linearly
/// between the grid points around it; the first x itself if the row starts there.
pub(crate) fn crossing(xs: &[f64], row: &[Cell], level: f64) -> Option<f64> {
    let mut prev: Option<(f64, f64)> = None;
    for (x, c) in xs.iter().zip(row) {
        let Some(v) = c.value else {
            prev = None;
            continue;
        };
        if v <= level {
            return Some(match prev {
                Some((px, pv)) => px + (pv - level) / (pv - v) * (x - px),
                None => *x,
            });
        }
        prev = Some((*x, v));
    }
    None
}

/// Write `results.csv`, `summary.md`, `map.png` and `map.svg` from the records.
pub fn write_outputs(
    dir: &Path,
    sweep: &Sweep,
    records: &BTreeMap<usize, CaseRecord>,
    font: Option<&Path>,
) -> Result<(Vec<PathBuf>, Option<String>), SweepRunError> {
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        write_atomically(&path, bytes)
            .map(|()| path.clone())
            .map_err(|source| SweepRunError::Write { path, source })
    };
    let mut files = vec![write(RESULTS_FILE, results_csv(sweep, records).as_bytes())?];
    let map_path = dir.join(MAP_FILE);
    let (drawn, note) = match map::draw(sweep, records, font, &map_path) {
        Ok(true) => (true, None),
        Ok(false) => (false, Some("no two numeric axes to map".to_owned())),
        Err(why) => (false, Some(why.with_causes())),
    };
    let md = summary_markdown(
        sweep,
        records,
        sweep.case_count(),
        drawn.then_some(MAP_FILE),
    );
    files.push(write(SUMMARY_FILE, md.as_bytes())?);
    if drawn {
        files.push(map_path.with_extension("svg"));
        files.push(map_path);
    }
    Ok((files, note))
}
