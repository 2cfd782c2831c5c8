//! Loading tests: shipped files, defaults, layering, round trip, and one test per kind of user
//! mistake, each checking that the message names the file and the key.

use std::path::{Path, PathBuf};

use chassis_model::Side;

use super::*;

const MINIMAL: &str = "name = \"t\"\n[manoeuvre]\ntype = \"park\"\nduration_s = 3.0\n";

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

fn load_str(text: &str, overrides: &[&str]) -> Result<Scenario, ScenarioError> {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scenario::from_str_with_base(text, "scenarios/x.toml", Path::new("/tmp/base"), &overrides)
}

/// The error's text, checked to name the file and contain every `needle`.
fn error_text(result: Result<Scenario, ScenarioError>, needles: &[&str]) -> String {
    let err = result.expect_err("should fail");
    let text = err.to_string();
    assert!(text.contains("scenarios/x.toml"), "no file name in: {text}");
    for needle in needles {
        assert!(text.contains(needle), "`{needle}` missing from: {text}");
    }
    text
}

fn toml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("readable dir") {
        let path = entry.expect("dir entry").path();
        if path.is_dir() {
            toml_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "toml")
            // Sweep files (`*.sweep.toml`) stand beside the scenarios.
            && !path.to_string_lossy().ends_with(".sweep.toml")
        {
            out.push(path);
        }
    }
}

#[test]
fn every_shipped_scenario_loads_and_round_trips() {
    let mut files = Vec::new();
    toml_files(&scenarios_dir(), &mut files);
    files.sort();
    assert!(files.len() >= 11, "found only {files:?}");
    for file in &files {
        let s = Scenario::load(file, &[]).unwrap_or_else(|e| panic!("{e}"));
        let printed = s.to_toml_string().expect("printable");
        let again = Scenario::from_str_with_base(&printed, "printed", Path::new("/elsewhere"), &[])
            .unwrap_or_else(|e| panic!("{}: {e}\n{printed}", file.display()));
        assert_eq!(s, again, "{}", file.display());
    }
}

#[test]
fn default_embedded_is_the_papers_9ms_case() {
    let s = Scenario::default_embedded();
    assert_eq!(s.chassis, None);
    assert_eq!(s.terrain.slope_deg(), 30.0);
    assert_eq!(s.terrain.uphill_side(), Side::Left);
    let Manoeuvre::DriveTurn(d) = &s.manoeuvre else {
        panic!("not a drive_turn: {:?}", s.manoeuvre)
    };
    assert_eq!(
        (d.speed_m_s, d.articulation_deg, d.turn),
        (9.0, 30.0, Turn::Uphill)
    );
    // Uphill on the left, turning uphill: a left (positive) articulation.
    assert!((s.target_articulation_rad(s.duration_s()).to_degrees() - 30.0).abs() < 1e-9);
    let on_disk = Scenario::load(scenarios_dir().join("paper/drive_turn_30deg_9ms.toml"), &[])
        .expect("loads");
    assert_eq!(s, on_disk);
}

#[test]
fn defaults_are_filled_and_printed() {
    let s = load_str(MINIMAL, &[]).expect("valid");
    assert_eq!(s.seed, 0);
    assert_eq!(s.terrain, TerrainConfig::Plane(PlaneTerrain::default()));
    assert_eq!(s.terrain.friction(), 0.8);
    assert_eq!(s.controller, ControllerConfig::None {});
    assert_eq!(s.timing, Timing::default());
    assert_eq!(s.timing.solver_iterations, 1);
    assert_eq!(s.timing.pgs_iterations, 12);
    assert_eq!(s.output.log_period_s, 0.01);
    assert_eq!(s.rollover.liftoff_debounce_s, 0.05);
    assert_eq!(
        s.manoeuvre,
        Manoeuvre::Park(Park {
            duration_s: 3.0,
            brakes: true
        })
    );
    let printed = s.to_toml_string().expect("printable");
    for key in [
        "seed = 0",
        "slope_deg = 30.0",
        "uphill_side = \"left\"",
        "dt_s = 0.0025",
        "solver_iterations = 1",
        "pgs_iterations = 12",
        "log_period_s = 0.01",
        "roll_limit_deg = 45.0",
        "liftoff_threshold_n = 50.0",
        "brakes = true",
        "[controller]",
    ] {
        assert!(printed.contains(key), "`{key}` not in:\n{printed}");
    }
}

