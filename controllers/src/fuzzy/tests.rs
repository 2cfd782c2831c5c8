//! Engine, format and round-trip tests. Expected values are derived by hand in the comments.
#![allow(clippy::unwrap_used)]

use super::engine::{aggregate, and, bisector, centroid, extreme_of_max, imply, mean_of_max, or};
use super::*;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// Two inputs on [0, 1] with a falling LOW and a rising HIGH (both degenerate triangles), one
/// output on [0, 10] with SMALL around 2 and LARGE around 8.
const TWO_RULES: &str = r#"
[system]
name = "two_rules"

[[inputs]]
name = "x1"
range = [0, 1]
terms = [
  { name = "LOW", mf = "trimf", params = [0, 0, 1] },
  { name = "HIGH", mf = "trimf", params = [0, 1, 1] },
]

[[inputs]]
name = "x2"
range = [0, 1]
terms = [
  { name = "LOW", mf = "trimf", params = [0, 0, 1] },
  { name = "HIGH", mf = "trimf", params = [0, 1, 1] },
]

[[outputs]]
name = "y"
range = [0, 10]
terms = [
  { name = "SMALL", mf = "trimf", params = [0, 2, 4] },
  { name = "LARGE", mf = "trimf", params = [6, 8, 10] },
]

[[rules]]
if = { x1 = "LOW", x2 = "HIGH" }
then = { y = "SMALL" }

[[rules]]
if = { x1 = "HIGH", x2 = "LOW" }
then = { y = "LARGE" }
connective = "or"
weight = 0.5
"#;

#[test]
fn operators_against_hand_values() {
    assert_eq!(and(AndMethod::Min, 0.3, 0.6), 0.3);
    assert!(close(and(AndMethod::Prod, 0.3, 0.6), 0.18, 1e-15));
    assert_eq!(or(OrMethod::Max, 0.3, 0.6), 0.6);
    assert!(close(or(OrMethod::Probor, 0.3, 0.6), 0.72, 1e-15)); // 0.3 + 0.6 - 0.18
    assert_eq!(imply(ImplicationMethod::Min, 0.4, 0.9), 0.4);
    assert!(close(imply(ImplicationMethod::Prod, 0.4, 0.9), 0.36, 1e-15));
    assert_eq!(aggregate(AggregationMethod::Max, 0.2, 0.5), 0.5);
    assert!(close(
        aggregate(AggregationMethod::Sum, 0.2, 0.5),
        0.7,
        1e-15
    ));
    assert!(close(
        aggregate(AggregationMethod::Probor, 0.2, 0.5),
        0.6,
        1e-15
    )); // 0.7 - 0.1
}

#[test]
fn two_rule_base_matches_the_hand_centroid() {
    // x1 = 0.25: LOW = 0.75, HIGH = 0.25.   x2 = 0.5: LOW = HIGH = 0.5.
    // Rule 1 (AND, min):        min(0.75, 0.5)        = 0.5  -> SMALL clipped at 0.5
    // Rule 2 (OR, max, w 0.5):  0.5 * max(0.25, 0.5)  = 0.25 -> LARGE clipped at 0.25
    // The output is sampled at x_k = 0.1 k, k = 0..100. SMALL at x_k is 1 - |k-20|/20.
    //   Clipped at 0.5: 21 samples (|k-20| <= 10) at 0.5 = 10.5, plus the flanks
    //   2 * (9 + 8 + ... + 0)/20 = 4.5: area A1 = 15, centroid 2 (symmetric on the grid).
    //   LARGE clipped at 0.25: 31 samples (|k-80| <= 15) at 0.25 = 7.75, flanks
    //   2 * (4 + 3 + 2 + 1 + 0)/20 = 1: area A2 = 8.75, centroid 8.
    // The supports do not overlap, so max aggregation keeps both sets whole:
    //   centroid = (15 * 2 + 8.75 * 8) / (15 + 8.75) = 100 / 23.75 = 4.2105263...
    let fis = Fis::from_toml_str(TWO_RULES).unwrap();
    let y = fis.eval(&[0.25, 0.5]).unwrap();
    assert!(close(y[0], 100.0 / 23.75, 1e-9), "got {}", y[0]);
}

