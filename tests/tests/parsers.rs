//! Every input parser against random and mutated input. A user's file may hold anything: each
//! parser must answer with `Ok` or its typed error, whose message names the file, and never
//! panic, abort, overflow its stack, allocate without bound or hang.
//!
//! The parsers: the scenario (`Scenario::from_str_with_base`) and its `--set KEY=VALUE`
//! overrides, the chassis description (`Chassis::from_toml`), the rule bases in TOML and MATLAB
//! `.fis` (`Fis::from_toml_str`, `Fis::from_fis_str`, then evaluated), the height file
//! (`parse_height_text`), and every file-reading entry point on raw bytes. The sweep file's
//! parser belongs to the tools and is tested beside them (`sim/tools/tests/sweep_parser.rs`).
//!
//! Inputs: (a) arbitrary text, token soup of the format and raw bytes; (b) the shipped files with
//! lines deleted, duplicated, copied over others or inserted, characters flipped, the text cut
//! short, and numbers and the values of keys replaced with extreme values (±1e308, NaN, inf, 0,
//! -0, i64::MAX, 40 000 digits), nesting 10 000 levels deep and keys of 40 000 dotted names;
//! (c) random `--set` keys and values on a shipped scenario; (d) rule bases built from parts, in
//! both formats, which must also agree. Beside the random cases, every number of the shipped
//! files is set to each extreme value in turn, and NaN (in a chassis also ±infinity) in place of
//! any number must be refused.
//!
//! Each case runs on a thread of its own with the 8 MiB stack of the binary's main thread, where
//! `chassis-sim` parses, and a deadline, so a hang fails the property instead of stalling the
//! suite. A stack overflow or an abort still ends the whole test process: the plain tests at the
//! end keep the inputs that once did, one each. The runs are deterministic (a fixed seed) and
//! write no failure files into the repository. The file takes about 15 s of processor time in the
//! dev profile, 9 s on the two cores.

use chassis_model::Chassis;
use chassis_tests::mutate::{
    Extreme, config, extreme, guarded, mutated, mutations, number_spans, random_text,
};
use chassis_tests::{repo, scratch};
use controllers::fuzzy::Fis;
use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::TestCaseError;
use sim::scenario::Scenario;
use sim::terrain::{Terrain, parse_height_text, read_height_file};
use std::path::{Path, PathBuf};
use std::sync::{LazyLock, Mutex};

/// Cases per property over a mutated shipped file or a generated one: a few milliseconds each
/// (the TOML reader is unoptimised in the dev profile).
const MUTATED_CASES: u32 = 256;
/// Generated rule bases: about one in seven gets past every check and is evaluated.
const GENERATED_CASES: u32 = 512;
/// Cases per property over arbitrary text or bytes: most are refused at the first character.
const RANDOM_CASES: u32 = 128;
/// Cases of random files written to disk and read through each kind's loader.
const FILE_CASES: u32 = 48;

/// A typed error must say something, and where the parser was given a name, name it.
fn names_file(message: &str, file: &str) -> Result<(), String> {
    if message.trim().is_empty() {
        return Err("the error message is empty".into());
    }
    if !message.contains(file) {
        return Err(format!("the error does not name `{file}`: {message}"));
    }
    Ok(())
}

/// A shipped file of the repository, read once.
fn shipped(path: &str) -> &'static str {
    static FILES: LazyLock<Mutex<Vec<(String, &'static str)>>> =
        LazyLock::new(|| Mutex::new(Vec::new()));
    let mut files = FILES
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some((_, text)) = files.iter().find(|(p, _)| p == path) {
        return text;
    }
    let text = std::fs::read_to_string(repo(path)).unwrap_or_else(|e| panic!("{path}: {e}"));
    let text: &'static str = Box::leak(text.into_boxed_str());
    files.push((path.to_owned(), text));
    text
}

// ---------------------------------------------------------------------------------------------
// The scenario and its `--set` overrides.

const SCENARIOS: &[&str] = &[
    "scenarios/examples/park.toml",
    "scenarios/examples/tilt_table.toml",
    "scenarios/examples/steady_circle.toml",
    "scenarios/examples/drive_turn_rough_downhill.toml",
    "scenarios/regression/rough_heightfield.toml",
    "scenarios/paper/drive_turn_30deg_9ms_fuzzy.toml",
    "scenarios/paper/drive_turn_30deg_9ms_pid.toml",
];

const SCENARIO_LINES: &[&str] = &[
    "{v}",
    "{v} = 1",
    "x = {v}",
    "[{v}]",
    "[[{v}]]",
    "seed = {v}",
    "chassis = \"{v}\"",
    "name = {v}",
    "[terrain]",
    "type = \"heightfield\"",
    "slope_deg = {v}",
    "friction = {v}",
    "size_m = [{v}, 6.0]",
    "cells = [{v}, {v}]",
    "source = { file = \"{v}\" }",
    "source = { generator = { rms_height_m = {v}, correlation_length_m = 1.0 } }",
    "source = { generator = { rms_height_m = 0.05, correlation_length_m = {v} } }",
    "[manoeuvre]",
    "type = \"tilt_table\"",
    "type = \"drive_turn\"",
    "rate_deg_s = {v}",
    "max_tilt_deg = {v}",
    "duration_s = {v}",
    "speed_m_s = {v}",
    "turn = {v}",
    "turn_start_s = {v}",
    "articulation_rate_deg_s = {v}",
    "settle_s = {v}",
    "[controller]",
    "type = \"fuzzy\"",
    "rule_base = \"{v}\"",
    "groups = [{v}]",
    "inputs = [{ signal = \"error\", scale = {v} }]",
    "[timing]",
    "dt_s = {v}",
    "control_period_s = {v}",
    "solver_iterations = {v}",
    "[output]",
    "log_period_s = {v}",
    "[rollover]",
    "grace_s = {v}",
    "[expect]",
    "min_index = { gt = {v} }",
    "[expect.golden]",
    "every_s = {v}",
];

