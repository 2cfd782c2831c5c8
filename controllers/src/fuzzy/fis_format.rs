//! MATLAB `.fis` text: import and export.
//!
//! ```text
//! [System]
//! Name='tipper'
//! Type='mamdani'
//! Version=2.0
//! NumInputs=1
//! NumOutputs=1
//! NumRules=1
//! AndMethod='min'
//! OrMethod='max'
//! ImpMethod='min'
//! AggMethod='max'
//! DefuzzMethod='centroid'
//!
//! [Input1]
//! Name='service'
//! Range=[0 10]
//! NumMFs=1
//! MF1='poor':'gaussmf',[1.5 0]
//!
//! [Output1]
//! ...
//!
//! [Rules]
//! 1, 1 (1) : 1
//! ```
//! A rule line lists one signed 1-based term index per input, a comma, one per output, the
//! weight in parentheses and the connective after the colon (1 = AND, 2 = OR). `%` starts a
//! comment, as in the toolbox's reader. The reader is strict: unknown sections or keys, missing
//! keys and counts that disagree are errors naming the section, key and line.
//!
//! `NumSamplePoints` is not part of MATLAB's format (it is an `evalfis` option); this writer adds
//! it to `[System]` only when it differs from 101, and this reader accepts it.

use super::{
    AggregationMethod, AndMethod, Connective, DEFAULT_NUM_SAMPLES, DefuzzMethod, Fis, FisError,
    FisSpec, ImplicationMethod, MembershipFunction, Methods, OrMethod, Rule, Term, TermRef,
    Variable,
};
use std::fmt::Write as _;

/// A `Key=Value` line with its position, for error messages.
#[derive(Debug)]
struct Entry {
    key: String,
    value: String,
    line: usize,
}

#[derive(Debug)]
struct Section {
    name: String,
    line: usize,
    entries: Vec<Entry>,
}

fn parse_error(location: String, message: impl Into<String>) -> FisError {
    FisError::Parse {
        file: super::error::IN_MEMORY.to_string(),
        location,
        message: message.into(),
    }
}

pub(crate) fn parse(text: &str) -> Result<Fis, FisError> {
    let sections = split_sections(text)?;
    let system = find_section(&sections, "System")?;
    let sys = SystemInfo::read(system)?;
    let inputs = (1..=sys.num_inputs)
        .map(|i| read_variable(find_section(&sections, &format!("Input{i}"))?))
        .collect::<Result<Vec<_>, _>>()?;
    let outputs = (1..=sys.num_outputs)
        .map(|i| read_variable(find_section(&sections, &format!("Output{i}"))?))
        .collect::<Result<Vec<_>, _>>()?;
    check_no_extra_sections(&sections, &sys)?;
    let rules_section = find_section(&sections, "Rules")?;
    let rules = read_rules(rules_section, &sys, &inputs, &outputs)?;
    Fis::new(FisSpec {
        name: sys.name,
        methods: sys.methods,
        num_samples: sys.num_samples,
        inputs,
        outputs,
        rules,
    })
}

/// Splits the text into sections of `Key=Value` lines (the `[Rules]` lines are kept whole, in
/// `value`, with an empty key).
fn split_sections(text: &str) -> Result<Vec<Section>, FisError> {
    let mut sections: Vec<Section> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let content = raw.split('%').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        if let Some(name) = content.strip_prefix('[').and_then(|s| s.strip_suffix(']')) {
            let name = name.trim().to_string();
            if sections.iter().any(|s| s.name == name) {
                return Err(parse_error(
                    format!("[{name}], line {line}"),
                    "the section appears twice",
                ));
            }
            sections.push(Section {
                name,
                line,
                entries: Vec::new(),
            });
            continue;
        }
        let Some(section) = sections.last_mut() else {
            return Err(parse_error(
                format!("line {line}"),
                format!("`{content}` comes before the first section ([System])"),
            ));
        };
        let entry = if section.name == "Rules" {
            Entry {
                key: String::new(),
                value: content.to_string(),
                line,
            }
        } else {
            let Some((key, value)) = content.split_once('=') else {
                return Err(parse_error(
                    format!("[{}], line {line}", section.name),
                    format!("expected `Key=Value`, got `{content}`"),
                ));
            };
            Entry {
                key: key.trim().to_string(),
                value: value.trim().to_string(),
                line,
            }
        };
        section.entries.push(entry);
    }
    Ok(sections)
}

fn find_section<'a>(sections: &'a [Section], name: &str) -> Result<&'a Section, FisError> {
    sections
        .iter()
        .find(|s| s.name == name)
        .ok_or_else(|| parse_error(format!("[{name}]"), "the section is missing"))
}

