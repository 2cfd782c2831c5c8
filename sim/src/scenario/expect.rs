//! The optional `[expect]` table: bounds on the run's summary figures and an optional golden
//! trace, which `chassis-sim check` (the `check` module) compares a run against.
//!
//! ```toml
//! [expect]
//! rollover = false
//! first_liftoff_s = "none"                       # the figure must be absent (null)
//! min_index = { gt = 0.1 }                       # gt, ge, lt, le: all given must hold
//! tilt_tip_deg = { value = 40.04, tol = 0.5 }    # |figure − value| ≤ tol
//! golden = { file = "x.golden.csv", channels = ["index_whole"], every_s = 0.1, abs_tol = 1e-3 }
//! ```

use std::collections::BTreeMap;
use std::fmt;
use std::path::PathBuf;

use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};

use super::error::Problem;

/// A bound on one numeric summary figure.
#[derive(Debug, Clone, PartialEq)]
pub enum Bound {
    /// `"none"`: the figure must be absent (no lift-off, never tipped).
    Absent,
    /// `"some"`: the figure must be present, whatever its value.
    Present,
    /// The figure must be present and satisfy every condition given.
    Range(RangeBound),
}

/// `{ gt, ge, lt, le, value, tol }`; `value` and `tol` go together.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeBound {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gt: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ge: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lt: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub le: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tol: Option<f64>,
}

/// Where an `[expect]` table's bounds come from, said on every `check` line.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundKind {
    /// A regression guard: this model's own behaviour when the bound was written, with a margin.
    #[default]
    Guard,
    /// A closed form or an independent result the physics must reproduce.
    Validation,
    /// A value the paper reports.
    Paper,
}

impl BoundKind {
    pub fn name(self) -> &'static str {
        match self {
            Self::Guard => "guard",
            Self::Validation => "validation",
            Self::Paper => "paper",
        }
    }
}

impl Bound {
    /// How far `actual` is inside the bound, in the figure's unit: the least distance to any
    /// edge given (negative outside). `None` for `none`/`some` bounds and an absent figure.
    pub fn margin(&self, actual: Option<f64>) -> Option<f64> {
        let (Self::Range(r), Some(x)) = (self, actual) else {
            return None;
        };
        let tol = match (r.value, r.tol) {
            (Some(v), Some(t)) => Some(t - (x - v).abs()),
            _ => None,
        };
        [
            r.gt.map(|b| x - b),
            r.ge.map(|b| x - b),
            r.lt.map(|b| b - x),
            r.le.map(|b| b - x),
            tol,
        ]
        .into_iter()
        .flatten()
        .reduce(f64::min)
    }

    /// The scale a margin is judged against: the tolerance of `value ± tol`, else the largest
    /// edge's magnitude (1 when every edge is 0).
    pub fn scale(&self) -> f64 {
        let Self::Range(r) = self else { return 1.0 };
        if let Some(t) = r.tol.filter(|t| *t > 0.0) {
            return t;
        }
        let edge = [r.gt, r.ge, r.lt, r.le]
            .into_iter()
            .flatten()
            .map(f64::abs)
            .fold(0.0, f64::max);
        if edge > 0.0 { edge } else { 1.0 }
    }

    /// Whether `actual` satisfies the bound.
    pub fn holds(&self, actual: Option<f64>) -> bool {
        match (self, actual) {
            (Self::Absent, a) => a.is_none(),
            (Self::Present, a) => a.is_some(),
            (Self::Range(_), None) => false,
            (Self::Range(r), Some(x)) => {
                r.gt.is_none_or(|b| x > b)
                    && r.ge.is_none_or(|b| x >= b)
                    && r.lt.is_none_or(|b| x < b)
                    && r.le.is_none_or(|b| x <= b)
                    && match (r.value, r.tol) {
                        (Some(v), Some(t)) => (x - v).abs() <= t,
                        _ => true,
                    }
            }
        }
    }

