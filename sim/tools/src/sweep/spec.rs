//! The sweep file and its expansion into cases.
//!
//! ```toml
//! name = "speed x articulation"
//! base = "../paper/drive_turn_30deg_9ms.toml"   # the scenario every case starts from
//! set = ["manoeuvre.duration_s=12"]              # applied to every case, like --set
//!
//! [[axis]]
//! key = "manoeuvre.speed_m_s"
//! range = { from = 5.0, to = 9.0, step = 0.5 }   # both ends included
//!
//! [[axis]]
//! key = "controller"
//! values = [{ type = "none" }, { type = "pid" }]
//! labels = ["none", "pid"]
//!
//! [monte_carlo]                                   # optional: `samples` draws per grid point
//! samples = 20
//! seed = 7
//! vary."terrain.friction" = { type = "uniform", low = 0.5, high = 0.9 }
//!
//! [map]                                           # optional: the heat map's axes
//! x = "manoeuvre.speed_m_s"
//! y = "manoeuvre.articulation_deg"
//! ```
//!
//! Cases are the grid's points in order (the last axis fastest), each repeated for the samples;
//! case `id` = point × samples + sample. A sample's seed depends only on the sweep's seed and the
//! sample's number, so every grid point sees the same draws (paired comparisons across the
//! grid, as common random numbers) and any case can be run again alone from its overrides.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use sim::scenario::{self, Problem, Scenario};
use sim::stable::SplitMix64;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Value;

/// Most cases one sweep may expand to.
pub const MAX_CASES: usize = 100_000;

/// Why a sweep file cannot be used. Every message names the file.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{file}: cannot read the sweep file")]
    Read {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error(transparent)]
    Syntax(scenario::ScenarioError),
    #[error("{}", .problems.iter().map(|p| format!("{file}: {p}")).collect::<Vec<_>>().join("\n"))]
    Invalid {
        file: String,
        problems: Vec<Problem>,
    },
}

/// The file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    name: String,
    #[serde(default)]
    description: Option<String>,
    base: PathBuf,
    #[serde(default)]
    set: Vec<String>,
    #[serde(default, rename = "axis")]
    axes: Vec<AxisFile>,
    #[serde(default)]
    monte_carlo: Option<MonteCarloFile>,
    #[serde(default)]
    map: Option<MapSpec>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisFile {
    key: String,
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    values: Option<Vec<Value>>,
    #[serde(default)]
    range: Option<RangeFile>,
    #[serde(default)]
    labels: Option<Vec<String>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RangeFile {
    from: Value,
    to: Value,
    step: Value,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct MonteCarloFile {
    samples: u32,
    seed: u64,
    #[serde(default)]
    vary: BTreeMap<String, Distribution>,
}

/// How one Monte-Carlo parameter is drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Distribution {
    /// Uniform on [low, high).
    Uniform { low: f64, high: f64 },
    /// Normal, optionally truncated to [min, max] (redrawn until inside).
    Normal {
        mean: f64,
        sd: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        min: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        max: Option<f64>,
    },
    /// One of the values, each equally likely.
    Choice { values: Vec<Value> },
}

/// The heat map to draw: figure over two axes, one panel per combination of the other axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapSpec {
    /// Axis (its key or name) along x.
    pub x: String,
    /// Axis along y.
    pub y: String,
    /// Summary figure coloured (any numeric figure of `summary.json`).
    #[serde(default = "default_figure")]
    pub figure: String,
    /// The contour drawn: the figure's critical value.
    #[serde(default)]
    pub critical: f64,
}

fn default_figure() -> String {
    "min_index".into()
}

/// One swept key and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    pub key: String,
    /// Column name in the results (the key unless named).
    pub name: String,
    /// Each value as written (TOML text).
    pub values: Vec<String>,
    /// Each value as `--set` text, file paths in it made absolute.
    #[serde(skip)]
    pub set_values: Vec<String>,
    /// Each value as written in the results.
    pub labels: Vec<String>,
    /// Each value as a number, where all are numbers (a map can lie along this axis).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub numbers: Option<Vec<f64>>,
}

/// The Monte-Carlo block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MonteCarlo {
    pub samples: u32,
    pub seed: u64,
    pub vary: BTreeMap<String, Distribution>,
}

