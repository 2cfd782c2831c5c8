//! Controllers as co-simulation FMUs (`[controller] type = "fmu"`), built from C during the
//! test (`assets/fmu/`, `chassis_tests::fmu`): the same control law as an FMU and in Rust gives
//! the same run to the bit, the simulator's PID exported as an FMU matches the built-in one on
//! the paper's 30° case, and every kind of mistake in wiring an FMU up is reported naming the
//! FMU, the variable and the problem.

use chassis_model::Chassis;
use chassis_tests::fmu;
use controllers::{Controller, ControllerConfig, Observation};
use sim::metrics::{Status, Summary};
use sim::scenario::Scenario;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[path = "../../sim/examples/roll_levelling/law.rs"]
#[allow(dead_code)]
mod law;

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(path)
}

/// A fresh, empty folder for one test.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("chassis_fmu_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Builds `assets/fmu/<model>` into `dir`.
fn build(model: &str, dir: &Path) -> PathBuf {
    fmu::build(&fmu::sources().join(model), dir).unwrap_or_else(|e| panic!("{e}"))
}

/// The roll-levelling FMU's wiring, as a scenario writes it, with its FMU at `fmu`.
fn roll_levelling_controller(fmu: &Path) -> String {
    format!(
        "controller={{ type = \"fmu\", fmu = \"{}\", \
         inputs = {{ rear_lean = \"rear.downhill_lean_rad\", front_lean = \"front.downhill_lean_rad\" }}, \
         outputs = [{{ variable = \"u_rear\", drive = \"differential_rate_m_s\", groups = [\"rear\"] }}, \
                    {{ variable = \"u_front\", drive = \"differential_rate_m_s\", groups = [\"front\"] }}], \
         parameters = {{ gain = {}, max_rate = {} }} }}",
        fmu.display(),
        GAIN,
        MAX_RATE
    )
}

const GAIN: f64 = 0.5;
const MAX_RATE: f64 = 0.05;

/// The time series of a run, column name -> the values as written (shortest round-trip text,
/// so equal text is equal bits).
type Columns = BTreeMap<String, Vec<String>>;

fn run(
    scenario: &Scenario,
    controller: Box<dyn Controller + Send>,
    dir: &Path,
) -> (Summary, Columns) {
    let chassis = Chassis::default_asset().expect("chassis");
    let summary = sim::run::run(scenario, &chassis, controller, dir).expect("the run starts");
    let series = chassis_tests::timeseries(dir);
    let mut columns: Columns = series
        .columns
        .iter()
        .map(|h| (h.clone(), Vec::new()))
        .collect();
    for row in &series.rows {
        for (h, v) in series.columns.iter().zip(row) {
            // Rust prints the shortest text that reads back to the same bits.
            columns.entry(h.clone()).or_default().push(v.to_string());
        }
    }
    (summary, columns)
}

/// The columns both runs logged that differ, with the first row where each does.
fn differences(a: &Columns, b: &Columns) -> Vec<String> {
    a.iter()
        .filter_map(|(name, va)| {
            let vb = b.get(name)?;
            let row = va.iter().zip(vb).position(|(x, y)| x != y);
            let row = row.or((va.len() != vb.len()).then_some(va.len().min(vb.len())))?;
            Some(format!("{name} from row {row}"))
        })
        .collect()
}

/// Largest absolute difference between two logged columns.
fn max_abs_difference(a: &[String], b: &[String]) -> f64 {
    let num = |s: &String| s.parse::<f64>().expect("a number");
    a.iter()
        .zip(b)
        .map(|(x, y)| (num(x) - num(y)).abs())
        .fold(0.0, f64::max)
}

