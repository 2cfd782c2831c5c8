//! A Mamdani fuzzy inference engine that evaluates rule bases to the same numbers as MATLAB's
//! Fuzzy Logic Toolbox (`mamfis` defaults, `evalfis` sampling and edge cases).
//!
//! A [`Fis`] is built once from a [`FisSpec`] (validated, then frozen) and evaluated with
//! [`Fis::eval`]. Rule bases are read from this project's TOML format or imported from MATLAB
//! `.fis` files with [`Fis::load`], and written back as `.fis` text with [`Fis::to_fis_string`].
//!
//! Evaluation, as `evalfis` does it:
//! 1. each input is clipped to its range and fuzzified by every term;
//! 2. a rule's firing strength is the AND (or OR) of its antecedent degrees, times its weight;
//!    a "don't care" antecedent counts as 1 under AND and 0 under OR, a negated one as `1 - mu`;
//! 3. if no rule fires at all, every output is the middle of its range;
//! 4. otherwise each output's universe is sampled at `num_samples` (101) evenly spaced points
//!    `lo + k (hi - lo) / (n - 1)`, each rule's consequent set is cut (min) or scaled (prod) by
//!    its firing strength, the sets are aggregated (max, sum or probor) and defuzzified.

mod engine;
mod error;
mod fis_format;
pub mod membership;
mod toml_format;

pub use error::FisError;
pub use membership::MembershipFunction;

use chassis_model::Checks;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The evaluation stays exact to MATLAB's default number of output samples.
pub const DEFAULT_NUM_SAMPLES: usize = 101;

macro_rules! method_enum {
    ($(#[$doc:meta])* $name:ident { $($variant:ident => $text:literal),+ $(,)? }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
        #[serde(rename_all = "lowercase")]
        pub enum $name {
            // The first variant listed is MATLAB's default.
            #[default]
            $($variant),+
        }

        impl $name {
            /// All choices, in the order MATLAB lists them.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];

            /// The name MATLAB (and the TOML format) uses.
            pub fn name(self) -> &'static str {
                match self { $($name::$variant => $text),+ }
            }

            /// The choice with MATLAB's name, if there is one.
            pub fn from_name(text: &str) -> Option<Self> {
                Self::ALL.iter().copied().find(|m| m.name() == text)
            }
        }
    };
}

method_enum!(
    /// How an AND rule combines its antecedents (`AndMethod`).
    AndMethod { Min => "min", Prod => "prod" }
);
method_enum!(
    /// How an OR rule combines its antecedents (`OrMethod`).
    OrMethod { Max => "max", Probor => "probor" }
);
method_enum!(
    /// How a firing strength shapes a consequent set (`ImpMethod`): clip or scale.
    ImplicationMethod { Min => "min", Prod => "prod" }
);
method_enum!(
    /// How the rules' consequent sets of one output are combined (`AggMethod`).
    AggregationMethod { Max => "max", Sum => "sum", Probor => "probor" }
);
method_enum!(
    /// How the aggregated set becomes a number (`DefuzzMethod`). `som`/`lom` are MATLAB's:
    /// the maximising point smallest/largest in magnitude (first one on a tie).
    DefuzzMethod {
        Centroid => "centroid",
        Bisector => "bisector",
        Mom => "mom",
        Som => "som",
        Lom => "lom",
    }
);

/// The inference operators; the default is MATLAB's `mamfis`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Methods {
    pub and: AndMethod,
    pub or: OrMethod,
    pub implication: ImplicationMethod,
    pub aggregation: AggregationMethod,
    pub defuzzification: DefuzzMethod,
}

/// A linguistic term of a variable: a name and its membership function.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    pub name: String,
    pub mf: MembershipFunction,
}

/// An input or output variable: its universe `[lo, hi]` and its terms, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub range: [f64; 2],
    pub terms: Vec<Term>,
}

impl Variable {
    /// The index of the term with this name.
    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name == name)
    }
}

/// Which term of a variable a rule refers to (indices are 0-based into `Variable::terms`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TermRef {
    /// MATLAB's 0: the variable does not take part in this rule.
    Any,
    Is(usize),
    /// MATLAB's negative index: `1 - mu`.
    Not(usize),
}