/// A loaded, checked sweep. What it serializes to (in the output's `sweep.json`) holds no
/// absolute path, so the same sweep run on two machines describes itself the same way.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sweep {
    pub name: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The sweep file as given (for messages).
    #[serde(skip)]
    pub file: String,
    /// The base scenario, absolute.
    #[serde(skip)]
    pub base: PathBuf,
    /// The base scenario as written in the sweep file.
    pub base_as_written: String,
    /// Overrides applied to every case, file paths made absolute.
    #[serde(skip)]
    pub set: Vec<String>,
    /// The same as written in the sweep file.
    pub set_as_written: Vec<String>,
    pub axes: Vec<Axis>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<MonteCarlo>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub map: Option<MapSpec>,
}

/// One case: a grid point, and a sample of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Case {
    pub id: usize,
    /// Index into each axis' values.
    pub point: Vec<usize>,
    /// The Monte-Carlo sample's number and seed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample_seed: Option<u64>,
    /// Column name → value as written in the results: the axes, then the drawn parameters.
    pub params: Vec<(String, String)>,
    /// The `--set` overrides that make this case from the base scenario (the sweep's `set`
    /// first). File paths in them are absolute.
    pub overrides: Vec<String>,
}

impl Sweep {
    /// Read and check a sweep file. Paths in it (`base`, file keys in values) are relative to it.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SweepError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| SweepError::Read {
            file: file.clone(),
            source,
        })?;
        let folder = path.parent().unwrap_or(Path::new("."));
        let sweep = Self::from_str_with_base(&text, &file, folder)?;
        if !sweep.base.is_file() {
            let folder = match folder.as_os_str().is_empty() {
                true => std::env::current_dir().unwrap_or_default(),
                false => std::path::absolute(folder).unwrap_or_else(|_| folder.to_path_buf()),
            };
            let shown = crate::shipped::relative(&folder)
                .unwrap_or(&folder)
                .display()
                .to_string();
            return Err(SweepError::Invalid {
                file,
                problems: vec![Problem::new(
                    "base",
                    format!(
                        "no scenario file {:?}: resolved against {shown}, the sweep file's \
                         folder (paths in a sweep file are relative to it)",
                        sweep.base_as_written
                    ),
                )],
            });
        }
        Ok(sweep)
    }

    /// [`Sweep::load`] for text already read; `file` names it in errors.
    pub fn from_str_with_base(text: &str, file: &str, base_dir: &Path) -> Result<Self, SweepError> {
        let table = scenario::parse_document(text, file).map_err(SweepError::Syntax)?;
        let invalid = |problems: Vec<Problem>| SweepError::Invalid {
            file: file.to_owned(),
            problems,
        };
        let raw: SweepFile = scenario::deserialize_strict(&table).map_err(|p| invalid(vec![p]))?;
        let base_dir = std::path::absolute(base_dir).unwrap_or_else(|_| base_dir.to_path_buf());
        // Every problem of the file, in the file's order.
        let mut problems = Vec::new();
        let set = overrides(&raw.set, &base_dir, &mut problems);
        let axes = axes(&raw.axes, &base_dir, &mut problems);
        let monte_carlo = raw
            .monte_carlo
            .map(|m| monte_carlo(m, &axes, &mut problems));
        if let Some(map) = &raw.map {
            check_map(map, &axes, &mut problems);
        }
        check_case_count(&axes, monte_carlo.as_ref(), &mut problems);
        if !problems.is_empty() {
            return Err(invalid(problems));
        }
        Ok(Self {
            name: raw.name,
            description: raw.description,
            file: file.to_owned(),
            base: base_dir.join(&raw.base),
            base_as_written: raw.base.display().to_string(),
            set,
            set_as_written: raw.set,
            axes,
            monte_carlo,
            map: raw.map,
        })
    }

    /// Number of cases.
    pub fn case_count(&self) -> usize {
        self.points() * self.samples()
    }

    fn points(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    fn samples(&self) -> usize {
        self.monte_carlo.as_ref().map_or(1, |m| m.samples as usize)
    }

    /// Every case, in id order.
    pub fn cases(&self) -> Result<Vec<Case>, SweepError> {
        (0..self.case_count()).map(|id| self.case(id)).collect()
    }

    /// Case `id` (below [`Sweep::case_count`]).
    pub fn case(&self, id: usize) -> Result<Case, SweepError> {
        let samples = self.samples();
        let (mut rest, sample) = (id / samples, id % samples);
        let mut point = vec![0; self.axes.len()];
        for (i, a) in self.axes.iter().enumerate().rev() {
            point[i] = rest % a.values.len();
            rest /= a.values.len();
        }
        let mut params = Vec::new();
        let mut overrides = self.set.clone();
        for (a, &j) in self.axes.iter().zip(&point) {
            params.push((a.name.clone(), a.labels[j].clone()));
            overrides.push(format!("{}={}", a.key, a.set_values[j]));
        }
        let (mut sample_no, mut sample_seed) = (None, None);
        if let Some(mc) = &self.monte_carlo {
            let seed = sample_seed_of(mc.seed, sample as u64);
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            for (key, d) in &mc.vary {
                let v = draw(d, &mut rng).map_err(|m| SweepError::Invalid {
                    file: self.file.clone(),
                    problems: vec![Problem::new(format!("monte_carlo.vary.\"{key}\""), m)],
                })?;
                params.push((key.clone(), label_of(&v)));
                overrides.push(format!("{key}={v}"));
            }
            let seed_is_set = self.axes.iter().any(|a| a.key == "seed")
                || mc.vary.contains_key("seed")
                || self.set.iter().any(|s| s.split('=').next() == Some("seed"));
            if !seed_is_set {
                overrides.push(format!("seed={seed}"));
            }
            sample_no = Some(sample as u32);
            sample_seed = Some(seed);
        }
        Ok(Case {
            id,
            point,
            sample: sample_no,
            sample_seed,
            params,
            overrides,
        })
    }

    /// The case's scenario: the base file with the case's overrides, its `[expect]` dropped.
    pub fn scenario(&self, case: &Case) -> Result<Scenario, scenario::ScenarioError> {
        let mut s = Scenario::load(&self.base, &case.overrides)?;
        s.expect = None;
        Ok(s)
    }

    /// The axis named `key_or_name`.
    pub fn axis(&self, key_or_name: &str) -> Option<(usize, &Axis)> {
        self.axes
            .iter()
            .enumerate()
            .find(|(_, a)| a.key == key_or_name || a.name == key_or_name)
    }
}

