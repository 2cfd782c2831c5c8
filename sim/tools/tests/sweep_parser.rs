//! The sweep file's parser (`Sweep::from_str_with_base`) and its expansion into cases against
//! random and mutated input: `Ok` or its typed error naming the file, never a panic, an abort,
//! a stack overflow, an unbounded allocation or a hang. The other parsers are tested the same
//! way in `tests/tests/parsers.rs`, with the same mutations (deleted, duplicated, copied and
//! inserted lines, flipped characters, a cut, numbers and values replaced with extreme values).
//!
//! A sweep that loads is also expanded: its first and last case are drawn (the Monte-Carlo
//! draws happen there) and the first case's scenario is loaded from the base file with the
//! case's overrides, as the runner does before it runs anything.

use chassis_tests::mutate::{Extreme, config, guarded, mutated, mutations};
use chassis_tests::repo;
use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::TestCaseError;
use sim_tools::sweep::Sweep;

/// Cases per property over a mutated sweep file: a millisecond or two each in the dev profile
/// (the first case's base scenario is read from disk); the whole file takes about 2 s.
const MUTATED_CASES: u32 = 512;
/// Generated sweep files: most get past the TOML reader to the checks of their values.
const GENERATED_CASES: u32 = 1024;
/// Cases over arbitrary text: most are refused at the first character.
const RANDOM_CASES: u32 = 256;

const SWEEP_FILE: &str = "mutated.sweep.toml";

fn names_file(message: &str) -> Result<(), String> {
    if message.trim().is_empty() || !message.contains(SWEEP_FILE) {
        return Err(format!(
            "the error does not name `{SWEEP_FILE}`: {message:?}"
        ));
    }
    Ok(())
}