#[test]
fn overrides_set_nested_keys_and_create_tables() {
    let s = load_str(
        MINIMAL,
        &[
            "terrain.slope_deg=20",
            "timing.dt_s=0.002",
            "seed=42",
            "name=my run",
            "manoeuvre.brakes=false",
        ],
    )
    .expect("valid");
    assert_eq!(s.terrain.slope_deg(), 20.0); // an integer is read as a number
    assert_eq!(s.timing.dt_s, 0.002);
    assert_eq!(s.seed, 42);
    assert_eq!(s.name, "my run"); // not TOML: taken as a string
    assert!(!s.brakes_applied(0.0));
    // A later override wins.
    let s = load_str(MINIMAL, &["seed=1", "seed=2"]).expect("valid");
    assert_eq!(s.seed, 2);
}

#[test]
fn overrides_switch_a_tagged_section() {
    let dt = std::fs::read_to_string(scenarios_dir().join("paper/drive_turn_30deg_9ms.toml"))
        .expect("readable");
    // Switching only the tag leaves drive_turn's keys behind: every one is named.
    let text = error_text(
        load_str(&dt, &["manoeuvre.type=park", "manoeuvre.duration_s=5"]),
        &[
            "manoeuvre.speed_m_s: unknown key for manoeuvre type `park`",
            "manoeuvre.turn_start_s",
            "--set 'manoeuvre=",
        ],
    );
    assert!(!text.contains("manoeuvre.duration_s:"), "{text}");
    // Replacing the table switches cleanly.
    let s = load_str(&dt, &["manoeuvre={ type = \"park\", duration_s = 5 }"]).expect("valid");
    assert_eq!(
        s.manoeuvre,
        Manoeuvre::Park(Park {
            duration_s: 5.0,
            brakes: true
        })
    );
    // Switching to a type whose keys are all given.
    let s = load_str(MINIMAL, &["terrain.type=plane", "terrain.slope_deg=10"]).expect("valid");
    assert_eq!(s.terrain.slope_deg(), 10.0);
}

#[test]
fn unknown_key_via_override_fails_like_the_file() {
    let from_set = error_text(
        load_str(MINIMAL, &["timing.dtt_s=0.001"]),
        &["timing.dtt_s: unknown key", "--set timing.dtt_s=0.001"],
    );
    let from_file = error_text(
        load_str(&format!("{MINIMAL}[timing]\ndtt_s = 0.001\n"), &[]),
        &["timing.dtt_s: unknown key"],
    );
    assert!(
        from_set.starts_with(&from_file),
        "{from_set}\nvs\n{from_file}"
    );
    error_text(
        load_str(MINIMAL, &["manoeuvre.speed_m_s=3"]),
        &["manoeuvre.speed_m_s: unknown key for manoeuvre type `park`"],
    );
    error_text(load_str(MINIMAL, &["colour=red"]), &["colour: unknown key"]);
}

#[test]
fn malformed_overrides_are_reported() {
    error_text(
        load_str(MINIMAL, &["seed"]),
        &["--set seed", "key.path=value"],
    );
    error_text(load_str(MINIMAL, &["a..b=1"]), &["--set a..b=1"]);
    error_text(
        load_str(MINIMAL, &["name.x=1"]),
        &["`name` is a string, not a table"],
    );
}

#[test]
fn bad_input_unknown_key_in_file() {
    let text = format!("{MINIMAL}[rollover]\nroll_limit = 40\n");
    error_text(
        load_str(&text, &[]),
        &["rollover.roll_limit: unknown key", "roll_limit_deg"],
    );
    let text = "name = \"t\"\n[manoeuvre]\ntype = \"drive_turn\"\nspeed_m_s = 9.0\nspeed = 1\narticulation_deg = 30.0\nturn_start_s = 1.0\nduration_s = 2.0\n";
    error_text(
        load_str(text, &[]),
        &["manoeuvre.speed: unknown key for manoeuvre type `drive_turn`"],
    );
}

#[test]
fn bad_input_wrong_type() {
    let text = "name = \"t\"\n[manoeuvre]\ntype = \"drive_turn\"\nspeed_m_s = \"fast\"\narticulation_deg = 30.0\nturn_start_s = 1.0\nduration_s = 2.0\n";
    error_text(
        load_str(text, &[]),
        &["scenarios/x.toml: manoeuvre.speed_m_s: expected a number, found a string"],
    );
    error_text(
        load_str(MINIMAL, &["seed=-3"]),
        &["seed: expected a non-negative integer"],
    );
    error_text(
        load_str(MINIMAL, &["timing.solver_iterations=2.5"]),
        &["timing.solver_iterations: expected"],
    );
    error_text(
        load_str(MINIMAL, &["terrain.uphill_side=up"]),
        &["terrain.uphill_side: unknown value `up`"],
    );
    error_text(
        load_str("name = \"t\"\n[[manoeuvre]]\n", &[]),
        &["manoeuvre: expected a table, found an array"],
    );
    let hf = format!(
        "{MINIMAL}[terrain]\ntype = \"heightfield\"\nsize_m = [1.0, \"x\"]\ncells = [2, 2]\nsource = {{ generator = {{ rms_height_m = 0.1, correlation_length_m = 1.0 }} }}\n"
    );
    error_text(
        load_str(&hf, &[]),
        &["terrain.size_m[1]: expected a number"],
    );
    let hf = format!(
        "{MINIMAL}[terrain]\ntype = \"heightfield\"\nsize_m = [1.0, 1.0]\ncells = [2, 2]\nsource = {{ generator = {{ rms_height_m = \"big\", correlation_length_m = 1.0 }} }}\n"
    );
    error_text(
        load_str(&hf, &[]),
        &["terrain.source.generator.rms_height_m: expected a number"],
    );
}