    fn check(&self, key: &str, problems: &mut Vec<Problem>) {
        let Self::Range(r) = self else { return };
        let given = [r.gt, r.ge, r.lt, r.le, r.value, r.tol];
        if given.iter().all(Option::is_none) {
            problems.push(Problem::new(
                key,
                "an empty bound: give gt, ge, lt, le or value and tol",
            ));
        }
        for (name, v) in ["gt", "ge", "lt", "le", "value", "tol"].iter().zip(given) {
            if let Some(v) = v
                && !v.is_finite()
            {
                problems.push(Problem::new(
                    format!("{key}.{name}"),
                    format!("{v} is not a finite number"),
                ));
            }
        }
        match (r.value, r.tol) {
            (Some(_), None) => problems.push(Problem::new(
                format!("{key}.tol"),
                "missing: `value` needs a tolerance `tol`",
            )),
            (None, Some(_)) => problems.push(Problem::new(
                format!("{key}.value"),
                "missing: `tol` needs a `value`",
            )),
            (_, Some(t)) if t < 0.0 => problems.push(Problem::new(
                format!("{key}.tol"),
                format!("{t} must not be negative"),
            )),
            _ => {}
        }
        let lower =
            r.gt.into_iter()
                .chain(r.ge)
                .fold(f64::NEG_INFINITY, f64::max);
        let upper = r.lt.into_iter().chain(r.le).fold(f64::INFINITY, f64::min);
        if lower > upper {
            problems.push(Problem::new(
                key,
                format!(
                    "no value can satisfy it: the lower bound {lower} exceeds the upper {upper}"
                ),
            ));
        }
    }
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Absent => write!(f, "none"),
            Self::Present => write!(f, "some value"),
            Self::Range(r) => {
                let mut parts = Vec::new();
                for (op, v) in [(">", r.gt), ("≥", r.ge), ("<", r.lt), ("≤", r.le)] {
                    if let Some(v) = v {
                        parts.push(format!("{op} {v}"));
                    }
                }
                if let (Some(v), Some(t)) = (r.value, r.tol) {
                    parts.push(format!("{v} ± {t}"));
                }
                write!(f, "{}", parts.join(" and "))
            }
        }
    }
}

impl Serialize for Bound {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Absent => s.serialize_str("none"),
            Self::Present => s.serialize_str("some"),
            Self::Range(r) => r.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Bound {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct BoundVisitor;
        impl<'de> Visitor<'de> for BoundVisitor {
            type Value = Bound;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(
                    f,
                    "\"none\", \"some\" or a table of gt, ge, lt, le, value and tol"
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Bound, E> {
                match v {
                    "none" => Ok(Bound::Absent),
                    "some" => Ok(Bound::Present),
                    other => Err(E::invalid_value(de::Unexpected::Str(other), &self)),
                }
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Bound, A::Error> {
                RangeBound::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(Bound::Range)
            }
        }
        d.deserialize_any(BoundVisitor)
    }
}

/// Tolerances of a golden comparison: a point passes when |run − golden| ≤ abs_tol +
/// rel_tol·|golden|.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    #[serde(default)]
    pub abs_tol: f64,
    #[serde(default)]
    pub rel_tol: f64,
}

impl Tolerance {
    pub fn allows(&self, run: f64, golden: f64) -> bool {
        if run.is_nan() || golden.is_nan() {
            return run.is_nan() && golden.is_nan();
        }
        run == golden || (run - golden).abs() <= self.abs_tol + self.rel_tol * golden.abs()
    }
}

/// A golden trace: chosen time-series channels, every `every_s` seconds, kept in a CSV file
/// beside the scenario and compared with the run's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Golden {
    /// The golden CSV, relative to the scenario file (absolute after loading). It need not exist
    /// until `check` compares against it (`check --update-golden` writes it).
    pub file: PathBuf,
    /// Columns of `timeseries.csv` (not `time_s`, which is always kept).
    pub channels: Vec<String>,
    /// Sampling of the trace, s: a whole multiple of `output.log_period_s`.
    pub every_s: f64,
    /// Tolerances of every channel without its own entry in `channel_tol`.
    #[serde(default)]
    pub abs_tol: f64,
    #[serde(default)]
    pub rel_tol: f64,
    /// Per-channel tolerances, replacing `abs_tol` and `rel_tol` for that channel.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub channel_tol: BTreeMap<String, Tolerance>,
}

