//! The sweep file's parser (`Sweep::from_str_with_base`) and its expansion into cases against
//! random and mutated input: `Ok` or its typed error naming the file, never a panic, an abort,
//! a stack overflow, an unbounded allocation or a hang. The other parsers are tested the same
//! way in `tests/tests/parsers.rs`, with the same mutations (deleted, duplicated, copied and
//! inserted lines, flipped characters, a cut, numbers and values replaced with extreme values).
//!
//! A sweep that loads is also expanded: its first and last case are drawn (the Monte-Carlo
//! draws happen there) and the first case's scenario is loaded from the base file with the
//! case's overrides, as the runner does before it runs anything.

use chassis_tests::repo;
use proptest::prelude::*;
use proptest::sample::{Index, select};
use proptest::test_runner::{Config, RngAlgorithm, RngSeed, TestCaseError};
use sim_tools::sweep::Sweep;
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

/// Cases per property over a mutated sweep file: a millisecond or two each in the dev profile
/// (the first case's base scenario is read from disk); the whole file takes about 2 s.
const MUTATED_CASES: u32 = 512;
/// Generated sweep files: most get past the TOML reader to the checks of their values.
const GENERATED_CASES: u32 = 1024;
/// Cases over arbitrary text: most are refused at the first character.
const RANDOM_CASES: u32 = 256;

/// The same draws on every run and machine, no `proptest-regressions` files, a bounded shrink.
fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(0x5eed_5eee9),
        max_shrink_iters: 512,
        max_shrink_time: 30_000,
        ..Config::default()
    }
}

/// The stack of the binary's main thread on Linux, where `chassis-sim sweep` reads the file.
const STACK_BYTES: usize = 8 << 20;
/// Far beyond any parse of these inputs (milliseconds), even on a loaded machine.
const DEADLINE: Duration = Duration::from_secs(20);