/// The same law as an FMU (C; exported for FMI 2.0 and for FMI 3.0) and as a Rust `Controller`
/// (the example's), on the paper's 30° drive: every logged channel is the same to the bit. Both
/// compute in f64 with the same operations in the same order, and the FMU is stepped with the
/// observation of the tick.
#[test]
fn an_fmu_and_the_same_law_in_rust_give_the_same_run_to_the_bit() {
    let dir = temp_dir("roll");
    let file = repo("scenarios/paper/drive_turn_30deg_9ms.toml");
    // The drive's first 2 s, the turn brought forward to start at 1 s.
    let short = ["manoeuvre.duration_s=2", "manoeuvre.turn_start_s=1"].map(String::from);
    let rust = Scenario::load(&file, &short).expect("scenario");
    let law = Box::new(law::RollLevelling::new(GAIN, MAX_RATE));
    let (s_rust, c_rust) = run(&rust, law, &dir.join("rust_run"));
    assert_eq!(s_rust.status, Status::Completed);
    for model in ["roll_levelling", "roll_levelling_fmi3"] {
        let fmu = build(model, &dir.join(model));
        let mut sets = short.to_vec();
        sets.push(roll_levelling_controller(&fmu));
        let with_fmu = Scenario::load(&file, &sets).expect("FMU scenario");
        let controller = with_fmu
            .controller
            .build(Path::new("."))
            .expect("the FMU opens");
        assert_eq!(controller.name(), "fmu");
        let (s_fmu, c_fmu) = run(&with_fmu, controller, &dir.join(format!("{model}_run")));
        assert_eq!(
            s_fmu.status,
            Status::Completed,
            "{model}: {:?}",
            s_fmu.failure
        );
        let diff = differences(&c_fmu, &c_rust);
        assert!(diff.is_empty(), "{model}: the runs differ: {diff:?}");
        // The FMU's outputs are logged, and the law acted: the cylinders were driven.
        let u = &c_fmu["ctrl_fmu_u_rear"];
        assert!(u.iter().any(|v| v != "0.0"), "{model}: u_rear never left 0");
        let shared = c_fmu.keys().filter(|k| c_rust.contains_key(*k)).count();
        assert!(shared > 50, "{model}: only {shared} shared columns");
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// The simulator's PID (`controllers/src/pid.rs`) written in C as an FMU, against the built-in
/// PID on the paper's controlled 30° case (`drive_turn_30deg_9ms_pid.toml`), for its first
/// 9 s (the steady drive and the first second of the turn; the whole case takes 16 s): the
/// same run to the bit, the PID's output included.
#[test]
fn the_pid_as_an_fmu_matches_the_built_in_pid_on_the_paper_30deg_case() {
    let dir = temp_dir("pid");
    let fmu = build("pid", &dir.join("fmu"));
    let file = repo("scenarios/paper/drive_turn_30deg_9ms_pid.toml");
    let short = "manoeuvre.duration_s=9".to_string();
    let builtin = Scenario::load(&file, std::slice::from_ref(&short)).expect("scenario");
    let ControllerConfig::Pid(pid) = &builtin.controller else {
        panic!("the paper's case is PID-controlled")
    };
    let wiring = format!(
        "controller={{ type = \"fmu\", fmu = \"{}\", inputs = {{ y = \"index_whole\" }}, \
         outputs = [{{ variable = \"u\", drive = \"differential_rate_m_s\", groups = [\"rear\", \"front\"] }}], \
         parameters = {{ target = {:?}, kp = {:?}, ki = {:?}, kd = {:?}, derivative_filter_s = {:?}, \
         output_min = {:?}, output_max = {:?}, rate_limit_per_s = {:?} }} }}",
        fmu.display(),
        pid.target,
        pid.kp,
        pid.ki,
        pid.kd,
        pid.derivative_filter_s,
        pid.output_min,
        pid.output_max,
        pid.rate_limit_per_s,
    );
    let with_fmu = Scenario::load(&file, &[short, wiring]).expect("FMU scenario");
    let controller = with_fmu
        .controller
        .build(Path::new("."))
        .expect("the FMU opens");
    let (s_fmu, c_fmu) = run(&with_fmu, controller, &dir.join("fmu_run"));
    let reference = builtin.controller.build(Path::new(".")).expect("pid");
    let (s_pid, c_pid) = run(&builtin, reference, &dir.join("pid_run"));
    assert_eq!(s_fmu.status, Status::Completed, "{:?}", s_fmu.failure);
    assert_eq!(s_pid.status, Status::Completed);
    let (u_fmu, u_pid) = (&c_fmu["ctrl_fmu_u"], &c_pid["ctrl_pid_u"]);
    assert_eq!(
        max_abs_difference(u_fmu, u_pid),
        0.0,
        "the PID outputs differ"
    );
    assert!(u_pid.iter().any(|v| v != "0.0"), "the PID never acted");
    let diff = differences(&c_fmu, &c_pid);
    assert!(diff.is_empty(), "the runs differ: {diff:?}");
    assert_eq!(s_fmu.min_index, s_pid.min_index);
    let _ = std::fs::remove_dir_all(dir);
}

/// The shipped example scenario's wiring fits the PID FMU built from the repository's source.
#[test]
fn the_example_fmu_scenario_runs_with_the_fmu_built_from_source() {
    let dir = temp_dir("example");
    let fmu = build("pid", &dir.join("fmu"));
    let sets = [
        format!("controller.fmu=\"{}\"", fmu.display()),
        "manoeuvre.duration_s=0.5".to_string(),
        "manoeuvre.turn_start_s=0.25".to_string(),
    ];
    let s = Scenario::load(repo("scenarios/examples/drive_turn_fmu_pid.toml"), &sets)
        .expect("the example scenario");
    let controller = s.controller.build(Path::new(".")).expect("the FMU opens");
    let (summary, columns) = run(&s, controller, &dir.join("run"));
    assert_eq!(summary.status, Status::Completed, "{:?}", summary.failure);
    assert!(columns.contains_key("ctrl_fmu_u"));
    let _ = std::fs::remove_dir_all(dir);
}

/// The error building the PID FMU's controller with `wiring` (a `[controller]` table's keys
/// after `type` and `fmu`).
fn pid_error(fmu: &Path, wiring: &str) -> String {
    let sets = [format!(
        "controller={{ type = \"fmu\", fmu = \"{}\", {wiring} }}",
        fmu.display()
    )];
    let s = Scenario::load(repo("scenarios/examples/park.toml"), &sets).expect("scenario");
    match s.controller.build(Path::new(".")) {
        Ok(c) => panic!("{wiring}: built {c:?}"),
        Err(e) => e.to_string(),
    }
}

const DRIVE_U: &str =
    "outputs = [{ variable = \"u\", drive = \"differential_rate_m_s\", groups = [\"rear\"] }]";

/// Every mistake in wiring an FMU up fails when the controller is built, naming the FMU, the
/// key and the variable, and saying what is wrong.
#[test]
fn wiring_mistakes_name_the_fmu_the_variable_and_the_problem() {
    let dir = temp_dir("wiring");
    let fmu = build("pid", &dir);
    let shown = fmu.display().to_string();
    let cases = [
        (
            format!("inputs = {{ yy = \"index_whole\" }}, {DRIVE_U}"),
            vec!["controller.inputs.yy", "`yy`", "no variable of that name"],
        ),
        (
            format!("inputs = {{ u = \"index_whole\" }}, {DRIVE_U}"),
            vec!["controller.inputs.u", "causality is `output`", "must be `input`"],
        ),
        (
            "outputs = [{ variable = \"y\", drive = \"differential_rate_m_s\", groups = [\"rear\"] }]"
                .to_string(),
            vec!["controller.outputs[0].variable", "`y`", "causality is `input`"],
        ),
        (
            format!("parameters = {{ integral = 1.0 }}, {DRIVE_U}"),
            vec!["controller.parameters.integral", "causality is `local`"],
        ),
        (
            format!("inputs = {{ y = \"speed_m_s\" }}, {DRIVE_U}"),
            vec!["controller.inputs.y", "unit is `1`", "speed_m_s is in `m/s`"],
        ),
        (
            "outputs = [{ variable = \"u\", drive = \"length_m\", cylinders = [\"rear_left\"] }]"
                .to_string(),
            vec!["controller.outputs[0].variable", "unit is `m/s`", "in `m`"],
        ),
    ];
    for (wiring, expected) in cases {
        let e = pid_error(&fmu, &wiring);
        assert!(e.contains(&shown), "{e}");
        for part in expected {
            assert!(e.contains(part), "{wiring}: `{part}` missing from: {e}");
        }
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// An FMU that cannot be a controller at all: missing, model exchange only, without a binary
/// for this platform, not an archive.
#[test]
fn fmus_that_cannot_be_controllers_are_refused_with_the_reason() {
    let dir = temp_dir("refused");
    let good = build("pid", &dir);
    let read = |p: &Path| std::fs::read(p).expect("read");
    let xml =
        String::from_utf8(read(&fmu::sources().join("pid/modelDescription.xml"))).expect("utf-8");
    let library = format!(
        "binaries/{}/pid{}",
        fmu::platform().expect("a platform"),
        std::env::consts::DLL_SUFFIX
    );
    let binary = read(&dir.join(format!("pid{}", std::env::consts::DLL_SUFFIX)));

    let model_exchange = dir.join("model_exchange.fmu");
    // The same model description with its <CoSimulation .../> element made <ModelExchange/>.
    let start = xml.find("<CoSimulation").expect("a co-simulation element");
    let end = start + xml[start..].find("/>").expect("its end") + 2;
    let me_xml = format!(
        "{}<ModelExchange modelIdentifier=\"pid\"/>{}",
        &xml[..start],
        &xml[end..]
    );
    let entries = [
        ("modelDescription.xml".to_string(), me_xml.into_bytes()),
        (library.clone(), binary),
    ];
    fmu::pack(&model_exchange, &entries).expect("pack");
    let e = pid_error(&model_exchange, DRIVE_U);
    assert!(
        e.contains("model_exchange.fmu") && e.contains("model exchange only"),
        "{e}"
    );

    let no_binary = dir.join("no_binary.fmu");
    fmu::pack(
        &no_binary,
        &[("modelDescription.xml".to_string(), xml.into_bytes())],
    )
    .expect("pack");
    let e = pid_error(&no_binary, DRIVE_U);
    assert!(
        e.contains("no_binary.fmu") && e.contains("no binary for this platform"),
        "{e}"
    );
    assert!(e.contains(&library), "{e}");

    let e = pid_error(&dir.join("missing.fmu"), DRIVE_U);
    assert!(
        e.contains("missing.fmu") && e.contains("cannot read it"),
        "{e}"
    );

    let not_zip = dir.join("not_a_zip.fmu");
    std::fs::write(&not_zip, "not an archive").expect("write");
    let e = pid_error(&not_zip, DRIVE_U);
    assert!(
        e.contains("not_a_zip.fmu") && e.contains("not a readable FMU archive"),
        "{e}"
    );

    // The good one opens with the same wiring.
    let sets = [format!(
        "controller={{ type = \"fmu\", fmu = \"{}\", {DRIVE_U} }}",
        good.display()
    )];
    let s = Scenario::load(repo("scenarios/examples/park.toml"), &sets).expect("scenario");
    assert!(s.controller.build(Path::new(".")).is_ok());
    let _ = std::fs::remove_dir_all(dir);
}

/// An FMU whose step fails stops the run as failed, naming the FMU and the time; its last
/// command was to hold.
#[test]
fn a_failing_fmu_step_stops_the_run_naming_the_time() {
    let dir = temp_dir("failing");
    let model = dir.join("roll_levelling");
    std::fs::create_dir_all(&model).expect("dir");
    std::fs::copy(
        fmu::sources().join("roll_levelling/modelDescription.xml"),
        model.join("modelDescription.xml"),
    )
    .expect("copy");
    // The roll-levelling variables, with a step that fails from t = 0.3 s on.
    std::fs::write(
        model.join("model.c"),
        "#include \"model.h\"\n\
         const unsigned int model_variable_count = 6;\n\
         const double model_start[6] = {0, 0, 0, 0, 0.5, 0.05};\n\
         const char *model_do_step(double *v, double t, double h) {\n\
             (void)v, (void)h;\n\
             return t >= 0.3 ? \"the model cannot go on\" : 0;\n\
         }\n",
    )
    .expect("model.c");
    let fmu = fmu::build(&model, &dir.join("out")).expect("the failing FMU builds");

    let mut controller = {
        let sets = [roll_levelling_controller(&fmu)];
        let s = Scenario::load(repo("scenarios/examples/park.toml"), &sets).expect("scenario");
        s.controller.build(Path::new(".")).expect("it opens")
    };
    let obs = |t: f64| Observation {
        time_s: t,
        dt_s: 0.3,
        ..Observation::default()
    };
    controller.update(&obs(0.0));
    assert_eq!(controller.failure(), None);
    let command = controller.update(&obs(0.3));
    assert_eq!(command, controllers::Command::hold());
    let why = controller.failure().expect("failed");
    assert!(why.contains("roll_levelling.fmu") && why.contains("fmi2DoStep returned Error"));
    assert!(why.contains("t = 0.3000 s"), "{why}");
    // reset() starts the instance again from t = 0.
    controller.reset();
    assert_eq!(controller.failure(), None);
    controller.update(&obs(0.0));
    assert_eq!(controller.failure(), None);

    let sets = [
        roll_levelling_controller(&fmu),
        "manoeuvre.duration_s=1".to_string(),
    ];
    let s = Scenario::load(repo("scenarios/examples/park.toml"), &sets).expect("scenario");
    let c = s.controller.build(Path::new(".")).expect("it opens");
    let chassis = Chassis::default_asset().expect("chassis");
    let summary = sim::run::run(&s, &chassis, c, &dir.join("run")).expect("the run starts");
    assert_eq!(summary.status, Status::Failed);
    let failure = summary.failure.unwrap_or_default();
    assert!(
        failure.contains("the controller failed at t = 0.3000 s")
            && failure.contains("roll_levelling.fmu"),
        "{failure}"
    );
    // It stopped at the tick that failed.
    let stopped_s = summary.steps as f64 * s.timing.dt_s;
    assert!((stopped_s - 0.3).abs() < 1e-9, "stopped at {stopped_s} s");
    let _ = std::fs::remove_dir_all(dir);
}
