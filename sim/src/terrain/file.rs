//! The height-file format: plain text, a two-line header, then the grid row by row.
//!
//! ```text
//! # comments run from `#` to the end of the line; blank lines are ignored
//! 5 3            # samples along x (nx) and along y (ny), integers ≥ 2
//! 4.0 2.0        # size along x and along y, metres, > 0
//! 0.00 0.01 0.02 0.01 0.00    # row 0: y = −size_y/2, x from −size_x/2 to +size_x/2
//! 0.01 0.03 0.02 0.00 -0.01   # row 1
//! 0.00 0.00 0.01 0.02 0.01    # row ny − 1: y = +size_y/2
//! ```
//!
//! Numbers are separated by spaces, tabs or commas (so a CSV file with `#` comments works). Each
//! data line is one row of exactly `nx` heights, metres along the slope normal; there are exactly
//! `ny` rows.

use std::fmt::Write as _;
use std::path::Path;

use super::{HeightGrid, TerrainError};

/// Read and parse a height file.
pub fn read_height_file(path: &Path) -> Result<HeightGrid, TerrainError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| TerrainError::Read {
        file: file.clone(),
        source,
    })?;
    parse_height_text(&text, &file)
}

/// Parse height-file text; `file` names it in errors.
pub fn parse_height_text(text: &str, file: &str) -> Result<HeightGrid, TerrainError> {
    let err = |line: usize, message: String| TerrainError::Parse {
        file: file.to_owned(),
        line,
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(n, l)| (n + 1, tokens(l)))
        .filter(|(_, t)| !t.is_empty());

    let (line, t) = lines
        .next()
        .ok_or_else(|| err(0, "empty file: no `nx ny` header".into()))?;
    let samples = header_pair(&t, "the sample counts `nx ny`", |s| {
        s.parse::<usize>().ok().filter(|n| *n >= 2)
    })
    .map_err(|m| err(line, format!("{m} (integers ≥ 2)")))?;
    let (line, t) = lines.next().ok_or_else(|| {
        err(
            line,
            "no `size_x_m size_y_m` line after the sample counts".into(),
        )
    })?;
    let size_m = header_pair(&t, "the size `size_x_m size_y_m`", |s| {
        s.parse::<f64>().ok().filter(|v| v.is_finite() && *v > 0.0)
    })
    .map_err(|m| err(line, format!("{m} (metres, > 0)")))?;
    super::grid::check_shape(samples, size_m).map_err(|e| err(line, e.problem()))?;

    let [nx, ny] = samples;
    let mut heights = Vec::with_capacity(nx * ny);
    let mut last_line = line;
    for (row, (line, t)) in lines.enumerate() {
        last_line = line;
        if row >= ny {
            return Err(err(
                line,
                format!("more than the {ny} rows the header gives"),
            ));
        }
        if t.len() != nx {
            return Err(err(
                line,
                format!("row {row} has {} heights, the header gives {nx}", t.len()),
            ));
        }
        for (col, s) in t.iter().enumerate() {
            let h: f64 = s.parse().map_err(|_| {
                err(
                    line,
                    format!("`{s}` (row {row}, column {col}) is not a number"),
                )
            })?;
            if !h.is_finite() {
                return Err(err(
                    line,
                    format!("`{s}` (row {row}, column {col}) is not a finite height"),
                ));
            }
            heights.push(h);
        }
    }
    let rows = heights.len() / nx;
    if rows < ny {
        return Err(err(
            last_line,
            format!("the file ends after {rows} rows, the header gives {ny}"),
        ));
    }
    HeightGrid::new(samples, size_m, heights).map_err(|e| err(last_line, e.problem()))
}

/// The grid as height-file text, `comment` (may be several lines) at the top. Heights are written
/// in Rust's shortest round-trip form, so parsing the text gives the identical grid.
pub fn to_height_text(grid: &HeightGrid, comment: &str) -> String {
    let [nx, ny] = grid.samples();
    let [sx, sy] = grid.size_m();
    let mut out = String::new();
    for l in comment.lines() {
        // Writing to a String cannot fail.
        let _ = writeln!(out, "# {l}");
    }
    let _ = writeln!(out, "{nx} {ny}");
    let _ = writeln!(out, "{sx} {sy}");
    for row in grid.heights().chunks(nx) {
        let mut sep = "";
        for h in row {
            let _ = write!(out, "{sep}{h}");
            sep = " ";
        }
        out.push('\n');
    }
    out
}

/// The numbers on one line, comment stripped.
fn tokens(line: &str) -> Vec<&str> {
    let data = line.split('#').next().unwrap_or("");
    data.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .collect()
}

fn header_pair<T>(
    t: &[&str],
    what: &str,
    parse: impl Fn(&str) -> Option<T>,
) -> Result<[T; 2], String> {
    let bad = || format!("expected {what}, found `{}`", t.join(" "));
    let [a, b] = t else { return Err(bad()) };
    match (parse(a), parse(b)) {
        (Some(a), Some(b)) => Ok([a, b]),
        _ => Err(bad()),
    }
}