/// Run `check` on a thread of its own; a panic or a missed deadline fails the case.
fn guarded<F>(check: F) -> Result<(), TestCaseError>
where
    F: FnOnce() -> Result<(), String> + Send + 'static,
{
    let (tx, rx) = mpsc::channel();
    let worker = std::thread::Builder::new()
        .name("the sweep parser".into())
        .stack_size(STACK_BYTES)
        .spawn(move || {
            let _ = tx.send(check());
        })
        .map_err(|e| TestCaseError::fail(format!("cannot start a thread: {e}")))?;
    match rx.recv_timeout(DEADLINE) {
        Ok(answer) => {
            let _ = worker.join();
            answer.map_err(TestCaseError::fail)
        }
        Err(RecvTimeoutError::Timeout) => Err(TestCaseError::fail(format!(
            "no answer within {DEADLINE:?} (the worker is left running)"
        ))),
        Err(RecvTimeoutError::Disconnected) => {
            let message = match worker.join() {
                Err(payload) => payload
                    .downcast_ref::<&str>()
                    .map(|s| (*s).to_owned())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "(a payload that is not text)".to_owned()),
                Ok(()) => "the worker ended without an answer".to_owned(),
            };
            Err(TestCaseError::fail(format!(
                "the sweep parser panicked: {message}"
            )))
        }
    }
}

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
    guarded(move || {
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
// Extreme values and mutations (as in tests/tests/parsers.rs).

/// A value put in place of a number or into an inserted line; long ones built on use.
#[derive(Debug, Clone, Copy)]
enum Extreme {
    Text(&'static str),
    /// A 40 000-digit integer.
    Digits,
    /// An array nested 10 000 levels deep.
    DeepArray,
    /// An inline table nested 10 000 levels deep.
    DeepTable,
    /// A key of 40 000 dotted names.
    DottedKey,
}

impl Extreme {
    fn text(self) -> String {
        match self {
            Self::Text(t) => t.to_owned(),
            Self::Digits => "9".repeat(40_000),
            Self::DeepArray => format!("{}{}", "[".repeat(10_000), "]".repeat(10_000)),
            Self::DeepTable => format!("{}1{}", "{ a = ".repeat(10_000), " }".repeat(10_000)),
            Self::DottedKey => vec!["a"; 40_000].join("."),
        }
    }
}

const EXTREMES: &[Extreme] = &[
    Extreme::Text("1e308"),
    Extreme::Text("-1e308"),
    Extreme::Text("1.7976931348623157e308"),
    Extreme::Text("nan"),
    Extreme::Text("inf"),
    Extreme::Text("-inf"),
    Extreme::Text("0"),
    Extreme::Text("-0"),
    Extreme::Text("0.0"),
    Extreme::Text("-0.0"),
    Extreme::Text("1e-308"),
    Extreme::Text("5e-324"),
    Extreme::Text("-1"),
    Extreme::Text("1"),
    Extreme::Text("2"),
    Extreme::Text("4294967295"),
    Extreme::Text("4294967296"),
    Extreme::Text("100001"),
    Extreme::Text("9223372036854775807"),
    Extreme::Text("-9223372036854775808"),
    Extreme::Text("9223372036854775808"),
    Extreme::Text(""),
    Extreme::Text("\"text\""),
    Extreme::Text("true"),
    Extreme::Text("[]"),
    Extreme::Text("{}"),
    Extreme::Digits,
    Extreme::DeepArray,
    Extreme::DeepTable,
    Extreme::DottedKey,
];

const FLIPS: &[char] = &[
    '[', ']', '{', '}', '"', '\'', '=', '.', ',', '\n', '#', '-', '0', '9', 'e', ' ', '\\', '\0',
    'é', '\u{feff}',
];

#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(Index),
    DuplicateLine(Index),
    CopyLine {
        from: Index,
        to: Index,
    },
    InsertLine {
        at: Index,
        template: &'static str,
        value: Extreme,
    },
    FlipChar(Index, char),
    ReplaceNumber(Index, Extreme),
    /// What follows the `=` of a `key = value` line replaced.
    ReplaceValue(Index, Extreme),
    Truncate(Index),
}

impl Mutation {
    fn apply(&self, text: &str) -> String {
        let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
        match self {
            Self::ReplaceValue(i, value) => {
                let keyed: Vec<usize> = (0..lines.len())
                    .filter(|&k| lines[k].contains('='))
                    .collect();
                if keyed.is_empty() {
                    return text.to_owned();
                }
                let k = keyed[i.index(keyed.len())];
                let key = lines[k]
                    .split_once('=')
                    .map_or("", |(key, _)| key)
                    .to_owned();
                lines[k] = format!("{key}= {}", value.text());
            }
            Self::DeleteLine(i) if !lines.is_empty() => {
                lines.remove(i.index(lines.len()));
            }
            Self::DuplicateLine(i) if !lines.is_empty() => {
                let at = i.index(lines.len());
                lines.insert(at, lines[at].clone());
            }
            Self::CopyLine { from, to } if !lines.is_empty() => {
                let line = lines[from.index(lines.len())].clone();
                let to = to.index(lines.len());
                lines[to] = line;
            }
            Self::InsertLine {
                at,
                template,
                value,
            } => {
                let at = at.index(lines.len() + 1);
                lines.insert(at, template.replace("{v}", &value.text()));
            }
            Self::FlipChar(i, c) => {
                let chars: Vec<(usize, char)> = text.char_indices().collect();
                if chars.is_empty() {
                    return c.to_string();
                }
                let (at, old) = chars[i.index(chars.len())];
                return format!("{}{c}{}", &text[..at], &text[at + old.len_utf8()..]);
            }
            Self::ReplaceNumber(i, value) => {
                let spans = number_spans(text);
                if spans.is_empty() {
                    return text.to_owned();
                }
                let (start, end) = spans[i.index(spans.len())];
                return format!("{}{}{}", &text[..start], value.text(), &text[end..]);
            }
            Self::Truncate(i) => {
                let cuts: Vec<usize> = text.char_indices().map(|(k, _)| k).collect();
                return match cuts.len() {
                    0 => String::new(),
                    n => text[..cuts[i.index(n)]].to_owned(),
                };
            }
            _ => return text.to_owned(),
        }
        lines.join("\n")
    }
}

/// Byte spans of number-like tokens (a digit, or a sign before one, not inside a word).
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut spans = Vec::new();
    let mut k = 0;
    while k < b.len() {
        let word_before = k > 0 && (b[k - 1].is_ascii_alphanumeric() || b[k - 1] == b'_');
        let signed = (b[k] == b'-' || b[k] == b'+') && b.get(k + 1).is_some_and(u8::is_ascii_digit);
        if !word_before && (b[k].is_ascii_digit() || signed) {
            let start = k;
            k += 1;
            while k < b.len() && (b[k].is_ascii_digit() || b"._eE+-".contains(&b[k])) {
                k += 1;
            }
            spans.push((start, k));
        } else {
            k += 1;
        }
    }
    spans
}

fn mutations() -> impl Strategy<Value = Vec<Mutation>> {
    let one = prop_oneof![
        1 => any::<Index>().prop_map(Mutation::DeleteLine),
        1 => any::<Index>().prop_map(Mutation::DuplicateLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(from, to)| Mutation::CopyLine { from, to }),
        3 => (any::<Index>(), select(SWEEP_LINES), select(EXTREMES))
            .prop_map(|(at, template, value)| Mutation::InsertLine { at, template, value }),
        2 => (any::<Index>(), prop_oneof![select(FLIPS), any::<char>()])
            .prop_map(|(i, c)| Mutation::FlipChar(i, c)),
        4 => (any::<Index>(), select(EXTREMES)).prop_map(|(i, v)| Mutation::ReplaceNumber(i, v)),
        3 => (any::<Index>(), select(EXTREMES)).prop_map(|(i, v)| Mutation::ReplaceValue(i, v)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
    ];
    prop::collection::vec(one, 1..=4)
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
    fn sweep_parser_answers_mutated_files(doc in any::<bool>(), changes in mutations()) {
        let seed = if doc {
            DOC_EXAMPLE.to_owned()
        } else {
            std::fs::read_to_string(repo("scenarios/sweeps/paper_speed_articulation.sweep.toml"))
                .expect("the shipped sweep")
        };
        check_sweep(changes.iter().fold(seed, |t, m| m.apply(&t)))?;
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