fn check_no_extra_sections(sections: &[Section], sys: &SystemInfo) -> Result<(), FisError> {
    for s in sections {
        let known = s.name == "System"
            || s.name == "Rules"
            || numbered(&s.name, "Input").is_some_and(|i| (1..=sys.num_inputs).contains(&i))
            || numbered(&s.name, "Output").is_some_and(|i| (1..=sys.num_outputs).contains(&i));
        if !known {
            return Err(parse_error(
                format!("[{}], line {}", s.name, s.line),
                format!(
                    "unexpected section (the system declares NumInputs={} and NumOutputs={})",
                    sys.num_inputs, sys.num_outputs
                ),
            ));
        }
    }
    Ok(())
}

fn numbered(name: &str, prefix: &str) -> Option<usize> {
    name.strip_prefix(prefix)?.parse().ok()
}

/// Looks keys up in a section and refuses unknown and repeated ones.
struct Keys<'a> {
    section: &'a Section,
}

impl<'a> Keys<'a> {
    fn new(section: &'a Section, allowed: impl Fn(&str) -> bool) -> Result<Self, FisError> {
        for (i, e) in section.entries.iter().enumerate() {
            if !allowed(&e.key) {
                return Err(parse_error(
                    format!("[{}] {}, line {}", section.name, e.key, e.line),
                    "unknown key",
                ));
            }
            if section.entries[..i].iter().any(|f| f.key == e.key) {
                return Err(parse_error(
                    format!("[{}] {}, line {}", section.name, e.key, e.line),
                    "the key appears twice",
                ));
            }
        }
        Ok(Keys { section })
    }

    fn optional(&self, key: &str) -> Option<&'a Entry> {
        self.section.entries.iter().find(|e| e.key == key)
    }

    fn required(&self, key: &str) -> Result<&'a Entry, FisError> {
        self.optional(key).ok_or_else(|| {
            parse_error(
                format!("[{}] {key}", self.section.name),
                format!(
                    "the key is missing (section starts at line {})",
                    self.section.line
                ),
            )
        })
    }

    fn location(&self, e: &Entry) -> String {
        format!("[{}] {}, line {}", self.section.name, e.key, e.line)
    }

    fn string(&self, key: &str) -> Result<String, FisError> {
        let e = self.required(key)?;
        quoted(&e.value).ok_or_else(|| {
            parse_error(
                self.location(e),
                format!("expected a quoted string like 'name', got `{}`", e.value),
            )
        })
    }

    fn count(&self, key: &str) -> Result<usize, FisError> {
        let e = self.required(key)?;
        self.count_of(e)
    }

    fn count_of(&self, e: &Entry) -> Result<usize, FisError> {
        e.value.parse().map_err(|_| {
            parse_error(
                self.location(e),
                format!("expected a whole number, got `{}`", e.value),
            )
        })
    }

    fn method<T>(
        &self,
        key: &str,
        from: fn(&str) -> Option<T>,
        all: &[&str],
    ) -> Result<T, FisError> {
        let name = self.string(key)?;
        from(&name).ok_or_else(|| {
            let e = self.optional(key).map_or(0, |e| e.line);
            parse_error(
                format!("[{}] {key}, line {e}", self.section.name),
                format!(
                    "unknown method '{name}' (expected one of {})",
                    all.join(", ")
                ),
            )
        })
    }
}

/// A single-quoted string, quotes removed.
fn quoted(text: &str) -> Option<String> {
    let inner = text.strip_prefix('\'')?.strip_suffix('\'')?;
    (!inner.contains('\'')).then(|| inner.to_string())
}

fn numbers(text: &str) -> Option<Vec<f64>> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().ok())
        .collect()
}

/// `[a b c]` as numbers.
fn bracketed(text: &str) -> Option<Vec<f64>> {
    numbers(text.strip_prefix('[')?.strip_suffix(']')?)
}

struct SystemInfo {
    name: String,
    methods: Methods,
    num_samples: usize,
    num_inputs: usize,
    num_outputs: usize,
    num_rules: usize,
}