/// The sweep's `set`: each `key=value` with file paths in the value made absolute.
fn overrides(set: &[String], base_dir: &Path, problems: &mut Vec<Problem>) -> Vec<String> {
    set.iter()
        .enumerate()
        .map(|(i, s)| match s.split_once('=') {
            Some((k, v)) => absolutized_override(k.trim(), v, base_dir),
            None => {
                problems.push(Problem::new(format!("set[{i}]"), "expected key.path=value"));
                s.clone()
            }
        })
        .collect()
}

/// The axes that are valid, each key and name swept once.
fn axes(raw: &[AxisFile], base_dir: &Path, problems: &mut Vec<Problem>) -> Vec<Axis> {
    let mut axes: Vec<Axis> = Vec::new();
    for (i, a) in raw.iter().enumerate() {
        if let Some(axis) = axis(a, &format!("axis[{i}]"), base_dir, problems) {
            if axes
                .iter()
                .any(|b| b.key == axis.key || b.name == axis.name)
            {
                problems.push(Problem::new(
                    format!("axis[{i}].key"),
                    format!("`{}` is swept twice", axis.key),
                ));
            }
            axes.push(axis);
        }
    }
    axes
}

/// The Monte-Carlo block, its draws checked and none of them an axis.
fn monte_carlo(m: MonteCarloFile, axes: &[Axis], problems: &mut Vec<Problem>) -> MonteCarlo {
    if m.samples == 0 {
        problems.push(Problem::new("monte_carlo.samples", "must be at least 1"));
    }
    for (key, d) in &m.vary {
        let at = format!("monte_carlo.vary.\"{key}\"");
        check_distribution(d, &at, problems);
        if axes.iter().any(|a| &a.key == key) {
            problems.push(Problem::new(&at, "is also an axis"));
        }
    }
    MonteCarlo {
        samples: m.samples,
        seed: m.seed,
        vary: m.vary,
    }
}

