//! What the parsers' property tests share (`tests/tests/parsers.rs`, and the sweep file's in
//! `sim/tools/tests/sweep_parser.rs`): the proptest configuration, one case run on a thread of its
//! own with a deadline, and the extreme values and mutations of a text file.

use proptest::prelude::*;
use proptest::sample::{Index, select};
use proptest::test_runner::{Config, RngAlgorithm, RngSeed, TestCaseError};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

/// The same draws on every run and machine, no `proptest-regressions` files, and a bounded
/// shrink (a failing case is reported with its smallest input found within it).
pub fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(0x00c4_a551_5eed),
        max_shrink_iters: 512,
        max_shrink_time: 30_000,
        ..Config::default()
    }
}

// ---------------------------------------------------------------------------------------------
// Running one case: its own thread, the binary's stack, a deadline.

/// The stack of the binary's main thread on Linux, where `chassis-sim` reads its inputs.
pub const STACK_BYTES: usize = 8 << 20;
/// Far beyond any parse of these inputs (milliseconds), even on a loaded machine.
pub const DEADLINE: Duration = Duration::from_secs(20);

/// Run `check` on a thread of its own. `Err` from it is a broken promise of the parser (an error
/// message without the file, say); a panic or a missed deadline fails the case too.
pub fn guarded<F>(what: &str, check: F) -> Result<(), TestCaseError>
where
    F: FnOnce() -> Result<(), String> + Send + 'static,
{
    let (tx, rx) = mpsc::channel();
    let worker = std::thread::Builder::new()
        .name(what.to_owned())
        .stack_size(STACK_BYTES)
        .spawn(move || {
            let _ = tx.send(check());
        })
        .map_err(|e| TestCaseError::fail(format!("{what}: cannot start a thread: {e}")))?;
    match rx.recv_timeout(DEADLINE) {
        Ok(answer) => {
            let _ = worker.join();
            answer.map_err(|m| TestCaseError::fail(format!("{what}: {m}")))
        }
        Err(RecvTimeoutError::Timeout) => Err(TestCaseError::fail(format!(
            "{what}: no answer within {DEADLINE:?} (the worker is left running)"
        ))),
        Err(RecvTimeoutError::Disconnected) => {
            let message = match worker.join() {
                Err(payload) => panic_message(payload.as_ref()),
                Ok(()) => "the worker ended without an answer".to_owned(),
            };
            Err(TestCaseError::fail(format!("{what} panicked: {message}")))
        }
    }
}

pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(a payload that is not text)".to_owned())
}

// ---------------------------------------------------------------------------------------------
// Extreme values and mutations of a text file.