impl Golden {
    /// The tolerance of `channel`.
    pub fn tolerance(&self, channel: &str) -> Tolerance {
        self.channel_tol.get(channel).copied().unwrap_or(Tolerance {
            abs_tol: self.abs_tol,
            rel_tol: self.rel_tol,
        })
    }
}

/// Declares [`Expect`] with a bound for each of the summary's numeric figures.
macro_rules! expect_table {
    ($($name:ident),* $(,)?) => {
        /// What a run must show. Every key is a field of `summary.json`.
        #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct Expect {
            /// Where the bounds come from: `guard` (the default), `validation` or `paper`.
            #[serde(default)]
            pub kind: BoundKind,
            /// Whether the machine rolled over.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub rollover: Option<bool>,
            $(
                #[serde(default, skip_serializing_if = "Option::is_none")]
                pub $name: Option<Bound>,
            )*
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub golden: Option<Golden>,
        }

        impl Expect {
            /// The numeric bounds given, in [`crate::metrics::FIGURES`] order.
            pub fn bounds(&self) -> Vec<(&'static str, &Bound)> {
                let mut out = Vec::new();
                $(
                    if let Some(b) = &self.$name {
                        out.push((stringify!($name), b));
                    }
                )*
                out
            }
        }
    };
}
crate::metrics::with_numeric_figures!(expect_table);

impl Expect {
    /// Whether anything is expected at all.
    pub fn is_empty(&self) -> bool {
        self.rollover.is_none() && self.golden.is_none() && self.bounds().is_empty()
    }

    /// Range and consistency checks; `log_period_s` is the run's logging period.
    pub(crate) fn check(&self, log_period_s: f64, problems: &mut Vec<Problem>) {
        for (name, b) in self.bounds() {
            b.check(&format!("expect.{name}"), problems);
        }
        if let Some(g) = &self.golden {
            g.check(log_period_s, problems);
        }
    }
}

impl Golden {
    fn check(&self, log_period_s: f64, problems: &mut Vec<Problem>) {
        let mut fail = |key: &str, m: String| problems.push(Problem::new(key, m));
        if self.channels.is_empty() {
            fail(
                "expect.golden.channels",
                "must name at least one channel".into(),
            );
        }
        let mut seen = std::collections::BTreeSet::new();
        for (i, c) in self.channels.iter().enumerate() {
            let key = format!("expect.golden.channels[{i}]");
            if c == "time_s" {
                fail(
                    &key,
                    "`time_s` is always kept; name only other channels".into(),
                );
            } else if !seen.insert(c.as_str()) {
                fail(&key, format!("`{c}` is named twice"));
            }
        }
        let steps = self.every_s / log_period_s;
        if !(self.every_s.is_finite() && self.every_s > 0.0) {
            fail(
                "expect.golden.every_s",
                format!("{} must be greater than 0", self.every_s),
            );
        } else if steps.round() < 1.0 || (steps - steps.round()).abs() > 1e-6 {
            fail(
                "expect.golden.every_s",
                format!(
                    "{} is not a multiple of output.log_period_s = {log_period_s}",
                    self.every_s
                ),
            );
        }
        let tols = std::iter::once(("expect.golden".to_owned(), self.tolerance(""))).chain(
            self.channel_tol
                .iter()
                .map(|(c, t)| (format!("expect.golden.channel_tol.{c}"), *t)),
        );
        for (key, t) in tols {
            for (name, v) in [("abs_tol", t.abs_tol), ("rel_tol", t.rel_tol)] {
                if !(v.is_finite() && v >= 0.0) {
                    fail(
                        &format!("{key}.{name}"),
                        format!("{v} must be a number ≥ 0"),
                    );
                }
            }
        }
        for c in self.channel_tol.keys() {
            if !self.channels.contains(c) {
                fail(
                    &format!("expect.golden.channel_tol.{c}"),
                    format!("`{c}` is not one of the golden channels"),
                );
            }
        }
    }
}
