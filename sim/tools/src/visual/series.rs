//! The time series: every column of `timeseries.csv` (but its time, which is the timeline) as a
//! named series, grouped into plots by what they measure. The values are the CSV row's own, so
//! the recording and the file agree to the bit. One plot is derived: the stability angles
//! γ = atan(index) in degrees, bounded to ±90° where the index d/h runs off to ±∞ as h crosses
//! zero. Series are coloured by frame: the front frame's in blues, the rear's in oranges.

use super::paths;
use super::sdk as rerun;
use rerun::RecordingStream;

/// A plot: an entity under [`paths::PLOTS`] holding one series per column.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesGroup {
    /// Relative to [`paths::PLOTS`], e.g. `stability_index`.
    pub name: String,
    /// Indices into the row, and the column names (the series' names).
    pub columns: Vec<usize>,
    pub names: Vec<String>,
    /// The values are atan(column) in degrees (the stability angle of an index), not the
    /// column's own.
    pub angle_of_index: bool,
}

impl SeriesGroup {
    pub fn path(&self) -> String {
        format!("{}/{}", paths::PLOTS, self.name)
    }

    /// The plotted value of a column's value.
    pub fn value(&self, column_value: f64) -> f64 {
        if self.angle_of_index {
            stability_angle_deg(column_value)
        } else {
            column_value
        }
    }
}

/// The stability angle γ = atan(i) of an index i = d/h, in degrees: within ±90°, ±90° at ±∞.
pub fn stability_angle_deg(index: f64) -> f64 {
    index.atan().to_degrees()
}

/// The derived plot of stability angles, and the plot of the indices it is made from.
pub const STABILITY_ANGLE: &str = "stability_angle_deg";
const STABILITY_INDEX: &str = "stability_index";

/// A plot's name and the test of which columns it takes.
type Rule = (&'static str, fn(&str) -> bool);

/// The plots, in the order the layout shows them, and which columns each takes.
const RULES: &[Rule] = &[
    (STABILITY_INDEX, |c| c.starts_with("index_")),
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
            angle_of_index: false,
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
                angle_of_index: false,
            }),
        }
    }
    groups.retain(|g| !g.columns.is_empty());
    if let Some(index) = groups.iter().find(|g| g.name == STABILITY_INDEX) {
        let angles = SeriesGroup {
            name: STABILITY_ANGLE.to_string(),
            columns: index.columns.clone(),
            names: index
                .names
                .iter()
                .map(|n| format!("gamma_{}_deg", n.trim_start_matches("index_")))
                .collect(),
            angle_of_index: true,
        };
        groups.insert(0, angles);
    }
    groups.extend(other);
    groups
}

/// Front frame: blues (legs and tyres 1-2 blue, bogies and tyres 3-4 teal); rear frame: oranges;
/// left bright, right pale; the whole machine white, the polygon's measures magenta and grey.
const BLUE: [[u8; 3]; 2] = [[60, 120, 255], [150, 190, 255]];
const TEAL: [[u8; 3]; 2] = [[0, 185, 200], [150, 230, 235]];
const ORANGE: [[u8; 3]; 2] = [[245, 110, 20], [255, 195, 100]];
const WHOLE: [u8; 3] = [235, 235, 235];
const POLYGON: [u8; 3] = [215, 80, 215];
const POLYGON_STATIC: [u8; 3] = [150, 150, 150];

/// A series' colour by its column name, if it belongs to a frame, a tyre or a cylinder.
pub fn colour(name: &str) -> Option<[u8; 3]> {
    let side = usize::from(name.contains("right"));
    let tyre = name
        .strip_prefix("load_w")
        .and_then(|r| r.chars().next())
        .and_then(|c| c.to_digit(10));
    if let Some(n) = tyre {
        let side = usize::from(n % 2 == 0);
        return Some(match n {
            1 | 2 => BLUE[side],
            3 | 4 => TEAL[side],
            _ => ORANGE[side],
        });
    }
    if name.starts_with("cyl_") {
        return Some(if name.starts_with("cyl_rear") {
            ORANGE[side]
        } else if name.starts_with("cyl_bogie") {
            TEAL[side]
        } else {
            BLUE[side]
        });
    }
    let pale = usize::from(name.starts_with("pitch_"));
    if name.contains("polygon_static") {
        Some(POLYGON_STATIC)
    } else if name.contains("polygon") {
        Some(POLYGON)
    } else if name.contains("front") {
        Some(BLUE[pale])
    } else if name.contains("rear") {
        Some(ORANGE[pale])
    } else if name.contains("whole") || name == "ltr" {
        Some(WHOLE)
    } else {
        None
    }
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
            let mut lines =
                rerun::SeriesLines::new().with_names(g.names.iter().map(String::as_str));
            let colours: Option<Vec<[u8; 3]>> = g.names.iter().map(|n| colour(n)).collect();
            if let Some(colours) = colours {
                lines = lines.with_colors(colours);
            }
            rec.log_static(g.path(), &lines)?;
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
                    .map(|&i| g.value(row.get(i).copied().unwrap_or(f64::NAN))),
            );
        }
    }

    /// The rows collected, as a buffer of their own; this one is left empty, its groups kept.
    pub fn take(&mut self) -> Self {
        Self {
            groups: self.groups.clone(),
            times: std::mem::take(&mut self.times),
            values: self.values.iter_mut().map(std::mem::take).collect(),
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