#[test]
fn prod_implication_with_sum_aggregation_is_linear_in_the_strengths() {
    // Overlapping triangles [0 4 8] and [2 6 10] of equal sampled area A (= 40, by the same sum
    // as above with half-width 40 samples). Scaling (prod) and summing keeps each triangle's
    // moment: centroid = (w1 A 4 + w2 A 6) / (w1 A + w2 A) = (0.5*4 + 0.25*6)/0.75 = 14/3.
    let text = TWO_RULES
        .replace(
            "[system]\n",
            "[system]\nimplication = \"prod\"\naggregation = \"sum\"\n",
        )
        .replace("[0, 2, 4]", "[0, 4, 8]")
        .replace("[6, 8, 10]", "[2, 6, 10]");
    let fis = Fis::from_toml_str(&text).unwrap();
    let y = fis.eval(&[0.25, 0.5]).unwrap();
    assert!(close(y[0], 14.0 / 3.0, 1e-9), "got {}", y[0]);
}

#[test]
fn nothing_fires_gives_the_middle_of_the_range() {
    let text = r#"
        [[inputs]]
        name = "x"
        range = [0, 10]
        terms = [{ name = "A", mf = "trimf", params = [0, 1, 2] }]
        [[outputs]]
        name = "y"
        range = [-2, 6]
        terms = [{ name = "B", mf = "trimf", params = [-2, 0, 2] }]
        [[rules]]
        if = { x = "A" }
        then = { y = "B" }
    "#;
    let fis = Fis::from_toml_str(text).unwrap();
    // A is zero at x = 5, no rule fires: (-2 + 6) / 2.
    assert_eq!(fis.eval(&[5.0]).unwrap(), vec![2.0]);
    for defuzz in ["bisector", "mom", "som", "lom"] {
        let t = format!("[system]\ndefuzzification = \"{defuzz}\"\n{text}");
        assert_eq!(
            Fis::from_toml_str(&t).unwrap().eval(&[5.0]).unwrap(),
            vec![2.0]
        );
    }
}

#[test]
fn an_output_no_fired_rule_concludes_on_is_the_middle_of_its_range() {
    // The rule fires but says nothing about z: its aggregated set is empty, and the centroid
    // falls back to the middle, as the toolbox's defuzzCentroid does.
    let text = r#"
        [[inputs]]
        name = "x"
        range = [0, 1]
        terms = [{ name = "A", mf = "trimf", params = [0, 0, 1] }]
        [[outputs]]
        name = "y"
        range = [0, 1]
        terms = [{ name = "B", mf = "trimf", params = [0, 0.5, 1] }]
        [[outputs]]
        name = "z"
        range = [10, 20]
        terms = [{ name = "C", mf = "trimf", params = [10, 12, 14] }]
        [[rules]]
        if = { x = "A" }
        then = { y = "B" }
    "#;
    let y = Fis::from_toml_str(text).unwrap().eval(&[0.2]).unwrap();
    assert!(close(y[0], 0.5, 1e-12)); // a symmetric clipped triangle
    assert_eq!(y[1], 15.0);
}

#[test]
fn negation_dont_care_and_clipping() {
    // Rule: x1 is NOT LOW (x2 don't care) -> LARGE. At x1 = 0.25, NOT LOW = 1 - 0.75 = 0.25;
    // under AND the don't-care counts as 1, so the strength is 0.25 and LARGE is clipped at
    // 0.25: symmetric about 8, so the centroid is 8.
    let text = TWO_RULES.split("[[rules]]").next().unwrap().to_string()
        + "[[rules]]\nif = { x1 = \"not LOW\" }\nthen = { y = \"LARGE\" }\n";
    let fis = Fis::from_toml_str(&text).unwrap();
    assert_eq!(
        fis.rules()[0].antecedent,
        vec![TermRef::Not(0), TermRef::Any]
    );
    assert!(close(fis.eval(&[0.25, 0.9]).unwrap()[0], 8.0, 1e-9));
    // Inputs outside the range are clipped to it: -5 acts as 0 (NOT LOW = 0, nothing fires),
    // 7 acts as 1.
    assert_eq!(fis.eval(&[-5.0, 0.0]).unwrap(), vec![5.0]);
    assert_eq!(
        fis.eval(&[7.0, 0.0]).unwrap(),
        fis.eval(&[1.0, 0.0]).unwrap()
    );
}