fn names<T: Copy>(all: &[T], name: fn(T) -> &'static str) -> Vec<&'static str> {
    all.iter().map(|m| name(*m)).collect()
}

impl SystemInfo {
    const KEYS: [&'static str; 12] = [
        "Name",
        "Type",
        "Version",
        "NumInputs",
        "NumOutputs",
        "NumRules",
        "AndMethod",
        "OrMethod",
        "ImpMethod",
        "AggMethod",
        "DefuzzMethod",
        "NumSamplePoints",
    ];

    fn read(section: &Section) -> Result<Self, FisError> {
        let keys = Keys::new(section, |k| Self::KEYS.contains(&k))?;
        let kind = keys.string("Type")?;
        if kind != "mamdani" {
            let e = keys.required("Type")?;
            return Err(parse_error(
                keys.location(e),
                format!("only 'mamdani' systems are supported, got '{kind}'"),
            ));
        }
        let num_samples = match keys.optional("NumSamplePoints") {
            Some(e) => {
                let n = keys.count_of(e)?;
                if !(2..=super::MAX_NUM_SAMPLES).contains(&n) {
                    return Err(parse_error(
                        keys.location(e),
                        format!(
                            "NumSamplePoints needs 2..={} points, got {n}",
                            super::MAX_NUM_SAMPLES
                        ),
                    ));
                }
                n
            }
            None => DEFAULT_NUM_SAMPLES,
        };
        let methods = Methods {
            and: keys.method(
                "AndMethod",
                AndMethod::from_name,
                &names(AndMethod::ALL, AndMethod::name),
            )?,
            or: keys.method(
                "OrMethod",
                OrMethod::from_name,
                &names(OrMethod::ALL, OrMethod::name),
            )?,
            implication: keys.method(
                "ImpMethod",
                ImplicationMethod::from_name,
                &names(ImplicationMethod::ALL, ImplicationMethod::name),
            )?,
            aggregation: keys.method(
                "AggMethod",
                AggregationMethod::from_name,
                &names(AggregationMethod::ALL, AggregationMethod::name),
            )?,
            defuzzification: keys.method(
                "DefuzzMethod",
                DefuzzMethod::from_name,
                &names(DefuzzMethod::ALL, DefuzzMethod::name),
            )?,
        };
        Ok(SystemInfo {
            name: keys.string("Name")?,
            methods,
            num_samples,
            num_inputs: keys.count("NumInputs")?,
            num_outputs: keys.count("NumOutputs")?,
            num_rules: keys.count("NumRules")?,
        })
    }
}

fn read_variable(section: &Section) -> Result<Variable, FisError> {
    let keys = Keys::new(section, |k| {
        matches!(k, "Name" | "Range" | "NumMFs") || numbered(k, "MF").is_some_and(|i| i >= 1)
    })?;
    let name = keys.string("Name")?;
    let range_entry = keys.required("Range")?;
    let range = match bracketed(&range_entry.value).as_deref() {
        Some(&[lo, hi]) => [lo, hi],
        _ => {
            return Err(parse_error(
                keys.location(range_entry),
                format!("expected [lo hi], got `{}`", range_entry.value),
            ));
        }
    };
    let num_mfs = keys.count("NumMFs")?;
    let terms = (1..=num_mfs)
        .map(|i| {
            let e = keys.required(&format!("MF{i}"))?;
            read_term(&e.value).map_err(|m| parse_error(keys.location(e), m))
        })
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(extra) = section
        .entries
        .iter()
        .find(|e| numbered(&e.key, "MF").is_some_and(|i| i > num_mfs))
    {
        return Err(parse_error(
            keys.location(extra),
            format!("NumMFs={num_mfs}, so this membership function is one too many"),
        ));
    }
    Ok(Variable { name, range, terms })
}

/// `'NB':'trimf',[-3 -2 -1]`
fn read_term(value: &str) -> Result<Term, String> {
    let expected = || format!("expected 'name':'type',[params], got `{value}`");
    let (label, rest) = value.split_once(':').ok_or_else(expected)?;
    let (kind, params) = rest.split_once(',').ok_or_else(expected)?;
    let name = quoted(label.trim()).ok_or_else(expected)?;
    let kind = quoted(kind.trim()).ok_or_else(expected)?;
    let params = bracketed(params.trim()).ok_or_else(expected)?;
    let mf = MembershipFunction::from_name(&kind, &params)?;
    Ok(Term { name, mf })
}

fn read_rules(
    section: &Section,
    sys: &SystemInfo,
    inputs: &[Variable],
    outputs: &[Variable],
) -> Result<Vec<Rule>, FisError> {
    if section.entries.len() != sys.num_rules {
        return Err(parse_error(
            "[System] NumRules".to_string(),
            format!(
                "declares {} rules but [Rules] (line {}) lists {}",
                sys.num_rules,
                section.line,
                section.entries.len()
            ),
        ));
    }
    section
        .entries
        .iter()
        .enumerate()
        .map(|(i, e)| {
            read_rule(&e.value, inputs, outputs)
                .map_err(|m| parse_error(format!("[Rules] rule {}, line {}", i + 1, e.line), m))
        })
        .collect()
}

/// `1 -2 0, 3 (0.5) : 1`
fn read_rule(text: &str, inputs: &[Variable], outputs: &[Variable]) -> Result<Rule, String> {
    let expected = || format!("expected `antecedents, consequents (weight) : 1|2`, got `{text}`");
    let (lhs, rest) = text.split_once(',').ok_or_else(expected)?;
    let (rhs, rest) = rest.split_once('(').ok_or_else(expected)?;
    let (weight, rest) = rest.split_once(')').ok_or_else(expected)?;
    let connective = rest.trim().strip_prefix(':').ok_or_else(expected)?.trim();
    let antecedent = indices("antecedent", lhs, inputs)?;
    let consequent = indices("consequent", rhs, outputs)?;
    let weight: f64 = weight
        .trim()
        .parse()
        .map_err(|_| format!("the weight `{}` is not a number", weight.trim()))?;
    let connective = match connective {
        "1" => Connective::And,
        "2" => Connective::Or,
        other => {
            return Err(format!(
                "the connective must be 1 (AND) or 2 (OR), got `{other}`"
            ));
        }
    };
    Ok(Rule {
        antecedent,
        consequent,
        weight,
        connective,
    })
}

fn indices(part: &str, text: &str, vars: &[Variable]) -> Result<Vec<TermRef>, String> {
    let values: Vec<i64> = text
        .split_whitespace()
        .map(|s| {
            s.parse()
                .map_err(|_| format!("`{s}` in the {part} is not a whole number"))
        })
        .collect::<Result<_, _>>()?;
    if values.len() != vars.len() {
        return Err(format!(
            "the {part} has {} indices for {} variables",
            values.len(),
            vars.len()
        ));
    }
    values
        .iter()
        .zip(vars)
        .map(|(&v, var)| {
            if v.unsigned_abs() as usize > var.terms.len() {
                Err(format!(
                    "index {v} in the {part}: `{}` has only {} terms",
                    var.name,
                    var.terms.len()
                ))
            } else {
                Ok(TermRef::from_matlab(v))
            }
        })
        .collect()
}

/// Writes the MATLAB text. `{}` on an f64 prints the shortest decimal that reads back to the
/// same bits, which is what makes the round trip exact.
pub(crate) fn write(spec: &FisSpec) -> String {
    let mut out = String::new();
    let m = spec.methods;
    // Writing into a String cannot fail; the results are ignored for that reason.
    let _ = writeln!(out, "[System]");
    let _ = writeln!(out, "Name='{}'", spec.name);
    let _ = writeln!(out, "Type='mamdani'");
    let _ = writeln!(out, "Version=2.0");
    let _ = writeln!(out, "NumInputs={}", spec.inputs.len());
    let _ = writeln!(out, "NumOutputs={}", spec.outputs.len());
    let _ = writeln!(out, "NumRules={}", spec.rules.len());
    let _ = writeln!(out, "AndMethod='{}'", m.and.name());
    let _ = writeln!(out, "OrMethod='{}'", m.or.name());
    let _ = writeln!(out, "ImpMethod='{}'", m.implication.name());
    let _ = writeln!(out, "AggMethod='{}'", m.aggregation.name());
    let _ = writeln!(out, "DefuzzMethod='{}'", m.defuzzification.name());
    if spec.num_samples != DEFAULT_NUM_SAMPLES {
        let _ = writeln!(out, "NumSamplePoints={}", spec.num_samples);
    }
    for (i, v) in spec.inputs.iter().enumerate() {
        write_variable(&mut out, &format!("Input{}", i + 1), v);
    }
    for (i, v) in spec.outputs.iter().enumerate() {
        write_variable(&mut out, &format!("Output{}", i + 1), v);
    }
    let _ = writeln!(out, "\n[Rules]");
    for r in &spec.rules {
        let _ = writeln!(out, "{}", rule_line(r));
    }
    out
}

fn write_variable(out: &mut String, section: &str, v: &Variable) {
    let _ = writeln!(out, "\n[{section}]");
    let _ = writeln!(out, "Name='{}'", v.name);
    let _ = writeln!(out, "Range=[{} {}]", v.range[0], v.range[1]);
    let _ = writeln!(out, "NumMFs={}", v.terms.len());
    for (j, t) in v.terms.iter().enumerate() {
        let _ = writeln!(
            out,
            "MF{}='{}':'{}',[{}]",
            j + 1,
            t.name,
            t.mf.name(),
            join(&t.mf.params())
        );
    }
}

fn join(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

fn rule_line(r: &Rule) -> String {
    let refs = |refs: &[TermRef]| {
        refs.iter()
            .map(|t| t.to_matlab().to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    let connective = match r.connective {
        Connective::And => 1,
        Connective::Or => 2,
    };
    format!(
        "{}, {} ({}) : {connective}",
        refs(&r.antecedent),
        refs(&r.consequent),
        r.weight
    )
}