#[test]
fn bad_input_missing_required_key() {
    error_text(
        load_str("name = \"t\"\n", &[]),
        &["manoeuvre: missing required key"],
    );
    error_text(
        load_str("name = \"t\"\n[manoeuvre]\ntype = \"park\"\n", &[]),
        &["manoeuvre.duration_s: missing required key"],
    );
    error_text(
        load_str("name = \"t\"\n[manoeuvre]\nduration_s = 1.0\n", &[]),
        &["manoeuvre.type: missing required key"],
    );
}

#[test]
fn bad_input_out_of_range_values_are_all_listed() {
    let err = load_str(
        MINIMAL,
        &[
            "terrain.slope_deg=50",
            "terrain.friction=-1",
            "manoeuvre.duration_s=0",
            "rollover.liftoff_debounce_s=nan",
        ],
    )
    .expect_err("invalid");
    let text = err.to_string();
    assert_eq!(err.problems().len(), 4, "{text}");
    for needle in [
        "scenarios/x.toml: terrain.slope_deg: 50 is outside 0..=45",
        "scenarios/x.toml: terrain.friction",
        "scenarios/x.toml: manoeuvre.duration_s: 0 must be greater than 0",
        "scenarios/x.toml: rollover.liftoff_debounce_s: NaN is not a finite number",
        "(from `--set terrain.slope_deg=50`)",
    ] {
        assert!(text.contains(needle), "`{needle}` missing from:\n{text}");
    }
}

#[test]
fn bad_input_articulation_and_turn_timing() {
    let dt = "name = \"t\"\n[manoeuvre]\ntype = \"drive_turn\"\nspeed_m_s = 9.0\narticulation_deg = 35.0\nturn_start_s = 20.0\nduration_s = 16.0\n";
    error_text(
        load_str(dt, &[]),
        &[
            "manoeuvre.articulation_deg: 35 exceeds the articulation limit of ±30",
            "manoeuvre.turn_start_s: 20 must be before duration_s = 16",
        ],
    );
    // A chassis with a smaller limit rejects what the default accepts.
    let s = load_str(
        dt,
        &["manoeuvre.articulation_deg=25", "manoeuvre.turn_start_s=5"],
    )
    .expect("valid");
    let problems = s
        .validate_with(&Limits {
            articulation_limit_deg: 20.0,
        })
        .expect_err("over the limit");
    assert_eq!(problems[0].key, "manoeuvre.articulation_deg");
}

#[test]
fn bad_input_period_not_a_multiple_of_dt() {
    error_text(
        load_str(MINIMAL, &["timing.control_period_s=0.013"]),
        &["timing.control_period_s: 0.013 is not a multiple of dt_s = 0.0025"],
    );
    error_text(
        load_str(MINIMAL, &["output.log_period_s=0.001"]),
        &["output.log_period_s: 0.001 is not a multiple"],
    );
    // 1/240 does not divide 10 ms.
    error_text(
        load_str(MINIMAL, &["timing.dt_s=0.004166666666666667"]),
        &["timing.control_period_s", "output.log_period_s"],
    );
    // Rounding noise within 1e-9 relative is accepted.
    load_str(
        MINIMAL,
        &[
            "timing.dt_s=0.001",
            "timing.control_period_s=0.0100000000000001",
        ],
    )
    .expect("a multiple");
}

#[test]
fn bad_input_toml_syntax_has_line_and_column() {
    let text = "name = \"t\"\n[manoeuvre]\ntype = \"park\"\nduration_s = = 3\n";
    let err = load_str(text, &[]).expect_err("syntax");
    let ScenarioError::Syntax { line, column, .. } = &err else {
        panic!("{err:?}")
    };
    assert_eq!(*line, 4);
    assert!(*column > 1);
    assert!(err.to_string().starts_with("scenarios/x.toml:4:"), "{err}");
}