const TOML_TOKENS: &[&str] = &[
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
    "\"\"\"",
    "'''",
    "\n",
    " ",
    "#",
    "\\",
    "\\u00e9",
    "name",
    "type",
    "terrain",
    "manoeuvre",
    "park",
    "tilt_table",
    "duration_s",
    "rate_deg_s",
    "controller",
    "fuzzy",
    "timing",
    "expect",
    "source",
    "file",
    "system",
    "inputs",
    "rules",
    "num_samples",
    "geometry",
    "wheel",
    "1",
    "1.5",
    "-0",
    "1e308",
    "nan",
    "inf",
    "9223372036854775807",
    "true",
    "1979-05-27",
];

const SCENARIO_FILE: &str = "mutated_scenario.toml";

/// Parse a scenario read from `seed`'s folder (its relative paths resolve), with `overrides`;
/// a scenario that loads must also print.
fn check_scenario(text: String, seed: &str, overrides: Vec<String>) -> Result<(), TestCaseError> {
    let base = repo(seed)
        .parent()
        .map_or_else(|| repo("scenarios"), Path::to_path_buf);
    guarded(
        "the scenario parser",
        move || match Scenario::from_str_with_base(&text, SCENARIO_FILE, &base, &overrides) {
            Ok(s) => s.to_toml_string().map(drop).map_err(|e| e.to_string()),
            Err(e) => names_file(&e.to_string(), SCENARIO_FILE),
        },
    )
}