#[test]
fn or_rule_with_dont_care_counts_it_as_zero() {
    // Rule 2 of TWO_RULES with x2 made don't care: 0.5 * max(HIGH(x1), 0) = 0.5 * HIGH(x1).
    // With rule 1 silenced (x2 = 0 makes HIGH(x2) = 0), x1 = 0 gives strength 0: nothing fires.
    let text = TWO_RULES.replace(
        "if = { x1 = \"HIGH\", x2 = \"LOW\" }",
        "if = { x1 = \"HIGH\" }",
    );
    let fis = Fis::from_toml_str(&text).unwrap();
    assert_eq!(fis.eval(&[0.0, 0.0]).unwrap(), vec![5.0]);
    // x1 = 1: strength 0.5, LARGE clipped at 0.5, centroid 8.
    assert!(close(fis.eval(&[1.0, 0.0]).unwrap()[0], 8.0, 1e-9));
}

#[test]
fn defuzzification_methods_on_a_plateau() {
    // The toolbox's own documentation example for defuzz: x = -1:0.5:1, mf = [.1 .8 .8 .8 .1]
    // gives som 0, lom -0.5 (the largest |x| among the maxima, the first on a tie), mom 0.
    let set = [0.1, 0.8, 0.8, 0.8, 0.1];
    let range = [-1.0, 1.0];
    let x = |k: usize| engine::sample_point(range, 5, k);
    assert_eq!(extreme_of_max(&set, x, |d, b| d < b), 0.0);
    assert_eq!(extreme_of_max(&set, x, |d, b| d > b), -0.5);
    assert_eq!(mean_of_max(&set, range), 0.0);
    // Bisector: total area 2.6, half 1.3; running sums 0.1, 0.9, 1.7 -> the third point, 0.
    assert_eq!(bisector(&set, x), Some(0.0));
    // Centroid of a symmetric set: 0 (up to rounding in the moment sum).
    assert!(close(centroid(&set, x).unwrap(), 0.0, 1e-15));
    // An asymmetric set: mu = [1 0 0 0 3] at x = -1..1: (-1 + 3) / 4 = 0.5; the bisector
    // reaches half of 4 only at the last point.
    let skew = [1.0, 0.0, 0.0, 0.0, 3.0];
    assert_eq!(centroid(&skew, x), Some(0.5));
    assert_eq!(bisector(&skew, x), Some(1.0));
    assert_eq!(centroid(&[0.0; 5], x), None);
}

#[test]
fn som_and_lom_pick_by_magnitude_like_the_toolbox() {
    // Maxima at x = -1 and x = 0.5 on -1:0.5:1: som is 0.5 (|0.5| < |-1|), lom is -1.
    let set = [0.9, 0.2, 0.2, 0.9, 0.2];
    let x = |k: usize| engine::sample_point([-1.0, 1.0], 5, k);
    assert_eq!(extreme_of_max(&set, x, |d, b| d < b), 0.5);
    assert_eq!(extreme_of_max(&set, x, |d, b| d > b), -1.0);
}