/// The map lies along two different numeric axes and colours a summary figure.
fn check_map(map: &MapSpec, axes: &[Axis], problems: &mut Vec<Problem>) {
    for (k, which) in [("map.x", &map.x), ("map.y", &map.y)] {
        match axes.iter().find(|a| &a.key == which || &a.name == which) {
            None => problems.push(Problem::new(k, format!("`{which}` is not an axis"))),
            Some(a) if a.numbers.is_none() => problems.push(Problem::new(
                k,
                format!("axis `{which}` has values that are not numbers"),
            )),
            Some(_) => {}
        }
    }
    if map.x == map.y {
        problems.push(Problem::new("map.y", "is the same axis as map.x"));
    }
    if !sim::metrics::FIGURES.contains(&map.figure.as_str()) {
        problems.push(Problem::new(
            "map.figure",
            format!(
                "unknown figure `{}` (one of {})",
                map.figure,
                sim::metrics::FIGURES.join(", ")
            ),
        ));
    }
}

/// At most [`MAX_CASES`] cases.
fn check_case_count(axes: &[Axis], mc: Option<&MonteCarlo>, problems: &mut Vec<Problem>) {
    let count = axes
        .iter()
        .map(|a| a.values.len())
        .try_fold(1usize, usize::checked_mul)
        .and_then(|n| n.checked_mul(mc.map_or(1, |m| m.samples as usize)));
    if count.is_none_or(|n| n > MAX_CASES) {
        problems.push(Problem::new(
            "axis",
            format!("the sweep expands to more than {MAX_CASES} cases"),
        ));
    }
}

/// `key=value` with file paths in the value made absolute against `base`.
fn absolutized_override(key: &str, raw: &str, base: &Path) -> String {
    let mut value = scenario::parse_value(raw.trim());
    scenario::absolutize_file_keys(key, &mut value, base);
    format!("{key}={value}")
}

fn axis(a: &AxisFile, at: &str, base: &Path, problems: &mut Vec<Problem>) -> Option<Axis> {
    let values = match (&a.values, &a.range) {
        (Some(v), None) => v.clone(),
        (None, Some(r)) => match range(r) {
            Ok(v) => v,
            Err(m) => {
                problems.push(Problem::new(format!("{at}.range"), m));
                return None;
            }
        },
        _ => {
            problems.push(Problem::new(at, "give exactly one of `values` or `range`"));
            return None;
        }
    };
    if values.is_empty() {
        problems.push(Problem::new(format!("{at}.values"), "is empty"));
        return None;
    }
    let labels = match &a.labels {
        Some(l) if l.len() != values.len() => {
            problems.push(Problem::new(
                format!("{at}.labels"),
                format!("{} labels for {} values", l.len(), values.len()),
            ));
            return None;
        }
        Some(l) => l.clone(),
        None => values.iter().map(label_of).collect(),
    };
    let numbers = numbers(&values);
    let set_values = values
        .iter()
        .map(|v| {
            let mut v = v.clone();
            scenario::absolutize_file_keys(&a.key, &mut v, base);
            v.to_string()
        })
        .collect();
    Some(Axis {
        key: a.key.clone(),
        name: a.name.clone().unwrap_or_else(|| a.key.clone()),
        values: values.iter().map(ToString::to_string).collect(),
        set_values,
        labels,
        numbers,
    })
}

/// Every value as a number, if all are numbers.
fn numbers(values: &[Value]) -> Option<Vec<f64>> {
    values
        .iter()
        .map(|v| match v {
            Value::Integer(i) => Some(*i as f64),
            Value::Float(f) => Some(*f),
            _ => None,
        })
        .collect()
}

/// [`numbers`] of values written as TOML text (an axis read back from `sweep.json`; TOML's
/// reader gives the exact bits the text was printed from).
pub(crate) fn numbers_of(texts: &[String]) -> Option<Vec<f64>> {
    let values: Option<Vec<Value>> = texts
        .iter()
        .map(|t| match scenario::parse_value(t) {
            v @ (Value::Integer(_) | Value::Float(_)) => Some(v),
            _ => None,
        })
        .collect();
    numbers(&values?)
}