#[test]
fn bad_input_missing_files() {
    let err = Scenario::load("/nonexistent/scenario.toml", &[]).expect_err("missing");
    assert!(matches!(err, ScenarioError::Read { .. }));
    assert!(
        err.to_string().contains("/nonexistent/scenario.toml"),
        "{err}"
    );
    let text = format!("chassis = \"no_such_chassis.toml\"\n{MINIMAL}");
    error_text(
        load_str(&text, &[]),
        &[
            "chassis: no such file: /tmp/base/no_such_chassis.toml",
            "resolved against the file's folder",
        ],
    );
    let hf = format!(
        "{MINIMAL}[terrain]\ntype = \"heightfield\"\nsize_m = [1.0, 1.0]\ncells = [2, 2]\nsource = {{ file = \"h.csv\" }}\n"
    );
    error_text(
        load_str(&hf, &[]),
        &["terrain.source.file: no such file: /tmp/base/h.csv"],
    );
}

#[test]
fn bad_input_unknown_enum_tag() {
    error_text(
        load_str(MINIMAL, &["manoeuvre.type=drift"]),
        &["manoeuvre.type: unknown type `drift`, expected one of `drive_turn`"],
    );
    error_text(
        load_str(MINIMAL, &["terrain.type=sand"]),
        &["terrain.type: unknown type `sand`"],
    );
    error_text(
        load_str(MINIMAL, &["controller.type=pidd"]),
        &["controller", "pidd"],
    );
    error_text(
        load_str(MINIMAL, &["terrain.type=3"]),
        &["terrain.type: expected a string"],
    );
    let hf = format!(
        "{MINIMAL}[terrain]\ntype = \"heightfield\"\nsize_m = [1.0, 1.0]\ncells = [2, 2]\nsource = {{ url = \"x\" }}\n"
    );
    error_text(load_str(&hf, &[]), &["terrain.source", "url"]);
}

#[test]
fn paths_resolve_relative_to_the_file_and_overrides_to_the_cwd() {
    let dir = std::env::temp_dir().join(format!("scenario-paths-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("assets")).expect("temp dir");
    std::fs::write(dir.join("assets/chassis.toml"), "").expect("write");
    std::fs::write(
        dir.join("s.toml"),
        format!("chassis = \"assets/chassis.toml\"\n{MINIMAL}"),
    )
    .expect("write");
    let s = Scenario::load(dir.join("s.toml"), &[]).expect("valid");
    assert_eq!(
        s.chassis.as_deref(),
        Some(dir.join("assets/chassis.toml").as_path())
    );
    // Round trip from anywhere: the printed path is absolute.
    let printed = s.to_toml_string().expect("printable");
    let again = Scenario::from_str_with_base(&printed, "p", Path::new("/"), &[]).expect("valid");
    assert_eq!(s, again);
    // On the command line, a relative path is relative to where the user is.
    let arg = format!("chassis={}", dir.join("assets/chassis.toml").display());
    let s = load_str(MINIMAL, &[arg.as_str()]).expect("valid");
    assert!(s.chassis.as_ref().is_some_and(|p| p.is_absolute()));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn generator_seed_defaults_to_the_scenario_seed() {
    let hf = format!(
        "seed = 9\n{MINIMAL}[terrain]\ntype = \"heightfield\"\nsize_m = [10.0, 5.0]\ncells = [41, 21]\nsource = {{ generator = {{ rms_height_m = 0.1, correlation_length_m = 1.0 }} }}\n"
    );
    let s = load_str(&hf, &[]).expect("valid");
    let TerrainConfig::Heightfield(h) = &s.terrain else {
        panic!("not a heightfield")
    };
    let HeightfieldSource::Generator(g) = &h.source else {
        panic!("not generated")
    };
    assert_eq!(g.seed, Some(9));
    assert!(s.to_toml_string().expect("printable").contains("seed = 9"));
}

#[test]
fn tilt_table_needs_a_plane_above_its_start() {
    let text = "name = \"t\"\n[terrain]\nslope_deg = 30.0\ntype = \"plane\"\n[manoeuvre]\ntype = \"tilt_table\"\nmax_tilt_deg = 25.0\n";
    error_text(
        load_str(text, &[]),
        &["manoeuvre.max_tilt_deg: 25 must exceed the starting tilt"],
    );
}

#[test]
fn no_panic_on_odd_input() {
    for text in [
        "",
        "\u{0}",
        "[[manoeuvre]]\n",
        "name = 1\nmanoeuvre = 3\n",
        "manoeuvre = { type = [] }",
        "x = \"\u{7f}",
    ] {
        assert!(load_str(text, &["a.b.c=", "=", "seed=99999999999999999999"]).is_err());
        assert!(load_str(text, &[]).is_err());
    }
}
