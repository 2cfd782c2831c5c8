//! The `chassis-sim` command line as a user meets it: commands that work with no arguments on a
//! fresh checkout, and bad input that fails with exit code 2 and a message naming the mistake.

mod common;

use common::{chassis_sim, repo, stderr, stdout};
use std::process::{Command, Output};

#[test]
fn kinematics_with_no_arguments_reports_the_nominal_pose() {
    let o = chassis_sim(&["kinematics", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["tyres"].as_array().map(Vec::len), Some(6));
    assert_eq!(
        v["index_at_rest"]["paper_axis"]["tyres"],
        serde_json::json!([2, 6])
    );
    let index = v["index_at_rest"]["paper_axis"]["index"]
        .as_f64()
        .expect("index");
    let (d, h) = (
        v["index_at_rest"]["paper_axis"]["d_m"].as_f64().expect("d"),
        v["index_at_rest"]["paper_axis"]["h_m"].as_f64().expect("h"),
    );
    // Straight on level ground the 2-6 axis is the right side: d is half the track.
    assert!((d - 0.513).abs() < 1e-6, "d = {d}");
    assert!((index - d / h).abs() < 1e-5);
    assert!(
        v["tyres"]
            .as_array()
            .expect("tyres")
            .iter()
            .all(|t| t["on_ground"] == true)
    );
}

#[test]
fn kinematics_applies_pose_settings() {
    let o = chassis_sim(&[
        "kinematics",
        "--json",
        "--pose",
        "articulation_deg=30",
        "--pose",
        "rear_deg=50",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["pose"]["articulation_deg"], 30.0);
    assert_eq!(v["pose"]["swing_deg"]["rear_right"], 50.0);
}

#[test]
fn kinematics_prints_tables_on_the_slope_and_warns_of_a_pose_that_cannot_stand() {
    let o = chassis_sim(&["kinematics", "--slope-deg", "30", "--uphill", "left"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("side slope 30.0° rising to the left"),
        "{text}"
    );
    let tyre_rows = text
        .lines()
        .filter(|l| {
            l.trim_start()
                .starts_with(|c: char| ('1'..='6').contains(&c))
        })
        .filter(|l| l.trim_end().ends_with("yes"))
        .count();
    assert_eq!(tyre_rows, 6, "{text}");
    // The weight leaning downhill: tan(40.04° − 30°) about the downhill 2-6 axis.
    assert!(
        text.contains("index at rest about the 2-6 axis: 0.177"),
        "{text}"
    );
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
    // The rear legs swung down stand the rear frame on its two tyres alone.
    let o = chassis_sim(&["kinematics", "--pose", "rear_deg=60"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning: at this pose only 2 tyres are touching the ground (5, 6)"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn static_with_no_arguments_prints_the_table() {
    let o = chassis_sim(&["static"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for angle in ["0.0", "5.0", "25.0", "30.0"] {
        assert!(
            text.lines().any(|l| l.trim_start().starts_with(angle)),
            "no row {angle}:\n{text}"
        );
    }
    let o = chassis_sim(&["static", "--json", "--articulation-deg", "25"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(
        rows.last().map(|r| r["articulation_deg"].clone()),
        Some(serde_json::json!(25.0))
    );
}

#[test]
fn bad_input_exits_2_naming_the_mistake() {
    for (args, needle) in [
        (vec!["kinematics", "--pose", "ankle_deg=3"], "ankle_deg"),
        (vec!["kinematics", "--pose", "rear_deg=90"], "swing range"),
        (
            vec!["kinematics", "--pose", "articulation_deg=abc"],
            "articulation_deg",
        ),
        (
            vec!["kinematics", "/no/such/chassis.toml"],
            "/no/such/chassis.toml",
        ),
        (vec!["static", "--slope-deg", "60"], "--slope-deg"),
        (
            vec!["static", "--articulation-deg", "40"],
            "--articulation-deg",
        ),
    ] {
        let o = chassis_sim(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
}

#[test]
fn a_bad_chassis_file_names_file_and_key() {
    let text =
        chassis_model::model::DEFAULT_CHASSIS_TOML.replace("radius_m = 0.26", "radius_m = -0.26");
    let path = std::env::temp_dir().join("chassis_sim_cli_bad_radius.toml");
    std::fs::write(&path, text).expect("write");
    let o = chassis_sim(&["kinematics", path.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("chassis_sim_cli_bad_radius.toml") && e.contains("wheel.radius_m"),
        "{e}"
    );
}

#[test]
fn fuzzy_eval_gives_the_same_numbers_for_toml_and_fis() {
    let toml = chassis_sim(&[
        "fuzzy-eval",
        &repo("assets/fuzzy/anti_rollover_e_ec.toml"),
        "--input",
        "0.7,-1.2",
    ]);
    let fis = chassis_sim(&[
        "fuzzy-eval",
        &repo("assets/fuzzy/anti_rollover_e_ec.fis"),
        "--input",
        "0.7,-1.2",
    ]);
    assert!(
        toml.status.success() && fis.status.success(),
        "{}",
        stderr(&toml)
    );
    assert_eq!(stdout(&toml), stdout(&fis));
    let clipped = chassis_sim(&[
        "fuzzy-eval",
        &repo("assets/fuzzy/anti_rollover_e_ec.toml"),
        "--input",
        "0.7,-4.5",
    ]);
    let text = stdout(&clipped);
    assert!(text.contains(": 2 inputs, 1 output, 49 rules"), "{text}");
    // The second input lies outside its universe (-3..3) and is clipped, as evalfis does.
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[1].trim_start().starts_with("input") && !lines[1].contains("clipped"));
    assert!(
        lines[2].contains("= -4.5") && lines[2].contains("clipped to -3)"),
        "{text}"
    );
    assert!(lines[3].trim_start().starts_with("output"), "{text}");
    let wrong = chassis_sim(&[
        "fuzzy-eval",
        &repo("assets/fuzzy/anti_rollover_e_ec.fis"),
        "--input",
        "1",
    ]);
    assert_eq!(wrong.status.code(), Some(2));
}

#[test]
fn run_writes_the_results_and_reports_the_summary() {
    let out = std::env::temp_dir().join("chassis_sim_cli_run");
    let o = chassis_sim(&[
        "run",
        &repo("scenarios/examples/park.toml"),
        "--out",
        out.to_str().expect("utf-8"),
        "--set",
        "manoeuvre.duration_s=1",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("summary JSON");
    assert_eq!(v["status"], "completed");
    assert_eq!(v["steps"], 400);
    let file: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
    )
    .expect("JSON");
    assert_eq!(file["result_hash"], v["result_hash"]);
}

#[test]
fn a_bad_scenario_exits_2_and_leaves_earlier_results_alone() {
    let out = std::env::temp_dir().join("chassis_sim_cli_run_keep");
    std::fs::create_dir_all(&out).expect("dir");
    std::fs::write(out.join("summary.json"), "{\"earlier\": true}").expect("write");
    let o = chassis_sim(&[
        "run",
        &repo("scenarios/examples/park.toml"),
        "--out",
        out.to_str().expect("utf-8"),
        "--set",
        "manoeuvre.duraton_s=1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("duraton_s"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(out.join("summary.json")).expect("kept"),
        "{\"earlier\": true}"
    );
}

/// The convergence check prints each figure at the step and at half of it, with the change.
#[test]
fn converge_compares_a_scenario_at_half_its_step() {
    let o = chassis_sim(&[
        "converge",
        &repo("scenarios/examples/park.toml"),
        "--set",
        "manoeuvre.duration_s=0.5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("dt 0.0025") && out.contains("dt 0.00125"),
        "{out}"
    );
    let row = out
        .lines()
        .find(|l| l.starts_with("min_index "))
        .unwrap_or_else(|| panic!("no min_index row in\n{out}"));
    assert!(row.trim_end().ends_with('%'), "{row}");
}

/// A recording target that cannot work (a file under a file, an address that is not one, a
/// URL of the wrong kind) stops the run before it starts: exit 2, the mistake named, earlier
/// results untouched.
#[test]
fn a_bad_recording_target_exits_2_and_leaves_earlier_results_alone() {
    let out = std::env::temp_dir().join("chassis_sim_cli_rrd_keep");
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).expect("dir");
    std::fs::write(out.join("summary.json"), "{\"earlier\": true}").expect("write");
    // Beside the output folder: a run's folder holds only a run's files.
    let blocker = std::env::temp_dir().join("chassis_sim_cli_rrd_keep_not_a_folder");
    std::fs::write(&blocker, "a file").expect("write");
    let under_a_file = blocker.join("run.rrd");
    for (flag, value, needle) in [
        (
            "--rrd",
            under_a_file.to_str().expect("utf-8"),
            "rrd_keep_not_a_folder",
        ),
        ("--connect", "not a url", "not a url"),
        (
            "--connect",
            "ftp://127.0.0.1:9876/proxy",
            "ftp://127.0.0.1:9876/proxy",
        ),
    ] {
        let o = chassis_sim(&[
            "run",
            &repo("scenarios/examples/park.toml"),
            "--out",
            out.to_str().expect("utf-8"),
            flag,
            value,
        ]);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}");
        assert!(
            stderr(&o).contains(needle),
            "{flag} {value}: {}",
            stderr(&o)
        );
        assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
        assert_eq!(
            std::fs::read_to_string(out.join("summary.json")).expect("kept"),
            "{\"earlier\": true}"
        );
    }
}

#[test]
fn run_with_rrd_writes_a_recording_beside_the_results() {
    let out = std::env::temp_dir().join("chassis_sim_cli_rrd");
    let _ = std::fs::remove_dir_all(&out);
    let rrd = out.join("recordings").join("park.rrd");
    let o = chassis_sim(&[
        "run",
        &repo("scenarios/examples/park.toml"),
        "--out",
        out.to_str().expect("utf-8"),
        "--set",
        "manoeuvre.duration_s=0.2",
        "--rrd",
        rrd.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("timeseries.csv").is_file());
    let bytes = std::fs::read(&rrd).expect("the recording");
    assert!(bytes.starts_with(b"RRF2"), "not an .rrd file");
}

/// A folder of tiny park scenarios for `check`, one per `(file, [expect] body)`.
fn check_folder(name: &str, scenarios: &[(&str, &str)]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("chassis_sim_cli_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (file, expect) in scenarios {
        let text = format!(
            "name = \"{file}\"\n[manoeuvre]\ntype = \"park\"\nduration_s = 0.5\n[expect]\n{expect}\n"
        );
        std::fs::write(dir.join(file), text).expect("write scenario");
    }
    dir
}

fn check(dir: &std::path::Path, extra: &[&str]) -> Output {
    let report = dir.join("report");
    let mut args = vec![
        "check",
        dir.to_str().expect("utf-8 path"),
        "--report",
        report.to_str().expect("utf-8 path"),
    ];
    args.extend(extra);
    chassis_sim(&args)
}

#[test]
fn check_passes_a_passing_set_and_fails_naming_the_figure() {
    let dir = check_folder(
        "check",
        &[
            (
                "a_holds.toml",
                "rollover = false\nfirst_liftoff_s = \"none\"",
            ),
            ("b_ltr.toml", "max_abs_ltr = { lt = 0.99 }"),
        ],
    );
    let o = check(&dir, &["--jobs", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("pass ") && text.contains("a_holds.toml"),
        "{text}"
    );
    let report = dir.join("report");
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(report.join("check.json")).expect("check.json"),
    )
    .expect("JSON");
    assert_eq!(json["passed"], 2);
    let xml = std::fs::read_to_string(report.join("check.xml")).expect("check.xml");
    assert!(
        xml.contains("<testsuite ") && xml.contains("tests=\"2\" failures=\"0\""),
        "{xml}"
    );

    // Standing still on the 30° slope the index is near 0.2: a bound above 10 cannot hold.
    std::fs::write(
        dir.join("c_index.toml"),
        "name = \"c\"\n[manoeuvre]\ntype = \"park\"\nduration_s = 0.5\n[expect]\nmin_index = { gt = 10.0 }\n",
    )
    .expect("write");
    let o = check(&dir, &[]);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    let line = stdout(&o)
        .lines()
        .find(|l| l.contains("c_index.toml"))
        .map(str::to_owned)
        .expect("a line for the failing scenario");
    assert!(
        line.starts_with("FAIL") && line.contains("min_index = ") && line.contains("expected > 10"),
        "{line}"
    );
    let xml = std::fs::read_to_string(dir.join("report/check.xml")).expect("check.xml");
    assert!(xml.contains("<failure message=\"min_index = "), "{xml}");
}

#[test]
fn check_exits_2_on_bad_input_and_keeps_the_earlier_report() {
    let dir = check_folder("check_bad", &[("ok.toml", "rollover = false")]);
    let o = check(&dir, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let before = std::fs::read_to_string(dir.join("report/check.json")).expect("report");

    std::fs::write(
        dir.join("typo.toml"),
        "name = \"t\"\n[manoeuvre]\ntype = \"park\"\nduration_s = 0.5\n[expect]\nmax_abs_ltr = { lt = 0.9 }\nmin_idex = { gt = 0.1 }\n",
    )
    .expect("write");
    let o = check(&dir, &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("typo.toml") && err.contains("expect.min_idex: unknown key"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("report/check.json")).expect("report"),
        before,
        "bad input must not touch the earlier report"
    );
    std::fs::remove_file(dir.join("typo.toml")).expect("remove");

    // A golden file that is not a trace: the scenario cannot be checked.
    std::fs::write(
        dir.join("golden.toml"),
        "name = \"g\"\n[manoeuvre]\ntype = \"park\"\nduration_s = 0.5\n[expect]\n\
         golden = { file = \"g.golden.csv\", channels = [\"cm_z_m\"], every_s = 0.1, abs_tol = 1e-3 }\n",
    )
    .expect("write");
    std::fs::write(dir.join("g.golden.csv"), "time_s,cm_z_m\n0.1,abc\n").expect("write");
    let o = check(&dir, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stdout(&o));
    let text = stdout(&o);
    assert!(
        text.contains("ERROR") && text.contains("g.golden.csv:2: a value is not a number"),
        "{text}"
    );

    let o = chassis_sim(&["check", "/no/such/folder"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/no/such/folder: no such file or folder"));
}

#[test]
fn check_update_golden_says_which_file_it_rewrote() {
    let dir = check_folder(
        "check_golden",
        &[(
            "g.toml",
            "golden = { file = \"g.golden.csv\", channels = [\"cm_z_m\"], every_s = 0.1, abs_tol = 1e-4 }",
        )],
    );
    let o = check(&dir, &["--update-golden"]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("golden trace rewritten: ") && stdout(&o).contains("g.golden.csv"));
    let o = check(&dir, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));
}

/// A sweep of 6 short drive_turn cases (1.5 s each) in `dir`.
fn small_sweep(dir: &std::path::Path) -> std::path::PathBuf {
    std::fs::create_dir_all(dir).expect("folder");
    let file = dir.join("sweep.toml");
    std::fs::write(
        &file,
        format!(
            "name = \"cli sweep\"\nbase = \"{}\"\n\
             set = [\"manoeuvre.accel_m_s2=4\", \"manoeuvre.turn_start_s=0.5\", \"manoeuvre.duration_s=1.5\"]\n\
             [[axis]]\nkey = \"manoeuvre.speed_m_s\"\nvalues = [2.0, 3.0, 4.0]\n\
             [[axis]]\nkey = \"manoeuvre.articulation_deg\"\nvalues = [0.0, 20.0]\n",
            repo("scenarios/paper/drive_turn_30deg_9ms.toml")
        ),
    )
    .expect("sweep file");
    file
}

#[test]
fn a_sweep_killed_mid_run_leaves_whole_files_and_resumes() {
    let dir = std::env::temp_dir().join("chassis_cli_sweep_kill");
    let _ = std::fs::remove_dir_all(&dir);
    let file = small_sweep(&dir);
    let out = dir.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_chassis-sim"))
        .args(["sweep", file.to_str().expect("utf-8"), "--out"])
        .arg(&out)
        .args(["--jobs", "1"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("starts");
    // Kill it (SIGKILL: no chance to tidy up) once the first case is recorded.
    let results = out.join("results.csv");
    let started = std::time::Instant::now();
    while !results.is_file() && started.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().expect("killed");
    child.wait().expect("reaped");
    let text = std::fs::read_to_string(&results).expect("results written before the kill");
    let rows: Vec<&str> = text.lines().collect();
    assert!(rows.len() >= 2, "{text}");
    let width = rows[0].split(',').count();
    assert!(
        rows.iter().all(|r| r.split(',').count() == width),
        "a half-written row:\n{text}"
    );
    // The records are the truth: one may be a step ahead of the table it was killed before.
    let done_before = std::fs::read_dir(out.join("cases"))
        .expect("case records")
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "json"))
        .count();
    assert!(done_before >= rows.len() - 1);

    let o = chassis_sim(&[
        "sweep",
        file.to_str().expect("utf-8"),
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let said = stdout(&o);
    assert!(
        said.contains(&format!("{done_before} already done")) || done_before == 6,
        "{said}"
    );
    let text = std::fs::read_to_string(&results).expect("results");
    assert_eq!(text.lines().count(), 7, "{text}");
    assert!(out.join("summary.md").is_file() && out.join("map.png").is_file());
}

#[test]
fn a_bad_sweep_file_exits_2_naming_file_and_key() {
    let dir = std::env::temp_dir().join("chassis_cli_sweep_bad");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("folder");
    let file = dir.join("bad.toml");
    std::fs::write(
        &file,
        format!(
            "name = \"bad\"\nbase = \"{}\"\n[[axis]]\nkey = \"manoeuvre.speed_m_s\"\nvalues = [5.0]\nstep = 1\n",
            repo("scenarios/paper/drive_turn_30deg_9ms.toml")
        ),
    )
    .expect("file");
    let o = chassis_sim(&["sweep", file.to_str().expect("utf-8"), "--out", "unused"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("bad.toml") && e.contains("axis[0].step: unknown key"),
        "{e}"
    );

    // Every case invalid (a misspelt key): bad input, not a sweep of failures.
    std::fs::write(
        &file,
        format!(
            "name = \"bad\"\nbase = \"{}\"\n[[axis]]\nkey = \"manoeuvre.sped_m_s\"\nvalues = [5.0, 6.0]\n",
            repo("scenarios/paper/drive_turn_30deg_9ms.toml")
        ),
    )
    .expect("file");
    let out = dir.join("out");
    let o = chassis_sim(&[
        "sweep",
        file.to_str().expect("utf-8"),
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("no case of the sweep can be loaded") && e.contains("manoeuvre.sped_m_s"),
        "{e}"
    );
    assert!(!out.exists(), "nothing written for a sweep that cannot run");
}

/// In a build without the FMU loader, the example FMU scenario is bad input before any step:
/// exit 2 naming the scenario file, the key, the feature and the command that builds it, and
/// nothing written.
#[cfg(not(feature = "fmu"))]
#[test]
fn an_fmu_scenario_without_the_fmu_loader_exits_2_naming_the_feature_and_the_build() {
    let scenario = repo("scenarios/examples/drive_turn_fmu_pid.toml");
    let out = std::env::temp_dir().join(format!("cli_fmu_not_built_{}", std::process::id()));
    let out_arg = out.to_string_lossy().into_owned();
    {
        let args = ["run", &scenario, "--out", &out_arg];
        let o = chassis_sim(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        for part in [
            "drive_turn_fmu_pid.toml",
            "[controller]",
            "type = \"fmu\"",
            "the cargo feature `fmu`",
            "cargo build --release --bin chassis-sim --features fmu",
        ] {
            assert!(e.contains(part), "{args:?}: `{part}` missing from: {e}");
        }
        assert!(!e.contains("panicked"), "{e}");
        assert!(
            !out.exists(),
            "{args:?}: nothing written for a run that cannot start"
        );
    }
}

/// A scenario whose FMU is not there (the example before its FMU is built, here pointed at a
/// file that does not exist) exits 2 naming the scenario file, the FMU and the problem.
#[cfg(feature = "fmu")]
#[test]
fn a_missing_controller_fmu_exits_2_naming_the_scenario_and_the_fmu() {
    let scenario = repo("scenarios/examples/drive_turn_fmu_pid.toml");
    let out = std::env::temp_dir().join(format!("cli_fmu_missing_{}", std::process::id()));
    let out = out.to_string_lossy().into_owned();
    let o = chassis_sim(&[
        "run",
        &scenario,
        "--out",
        &out,
        "--set",
        "controller.fmu=no_such_controller.fmu",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    for part in [
        "drive_turn_fmu_pid.toml",
        "[controller]",
        "no_such_controller.fmu",
        "cannot read it",
    ] {
        assert!(e.contains(part), "`{part}` missing from: {e}");
    }
    assert!(!e.contains("panicked"), "{e}");
    let _ = std::fs::remove_dir_all(out);
}

/// `tune` on a sweep folder made by hand (no case is run): an unknown axis is bad input naming
/// the axes there are, and the candidates of a good one are ranked by the objective.
#[test]
fn tune_ranks_the_candidates_of_a_sweep_folder() {
    let dir = std::env::temp_dir().join(format!("chassis_cli_tune_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("folder");
    // kp=0.5 rolls over once; kp=2 and kp=1 tie on rollovers and (within 1e-3) on the least
    // index, and kp=2 gives up less speed.
    let mut text = "case,controller.kp,manoeuvre.speed_m_s,status,rollover,min_index_polygon,\
                    speed_given_up_m_s,result_hash,error\n"
        .to_owned();
    for (i, row) in [
        "0.5,4,ok,false,0.40,0.1",
        "0.5,6,ok,true,0.01,0.0",
        "1,4,ok,false,0.38,0.6",
        "1,6,ok,false,0.2104,0.5",
        "2,4,ok,false,0.37,0.2",
        "2,6,ok,false,0.2100,0.3",
    ]
    .iter()
    .enumerate()
    {
        text.push_str(&format!("{i},{row},0123456789abcdef,\n"));
    }
    std::fs::write(dir.join("results.csv"), text).expect("results.csv");
    let folder = dir.to_str().expect("utf-8");

    let o = chassis_sim(&["tune", folder, "--by", "controller.kd"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("results.csv")
            && e.contains("--by controller.kd: no such axis")
            && e.contains("`controller.kp`, `manoeuvre.speed_m_s`")
            && !e.contains("panicked"),
        "{e}"
    );
    assert!(!dir.join("tune.csv").exists());

    let o = chassis_sim(&["tune", folder, "--by", "controller.kp", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let order: Vec<&str> = v["candidates"]
        .as_array()
        .expect("candidates")
        .iter()
        .map(|c| c["values"]["controller.kp"].as_str().expect("kp"))
        .collect();
    assert_eq!(order, ["2", "1", "0.5"]);
    assert_eq!(v["candidates"][1]["decided_by"], "speed given up");
    assert_eq!(v["candidates"][2]["rollovers"], 1);
    let csv = std::fs::read_to_string(dir.join("tune.csv")).expect("tune.csv");
    assert!(
        csv.lines().nth(1).is_some_and(|l| l.starts_with("1,2,")),
        "{csv}"
    );
    assert!(dir.join("tune.md").is_file());

    let o = chassis_sim(&["tune", folder, "--by", "controller.kp"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("best: controller.kp=2"),
        "{}",
        stdout(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