#[test]
fn wrong_input_count_and_non_finite_inputs_are_errors() {
    let fis = Fis::from_toml_str(TWO_RULES).unwrap();
    let e = fis.eval(&[0.1]).unwrap_err();
    assert!(
        matches!(
            e,
            FisError::InputCount {
                expected: 2,
                got: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = fis.eval(&[0.1, f64::NAN]).unwrap_err();
    assert!(e.to_string().contains("input 1 (`x2`)"), "{e}");
}

/// A system that uses every membership function, method and rule feature.
const EVERYTHING: &str = r#"
[system]
name = "everything"
and_method = "prod"
or_method = "probor"
implication = "prod"
aggregation = "probor"
defuzzification = "centroid"

[[inputs]]
name = "a"
range = [-3, 3]
terms = [
  { name = "tri", mf = "trimf", params = [-3, -3, 0.1] },
  { name = "trap", mf = "trapmf", params = [-2, -0.7, 0.3, 1.9] },
  { name = "gauss", mf = "gaussmf", params = [0.7, 1.3] },
  { name = "gauss2", mf = "gauss2mf", params = [0.4, -1.1, 0.9, 0.6] },
  { name = "bell", mf = "gbellmf", params = [1.1, 2.5, 2.2] },
  { name = "sig", mf = "sigmf", params = [3.3, 1.7] },
]

[[inputs]]
name = "b"
range = [0, 1]
terms = [
  { name = "z", mf = "zmf", params = [0.1, 0.45] },
  { name = "s", mf = "smf", params = [0.3, 0.85] },
  { name = "pi", mf = "pimf", params = [0.05, 0.4, 0.55, 0.95] },
  { name = "d", mf = "dsigmf", params = [20, 0.2, 15, 0.7] },
  { name = "p", mf = "psigmf", params = [12, 0.3, -9, 0.8] },
]

[[outputs]]
name = "u"
range = [-1, 1]
terms = [
  { name = "neg", mf = "trapmf", params = [-1, -1, -0.6, -0.1] },
  { name = "zero", mf = "gaussmf", params = [0.25, 0] },
  { name = "pos", mf = "trimf", params = [0.05, 0.7, 1] },
]

[[outputs]]
name = "v"
range = [0, 100]
terms = [
  { name = "lo", mf = "zmf", params = [10, 60] },
  { name = "hi", mf = "smf", params = [40, 95] },
]

[[rules]]
if = { a = "tri", b = "z" }
then = { u = "neg", v = "lo" }

[[rules]]
if = { a = "trap", b = "not s" }
then = { u = "zero" }
weight = 0.7

[[rules]]
if = { a = "gauss", b = "pi" }
then = { u = "pos", v = "not lo" }
connective = "or"

[[rules]]
if = { a = "not gauss2" }
then = { v = "hi" }
weight = 0.35

[[rules]]
if = { a = "bell", b = "d" }
then = { u = "not neg" }

[[rules]]
if = { a = "sig", b = "p" }
then = { u = "pos", v = "hi" }
connective = "or"
weight = 0.9
"#;

fn grid(fis: &Fis, n: usize) -> Vec<Vec<f64>> {
    let axes: Vec<Vec<f64>> = fis
        .inputs()
        .iter()
        .map(|v| {
            // A little beyond both ends, to exercise clipping.
            let (lo, hi) = (v.range[0], v.range[1]);
            let pad = 0.1 * (hi - lo);
            (0..n)
                .map(|k| lo - pad + (hi - lo + 2.0 * pad) * k as f64 / (n - 1) as f64)
                .collect()
        })
        .collect();
    let mut points = vec![Vec::new()];
    for axis in &axes {
        points = points
            .iter()
            .flat_map(|p| {
                axis.iter().map(move |&x| {
                    let mut q = p.clone();
                    q.push(x);
                    q
                })
            })
            .collect();
    }
    points
}

fn assert_bitwise_equal(a: &Fis, b: &Fis, n: usize) {
    for p in grid(a, n) {
        let ya = a.eval(&p).unwrap();
        let yb = b.eval(&p).unwrap();
        let bits = |y: &[f64]| y.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&ya), bits(&yb), "at {p:?}: {ya:?} vs {yb:?}");
    }
}

#[test]
fn fis_round_trip_is_bitwise_identical() {
    let from_toml = Fis::from_toml_str(EVERYTHING).unwrap();
    let text = from_toml.to_fis_string();
    let from_fis = Fis::from_fis_str(&text).unwrap();
    assert_eq!(from_toml.spec(), from_fis.spec());
    assert_eq!(from_fis.to_fis_string(), text);
    assert_bitwise_equal(&from_toml, &from_fis, 31);
    // Make sure the grid exercises something other than the no-fire default.
    let y = from_toml.eval(&[0.4, 0.5]).unwrap();
    assert!(y[0] != 0.0 && y[1] != 50.0, "{y:?}");
}

#[test]
fn writer_uses_matlab_layout() {
    let text = Fis::from_toml_str(TWO_RULES).unwrap().to_fis_string();
    assert!(text.starts_with("[System]\nName='two_rules'\nType='mamdani'\n"));
    assert!(
        text.contains("\n[Input2]\nName='x2'\nRange=[0 1]\nNumMFs=2\nMF1='LOW':'trimf',[0 0 1]\n")
    );
    assert!(text.contains("\n[Rules]\n1 2, 1 (1) : 1\n2 1, 2 (0.5) : 2\n"));
}

#[test]
fn num_samples_survive_the_round_trip() {
    let text = TWO_RULES.replace("[system]\n", "[system]\nnum_samples = 51\n");
    let fis = Fis::from_toml_str(&text).unwrap();
    let back = Fis::from_fis_str(&fis.to_fis_string()).unwrap();
    assert_eq!(back.spec().num_samples, 51);
    assert_bitwise_equal(&fis, &back, 11);
}

const SMALL_FIS: &str = "\
[System]
Name='small'
Type='mamdani'
Version=2.0
NumInputs=1
NumOutputs=1
NumRules=2
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

% comments are allowed, as in the toolbox's reader
[Input1]
Name='x'
Range=[0 1]
NumMFs=2
MF1='lo':'trimf',[0 0 1]
MF2='hi':'trimf',[0 1 1]

[Output1]
Name='y'
Range=[0 10]
NumMFs=2
MF1='small':'trimf',[0 2 4]
MF2='large':'trimf',[6 8 10]

[Rules]
1, 1 (1) : 1
-1, 2 (1) : 1   % NOT lo
";

#[test]
fn fis_import_reads_negation_and_comments() {
    let fis = Fis::from_fis_str(SMALL_FIS).unwrap();
    assert_eq!(fis.rules()[1].antecedent, vec![TermRef::Not(0)]);
    // x = 0.75: lo = 0.25 -> small clipped at 0.25 (area 8.75, centroid 2);
    // NOT lo = 0.75 -> large clipped at 0.75. Large's samples 1 - |k-80|/20 reach 0.75 for
    // |k-80| <= 5: 11 * 0.75 = 8.25, flanks 2 * (14 + 13 + ... + 0)/20 = 10.5: area 18.75.
    // centroid = (8.75 * 2 + 18.75 * 8) / 27.5 = 167.5 / 27.5 = 6.0909...
    let y = fis.eval(&[0.75]).unwrap();
    assert!(close(y[0], 167.5 / 27.5, 1e-9), "got {}", y[0]);
}

fn fis_error(text: &str) -> String {
    Fis::from_fis_str(text).unwrap_err().to_string()
}

#[test]
fn malformed_fis_files_name_the_section_key_and_problem() {
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "Type='mamdani'",
            "Type='sugeno'",
            &["[System] Type", "only 'mamdani'"],
        ),
        (
            "AndMethod='min'",
            "AndMethod='minimum'",
            &["[System] AndMethod", "'minimum'"],
        ),
        (
            "NumRules=2",
            "NumRules=3",
            &["[System] NumRules", "declares 3 rules"],
        ),
        ("NumRules=2\n", "", &["[System] NumRules", "missing"]),
        (
            "Range=[0 1]",
            "Range=[0 1 2]",
            &["[Input1] Range", "[lo hi]"],
        ),
        (
            "Range=[0 1]",
            "Range=[1 0]",
            &["inputs[0].range", "lo < hi"],
        ),
        (
            "NumMFs=2\nMF1='lo'",
            "NumMFs=x\nMF1='lo'",
            &["[Input1] NumMFs", "whole number"],
        ),
        ("[0 0 1]", "[0 0]", &["[Input1] MF1", "takes 3 parameters"]),
        (
            "'trimf',[6 8 10]",
            "'bellmf',[6 8 10]",
            &["[Output1] MF2", "unknown membership"],
        ),
        (
            "'small':'trimf',[0 2 4]",
            "'small'-'trimf'",
            &["[Output1] MF1", "expected 'name'"],
        ),
        (
            "1, 1 (1) : 1",
            "1, 3 (1) : 1",
            &["[Rules] rule 1", "only 2 terms"],
        ),
        (
            "1, 1 (1) : 1",
            "1 1, 1 (1) : 1",
            &["[Rules] rule 1", "2 indices for 1"],
        ),
        (
            "1, 1 (1) : 1",
            "1, 1 (1) : 3",
            &["[Rules] rule 1", "connective"],
        ),
        (
            "1, 1 (1) : 1",
            "1, 1 : 1",
            &["[Rules] rule 1", "expected `antecedents"],
        ),
        (
            "1, 1 (1) : 1",
            "0, 1 (1) : 1",
            &["rules[0].antecedent", "no premise"],
        ),
        (
            "1, 1 (1) : 1",
            "1, 1 (2) : 1",
            &["rules[0].weight", "[0, 1]"],
        ),
        (
            "Version=2.0",
            "Colour='red'",
            &["[System] Colour", "unknown key"],
        ),
        (
            "[Output1]",
            "[Output2]",
            &["[Output1]", "section is missing"],
        ),
        (
            "% comments",
            "[Extra]\nA=1\n%",
            &["[Extra]", "unexpected section"],
        ),
        ("MF2='hi'", "MF1='hi'", &["[Input1] MF1", "twice"]),
    ];
    for (from, to, needles) in cases {
        assert!(
            SMALL_FIS.contains(from),
            "test setup: `{from}` not in the file"
        );
        let msg = fis_error(&SMALL_FIS.replacen(from, to, 1));
        for n in *needles {
            assert!(
                msg.contains(n),
                "replacing `{from}` by `{to}`: `{msg}` lacks `{n}`"
            );
        }
    }
}

