//! The project's TOML rule-base format: strict (`deny_unknown_fields`), terms and rules by name.
//!
//! ```toml
//! [system]                      # every key optional; defaults are MATLAB's mamfis
//! name = "example"
//! and_method = "min"            # min | prod
//! or_method = "max"             # max | probor
//! implication = "min"           # min | prod
//! aggregation = "max"           # max | sum | probor
//! defuzzification = "centroid"  # centroid | bisector | mom | som | lom
//! num_samples = 101
//!
//! [[inputs]]
//! name = "e"
//! range = [-3, 3]
//! terms = [
//!   { name = "N", mf = "trimf", params = [-3, -3, 0] },
//!   { name = "P", mf = "trimf", params = [0, 3, 3] },
//! ]
//!
//! [[outputs]]
//! name = "u"
//! range = [-1, 1]
//! terms = [
//!   { name = "N", mf = "trimf", params = [-1, -1, 0] },
//!   { name = "P", mf = "trimf", params = [0, 1, 1] },
//! ]
//!
//! [[rules]]
//! if = { e = "N" }              # inputs left out are "don't care"; "not N" negates
//! then = { u = "P" }            # outputs left out are not affected by the rule
//! weight = 1.0                  # optional, default 1
//! connective = "and"            # optional: and | or
//! ```

use super::{
    AggregationMethod, AndMethod, Connective, DEFAULT_NUM_SAMPLES, DefuzzMethod, Fis, FisError,
    FisSpec, ImplicationMethod, MembershipFunction, Methods, OrMethod, Rule, Term, TermRef,
    Variable,
};
use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileForm {
    #[serde(default)]
    system: SystemForm,
    inputs: Vec<VariableForm>,
    outputs: Vec<VariableForm>,
    rules: Vec<RuleForm>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct SystemForm {
    name: String,
    and_method: AndMethod,
    or_method: OrMethod,
    implication: ImplicationMethod,
    aggregation: AggregationMethod,
    defuzzification: DefuzzMethod,
    num_samples: usize,
}

impl Default for SystemForm {
    fn default() -> Self {
        SystemForm {
            name: "fis".to_string(),
            and_method: AndMethod::default(),
            or_method: OrMethod::default(),
            implication: ImplicationMethod::default(),
            aggregation: AggregationMethod::default(),
            defuzzification: DefuzzMethod::default(),
            num_samples: DEFAULT_NUM_SAMPLES,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VariableForm {
    name: String,
    range: [f64; 2],
    terms: Vec<TermForm>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TermForm {
    name: String,
    mf: String,
    params: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RuleForm {
    #[serde(rename = "if")]
    premise: BTreeMap<String, String>,
    #[serde(rename = "then")]
    conclusion: BTreeMap<String, String>,
    #[serde(default = "one")]
    weight: f64,
    #[serde(default)]
    connective: Connective,
}

fn one() -> f64 {
    1.0
}

pub(crate) fn parse(text: &str) -> Result<Fis, FisError> {
    let form: FileForm = toml::from_str(text).map_err(|e| syntax_error(text, &e))?;
    let inputs = variables("inputs", form.inputs)?;
    let outputs = variables("outputs", form.outputs)?;
    // Rules refer to variables by name, so the names are checked before the rules are read.
    let mut names = chassis_model::Checks::new();
    super::check_variables(&mut names, "inputs", &inputs);
    super::check_variables(&mut names, "outputs", &outputs);
    names.into_result().map_err(FisError::invalid_all)?;
    let rules = form
        .rules
        .into_iter()
        .enumerate()
        .map(|(i, r)| rule(&format!("rules[{i}]"), r, &inputs, &outputs))
        .collect::<Result<_, _>>()?;
    let s = form.system;
    Fis::new(FisSpec {
        name: s.name,
        methods: Methods {
            and: s.and_method,
            or: s.or_method,
            implication: s.implication,
            aggregation: s.aggregation,
            defuzzification: s.defuzzification,
        },
        num_samples: s.num_samples,
        inputs,
        outputs,
        rules,
    })
}

/// The parser's message already names unknown or missing keys; the line it points at names
/// the key of a wrongly typed value.
fn syntax_error(text: &str, e: &toml::de::Error) -> FisError {
    // A missing key's span is the whole table that lacks it: its first line (a comment,
    // often) is no place to point at.
    let missing = e.message().trim_start().starts_with("missing field");
    let location = match e.span() {
        Some(span) if !missing => {
            let line = text[..span.start].matches('\n').count() + 1;
            let src = text.lines().nth(line - 1).unwrap_or("").trim();
            format!("line {line} `{src}`")
        }
        _ => "file".to_string(),
    };
    FisError::Parse {
        file: super::error::IN_MEMORY.to_string(),
        location,
        message: e.message().trim().to_string(),
    }
}

fn variables(key: &str, forms: Vec<VariableForm>) -> Result<Vec<Variable>, FisError> {
    forms
        .into_iter()
        .enumerate()
        .map(|(i, v)| {
            let terms = v
                .terms
                .into_iter()
                .enumerate()
                .map(|(j, t)| {
                    let mf = MembershipFunction::from_name(&t.mf, &t.params)
                        .map_err(|m| FisError::invalid(format!("{key}[{i}].terms[{j}]"), m))?;
                    Ok(Term { name: t.name, mf })
                })
                .collect::<Result<_, FisError>>()?;
            Ok(Variable {
                name: v.name,
                range: v.range,
                terms,
            })
        })
        .collect()
}

fn rule(
    key: &str,
    form: RuleForm,
    inputs: &[Variable],
    outputs: &[Variable],
) -> Result<Rule, FisError> {
    Ok(Rule {
        antecedent: term_refs(&format!("{key}.if"), &form.premise, inputs)?,
        consequent: term_refs(&format!("{key}.then"), &form.conclusion, outputs)?,
        weight: form.weight,
        connective: form.connective,
    })
}

/// One reference per variable, in variable order; variables not named are `Any`.
fn term_refs(
    key: &str,
    named: &BTreeMap<String, String>,
    vars: &[Variable],
) -> Result<Vec<TermRef>, FisError> {
    if let Some(unknown) = named.keys().find(|n| !vars.iter().any(|v| &v.name == *n)) {
        let known: Vec<&str> = vars.iter().map(|v| v.name.as_str()).collect();
        return Err(FisError::invalid(
            format!("{key}.{unknown}"),
            format!("no such variable (expected one of {})", known.join(", ")),
        ));
    }
    vars.iter()
        .map(|v| match named.get(&v.name) {
            None => Ok(TermRef::Any),
            Some(text) => term_ref(text, v).ok_or_else(|| {
                let terms: Vec<&str> = v.terms.iter().map(|t| t.name.as_str()).collect();
                FisError::invalid(
                    format!("{key}.{}", v.name),
                    format!(
                        "unknown term `{text}` (expected one of {}, optionally as \"not <term>\")",
                        terms.join(", ")
                    ),
                )
            }),
        })
        .collect()
}

/// A term by exact name first, so a term that happens to start with "not " still resolves.
fn term_ref(text: &str, var: &Variable) -> Option<TermRef> {
    if let Some(i) = var.term_index(text) {
        return Some(TermRef::Is(i));
    }
    let negated = text.strip_prefix("not ")?.trim();
    var.term_index(negated).map(TermRef::Not)
}