/// Parse `text` as a sweep file in `scenarios/sweeps/`; expand one that loads.
fn check_sweep(text: String) -> Result<(), TestCaseError> {
    let base = repo("scenarios/sweeps");
    guarded("the sweep parser", move || {
        let sweep = match Sweep::from_str_with_base(&text, SWEEP_FILE, &base) {
            Ok(sweep) => sweep,
            Err(e) => return names_file(&e.to_string()),
        };
        let count = sweep.case_count();
        let mut first = None;
        for id in [0, count.saturating_sub(1)] {
            match sweep.case(id) {
                Ok(case) => {
                    first.get_or_insert(case);
                }
                Err(e) => names_file(&e.to_string())?,
            }
        }
        if let Some(case) = first {
            let _ = sweep.scenario(&case); // Ok or a typed error: only a panic breaks it
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------------
// The sweep files.

/// The format's documented example (`sim_tools::sweep::spec`), with a Monte-Carlo block, laid in
/// `scenarios/sweeps/` beside the shipped sweep.
const DOC_EXAMPLE: &str = r#"name = "speed x articulation"
base = "../paper/drive_turn_30deg_9ms.toml"
set = ["manoeuvre.duration_s=12"]

[[axis]]
key = "manoeuvre.speed_m_s"
range = { from = 5.0, to = 9.0, step = 0.5 }

[[axis]]
key = "manoeuvre.articulation_deg"
range = { from = 0, to = 30, step = 10 }

[[axis]]
key = "controller"
values = [{ type = "none" }, { type = "pid" }]
labels = ["none", "pid"]

[monte_carlo]
samples = 20
seed = 7
vary."terrain.friction" = { type = "uniform", low = 0.5, high = 0.9 }
vary."terrain.slope_deg" = { type = "normal", mean = 30.0, sd = 2.0, min = 25.0, max = 35.0 }
vary."manoeuvre.turn" = { type = "choice", values = ["uphill", "downhill"] }

[map]
x = "manoeuvre.speed_m_s"
y = "manoeuvre.articulation_deg"
"#;

const SWEEP_LINES: &[&str] = &[
    "{v}",
    "{v} = 1",
    "[{v}]",
    "name = {v}",
    "base = \"{v}\"",
    "base = {v}",
    "set = [\"{v}\"]",
    "set = [\"manoeuvre.duration_s={v}\"]",
    "set = [\"{v}=1\"]",
    "[[axis]]",
    "key = \"manoeuvre.speed_m_s\"",
    "key = {v}",
    "name = \"{v}\"",
    "values = [{v}]",
    "values = [{v}, {v}]",
    "labels = [{v}]",
    "range = { from = {v}, to = {v}, step = {v} }",
    "range = { from = 0, to = {v}, step = 1 }",
    "range = { from = {v}, to = 9223372036854775807, step = 1 }",
    "range = { from = 0.0, to = {v}, step = {v} }",
    "[monte_carlo]",
    "samples = {v}",
    "seed = {v}",
    "vary.\"terrain.friction\" = { type = \"uniform\", low = {v}, high = {v} }",
    "vary.\"terrain.friction\" = { type = \"uniform\", low = -{v}, high = {v} }",
    "vary.\"terrain.friction\" = { type = \"normal\", mean = {v}, sd = {v} }",
    "vary.\"terrain.friction\" = { type = \"normal\", mean = 0.7, sd = 0.1, min = {v}, max = {v} }",
    "vary.\"terrain.friction\" = { type = \"choice\", values = [{v}] }",
    "vary.{v} = { type = \"choice\", values = [1] }",
    "[map]",
    "x = {v}",
    "y = \"{v}\"",
    "figure = {v}",
    "critical = {v}",
];

const TOKENS: &[&str] = &[
    "[",
    "]",
    "[[",
    "]]",
    "{",
    "}",
    "=",
    ",",
    ".",
    "\"",
    "'",
    "\n",
    " ",
    "#",
    "name",
    "base",
    "set",
    "axis",
    "key",
    "values",
    "range",
    "from",
    "to",
    "step",
    "labels",
    "monte_carlo",
    "samples",
    "seed",
    "vary",
    "type",
    "uniform",
    "normal",
    "choice",
    "low",
    "high",
    "map",
    "x",
    "y",
    "1",
    "0.5",
    "-1",
    "1e308",
    "nan",
    "9223372036854775807",
];

proptest! {
    #![proptest_config(config(MUTATED_CASES))]

    #[test]
    fn sweep_parser_answers_mutated_files(doc in any::<bool>(), changes in mutations(SWEEP_LINES)) {
        let seed = if doc {
            DOC_EXAMPLE.to_owned()
        } else {
            std::fs::read_to_string(repo("scenarios/sweeps/paper_speed_articulation.sweep.toml"))
                .expect("the shipped sweep")
        };
        check_sweep(mutated(&seed, &changes))?;
    }
}

proptest! {
    #![proptest_config(config(RANDOM_CASES))]

    #[test]
    fn sweep_parser_answers_random_text(
        text in prop_oneof![
            prop::collection::vec(any::<char>(), 0..2048).prop_map(String::from_iter),
            prop::collection::vec(select(TOKENS), 0..256).prop_map(|t| t.concat()),
        ],
    ) {
        check_sweep(text)?;
    }
}

// ---------------------------------------------------------------------------------------------
// Sweep files built from parts.

/// Numbers of a generated sweep: ordinary ones, and the ends of the floats and of the
/// integers.
const SWEEP_NUMBERS: &[&str] = &[
    "0",
    "1",
    "2",
    "0.5",
    "0.9",
    "5.0",
    "9.0",
    "-1",
    "-0.0",
    "1e-308",
    "5e-324",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "-1.7976931348623157e308",
    "nan",
    "inf",
    "-inf",
    "100000",
    "100001",
    "4294967296",
    "9223372036854775807",
    "-9223372036854775808",
];

const SWEEP_KEYS: &[&str] = &[
    "manoeuvre.duration_s",
    "manoeuvre.brakes",
    "seed",
    "terrain.friction",
    "terrain.slope_deg",
    "controller",
    "no.such.key",
];

/// One axis: its key, and its values or a range of three numbers.
#[derive(Debug, Clone)]
struct GenAxis {
    key: &'static str,
    values: Option<Vec<&'static str>>,
    range: Option<[&'static str; 3]>,
    labels: Option<usize>,
}

/// One Monte-Carlo draw.
#[derive(Debug, Clone)]
enum GenDraw {
    Uniform(&'static str, &'static str),
    Normal([&'static str; 2], Option<[&'static str; 2]>),
    Choice(Vec<&'static str>),
}

/// The Monte-Carlo block: samples, seed and the draws by key.
type GenMonteCarlo = (&'static str, &'static str, Vec<(&'static str, GenDraw)>);

#[derive(Debug, Clone)]
struct GenSweep {
    base: &'static str,
    set: Vec<&'static str>,
    axes: Vec<GenAxis>,
    monte_carlo: Option<GenMonteCarlo>,
    map: Option<(&'static str, &'static str)>,
}

fn sweep_number() -> impl Strategy<Value = &'static str> {
    select(SWEEP_NUMBERS)
}

fn gen_axis() -> impl Strategy<Value = GenAxis> {
    let values = || prop::collection::vec(sweep_number(), 0..4);
    let range = || [sweep_number(), sweep_number(), sweep_number()];
    // Mostly one of the two, as the format wants; now and then both or neither.
    let either = prop_oneof![
        9 => values().prop_map(|v| (Some(v), None)),
        9 => range().prop_map(|r| (None, Some(r))),
        1 => (values(), range()).prop_map(|(v, r)| (Some(v), Some(r))),
        1 => Just((None, None)),
    ];
    (
        select(SWEEP_KEYS),
        either,
        prop::option::weighted(0.2, 0..5usize),
    )
        .prop_map(|(key, (values, range), labels)| GenAxis {
            key,
            values,
            range,
            labels,
        })
}

fn gen_draw() -> impl Strategy<Value = GenDraw> {
    prop_oneof![
        3 => (sweep_number(), sweep_number()).prop_map(|(lo, hi)| GenDraw::Uniform(lo, hi)),
        2 => (
            [sweep_number(), sweep_number()],
            prop::option::of([sweep_number(), sweep_number()]),
        )
            .prop_map(|(m, b)| GenDraw::Normal(m, b)),
        1 => prop::collection::vec(sweep_number(), 0..3).prop_map(GenDraw::Choice),
    ]
}

fn gen_sweep() -> impl Strategy<Value = GenSweep> {
    let base = select(
        &[
            "../paper/drive_turn_30deg_9ms.toml",
            "../examples/park.toml",
            "no_such_base.toml",
        ][..],
    );
    let set = prop::collection::vec(
        prop_oneof![
            8 => select(&[
                "manoeuvre.duration_s=1",
                "manoeuvre.duration_s=1e308",
                "seed=9223372036854775807",
                "terrain.friction=nan",
            ][..]),
            1 => select(&["x", "="][..]),
        ],
        0..3,
    );
    let monte_carlo = prop::option::weighted(
        0.6,
        (
            prop_oneof![
                6 => select(&["1", "2", "3"][..]),
                1 => select(&["0", "100000", "4294967295", "4294967296", "-1"][..]),
            ],
            prop_oneof![
                6 => select(&["0", "7", "9223372036854775807"][..]),
                1 => Just("18446744073709551616"),
            ],
            prop::collection::vec((select(SWEEP_KEYS), gen_draw()), 0..3),
        ),
    );
    let map = prop::option::weighted(0.3, (select(SWEEP_KEYS), select(SWEEP_KEYS)));
    (
        base,
        set,
        prop::collection::vec(gen_axis(), 0..3),
        monte_carlo,
        map,
    )
        .prop_map(|(base, set, axes, monte_carlo, map)| GenSweep {
            base,
            set,
            axes,
            monte_carlo,
            map,
        })
}

impl GenSweep {
    fn text(&self) -> String {
        let quoted = |v: &[&str]| {
            v.iter()
                .map(|s| format!("\"{s}\""))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut t = format!(
            "name = \"generated\"\nbase = \"{}\"\nset = [{}]\n",
            self.base,
            quoted(&self.set)
        );
        for a in &self.axes {
            t += &format!("[[axis]]\nkey = \"{}\"\n", a.key);
            if let Some(v) = &a.values {
                t += &format!("values = [{}]\n", v.join(", "));
            }
            if let Some([from, to, step]) = a.range {
                t += &format!("range = {{ from = {from}, to = {to}, step = {step} }}\n");
            }
            if let Some(n) = a.labels {
                let labels: Vec<String> = (0..n).map(|i| format!("L{i}")).collect();
                t += &format!(
                    "labels = [{}]\n",
                    quoted(&labels.iter().map(String::as_str).collect::<Vec<_>>())
                );
            }
        }
        if let Some((samples, seed, vary)) = &self.monte_carlo {
            t += &format!("[monte_carlo]\nsamples = {samples}\nseed = {seed}\n");
            let mut seen = Vec::new();
            for (key, draw) in vary {
                if seen.contains(key) {
                    continue; // a key drawn twice is a TOML error, not the draws' business
                }
                seen.push(*key);
                let d = match draw {
                    GenDraw::Uniform(lo, hi) => {
                        format!("{{ type = \"uniform\", low = {lo}, high = {hi} }}")
                    }
                    GenDraw::Normal([mean, sd], bounds) => {
                        let b = bounds
                            .map(|[lo, hi]| format!(", min = {lo}, max = {hi}"))
                            .unwrap_or_default();
                        format!("{{ type = \"normal\", mean = {mean}, sd = {sd}{b} }}")
                    }
                    GenDraw::Choice(v) => {
                        format!("{{ type = \"choice\", values = [{}] }}", v.join(", "))
                    }
                };
                t += &format!("vary.\"{key}\" = {d}\n");
            }
        }
        if let Some((x, y)) = self.map {
            t += &format!("[map]\nx = \"{x}\"\ny = \"{y}\"\n");
        }
        t
    }
}

proptest! {
    #![proptest_config(config(GENERATED_CASES))]

    /// Sweep files built from parts: ranges and draws at the ends of the floats and the
    /// integers, sample counts past the limit, keys swept twice, drawn and swept.
    #[test]
    fn sweep_parser_answers_generated_sweeps(sweep in gen_sweep()) {
        check_sweep(sweep.text())?;
    }
}

// ---------------------------------------------------------------------------------------------
// Inputs that once broke the sweep parser: plain tests, each run once.

fn once(text: String) {
    if let Err(e) = check_sweep(text) {
        panic!("{e}");
    }
}

/// `to - from` of an integer range overflowed 64 bits (a panic in a debug build, a wrapped and
/// wrong count in a release build) before it was taken in 128.
#[test]
fn an_integer_range_past_64_bits_is_refused() {
    for (from, to, step) in [
        ("-9223372036854775808", "9223372036854775807", "1"),
        (
            "-9223372036854775808",
            "9223372036854775807",
            "9223372036854775807",
        ),
        ("0", "9223372036854775807", "1"),
        ("-1", "9223372036854775807", "2"),
    ] {
        once(format!(
            "name = \"r\"\nbase = \"../paper/drive_turn_30deg_9ms.toml\"\n\
             [[axis]]\nkey = \"seed\"\nrange = {{ from = {from}, to = {to}, step = {step} }}\n"
        ));
    }
}

/// A uniform draw over a span wider than the largest float (high - low = inf) panicked in the
/// random number generator when the first case was drawn, after the file had been accepted.
#[test]
fn a_uniform_span_past_the_largest_float_is_refused() {
    for (low, high) in [
        ("-1e308", "1e308"),
        ("-1.7976931348623157e308", "1.7976931348623157e308"),
    ] {
        once(format!(
            "name = \"u\"\nbase = \"../paper/drive_turn_30deg_9ms.toml\"\n\
             [monte_carlo]\nsamples = 2\nseed = 1\n\
             vary.\"terrain.friction\" = {{ type = \"uniform\", low = {low}, high = {high} }}\n"
        ));
    }
}

/// Nesting 10 000 deep and keys of 40 000 names, where the sweep file holds values.
#[test]
fn deep_values_and_long_keys_are_refused() {
    for v in [Extreme::DeepArray, Extreme::DeepTable] {
        let v = v.text();
        once(format!(
            "name = \"d\"\nbase = \"../paper/drive_turn_30deg_9ms.toml\"\n\
             [[axis]]\nkey = \"description\"\nvalues = [{v}]\n"
        ));
    }
    let key = Extreme::DottedKey.text();
    once(format!(
        "name = \"k\"\nbase = \"../paper/drive_turn_30deg_9ms.toml\"\nset = [\"{key}=1\"]\n\
         [[axis]]\nkey = \"{key}\"\nvalues = [1, 2]\n"
    ));
}
