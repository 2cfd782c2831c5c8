//! Evaluation: fuzzify, fire, imply, aggregate, defuzzify, in the toolbox's order of operations.
//!
//! Every fold runs from the first rule (or antecedent) to the last, like the toolbox's
//! `fisArrayOperation`, so sums are formed in the same order and give the same bits.

use super::{
    AggregationMethod, AndMethod, Connective, DefuzzMethod, Fis, FisError, ImplicationMethod,
    OrMethod, Rule, TermRef, Variable,
};

/// The k-th of n evenly spaced points of `[lo, hi]`, computed as the toolbox does.
pub(crate) fn sample_point(range: [f64; 2], n: usize, k: usize) -> f64 {
    let step = (range[1] - range[0]) / (n - 1) as f64;
    range[0] + step * k as f64
}

/// Every term of an output variable evaluated on the output grid.
pub(crate) fn sample_terms(var: &Variable, n: usize) -> Vec<Vec<f64>> {
    var.terms
        .iter()
        .map(|t| {
            (0..n)
                .map(|k| t.mf.eval(sample_point(var.range, n, k)))
                .collect()
        })
        .collect()
}

impl Fis {
    /// Evaluates the system: one value per output, in output order.
    ///
    /// Inputs outside a variable's range are clipped to it. A wrong number of inputs or a
    /// non-finite input is an error.
    pub fn eval(&self, inputs: &[f64]) -> Result<Vec<f64>, FisError> {
        let x = self.clipped_inputs(inputs)?;
        let strengths: Vec<f64> = self
            .rules()
            .iter()
            .map(|r| self.firing_strength(r, &x))
            .collect();
        let total: f64 = strengths.iter().sum();
        if total == 0.0 {
            return Ok(self.outputs().iter().map(middle).collect());
        }
        let outputs = (0..self.outputs().len())
            .map(|m| {
                let set = self.aggregated_set(m, &strengths);
                self.defuzzify(m, &set)
            })
            .collect();
        Ok(outputs)
    }

    fn clipped_inputs(&self, inputs: &[f64]) -> Result<Vec<f64>, FisError> {
        if inputs.len() != self.inputs().len() {
            return Err(FisError::InputCount {
                fis: self.name().to_string(),
                expected: self.inputs().len(),
                got: inputs.len(),
            });
        }
        inputs
            .iter()
            .zip(self.inputs())
            .enumerate()
            .map(|(index, (&value, var))| {
                if value.is_finite() {
                    Ok(value.clamp(var.range[0], var.range[1]))
                } else {
                    Err(FisError::NonFiniteInput {
                        fis: self.name().to_string(),
                        index,
                        name: var.name.clone(),
                        value,
                    })
                }
            })
            .collect()
    }

    /// The rule's weight times the AND/OR of its antecedent degrees.
    fn firing_strength(&self, rule: &Rule, x: &[f64]) -> f64 {
        let methods = self.methods();
        let dont_care = match rule.connective {
            Connective::And => 1.0,
            Connective::Or => 0.0,
        };
        let degrees = rule
            .antecedent
            .iter()
            .zip(self.inputs())
            .zip(x)
            .map(|((r, var), &xi)| match *r {
                TermRef::Any => dont_care,
                TermRef::Is(i) => var.terms[i].mf.eval(xi),
                TermRef::Not(i) => 1.0 - var.terms[i].mf.eval(xi),
            });
        let combined = match rule.connective {
            Connective::And => fold(degrees, |a, b| and(methods.and, a, b)),
            Connective::Or => fold(degrees, |a, b| or(methods.or, a, b)),
        };
        rule.weight * combined
    }

    /// The aggregated output set of output `m` on its sample grid.
    fn aggregated_set(&self, m: usize, strengths: &[f64]) -> Vec<f64> {
        let methods = self.methods();
        let terms = &self.sampled_terms[m];
        let n = self.spec.num_samples;
        let implied = |rule: &Rule, w: f64, k: usize| {
            let mu = match rule.consequent[m] {
                TermRef::Any => 0.0,
                TermRef::Is(i) => terms[i][k],
                TermRef::Not(i) => 1.0 - terms[i][k],
            };
            imply(methods.implication, w, mu)
        };
        (0..n)
            .map(|k| {
                let per_rule = self
                    .rules()
                    .iter()
                    .zip(strengths)
                    .map(|(r, &w)| implied(r, w, k));
                fold(per_rule, |a, b| aggregate(methods.aggregation, a, b))
            })
            .collect()
    }