fn toml_error(text: &str) -> String {
    Fis::from_toml_str(text).unwrap_err().to_string()
}

#[test]
fn malformed_toml_files_name_the_key_and_problem() {
    let cases: &[(&str, &str, &[&str])] = &[
        ("name = \"x1\"", "nam = \"x1\"", &["unknown field `nam`"]),
        (
            "[system]\n",
            "[system]\ncolour = 1\n",
            &["unknown field `colour`"],
        ),
        (
            "[system]\n",
            "[system]\ndefuzzification = \"middle\"\n",
            &["unknown variant `middle`"],
        ),
        (
            "range = [0, 10]",
            "range = [0, \"ten\"]",
            &["line", "range = [0, \"ten\"]"],
        ),
        (
            "range = [0, 10]",
            "range = [10, 0]",
            &["outputs[0].range", "lo < hi"],
        ),
        (
            "params = [0, 2, 4]",
            "params = [0, 2]",
            &["outputs[0].terms[0]", "takes 3"],
        ),
        (
            "mf = \"trimf\", params = [6",
            "mf = \"tri\", params = [6",
            &["outputs[0].terms[1]", "`tri`"],
        ),
        (
            "x2 = \"HIGH\"",
            "x2 = \"TALL\"",
            &["rules[0].if.x2", "unknown term `TALL`"],
        ),
        (
            "x2 = \"HIGH\"",
            "x3 = \"HIGH\"",
            &["rules[0].if.x3", "no such variable"],
        ),
        (
            "y = \"SMALL\"",
            "y = \"not BIG\"",
            &["rules[0].then.y", "unknown term `not BIG`"],
        ),
        (
            "weight = 0.5",
            "weight = 1.5",
            &["rules[1].weight", "[0, 1]"],
        ),
        (
            "connective = \"or\"",
            "connective = \"xor\"",
            &["unknown variant `xor`"],
        ),
        (
            "name = \"x2\"",
            "name = \"x1\"",
            &["inputs[1].name", "used twice"],
        ),
    ];
    for (from, to, needles) in cases {
        assert!(
            TWO_RULES.contains(from),
            "test setup: `{from}` not in the file"
        );
        let msg = toml_error(&TWO_RULES.replacen(from, to, 1));
        for n in *needles {
            assert!(
                msg.contains(n),
                "replacing `{from}` by `{to}`: `{msg}` lacks `{n}`"
            );
        }
    }
    let missing = toml_error(&TWO_RULES.replace("[[outputs]]", "[[outputz]]"));
    assert!(missing.contains("outputz"), "{missing}");
}