impl TermRef {
    /// From MATLAB's 1-based signed index.
    pub fn from_matlab(index: i64) -> Self {
        match index {
            0 => TermRef::Any,
            i if i > 0 => TermRef::Is((i - 1) as usize),
            i => TermRef::Not((-i - 1) as usize),
        }
    }

    /// To MATLAB's 1-based signed index.
    pub fn to_matlab(self) -> i64 {
        match self {
            TermRef::Any => 0,
            TermRef::Is(i) => i as i64 + 1,
            TermRef::Not(i) => -(i as i64 + 1),
        }
    }

    fn index(self) -> Option<usize> {
        match self {
            TermRef::Any => None,
            TermRef::Is(i) | TermRef::Not(i) => Some(i),
        }
    }
}

/// How a rule joins its antecedents.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Connective {
    #[default]
    And,
    Or,
}

/// One rule: a term reference per input, one per output, a weight in `[0, 1]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    pub antecedent: Vec<TermRef>,
    pub consequent: Vec<TermRef>,
    pub weight: f64,
    pub connective: Connective,
}

/// Everything that defines a system, before validation. Build a [`Fis`] from it.
#[derive(Debug, Clone, PartialEq)]
pub struct FisSpec {
    pub name: String,
    pub methods: Methods,
    /// Points at which each output universe is sampled (MATLAB's `NumSamplePoints`, 101).
    pub num_samples: usize,
    pub inputs: Vec<Variable>,
    pub outputs: Vec<Variable>,
    pub rules: Vec<Rule>,
}

/// A validated, immutable Mamdani system, ready to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct Fis {
    spec: FisSpec,
    /// Per output, per term: the membership function sampled on the output grid. Computed once,
    /// as the toolbox does when a system is loaded.
    sampled_terms: Vec<Vec<Vec<f64>>>,
}

impl Fis {
    /// Validates a specification and freezes it. Errors name the offending key, e.g.
    /// `inputs[1].terms[2]` or `rules[4].weight`.
    pub fn new(spec: FisSpec) -> Result<Self, FisError> {
        validate(&spec)?;
        let sampled_terms = spec
            .outputs
            .iter()
            .map(|v| engine::sample_terms(v, spec.num_samples))
            .collect();
        Ok(Fis {
            spec,
            sampled_terms,
        })
    }

    /// Reads a rule base, choosing the format by extension: `.toml` (this project's format) or
    /// `.fis` (MATLAB). Errors name the file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, FisError> {
        let path = path.as_ref();
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let parse = match ext.as_deref() {
            Some("toml") => Self::from_toml_str,
            Some("fis") => Self::from_fis_str,
            _ => {
                return Err(FisError::UnknownFormat {
                    file: path.to_path_buf(),
                });
            }
        };
        let text = std::fs::read_to_string(path).map_err(|source| FisError::Read {
            file: path.to_path_buf(),
            source,
        })?;
        parse(&text).map_err(|e| e.in_file(&path.display().to_string()))
    }

    /// Parses this project's TOML rule-base format (see `assets/fuzzy/README.md`).
    pub fn from_toml_str(text: &str) -> Result<Self, FisError> {
        toml_format::parse(text)
    }

    /// Parses MATLAB `.fis` text.
    pub fn from_fis_str(text: &str) -> Result<Self, FisError> {
        fis_format::parse(text)
    }

    /// Writes the system as MATLAB `.fis` text. Numbers are written in their shortest exact form,
    /// so reading the text back gives a bitwise identical system.
    pub fn to_fis_string(&self) -> String {
        fis_format::write(&self.spec)
    }

    pub fn spec(&self) -> &FisSpec {
        &self.spec
    }

    pub fn name(&self) -> &str {
        &self.spec.name
    }

    pub fn inputs(&self) -> &[Variable] {
        &self.spec.inputs
    }

    pub fn outputs(&self) -> &[Variable] {
        &self.spec.outputs
    }

    pub fn rules(&self) -> &[Rule] {
        &self.spec.rules
    }

    pub fn methods(&self) -> Methods {
        self.spec.methods
    }

    /// The index of the input with this name.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.spec.inputs.iter().position(|v| v.name == name)
    }

    /// The index of the output with this name.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.spec.outputs.iter().position(|v| v.name == name)
    }
}