    fn defuzzify(&self, m: usize, set: &[f64]) -> f64 {
        let var = &self.outputs()[m];
        let n = set.len();
        let x = |k: usize| sample_point(var.range, n, k);
        match self.methods().defuzzification {
            DefuzzMethod::Centroid => centroid(set, x).unwrap_or_else(|| middle(var)),
            DefuzzMethod::Bisector => bisector(set, x).unwrap_or_else(|| middle(var)),
            DefuzzMethod::Mom => mean_of_max(set, var.range),
            DefuzzMethod::Som => extreme_of_max(set, x, |d, best| d < best),
            DefuzzMethod::Lom => extreme_of_max(set, x, |d, best| d > best),
        }
    }
}

/// What `evalfis` returns when nothing fires: the middle of the output range.
fn middle(var: &Variable) -> f64 {
    (var.range[0] + var.range[1]) / 2.0
}

/// Left fold from the first element; an empty sequence gives 0 (only a rule base without rules
/// gets here, and it never fires).
fn fold(mut values: impl Iterator<Item = f64>, op: impl Fn(f64, f64) -> f64) -> f64 {
    let first = values.next().unwrap_or(0.0);
    values.fold(first, op)
}

pub(crate) fn and(method: AndMethod, a: f64, b: f64) -> f64 {
    match method {
        AndMethod::Min => min(a, b),
        AndMethod::Prod => a * b,
    }
}

pub(crate) fn or(method: OrMethod, a: f64, b: f64) -> f64 {
    match method {
        OrMethod::Max => max(a, b),
        OrMethod::Probor => probor(a, b),
    }
}

pub(crate) fn imply(method: ImplicationMethod, strength: f64, mu: f64) -> f64 {
    match method {
        ImplicationMethod::Min => min(strength, mu),
        ImplicationMethod::Prod => strength * mu,
    }
}

pub(crate) fn aggregate(method: AggregationMethod, a: f64, b: f64) -> f64 {
    match method {
        AggregationMethod::Max => max(a, b),
        AggregationMethod::Sum => a + b,
        AggregationMethod::Probor => probor(a, b),
    }
}

fn min(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}

fn max(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

fn probor(a: f64, b: f64) -> f64 {
    a + b - a * b
}

/// `sum(mu x) / sum(mu)`; `None` when the set is empty.
pub(crate) fn centroid(set: &[f64], x: impl Fn(usize) -> f64) -> Option<f64> {
    let mut area = 0.0;
    let mut moment = 0.0;
    for (k, &mu) in set.iter().enumerate() {
        area += mu;
        moment += mu * x(k);
    }
    (area != 0.0).then(|| moment / area)
}

/// The first sample at which the running area reaches half the total; `None` when empty.
pub(crate) fn bisector(set: &[f64], x: impl Fn(usize) -> f64) -> Option<f64> {
    let area: f64 = set.iter().sum();
    if area == 0.0 {
        return None;
    }
    let mut partial = 0.0;
    for (k, &mu) in set.iter().enumerate() {
        partial += mu;
        if partial >= area / 2.0 {
            return Some(x(k));
        }
    }
    Some(x(set.len() - 1))
}

fn peak(set: &[f64]) -> f64 {
    fold(set.iter().copied(), max)
}

/// The mean of the maximising samples, formed from their mean index as the toolbox does.
pub(crate) fn mean_of_max(set: &[f64], range: [f64; 2]) -> f64 {
    let top = peak(set);
    let (mut sum, mut count) = (0.0, 0.0);
    for (k, &mu) in set.iter().enumerate() {
        if mu == top {
            sum += k as f64;
            count += 1.0;
        }
    }
    let step = (range[1] - range[0]) / (set.len() - 1) as f64;
    range[0] + step * sum / count
}

/// The maximising sample whose distance to zero wins `better` against all earlier ones
/// (`som`: smallest |x|, `lom`: largest |x|; the first one wins a tie).
pub(crate) fn extreme_of_max(
    set: &[f64],
    x: impl Fn(usize) -> f64,
    better: impl Fn(f64, f64) -> bool,
) -> f64 {
    let top = peak(set);
    let mut best: Option<(f64, usize)> = None;
    for (k, &mu) in set.iter().enumerate() {
        if mu != top {
            continue;
        }
        let d = x(k).abs();
        if best.is_none_or(|(bd, _)| better(d, bd)) {
            best = Some((d, k));
        }
    }
    x(best.map_or(0, |(_, k)| k))
}