/// A rule base with several mistakes names every one of them, not the first only.
#[test]
fn every_mistake_in_a_rule_base_is_named() {
    let text = TWO_RULES
        .replacen("range = [0, 10]", "range = [10, 0]", 1)
        .replacen("name = \"x2\"", "name = \"x1\"", 1);
    let err = Fis::from_toml_str(&text).unwrap_err();
    let keys: Vec<&str> = err.problems().iter().map(|p| p.key.as_str()).collect();
    assert_eq!(keys, ["inputs[1].name", "outputs[0].range"], "{err}");
    let msg = err.to_string();
    assert!(
        msg.contains("used twice") && msg.contains("lo < hi"),
        "{msg}"
    );
}

fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("controllers-fis-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn load_chooses_the_format_by_extension_and_names_the_file() {
    let toml_path = temp_file("two.toml", TWO_RULES);
    let fis_path = temp_file(
        "two.FIS",
        &Fis::from_toml_str(TWO_RULES).unwrap().to_fis_string(),
    );
    let a = Fis::load(&toml_path).unwrap();
    let b = Fis::load(&fis_path).unwrap();
    assert_eq!(a.spec(), b.spec());

    let bad = temp_file(
        "bad.toml",
        &TWO_RULES.replace("x2 = \"HIGH\"", "x2 = \"TALL\""),
    );
    let msg = Fis::load(&bad).unwrap_err().to_string();
    assert!(msg.starts_with(&bad.display().to_string()), "{msg}");
    assert!(msg.contains("rules[0].if.x2"), "{msg}");

    let other = temp_file("two.json", "{}");
    assert!(matches!(
        Fis::load(&other),
        Err(FisError::UnknownFormat { .. })
    ));
    let missing = toml_path.with_file_name("absent.fis");
    let msg = Fis::load(&missing).unwrap_err().to_string();
    assert!(
        msg.contains("absent.fis") && msg.contains("cannot read"),
        "{msg}"
    );
}

