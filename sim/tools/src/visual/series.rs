//! The time series: every column of `timeseries.csv` (but its time, which is the timeline) as a
//! named series, grouped into plots by what they measure. The values are the CSV row's own, so
//! the recording and the file agree to the bit.

use super::paths;
use rerun::RecordingStream;

/// A plot: an entity under [`paths::PLOTS`] holding one series per column.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesGroup {
    /// Relative to [`paths::PLOTS`], e.g. `stability_index`.
    pub name: String,
    /// Indices into the row, and the column names (the series' names).
    pub columns: Vec<usize>,
    pub names: Vec<String>,
}

impl SeriesGroup {
    pub fn path(&self) -> String {
        format!("{}/{}", paths::PLOTS, self.name)
    }
}

/// A plot's name and the test of which columns it takes.
type Rule = (&'static str, fn(&str) -> bool);

/// The plots, in the order the layout shows them, and which columns each takes.
const RULES: &[Rule] = &[
    ("stability_index", |c| c.starts_with("index_")),
    ("ltr", |c| c == "ltr" || c.starts_with("ltr_")),
    ("wheel_load_n", |c| c.starts_with("load_w")),
    ("cylinder_force_n", |c| {
        c.starts_with("cyl_") && c.ends_with("_force_n") && !c.ends_with("_stop_force_n")
    }),
    ("cylinder_stop_force_n", |c| {
        c.starts_with("cyl_") && c.ends_with("_stop_force_n")
    }),
    ("cylinder_length_m", |c| {
        c.starts_with("cyl_") && c.ends_with("_length_m")
    }),
    ("cylinder_rate_m_s", |c| {
        c.starts_with("cyl_") && c.ends_with("_rate_m_s")
    }),
    ("saturation", |c| c.ends_with("_sat")),
    ("speed_m_s", |c| {
        !c.starts_with("ctrl_") && c.ends_with("speed_m_s")
    }),
    ("articulation_deg", |c| {
        !c.starts_with("ctrl_") && c.ends_with("articulation_deg")
    }),
    ("attitude_deg", |c| {
        c.starts_with("roll_") && c.ends_with("_deg") || c.starts_with("pitch_")
    }),
    ("roll_rate_deg_s", |c| c.starts_with("roll_rate_")),
    ("controller", |c| c.starts_with("ctrl_")),
];

/// Group the columns (the first, `time_s`, is the timeline). A column no rule takes gets a plot
/// of its own under `other/`.
pub fn groups(columns: &[String]) -> Vec<SeriesGroup> {
    let mut groups: Vec<SeriesGroup> = RULES
        .iter()
        .map(|(name, _)| SeriesGroup {
            name: (*name).to_string(),
            columns: Vec::new(),
            names: Vec::new(),
        })
        .collect();
    let mut other = Vec::new();
    for (i, c) in columns.iter().enumerate().skip(1) {
        match RULES.iter().position(|(_, takes)| takes(c)) {
            Some(g) => {
                groups[g].columns.push(i);
                groups[g].names.push(c.clone());
            }
            None => other.push(SeriesGroup {
                name: format!("other/{c}"),
                columns: vec![i],
                names: vec![c.clone()],
            }),
        }
    }
    groups.retain(|g| !g.columns.is_empty());
    groups.extend(other);
    groups
}

/// Rows collected since the last flush.
#[derive(Debug)]
pub(super) struct SeriesBuffer {
    pub groups: Vec<SeriesGroup>,
    times: Vec<f64>,
    values: Vec<Vec<f64>>,
}

impl SeriesBuffer {
    pub fn new(columns: &[String]) -> Self {
        let groups = groups(columns);
        Self {
            values: vec![Vec::new(); groups.len()],
            groups,
            times: Vec::new(),
        }
    }

    /// Name every series, once.
    pub fn log_names(&self, rec: &RecordingStream) -> rerun::RecordingStreamResult<()> {
        for g in &self.groups {
            rec.log_static(
                g.path(),
                &rerun::SeriesLines::new().with_names(g.names.iter().map(String::as_str)),
            )?;
        }
        Ok(())
    }

    /// One row, in column order.
    pub fn push(&mut self, time_s: f64, row: &[f64]) {
        self.times.push(time_s);
        for (g, v) in self.groups.iter().zip(&mut self.values) {
            v.extend(
                g.columns
                    .iter()
                    .map(|&i| row.get(i).copied().unwrap_or(f64::NAN)),
            );
        }
    }

    pub fn flush(&mut self, rec: &RecordingStream) -> rerun::RecordingStreamResult<()> {
        if self.times.is_empty() {
            return Ok(());
        }
        let n = self.times.len();
        for (g, v) in self.groups.iter().zip(&mut self.values) {
            rec.send_columns(
                g.path(),
                [rerun::TimeColumn::new_duration_secs(
                    paths::TIMELINE,
                    self.times.iter().copied(),
                )],
                rerun::Scalars::new(std::mem::take(v)).columns(vec![g.columns.len(); n])?,
            )?;
        }
        self.times.clear();
        Ok(())
    }
}