/// `from`, `from + step`, ... up to `to` inclusive; integers if all three are.
fn range(r: &RangeFile) -> Result<Vec<Value>, String> {
    if let (Value::Integer(from), Value::Integer(to), Value::Integer(step)) =
        (&r.from, &r.to, &r.step)
    {
        if *step <= 0 || to < from {
            return Err("needs step > 0 and to >= from".into());
        }
        // In 128 bits: `to - from` of two 64-bit integers can overflow 64.
        let span = i128::from(*to) - i128::from(*from);
        let step128 = i128::from(*step);
        if span % step128 != 0 {
            return Err(format!(
                "`to` = {to} is not a whole number of steps from {from}"
            ));
        }
        let n = span / step128 + 1;
        if n > MAX_CASES as i128 {
            return Err(format!("more than {MAX_CASES} values"));
        }
        let n = n as i64;
        return Ok((0..n).map(|i| Value::Integer(from + i * step)).collect());
    }
    let num = |v: &Value, k: &str| match v {
        Value::Integer(i) => Ok(*i as f64),
        Value::Float(f) if f.is_finite() => Ok(*f),
        _ => Err(format!("`{k}` must be a number")),
    };
    let (from, to, step) = (
        num(&r.from, "from")?,
        num(&r.to, "to")?,
        num(&r.step, "step")?,
    );
    if step <= 0.0 || to < from {
        return Err("needs step > 0 and to >= from".into());
    }
    let steps = (to - from) / step;
    if steps > MAX_CASES as f64 {
        return Err(format!("more than {MAX_CASES} values"));
    }
    let n = steps.round();
    if (steps - n).abs() > 1e-9 * steps.max(1.0) {
        return Err(format!(
            "`to` = {to} is not a whole number of steps from {from}"
        ));
    }
    // Each value from its index, not by accumulation, so 0.1 steps do not drift.
    Ok((0..=n as usize)
        .map(|i| Value::Float(from + i as f64 * step))
        .collect())
}

fn check_distribution(d: &Distribution, at: &str, problems: &mut Vec<Problem>) {
    match d {
        Distribution::Uniform { low, high } => {
            if !(low.is_finite() && high.is_finite() && low < high) {
                problems.push(Problem::new(at, "uniform needs finite low < high"));
            } else if !(high - low).is_finite() {
                problems.push(Problem::new(
                    at,
                    format!(
                        "uniform's span high - low = {} - ({}) is not a finite number",
                        sim::scenario::number(*high),
                        sim::scenario::number(*low)
                    ),
                ));
            }
        }
        Distribution::Normal { mean, sd, min, max } => {
            if !(mean.is_finite() && sd.is_finite() && *sd > 0.0) {
                problems.push(Problem::new(at, "normal needs a finite mean and sd > 0"));
            }
            if let (Some(lo), Some(hi)) = (min, max)
                && lo >= hi
            {
                problems.push(Problem::new(at, "normal needs min < max"));
            }
        }
        Distribution::Choice { values } => {
            if values.is_empty() {
                problems.push(Problem::new(at, "choice needs at least one value"));
            }
        }
    }
}

/// One draw. A truncated normal is redrawn until inside its bounds (at most 10 000 times).
fn draw(d: &Distribution, rng: &mut ChaCha8Rng) -> Result<Value, String> {
    match d {
        Distribution::Uniform { low, high } => Ok(Value::Float(rng.random_range(*low..*high))),
        Distribution::Normal { mean, sd, min, max } => {
            let normal = rand_distr::Normal::new(*mean, *sd).map_err(|e| e.to_string())?;
            for _ in 0..10_000 {
                let x: f64 = rng.sample(normal);
                if min.is_none_or(|lo| x >= lo) && max.is_none_or(|hi| x <= hi) {
                    return Ok(Value::Float(x));
                }
            }
            Err("the truncated normal's bounds are too far out in its tails".into())
        }
        Distribution::Choice { values } => Ok(values[rng.random_range(0..values.len())].clone()),
    }
}

/// A value as written in the results: strings bare, everything else as TOML.
fn label_of(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Sample `i`'s seed: SplitMix64 of the sweep's seed mixed with the sample's number, kept to 63
/// bits so it is also a valid scenario `seed` (TOML integers are signed).
pub fn sample_seed_of(seed: u64, i: u64) -> u64 {
    let mixed = SplitMix64::first(i.wrapping_add(SplitMix64::GAMMA));
    SplitMix64::first(seed ^ mixed) & (i64::MAX as u64)
}