fn asset(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/fuzzy")
        .join(name)
}

/// The shipped `.fis` files are generated from the TOML sources. Run with
/// `UPDATE_FUZZY_ASSETS=1` to regenerate them after editing a TOML file on purpose.
#[test]
fn shipped_fis_files_match_their_toml_sources() {
    for stem in [
        "table2_stability_level",
        "anti_rollover_e_ec",
        "anti_rollover_edge",
    ] {
        let toml = Fis::load(asset(&format!("{stem}.toml"))).unwrap();
        let fis_path = asset(&format!("{stem}.fis"));
        let expected = toml.to_fis_string();
        if std::env::var_os("UPDATE_FUZZY_ASSETS").is_some() {
            std::fs::write(&fis_path, &expected).unwrap();
        }
        let text = std::fs::read_to_string(&fis_path).unwrap();
        assert_eq!(
            text, expected,
            "{stem}.fis is stale: regenerate with UPDATE_FUZZY_ASSETS=1"
        );
        let fis = Fis::load(&fis_path).unwrap();
        assert_bitwise_equal(&toml, &fis, 41);
    }
}

/// The weakest-edge rule base: the error decides the direction, its rate only how hard. The
/// downhill side is never lowered while the downhill edge is the weak one (e >= 0), whatever
/// the rate, and the table is antisymmetric.
#[test]
fn the_edge_rule_base_never_acts_against_its_error() {
    let fis = Fis::load(asset("anti_rollover_edge.toml")).unwrap();
    let u = |e: f64, ec: f64| fis.eval(&[e, ec]).unwrap()[0];
    for i in 0..=30 {
        let e = f64::from(i) * 0.1;
        for j in -30..=30 {
            let ec = f64::from(j) * 0.1;
            // Zero to the centroid's rounding where only ZO fires.
            assert!(u(e, ec) >= -1e-12, "u({e}, {ec}) = {}", u(e, ec));
            assert!(
                (u(-e, -ec) + u(e, ec)).abs() < 1e-9,
                "antisymmetric at ({e}, {ec})"
            );
        }
    }
    // At no error, nothing, however fast it moves; a growing error pushes harder than a
    // shrinking one.
    for ec in [-3.0, -1.0, 1.0, 3.0] {
        assert!(u(0.0, ec).abs() < 1e-12, "u(0, {ec}) = {}", u(0.0, ec));
    }
    assert!(u(1.0, 2.0) > u(1.0, 0.0) && u(1.0, 0.0) > u(1.0, -2.0));
}