/// A value put in place of a number or into an inserted line. Long ones are built on use, so a
/// failing case prints as a short name.
#[derive(Debug, Clone, Copy)]
pub enum Extreme {
    Text(&'static str),
    /// A 40 000-digit integer.
    Digits,
    /// An array nested 10 000 levels deep.
    DeepArray,
    /// An inline table nested 10 000 levels deep.
    DeepTable,
    /// A key of 40 000 dotted names.
    DottedKey,
    /// A 100 000-character string.
    LongString,
}

impl Extreme {
    pub fn text(self) -> String {
        match self {
            Self::Text(t) => t.to_owned(),
            Self::Digits => "9".repeat(40_000),
            Self::DeepArray => format!("{}{}", "[".repeat(10_000), "]".repeat(10_000)),
            Self::DeepTable => format!("{}1{}", "{ a = ".repeat(10_000), " }".repeat(10_000)),
            Self::DottedKey => vec!["a"; 40_000].join("."),
            Self::LongString => format!("\"{}\"", "x".repeat(100_000)),
        }
    }
}

pub const EXTREMES: &[Extreme] = &[
    Extreme::Text("1e308"),
    Extreme::Text("-1e308"),
    Extreme::Text("1.7976931348623157e308"),
    Extreme::Text("1e309"),
    Extreme::Text("nan"),
    Extreme::Text("-nan"),
    Extreme::Text("NaN"),
    Extreme::Text("inf"),
    Extreme::Text("-inf"),
    Extreme::Text("Infinity"),
    Extreme::Text("0"),
    Extreme::Text("-0"),
    Extreme::Text("0.0"),
    Extreme::Text("-0.0"),
    Extreme::Text("1e-308"),
    Extreme::Text("5e-324"),
    Extreme::Text("-1"),
    Extreme::Text("1"),
    Extreme::Text("2"),
    Extreme::Text("1e30"),
    Extreme::Text("1e300"),
    Extreme::Text("4294967296"),
    Extreme::Text("9223372036854775807"),
    Extreme::Text("-9223372036854775808"),
    Extreme::Text("9223372036854775808"),
    Extreme::Text("18446744073709551616"),
    Extreme::Text("0x7fffffffffffffff"),
    Extreme::Text("1_000"),
    Extreme::Text("1e"),
    Extreme::Text(""),
    Extreme::Text("\"text\""),
    Extreme::Text("true"),
    Extreme::Text("1979-05-27T07:32:00Z"),
    Extreme::Text("[]"),
    Extreme::Text("{}"),
    Extreme::Digits,
    Extreme::DeepArray,
    Extreme::DeepTable,
    Extreme::DottedKey,
    Extreme::LongString,
];

/// Characters that mean something to one of the formats, and a few that mean trouble.
pub const FLIPS: &[char] = &[
    '[',
    ']',
    '{',
    '}',
    '"',
    '\'',
    '=',
    '.',
    ',',
    ':',
    '(',
    ')',
    '\n',
    '\r',
    '#',
    '%',
    '-',
    '+',
    '0',
    '9',
    'e',
    ' ',
    '\t',
    '\\',
    '\0',
    'é',
    '\u{feff}',
    '\u{202e}',
    '\u{10ffff}',
];

/// One change to a text.
#[derive(Debug, Clone)]
pub enum Mutation {
    DeleteLine(Index),
    DuplicateLine(Index),
    /// Line `to` replaced by a copy of line `from`.
    CopyLine {
        from: Index,
        to: Index,
    },
    /// A line of the format (a template with `{v}` standing for the value) inserted.
    InsertLine {
        at: Index,
        template: &'static str,
        value: Extreme,
    },
    FlipChar(Index, char),
    /// A number-like token replaced.
    ReplaceNumber(Index, Extreme),
    /// What follows the `=` of a `key = value` line replaced: every key of the file is reached
    /// with the file's structure kept.
    ReplaceValue(Index, Extreme),
    Truncate(Index),
}

impl Mutation {
    pub fn apply(&self, text: &str) -> String {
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
            Self::FlipChar(i, c) => return flip(text, i, *c),
            Self::ReplaceNumber(i, value) => return replace_number(text, i, &value.text()),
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

pub fn flip(text: &str, i: &Index, c: char) -> String {
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    if chars.is_empty() {
        return c.to_string();
    }
    let (at, old) = chars[i.index(chars.len())];
    format!("{}{c}{}", &text[..at], &text[at + old.len_utf8()..])
}

/// Byte spans of number-like tokens: a digit (or a sign before one) not inside a word, and what
/// follows of digits, `.`, `e`, `E`, `+`, `-`, `_`.
pub fn number_spans(text: &str) -> Vec<(usize, usize)> {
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

pub fn replace_number(text: &str, i: &Index, value: &str) -> String {
    let spans = number_spans(text);
    if spans.is_empty() {
        return text.to_owned();
    }
    let (start, end) = spans[i.index(spans.len())];
    format!("{}{value}{}", &text[..start], &text[end..])
}

pub fn extreme() -> impl Strategy<Value = Extreme> {
    select(EXTREMES)
}

/// One to four changes, numbers and inserted lines the likeliest: they reach past the syntax
/// into the checks of values.
pub fn mutations(templates: &'static [&'static str]) -> impl Strategy<Value = Vec<Mutation>> {
    let one = prop_oneof![
        1 => any::<Index>().prop_map(Mutation::DeleteLine),
        1 => any::<Index>().prop_map(Mutation::DuplicateLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(from, to)| Mutation::CopyLine { from, to }),
        3 => (any::<Index>(), select(templates), extreme())
            .prop_map(|(at, template, value)| Mutation::InsertLine { at, template, value }),
        2 => (any::<Index>(), prop_oneof![select(FLIPS), any::<char>()])
            .prop_map(|(i, c)| Mutation::FlipChar(i, c)),
        4 => (any::<Index>(), extreme()).prop_map(|(i, v)| Mutation::ReplaceNumber(i, v)),
        3 => (any::<Index>(), extreme()).prop_map(|(i, v)| Mutation::ReplaceValue(i, v)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
    ];
    prop::collection::vec(one, 1..=4)
}

pub fn mutated(text: &str, mutations: &[Mutation]) -> String {
    mutations.iter().fold(text.to_owned(), |t, m| m.apply(&t))
}

/// Arbitrary characters, or the format's tokens strung together at random.
pub fn random_text(tokens: &'static [&'static str]) -> impl Strategy<Value = String> {
    prop_oneof![
        prop::collection::vec(any::<char>(), 0..2048).prop_map(String::from_iter),
        prop::collection::vec(select(tokens), 0..256).prop_map(|t| t.concat()),
    ]
}