/// The most points an output universe may be sampled at. The toolbox's default is 101 and a
/// finer grid than this moves a centroid by less than a hundred-thousandth of the universe; a
/// number far larger is a mistake, and each output term keeps its samples in memory.
pub const MAX_NUM_SAMPLES: usize = 100_001;

/// Every problem with a specification, each at its key.
fn validate(spec: &FisSpec) -> Result<(), FisError> {
    let mut c = Checks::new();
    check_name(&mut c, "name", &spec.name);
    if !(2..=MAX_NUM_SAMPLES).contains(&spec.num_samples) {
        c.fail(
            "num_samples",
            format!(
                "needs 2..={MAX_NUM_SAMPLES} points, got {}",
                spec.num_samples
            ),
        );
    }
    check_variables(&mut c, "inputs", &spec.inputs);
    check_variables(&mut c, "outputs", &spec.outputs);
    for (i, rule) in spec.rules.iter().enumerate() {
        check_rule(&mut c, &format!("rules[{i}]"), rule, spec);
    }
    c.into_result().map_err(FisError::invalid_all)
}

/// Names end up between single quotes in `.fis` files, so quotes and line breaks are refused.
fn check_name(c: &mut Checks, key: &str, name: &str) {
    if name.trim().is_empty() {
        c.fail(key, "the name is empty");
    } else if name.contains(['\'', '%']) || name.chars().any(char::is_control) {
        c.fail(
            key,
            format!("the name `{name}` contains a quote, `%` or a control character"),
        );
    }
}

/// Each variable's name (once), its range and its terms (each named once).
pub(crate) fn check_variables(c: &mut Checks, key: &str, vars: &[Variable]) {
    if vars.is_empty() {
        c.fail(key, "at least one variable is needed");
    }
    for (i, v) in vars.iter().enumerate() {
        let vkey = format!("{key}[{i}]");
        check_name(c, &format!("{vkey}.name"), &v.name);
        if vars[..i].iter().any(|w| w.name == v.name) {
            c.fail(
                &format!("{vkey}.name"),
                format!("the name `{}` is used twice", v.name),
            );
        }
        let [lo, hi] = v.range;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            c.fail(
                &format!("{vkey}.range"),
                format!("needs finite lo < hi, got [{lo} {hi}]"),
            );
        }
        if v.terms.is_empty() {
            c.fail(&format!("{vkey}.terms"), "no terms");
        }
        for (j, t) in v.terms.iter().enumerate() {
            let tkey = format!("{vkey}.terms[{j}].name");
            check_name(c, &tkey, &t.name);
            if v.terms[..j].iter().any(|u| u.name == t.name) {
                c.fail(&tkey, format!("the term `{}` is defined twice", t.name));
            }
        }
    }
}

fn check_rule(c: &mut Checks, key: &str, rule: &Rule, spec: &FisSpec) {
    check_refs(
        c,
        &format!("{key}.antecedent"),
        &rule.antecedent,
        &spec.inputs,
    );
    check_refs(
        c,
        &format!("{key}.consequent"),
        &rule.consequent,
        &spec.outputs,
    );
    // The toolbox refuses a rule without a premise: it would fire always at full strength.
    if rule.antecedent.iter().all(|r| *r == TermRef::Any) {
        c.fail(
            &format!("{key}.antecedent"),
            "the rule has no premise (every input is \"don't care\")",
        );
    }
    if !(0.0..=1.0).contains(&rule.weight) {
        c.fail(
            &format!("{key}.weight"),
            format!("must lie in [0, 1], got {}", rule.weight),
        );
    }
}

/// One reference per variable, each to a term the variable has; the first that is not.
fn check_refs(c: &mut Checks, key: &str, refs: &[TermRef], vars: &[Variable]) {
    if refs.len() != vars.len() {
        c.fail(
            key,
            format!("{} entries for {} variables", refs.len(), vars.len()),
        );
        return;
    }
    let missing = refs
        .iter()
        .zip(vars)
        .find_map(|(r, v)| r.index().filter(|&i| i >= v.terms.len()).map(|i| (i, v)));
    if let Some((i, v)) = missing {
        c.fail(
            key,
            format!(
                "term {} of `{}` does not exist (it has {} terms)",
                i + 1,
                v.name,
                v.terms.len()
            ),
        );
    }
}

#[cfg(test)]
mod tests;