/// A `--set` key: one of the scenario's, or made up.
#[derive(Debug, Clone)]
enum SetKey {
    Known(&'static str),
    Made(Vec<String>),
    Extreme(Extreme),
}

/// A `--set` value: TOML, an extreme, or any text.
#[derive(Debug, Clone)]
enum SetValue {
    Toml(&'static str),
    Extreme(Extreme),
    Any(String),
}

#[derive(Debug, Clone)]
struct SetArg {
    key: SetKey,
    /// Whether the `=` is there.
    equals: bool,
    value: SetValue,
}

impl SetArg {
    fn text(&self) -> String {
        let key = match &self.key {
            SetKey::Known(k) => (*k).to_owned(),
            SetKey::Made(segments) => segments.join("."),
            SetKey::Extreme(e) => e.text(),
        };
        let value = match &self.value {
            SetValue::Toml(v) => (*v).to_owned(),
            SetValue::Extreme(e) => e.text(),
            SetValue::Any(v) => v.clone(),
        };
        let equals = if self.equals { "=" } else { "" };
        format!("{key}{equals}{value}")
    }
}

const SET_KEYS: &[&str] = &[
    "name",
    "description",
    "seed",
    "chassis",
    "terrain",
    "terrain.type",
    "terrain.slope_deg",
    "terrain.friction",
    "terrain.uphill_side",
    "terrain.size_m",
    "terrain.cells",
    "terrain.source",
    "terrain.source.file",
    "terrain.source.generator",
    "terrain.source.generator.rms_height_m",
    "terrain.source.generator.correlation_length_m",
    "terrain.source.generator.seed",
    "manoeuvre",
    "manoeuvre.type",
    "manoeuvre.speed_m_s",
    "manoeuvre.accel_m_s2",
    "manoeuvre.duration_s",
    "manoeuvre.turn",
    "manoeuvre.turn_start_s",
    "manoeuvre.articulation_deg",
    "manoeuvre.articulation_rate_deg_s",
    "manoeuvre.rate_deg_s",
    "manoeuvre.max_tilt_deg",
    "manoeuvre.settle_s",
    "manoeuvre.max_speed_m_s",
    "manoeuvre.speed_ramp_m_s2",
    "manoeuvre.brakes",
    "controller",
    "controller.type",
    "controller.rule_base",
    "controller.fmu",
    "controller.kp",
    "controller.target",
    "controller.groups",
    "controller.inputs",
    "controller.outputs",
    "controller.rate_limit_per_s",
    "timing",
    "timing.dt_s",
    "timing.control_period_s",
    "timing.solver_iterations",
    "timing.pgs_iterations",
    "timing.settle_s",
    "output.log_period_s",
    "output.visual_period_s",
    "rollover.roll_limit_deg",
    "rollover.liftoff_threshold_n",
    "rollover.accel_filter_hz",
    "rollover.grace_s",
    "expect",
    "expect.min_index",
    "expect.rollover",
    "expect.golden",
    "expect.golden.file",
    "expect.golden.every_s",
    "",
    " ",
    ".",
    "a..b",
    "manoeuvre.",
    "=",
];

const SET_VALUES: &[&str] = &[
    "park",
    "uphill",
    "\"uphill\"",
    "left",
    "9",
    "9.5",
    "true",
    "[120.0, 40.0]",
    "[2, 2]",
    "[1, \"a\"]",
    "{ type = \"park\", duration_s = 1.0 }",
    "{ type = \"park\", duration_s = 1e308 }",
    "{ type = \"tilt_table\", rate_deg_s = 1e-308, max_tilt_deg = 50.0 }",
    "{ type = \"drive_turn\", speed_m_s = 9, articulation_deg = 30, turn_start_s = 1, duration_s = 2, turn = 1 }",
    "{ type = \"heightfield\", size_m = [10.0, 6.0], cells = [41, 25], source = { generator = { rms_height_m = 1e30, correlation_length_m = 1.0 } } }",
    "{ type = \"heightfield\", size_m = [1e308, 1e308], cells = [4294967296, 4294967296], source = { generator = { rms_height_m = 0.1, correlation_length_m = 1e-308 } } }",
    "{ type = \"fuzzy\", rule_base = \"../../assets/fuzzy/anti_rollover_e_ec.fis\" }",
    "{ type = \"pid\", kp = nan }",
    "{ type = \"none\" }",
    "{ file = \"../../assets/terrain/rough_example.txt\" }",
    "{ file = \"g.csv\", channels = [], every_s = 0.013 }",
    "{ gt = 1.0, lt = 0.5 }",
    "\"none\"",
    "1\nx = 2",
    "x = 2",
    "'",
    "\"",
    "[",
    "{",
    "/",
    "/dev/null",
    ".",
    "..",
];

fn set_arg() -> impl Strategy<Value = SetArg> {
    let segment = prop_oneof!["[a-z_]{1,12}", "[a-zA-Z0-9_-]{0,4}", any::<String>(),];
    let key = prop_oneof![
        4 => select(SET_KEYS).prop_map(SetKey::Known),
        2 => prop::collection::vec(segment, 1..24).prop_map(SetKey::Made),
        1 => extreme().prop_map(SetKey::Extreme),
    ];
    let value = prop_oneof![
        3 => select(SET_VALUES).prop_map(SetValue::Toml),
        3 => extreme().prop_map(SetValue::Extreme),
        1 => any::<String>().prop_map(SetValue::Any),
    ];
    (key, prop::bool::weighted(0.95), value).prop_map(|(key, equals, value)| SetArg {
        key,
        equals,
        value,
    })
}

proptest! {
    #![proptest_config(config(MUTATED_CASES))]

    #[test]
    fn scenario_parser_answers_mutated_files(
        seed in select(SCENARIOS),
        changes in mutations(SCENARIO_LINES),
    ) {
        check_scenario(mutated(shipped(seed), &changes), seed, Vec::new())?;
    }

    #[test]
    fn set_overrides_are_answered(
        seed in select(&["scenarios/examples/park.toml", "scenarios/regression/rough_heightfield.toml"][..]),
        args in prop::collection::vec(set_arg(), 1..=4),
    ) {
        let overrides = args.iter().map(SetArg::text).collect();
        check_scenario(shipped(seed).to_owned(), seed, overrides)?;
    }
}

proptest! {
    #![proptest_config(config(RANDOM_CASES))]

    #[test]
    fn scenario_parser_answers_random_text(text in random_text(TOML_TOKENS)) {
        check_scenario(text, "scenarios/examples/park.toml", Vec::new())?;
    }
}

// ---------------------------------------------------------------------------------------------
// The chassis description.

const CHASSIS: &[&str] = &[
    "assets/chassis/forest_6wl.toml",
    "assets/chassis/forest_6wl_rigid_waist.toml",
    "assets/chassis/forest_6wl_uneven.toml",
];

const CHASSIS_LINES: &[&str] = &[
    "{v}",
    "{v} = 1",
    "x = {v}",
    "[{v}]",
    "name = {v}",
    "full_load_mass_kg = {v}",
    "[geometry]",
    "track_m = {v}",
    "rear_pivot_m = [{v}, {v}]",
    "[wheel]",
    "radius_m = {v}",
    "mass_kg = {v}",
    "inertia_kg_m2 = [{v}, {v}, {v}]",
    "radial_travel_m = {v}",
    "[waist]",
    "yaw = { mode = \"actuated\", min_deg = {v}, max_deg = 30.0, max_rate_deg_s = {v}, max_torque_n_m = 1.0 }",
    "pitch = { mode = \"free\", min_deg = {v}, max_deg = {v} }",
    "[rear_leg]",
    "length_m = {v}",
    "swing_min_deg = {v}",
    "inertial = { mass_kg = {v}, cm_m = [{v}, 0.0, 0.0], inertia_kg_m2 = [0.02, 0.29, 0.29] }",
    "cylinder = { base_m = [{v}, 0.25899], rod_end_m = [-0.30, {v}] }",
    "[bogie]",
    "arm_angle_deg = {v}",
    "[hydraulics]",
    "bore_m = {v}",
    "rod_m = {v}",
    "[drive]",
    "motor_displacement_cc_rev = {v}",
    "[nominal_pose]",
    "rear_swing_deg = {v}",
    "[tyres]",
    "tilt_axis_right = [{v}, 6]",
];

const CHASSIS_FILE: &str = "mutated_chassis.toml";

fn check_chassis(text: String) -> Result<(), TestCaseError> {
    guarded("the chassis parser", move || {
        match Chassis::from_toml(&text, CHASSIS_FILE) {
            Ok(_) => Ok(()),
            Err(e) => names_file(&e.to_string(), CHASSIS_FILE),
        }
    })
}

proptest! {
    #![proptest_config(config(MUTATED_CASES))]

    #[test]
    fn chassis_parser_answers_mutated_files(
        seed in select(CHASSIS),
        changes in mutations(CHASSIS_LINES),
    ) {
        check_chassis(mutated(shipped(seed), &changes))?;
    }
}

proptest! {
    #![proptest_config(config(RANDOM_CASES))]

    #[test]
    fn chassis_parser_answers_random_text(text in random_text(TOML_TOKENS)) {
        check_chassis(text)?;
    }
}

// ---------------------------------------------------------------------------------------------
// The fuzzy rule bases, TOML and MATLAB `.fis`.

const RULE_BASES_TOML: &[&str] = &[
    "assets/fuzzy/anti_rollover_e_ec.toml",
    "assets/fuzzy/table2_stability_level.toml",
];

const RULE_BASES_FIS: &[&str] = &[
    "assets/fuzzy/anti_rollover_e_ec.fis",
    "assets/fuzzy/table2_stability_level.fis",
];

const RULE_TOML_LINES: &[&str] = &[
    "{v}",
    "{v} = 1",
    "[{v}]",
    "[system]",
    "num_samples = {v}",
    "name = {v}",
    "defuzzification = {v}",
    "[[inputs]]",
    "[[outputs]]",
    "name = \"e\"",
    "range = [{v}, {v}]",
    "range = [-3, {v}]",
    "terms = [{ name = \"X\", mf = \"gaussmf\", params = [{v}, 0] }]",
    "terms = [{ name = \"X\", mf = \"trimf\", params = [{v}, {v}, {v}] }]",
    "terms = [{ name = \"X\", mf = \"gbellmf\", params = [{v}, {v}, 0] }]",
    "terms = [{ name = {v}, mf = {v}, params = [] }]",
    "[[rules]]",
    "if = { e = \"{v}\" }",
    "then = { u = \"not {v}\" }",
    "weight = {v}",
    "connective = {v}",
];

const FIS_LINES: &[&str] = &[
    "{v}",
    "{v}={v}",
    "[{v}]",
    "[System]",
    "[Input{v}]",
    "[Output{v}]",
    "[Rules]",
    "Name='{v}'",
    "Name={v}",
    "Type='{v}'",
    "Version={v}",
    "NumInputs={v}",
    "NumOutputs={v}",
    "NumRules={v}",
    "NumSamplePoints={v}",
    "DefuzzMethod='{v}'",
    "Range=[{v} {v}]",
    "Range=[-3 {v}]",
    "NumMFs={v}",
    "MF1='A':'trimf',[{v} {v} {v}]",
    "MF{v}='A':'gaussmf',[1 0]",
    "MF1='A':'{v}',[1 0]",
    "MF1='A':'gbellmf',[{v} {v} 0]",
    "1, 1 ({v}) : 1",
    "{v}, 1 (1) : 1",
    "1 1, 1 (1) : {v}",
    "1, {v} (1) : 1",
];

const FIS_TOKENS: &[&str] = &[
    "[System]",
    "[Input1]",
    "[Input2]",
    "[Output1]",
    "[Rules]",
    "[",
    "]",
    "Name=",
    "Type=",
    "'mamdani'",
    "'x'",
    "'",
    "NumInputs=",
    "NumOutputs=",
    "NumRules=",
    "NumMFs=",
    "Range=",
    "MF1=",
    "MF2=",
    "'trimf'",
    "'gaussmf'",
    ":",
    ",",
    "(",
    ")",
    "=",
    "%",
    "\n",
    " ",
    "1",
    "2",
    "-1",
    "0",
    "0.5",
    "1e308",
    "NaN",
    "Inf",
    "9223372036854775807",
];

/// A rule base that loads is evaluated at its inputs' midpoints and range ends (what
/// `fuzzy-eval` does next), and its `.fis` text reads back.
fn exercise(fis: &Fis) -> Result<(), String> {
    let inputs = fis.inputs();
    for pick in [0.0, 0.5, 1.0] {
        let x: Vec<f64> = inputs
            .iter()
            .map(|v| v.range[0] + pick * (v.range[1] - v.range[0]))
            .collect();
        let _ = fis.eval(&x); // Ok or a typed error: only a panic breaks it
    }
    Fis::from_fis_str(&fis.to_fis_string())
        .map(drop)
        .map_err(|e| format!("its own .fis text does not read back: {e}"))
}

fn check_rule_base(text: String, fis_format: bool) -> Result<(), TestCaseError> {
    guarded("the rule-base parser", move || {
        let parsed = if fis_format {
            Fis::from_fis_str(&text)
        } else {
            Fis::from_toml_str(&text)
        };
        match parsed {
            Ok(fis) => exercise(&fis),
            // Read from text, not a file: the name is the in-memory origin's.
            Err(e) => names_file(&e.to_string(), "<in memory>"),
        }
    })
}

proptest! {
    #![proptest_config(config(MUTATED_CASES))]

    #[test]
    fn toml_rule_base_parser_answers_mutated_files(
        seed in select(RULE_BASES_TOML),
        changes in mutations(RULE_TOML_LINES),
    ) {
        check_rule_base(mutated(shipped(seed), &changes), false)?;
    }

    #[test]
    fn fis_parser_answers_mutated_files(
        seed in select(RULE_BASES_FIS),
        changes in mutations(FIS_LINES),
    ) {
        check_rule_base(mutated(shipped(seed), &changes), true)?;
    }
}

proptest! {
    #![proptest_config(config(RANDOM_CASES))]

    #[test]
    fn rule_base_parsers_answer_random_text(
        toml in random_text(TOML_TOKENS),
        fis in random_text(FIS_TOKENS),
    ) {
        check_rule_base(toml, false)?;
        check_rule_base(fis, true)?;
    }
}

/// Numbers of a generated rule base, written the same in both formats: mostly ordinary ones,
/// so that most systems get past their checks, and now and then an extreme.
const FUZZY_ORDINARY: &[&str] = &["-3", "-2", "-1", "-0.5", "0", "0.25", "0.5", "1", "2", "3"];
const FUZZY_EXTREMES: &[&str] = &[
    "-0",
    "1e-308",
    "5e-324",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "nan",
    "inf",
    "-inf",
    "9223372036854775807",
];

const FUZZY_SAMPLES: &[&str] = &[
    "0",
    "1",
    "2",
    "3",
    "100001",
    "100002",
    "4294967296",
    "9223372036854775807",
    "-1",
];

/// The membership functions and how many parameters each takes.
const MF_ARITY: &[(&str, usize)] = &[
    ("trimf", 3),
    ("trapmf", 4),
    ("gaussmf", 2),
    ("gauss2mf", 4),
    ("gbellmf", 3),
    ("sigmf", 2),
    ("dsigmf", 4),
    ("psigmf", 4),
    ("zmf", 2),
    ("smf", 2),
    ("pimf", 4),
];

const DEFUZZ: &[&str] = &["centroid", "bisector", "mom", "som", "lom"];
const AND: &[&str] = &["min", "prod"];
const AGGREGATION: &[&str] = &["max", "sum", "probor"];

/// A variable of a generated rule base: a range and its terms (a function and its numbers).
#[derive(Debug, Clone)]
struct GenVariable {
    range: [&'static str; 2],
    terms: Vec<(&'static str, Vec<&'static str>)>,
}

/// A rule of a generated rule base: MATLAB's signed 1-based term numbers (0: don't care, past
/// the terms: a term that is not there), a weight and the connective.
#[derive(Debug, Clone)]
struct GenRule {
    antecedent: Vec<i64>,
    consequent: Vec<i64>,
    weight: &'static str,
    or: bool,
}

/// A whole rule base, written as TOML and as `.fis` text from the same parts.
#[derive(Debug, Clone)]
struct GenRuleBase {
    num_samples: &'static str,
    and: &'static str,
    aggregation: &'static str,
    defuzz: &'static str,
    inputs: Vec<GenVariable>,
    outputs: Vec<GenVariable>,
    rules: Vec<GenRule>,
}

fn fuzzy_number() -> impl Strategy<Value = &'static str> {
    prop_oneof![20 => select(FUZZY_ORDINARY), 1 => select(FUZZY_EXTREMES)]
}

/// Numbers in ascending order where they parse (the order most functions need), mostly.
fn ascending(mut numbers: Vec<&'static str>, sort: bool) -> Vec<&'static str> {
    if sort {
        numbers.sort_by(|a, b| {
            let v = |t: &str| t.parse::<f64>().unwrap_or(f64::NAN);
            v(a).total_cmp(&v(b))
        });
    }
    numbers
}

fn gen_term() -> impl Strategy<Value = (&'static str, Vec<&'static str>)> {
    let kind = prop_oneof![100 => select(MF_ARITY), 1 => Just(("nomf", 2))];
    kind.prop_flat_map(|(mf, arity)| {
        let count = prop_oneof![30 => Just(arity), 1 => 0..=5usize];
        (
            count.prop_flat_map(|n| prop::collection::vec(fuzzy_number(), n)),
            prop::bool::weighted(0.95),
        )
            .prop_map(move |(params, sort)| (mf, ascending(params, sort)))
    })
}

fn gen_variable() -> impl Strategy<Value = GenVariable> {
    let range = prop_oneof![
        4 => Just(["-3", "3"]),
        1 => [fuzzy_number(), fuzzy_number()],
    ];
    (range, prop::collection::vec(gen_term(), 1..=3))
        .prop_map(|(range, terms)| GenVariable { range, terms })
}

fn gen_rule_base() -> impl Strategy<Value = GenRuleBase> {
    let refs = || prop::collection::vec(prop_oneof![12 => -1i64..=1, 1 => -5i64..=5], 1..=2);
    let rule = (
        refs(),
        refs(),
        prop_oneof![4 => Just("1"), 1 => select(&["0.5", "0", "-1", "2", "nan"][..])],
        any::<bool>(),
    )
        .prop_map(|(antecedent, consequent, weight, or)| GenRule {
            antecedent,
            consequent,
            weight,
            or,
        });
    (
        (
            prop_oneof![4 => Just("101"), 1 => select(FUZZY_SAMPLES)],
            select(AND),
            select(AGGREGATION),
            select(DEFUZZ),
        ),
        prop::collection::vec(gen_variable(), 1..=2),
        prop::collection::vec(gen_variable(), 1..=2),
        prop::collection::vec(rule, 0..=4),
        prop::bool::weighted(0.05),
    )
        .prop_map(
            |((num_samples, and, aggregation, defuzz), inputs, outputs, mut rules, odd)| {
                // Now and then a method that does not exist.
                let (and, aggregation, defuzz) = if odd {
                    ("max", "min", "wtaver")
                } else {
                    (and, aggregation, defuzz)
                };
                // A rule names one term (or none) per variable.
                for r in &mut rules {
                    r.antecedent.resize(inputs.len(), 0);
                    r.consequent.resize(outputs.len(), 0);
                }
                GenRuleBase {
                    num_samples,
                    and,
                    aggregation,
                    defuzz,
                    inputs,
                    outputs,
                    rules,
                }
            },
        )
}

impl GenRuleBase {
    /// A term reference by name: `0` left out, negative as `not`.
    fn toml_refs(refs: &[i64], prefix: &str) -> String {
        let named: Vec<String> = refs
            .iter()
            .enumerate()
            .filter(|(_, r)| **r != 0)
            .map(|(i, r)| {
                let not = if *r < 0 { "not " } else { "" };
                format!("{prefix}{i} = \"{not}T{}\"", r.unsigned_abs() - 1)
            })
            .collect();
        format!("{{ {} }}", named.join(", "))
    }

    fn toml(&self) -> String {
        let mut t = format!(
            "[system]\nname = \"generated\"\nand_method = \"{}\"\naggregation = \"{}\"\n\
             defuzzification = \"{}\"\nnum_samples = {}\n",
            self.and, self.aggregation, self.defuzz, self.num_samples
        );
        for (table, prefix, vars) in [
            ("inputs", "e", &self.inputs),
            ("outputs", "u", &self.outputs),
        ] {
            for (i, v) in vars.iter().enumerate() {
                t += &format!(
                    "[[{table}]]\nname = \"{prefix}{i}\"\nrange = [{}, {}]\nterms = [\n",
                    v.range[0], v.range[1]
                );
                for (k, (mf, params)) in v.terms.iter().enumerate() {
                    t += &format!(
                        "  {{ name = \"T{k}\", mf = \"{mf}\", params = [{}] }},\n",
                        params.join(", ")
                    );
                }
                t += "]\n";
            }
        }
        if self.rules.is_empty() {
            // Before any table header: a key of the top level.
            t = format!("rules = []\n{t}");
        }
        for r in &self.rules {
            let connective = if r.or { "or" } else { "and" };
            t += &format!(
                "[[rules]]\nif = {}\nthen = {}\nweight = {}\nconnective = \"{connective}\"\n",
                Self::toml_refs(&r.antecedent, "e"),
                Self::toml_refs(&r.consequent, "u"),
                r.weight
            );
        }
        t
    }

    fn fis(&self) -> String {
        let mut t = format!(
            "[System]\nName='generated'\nType='mamdani'\nVersion=2.0\nNumInputs={}\n\
             NumOutputs={}\nNumRules={}\nAndMethod='{}'\nOrMethod='max'\nImpMethod='min'\n\
             AggMethod='{}'\nDefuzzMethod='{}'\nNumSamplePoints={}\n",
            self.inputs.len(),
            self.outputs.len(),
            self.rules.len(),
            self.and,
            self.aggregation,
            self.defuzz,
            self.num_samples
        );
        for (section, vars) in [("Input", &self.inputs), ("Output", &self.outputs)] {
            for (i, v) in vars.iter().enumerate() {
                t += &format!(
                    "\n[{section}{}]\nName='{}{i}'\nRange=[{} {}]\nNumMFs={}\n",
                    i + 1,
                    if section == "Input" { "e" } else { "u" },
                    v.range[0],
                    v.range[1],
                    v.terms.len()
                );
                for (k, (mf, params)) in v.terms.iter().enumerate() {
                    t += &format!("MF{}='T{k}':'{mf}',[{}]\n", k + 1, params.join(" "));
                }
            }
        }
        t += "\n[Rules]\n";
        for r in &self.rules {
            let list = |refs: &[i64]| {
                refs.iter()
                    .map(i64::to_string)
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            t += &format!(
                "{}, {} ({}) : {}\n",
                list(&r.antecedent),
                list(&r.consequent),
                r.weight,
                if r.or { 2 } else { 1 }
            );
        }
        t
    }
}

/// The two forms of one system agree: both load or neither does, and what loads evaluates to
/// the same bits at the same inputs (`assets/fuzzy/README.md`).
fn check_forms_agree(base: &GenRuleBase) -> Result<(), TestCaseError> {
    let (toml, fis) = (base.toml(), base.fis());
    guarded("the two rule-base formats", move || {
        let outputs = |fis: &Fis| -> Vec<Option<Vec<u64>>> {
            [0.0, 0.3, 1.0]
                .iter()
                .map(|pick| {
                    let x: Vec<f64> = fis
                        .inputs()
                        .iter()
                        .map(|v| v.range[0] + pick * (v.range[1] - v.range[0]))
                        .collect();
                    fis.eval(&x)
                        .ok()
                        .map(|y| y.iter().map(|v| v.to_bits()).collect())
                })
                .collect()
        };
        match (Fis::from_toml_str(&toml), Fis::from_fis_str(&fis)) {
            (Ok(a), Ok(b)) if outputs(&a) != outputs(&b) => Err(format!(
                "the TOML and .fis forms evaluate differently: {:?} and {:?}",
                outputs(&a),
                outputs(&b)
            )),
            (Ok(_), Err(e)) => Err(format!("the TOML form loads, the .fis form does not: {e}")),
            (Err(e), Ok(_)) => Err(format!("the .fis form loads, the TOML form does not: {e}")),
            _ => Ok(()),
        }
    })
}

proptest! {
    #![proptest_config(config(GENERATED_CASES))]

    /// Rule bases built from parts: extreme ranges, parameters, sample counts and weights, term
    /// references past the terms, in both formats. What loads is evaluated, and the two forms
    /// agree.
    #[test]
    fn rule_base_parsers_answer_generated_rule_bases(base in gen_rule_base()) {
        check_rule_base(base.toml(), false)?;
        check_rule_base(base.fis(), true)?;
        check_forms_agree(&base)?;
    }
}

// ---------------------------------------------------------------------------------------------
// The height file.

/// The README's example, beside the shipped file.
const SMALL_HEIGHT_FILE: &str = "# 5 × 3 samples over 4 m × 2 m\n5 3\n4.0 2.0\n\
0.00 0.01 0.02 0.01 0.00\n0.01 0.03 0.02 0.00 -0.01\n0.00 0.00 0.01 0.02 0.01\n";

const HEIGHT_LINES: &[&str] = &[
    "{v}",
    "{v} {v}",
    "{v},{v},{v},{v},{v}",
    "{v}\t0.0\t0.0\t0.0\t0.0",
    "# {v}",
    "2 2",
    "1 1",
    "0 0",
];

const HEIGHT_TOKENS: &[&str] = &[
    "2",
    "3",
    "5",
    "41",
    "0.5",
    "-1",
    "10",
    "nan",
    "NaN",
    "inf",
    "1e300",
    "1e308",
    " ",
    ",",
    "\t",
    "\n",
    "\r\n",
    "#",
    "9223372036854775807",
    "18446744073709551616",
    "x",
];

const HEIGHT_FILE: &str = "mutated_heights.txt";

fn check_heights(text: String) -> Result<(), TestCaseError> {
    guarded("the height-file parser", move || {
        match parse_height_text(&text, HEIGHT_FILE) {
            Ok(_) => Ok(()),
            Err(e) => names_file(&e.to_string(), HEIGHT_FILE),
        }
    })
}

proptest! {
    #![proptest_config(config(MUTATED_CASES))]

    #[test]
    fn height_parser_answers_mutated_files(
        small in any::<bool>(),
        changes in mutations(HEIGHT_LINES),
    ) {
        let seed = if small { SMALL_HEIGHT_FILE } else { shipped("assets/terrain/rough_example.txt") };
        check_heights(mutated(seed, &changes))?;
    }
}

proptest! {
    #![proptest_config(config(RANDOM_CASES))]

    #[test]
    fn height_parser_answers_random_text(text in random_text(HEIGHT_TOKENS)) {
        check_heights(text)?;
    }
}

// ---------------------------------------------------------------------------------------------
// Raw bytes on disk, through every loader (invalid UTF-8 included).

/// A scenario laid on the height file `heights.txt` beside it: the terrain is built from it,
/// so the file is read, parsed and checked against `cells` and `size_m`.
const ON_HEIGHT_FILE: &str = "name = \"on a random height file\"\n\
[terrain]\ntype = \"heightfield\"\nsize_m = [4.0, 2.0]\ncells = [5, 3]\n\
source = { file = \"heights.txt\" }\n[manoeuvre]\ntype = \"park\"\nduration_s = 1.0\n";

fn scratch_folder() -> PathBuf {
    static DIR: LazyLock<PathBuf> =
        LazyLock::new(|| scratch(&format!("chassis_tests_parsers_{}", std::process::id())));
    DIR.clone()
}

fn check_files(bytes: Vec<u8>) -> Result<(), TestCaseError> {
    let dir = scratch_folder();
    guarded("the file loaders", move || {
        let write = |name: &str| {
            let path = dir.join(name);
            std::fs::write(&path, &bytes).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok::<_, String>(path)
        };
        let shown = |p: &Path| p.display().to_string();
        let path = write("scenario.toml")?;
        if let Err(e) = Scenario::load(&path, &[]) {
            names_file(&e.to_string(), &shown(&path))?;
        }
        let path = write("chassis.toml")?;
        if let Err(e) = Chassis::load(&path) {
            names_file(&e.to_string(), &shown(&path))?;
        }
        for name in ["rules.toml", "rules.fis"] {
            let path = write(name)?;
            match Fis::load(&path) {
                Ok(fis) => exercise(&fis)?,
                Err(e) => names_file(&e.to_string(), &shown(&path))?,
            }
        }
        let path = write("heights.txt")?;
        if let Err(e) = read_height_file(&path) {
            names_file(&e.to_string(), &shown(&path))?;
        }
        let on = dir.join("on_heights.toml");
        std::fs::write(&on, ON_HEIGHT_FILE).map_err(|e| e.to_string())?;
        let s = Scenario::load(&on, &[]).map_err(|e| e.to_string())?;
        if let Err(e) = Terrain::from_section(&s.terrain, s.seed) {
            names_file(&e.to_string(), &shown(&path))?;
        }
        Ok(())
    })
}

proptest! {
    #![proptest_config(config(FILE_CASES))]

    #[test]
    fn loaders_answer_random_bytes(
        bytes in prop_oneof![
            prop::collection::vec(any::<u8>(), 0..1024),
            random_text(HEIGHT_TOKENS).prop_map(String::into_bytes),
        ],
    ) {
        check_files(bytes)?;
    }
}

// ---------------------------------------------------------------------------------------------
// Inputs that once crashed a parser, or would if a bound were lost: plain tests, each run once,
// so a stack overflow or an abort names its input.

/// Run one check as a case would, failing the test with its message.
fn once(result: Result<(), TestCaseError>) {
    if let Err(e) = result {
        panic!("{e}");
    }
}

/// Values put, one at a time, in place of every number of the shipped files: the largest float,
/// NaN, minus infinity, zero, the largest integer and 40 000 digits.
const EVERY_NUMBER: &[Extreme] = &[
    Extreme::Text("1e308"),
    Extreme::Text("nan"),
    Extreme::Text("-inf"),
    Extreme::Text("0"),
    Extreme::Text("9223372036854775807"),
    Extreme::Digits,
];

/// Every number of `text`, replaced by each of [`EVERY_NUMBER`] in turn, through `check`; the
/// failures, each with the number and the value.
fn every_number(text: &str, check: impl Fn(String) -> Result<(), TestCaseError>) -> Vec<String> {
    let spans = number_spans(text);
    let mut failures = Vec::new();
    for (start, end) in spans {
        for value in EVERY_NUMBER {
            let changed = format!("{}{}{}", &text[..start], value.text(), &text[end..]);
            if let Err(e) = check(changed) {
                let line = text[..start].matches('\n').count() + 1;
                failures.push(format!(
                    "line {line}, `{}` → {value:?}: {e}",
                    &text[start..end]
                ));
            }
        }
    }
    failures
}

/// Each number of the shipped files set to each extreme value, one at a time: the systematic
/// sweep of the mistakes the random properties reach only now and then (a sample count, a
/// mass, a rate, a size at 1e308 or past every integer). About 600 numbers × 6 values; the
/// rigid-waist chassis and the 49-rule `.fis` file are left out for time (their keys are the
/// other files').
#[test]
fn every_number_of_the_shipped_files_at_each_extreme() {
    let mut failures = Vec::new();
    for seed in SCENARIOS {
        failures.extend(
            every_number(shipped(seed), |t| check_scenario(t, seed, Vec::new()))
                .into_iter()
                .map(|f| format!("{seed}: {f}")),
        );
    }
    for seed in &CHASSIS[..1] {
        let stripped = without_comments(shipped(seed));
        failures.extend(
            every_number(&stripped, check_chassis)
                .into_iter()
                .map(|f| format!("{seed} (comments left out): {f}")),
        );
    }
    for (seeds, fis_format) in [(RULE_BASES_TOML, false), (&RULE_BASES_FIS[1..], true)] {
        for seed in seeds {
            failures.extend(
                every_number(shipped(seed), |t| check_rule_base(t, fis_format))
                    .into_iter()
                    .map(|f| format!("{seed}: {f}")),
            );
        }
    }
    failures.extend(
        every_number(SMALL_HEIGHT_FILE, check_heights)
            .into_iter()
            .map(|f| format!("the README's height file: {f}")),
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The text without its `#` comments and blank lines (a `#` inside a string is not in the
/// shipped files).
fn without_comments(text: &str) -> String {
    text.lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .filter(|l| !l.trim().is_empty())
        .collect::<Vec<_>>()
        .join("\n")
}

/// Whether byte `at` of `text` lies inside a `"..."` string of its line.
fn in_string(text: &str, at: usize) -> bool {
    let line_start = text[..at].rfind('\n').map_or(0, |n| n + 1);
    text[line_start..at].matches('"').count() % 2 == 1
}

/// NaN is no value of any key of a scenario or a chassis description, and neither is an
/// infinity of any key of a chassis (a scenario has one: `rate_limit_per_s = inf`, no limit): in
/// place of any number of the shipped files (outside strings and comments) they must be refused,
/// never loaded as numbers. A NaN that loads compares false with every bound and runs; an
/// infinite point of the machine fails later, far from its key.
#[test]
fn non_finite_numbers_in_place_of_any_number_are_refused() {
    let mut accepted = Vec::new();
    let mut probe = |what: &str, text: &str, values: &[&str], loads: &dyn Fn(String) -> bool| {
        for (start, end) in number_spans(text) {
            if in_string(text, start) {
                continue;
            }
            for value in values {
                let changed = format!("{}{value}{}", &text[..start], &text[end..]);
                if loads(changed) {
                    let line = &text[text[..start].rfind('\n').map_or(0, |n| n + 1)..];
                    let line = line.lines().next().unwrap_or_default().trim();
                    accepted.push(format!(
                        "{what}: `{}` → {value} in `{line}`",
                        &text[start..end]
                    ));
                }
            }
        }
    };
    for seed in SCENARIOS {
        let base = repo(seed)
            .parent()
            .map_or_else(|| repo("scenarios"), Path::to_path_buf);
        let loads =
            move |t: String| Scenario::from_str_with_base(&t, SCENARIO_FILE, &base, &[]).is_ok();
        probe(seed, &without_comments(shipped(seed)), &["nan"], &loads);
    }
    for seed in CHASSIS {
        let loads = |t: String| Chassis::from_toml(&t, CHASSIS_FILE).is_ok();
        let text = without_comments(shipped(seed));
        probe(seed, &text, &["nan", "inf", "-inf"], &loads);
    }
    assert!(
        accepted.is_empty(),
        "a value that is not a finite number loaded:\n{}",
        accepted.join("\n")
    );
}

/// A key of 40 000 dotted names nested tables 40 000 deep, past the deserializer's stack: it
/// must be refused by its length, in the file and from `--set`.
#[test]
fn a_key_of_40000_names_is_refused() {
    let key = Extreme::DottedKey.text();
    let park = shipped("scenarios/examples/park.toml");
    once(check_scenario(
        format!("{park}\n{key} = 1\n"),
        "scenarios/examples/park.toml",
        Vec::new(),
    ));
    once(check_scenario(
        format!("[{key}]\n{park}"),
        "scenarios/examples/park.toml",
        Vec::new(),
    ));
    once(check_scenario(
        park.to_owned(),
        "scenarios/examples/park.toml",
        vec![format!("{key}=1")],
    ));
    let chassis = shipped("assets/chassis/forest_6wl.toml");
    once(check_chassis(format!("{key} = 1\n{chassis}")));
    let rules = shipped("assets/fuzzy/anti_rollover_e_ec.toml");
    once(check_rule_base(format!("{key} = 1\n{rules}"), false));
}

/// Arrays and tables nested 10 000 deep, in every TOML format and as a `--set` value.
#[test]
fn nesting_10000_deep_is_refused() {
    for deep in [Extreme::DeepArray, Extreme::DeepTable] {
        let v = deep.text();
        let park = shipped("scenarios/examples/park.toml");
        once(check_scenario(
            format!("description = {v}\n{park}"),
            "scenarios/examples/park.toml",
            Vec::new(),
        ));
        once(check_scenario(
            park.to_owned(),
            "scenarios/examples/park.toml",
            vec![format!("description={v}"), format!("manoeuvre.x={v}")],
        ));
        let chassis = shipped("assets/chassis/forest_6wl.toml");
        once(check_chassis(format!("x = {v}\n{chassis}")));
        let rules = shipped("assets/fuzzy/anti_rollover_e_ec.toml");
        once(check_rule_base(format!("x = {v}\n{rules}"), false));
    }
}

/// Every output term keeps `num_samples` samples: a huge count asked for memory without bound
/// (an abort, or a capacity overflow) before it was limited.
#[test]
fn a_huge_number_of_samples_is_refused() {
    let toml = shipped("assets/fuzzy/anti_rollover_e_ec.toml");
    let fis = shipped("assets/fuzzy/table2_stability_level.fis");
    for n in ["4294967296", "9223372036854775807", "1000000000000"] {
        once(check_rule_base(
            toml.replace("num_samples = 101", &format!("num_samples = {n}")),
            false,
        ));
        once(check_rule_base(
            fis.replace("NumRules=7", &format!("NumRules=7\nNumSamplePoints={n}")),
            true,
        ));
    }
}

/// Height-file headers past every integer, and heights past every float.
#[test]
fn extreme_height_files_are_refused() {
    let big = Extreme::Digits.text();
    for text in [
        "9223372036854775807 9223372036854775807\n1 1\n".to_owned(),
        "4294967296 4294967296\n1 1\n".to_owned(),
        format!("{big} 2\n1 1\n0 0\n0 0\n"),
        "2 2\n1e308 1e308\n0 0\n0 0\n".to_owned(),
        "2 2\n1 1\n1e300 0\n0 0\n".to_owned(),
        format!("2 2\n1 1\n{big} 0\n0 0\n"),
        "2 2\n1 1\nNaN 0\n0 0\n".to_owned(),
    ] {
        once(check_heights(text));
    }
}
