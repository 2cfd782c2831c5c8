//! The command line when things go wrong: a run killed part way, refused, or pointed at a folder
//! that is not its own; a reader that closes the pipe; a sweep folder two sweeps want; exit
//! codes of failed sweeps; inputs whose derived sizes are out of bounds. Each answer is exit 2
//! with a message naming the mistake (or the documented code), no panic, and earlier results
//! left whole.

use chassis_tests::{repo, scratch};
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn chassis_sim() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_chassis-sim"));
    c.current_dir(std::env::temp_dir());
    c
}

fn run(args: &[&str]) -> Output {
    chassis_sim().args(args).output().expect("the binary runs")
}

/// Run with the output thrown away: whether it ended well.
fn quietly<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> bool {
    chassis_sim()
        .args(args)
        .stdout(Stdio::null())
        .status()
        .expect("the binary runs")
        .success()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn path(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn result_hash(dir: &Path) -> String {
    let v: serde_json::Value =
        serde_json::from_slice(&read(&dir.join("summary.json"))).expect("summary JSON");
    v["result_hash"].as_str().unwrap_or_default().to_owned()
}

/// A run folder's identity: its resolved scenario, its time series, its summary's result hash.
fn set_of(dir: &Path) -> (Vec<u8>, Vec<u8>, String) {
    (
        read(&dir.join("scenario.toml")),
        read(&dir.join("timeseries.csv")),
        result_hash(dir),
    )
}

fn park(duration_s: &str, out: &Path) -> Vec<String> {
    vec![
        "run".into(),
        path(&repo("scenarios/examples/park.toml")).into(),
        "--out".into(),
        path(out).into(),
        "--set".into(),
        format!("manoeuvre.duration_s={duration_s}"),
    ]
}

#[test]
fn a_killed_run_leaves_the_previous_results_or_the_new_ones_never_a_mix() {
    let root = scratch("chassis_sim_killed_run");
    let (old_dir, new_dir, out) = (root.join("old"), root.join("new"), root.join("out"));
    // The two complete sets: a short park, and a longer one whose run is then killed.
    let a: Vec<String> = park("0.5", &old_dir);
    assert!(quietly(&a));
    let began = Instant::now();
    let b: Vec<String> = park("4", &new_dir);
    assert!(quietly(&b));
    let wall = began.elapsed();
    let (old, new) = (set_of(&old_dir), set_of(&new_dir));
    assert_ne!(old, new);

    let mut seen_old = 0;
    let mut seen_new = 0;
    for share in [0.0, 0.05, 0.2, 0.4, 0.6, 0.8, 0.9, 0.97, 1.05] {
        let _ = std::fs::remove_dir_all(&out);
        assert!(quietly(&park("0.5", &out)));
        let mut child = chassis_sim()
            .args(park("4", &out))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("spawns");
        if share > 1.0 {
            // After the end: waited for, not timed, so a loaded machine cannot make it a kill.
            let _ = child.wait();
        } else {
            std::thread::sleep(wall.mul_f64(share));
            let _ = child.kill(); // it may have finished already
            let _ = child.wait();
        }
        let now = set_of(&out);
        assert!(
            now == old || now == new,
            "killed at {share} of the run: the folder holds neither complete set"
        );
        if now == old {
            seen_old += 1;
        } else {
            seen_new += 1;
        }
        let names: Vec<String> = std::fs::read_dir(&out)
            .expect("listable")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names.len(), 3, "only the run's three files: {names:?}");
    }
    // Killed early the old set stays, killed after the end the new one is there.
    assert!(
        seen_old > 0 && seen_new > 0,
        "old {seen_old}, new {seen_new}"
    );
    // No staging folder is left beside the output once a later run has started.
    assert!(quietly(&park("0.5", &out)));
    let leftovers: Vec<_> = std::fs::read_dir(&root)
        .expect("listable")
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().contains(".partial-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn a_run_refused_at_the_start_leaves_the_previous_results_whole() {
    let root = scratch("chassis_sim_refused_run");
    let out = root.join("out");
    assert!(quietly(&park("0.5", &out)));
    let before = set_of(&out);
    // A height file whose grid does not match the scenario's: refused when the terrain is built,
    // after the scenario has loaded.
    let o = run(&[
        "run",
        path(&repo("scenarios/regression/rough_heightfield.toml")),
        "--out",
        path(&out),
        "--set",
        &format!(
            "terrain.source.file={}",
            path(&repo("assets/terrain/rough_example.txt"))
        ),
        "--set",
        "terrain.cells=[3, 3]",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    assert_eq!(set_of(&out), before);
}

#[test]
fn a_run_will_not_overwrite_its_own_input_or_a_folder_that_is_not_a_runs() {
    let root = scratch("chassis_sim_own_input");
    let out = root.join("out");
    assert!(quietly(&park("0.5", &out)));
    let input = out.join("scenario.toml");
    let text = read(&input);
    let o = run(&["run", path(&input), "--out", path(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("holds this run's input"),
        "{}",
        stderr(&o)
    );
    assert_eq!(read(&input), text);

    // A folder with a file a run does not write (here: the current directory of a project).
    let project = root.join("project");
    std::fs::create_dir_all(&project).expect("dir");
    std::fs::write(project.join("notes.txt"), "mine").expect("write");
    let o = run(&park("0.5", &project)
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>());
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("not a run's output folder") && e.contains("notes.txt"),
        "{e}"
    );
    assert_eq!(read(&project.join("notes.txt")), b"mine");
    assert_eq!(std::fs::read_dir(&project).expect("dir").count(), 1);
}

#[test]
fn a_reader_that_closes_the_pipe_is_not_a_crash() {
    let out = scratch("chassis_sim_closed_pipe").join("out");
    let run = vec![
        "run",
        "examples/park",
        "--set",
        "manoeuvre.duration_s=0.5",
        "--out",
        path(&out),
    ];
    for args in [
        vec!["static", "--json"],
        vec!["kinematics"],
        vec!["kinematics", "--json"],
        vec!["static"],
        run.clone(),
        vec!["check", "validation/park_30deg", "--quiet"],
    ] {
        let mut child = chassis_sim()
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawns");
        drop(child.stdout.take()); // the reader has gone before the first line
        let o = child.wait_with_output().expect("ends");
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn run_lengths_that_follow_from_the_keys_are_capped_before_any_step() {
    for (file, set) in [
        (
            "scenarios/validation/tilt_table_straight.toml",
            "manoeuvre.rate_deg_s=1e-308",
        ),
        (
            "scenarios/examples/steady_circle.toml",
            "manoeuvre.speed_ramp_m_s2=1e-9",
        ),
        (
            "scenarios/validation/tilt_table_straight.toml",
            "manoeuvre.settle_s=1.7e308",
        ),
    ] {
        let out = scratch("chassis_sim_capped_length");
        let began = Instant::now();
        let o = run(&["run", path(&repo(file)), "--out", path(&out), "--set", set]);
        assert_eq!(o.status.code(), Some(2), "{set}: {}", stderr(&o));
        assert!(stderr(&o).contains("would last"), "{set}: {}", stderr(&o));
        assert!(
            began.elapsed() < Duration::from_secs(30),
            "{set}: refused late"
        );
        assert_eq!(std::fs::read_dir(&out).expect("dir").count(), 0, "{set}");
    }
}

#[test]
fn a_key_of_thousands_of_segments_is_refused_not_a_stack_overflow() {
    let key = vec!["a"; 40_000].join(".");
    let o = run(&[
        "run",
        "--set",
        &format!("{key}=1"),
        "--out",
        "/nonexistent/x",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("dot-separated names"), "{}", stderr(&o));
}

#[test]
fn converge_refuses_a_halving_below_the_step_floor_before_running() {
    let began = Instant::now();
    let o = run(&["converge", "--halvings", "12"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("timing.dt_s"), "{}", stderr(&o));
    assert!(began.elapsed() < Duration::from_secs(30), "refused late");
    let o = run(&["converge", "--halvings", "40"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn an_error_names_each_cause_once() {
    let missing = std::env::temp_dir().join("chassis_sim_no_such_scenario.toml");
    let o = run(&["run", path(&missing)]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("chassis_sim_no_such_scenario.toml: no such file or folder"),
        "{e}"
    );
    // Once, not "X: Y: Y".
    assert_eq!(e.matches("no such file").count(), 1, "{e}");
    let o = run(&["sweep", path(&missing), "--out", "/proc/x"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o).matches("no such file").count(),
        1,
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_folder_given_as_the_chassis_is_named_a_folder() {
    let o = run(&[
        "run",
        path(&repo("scenarios/examples/park.toml")),
        "--set",
        &format!("chassis={}", path(&repo("assets"))),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("is a folder, not a file") && !e.contains("no such file"),
        "{e}"
    );
}

/// The smallest sweep file over the park scenario, with `extra` appended.
fn sweep_file(dir: &Path, name: &str, base_set: &str, extra: &str) -> std::path::PathBuf {
    let file = dir.join(format!("{name}.sweep.toml"));
    std::fs::write(
        &file,
        format!(
            "name = \"{name}\"\nbase = \"{}\"\nset = [\"manoeuvre.duration_s=0.3\"{base_set}]\n{extra}",
            path(&repo("scenarios/examples/park.toml"))
        ),
    )
    .expect("write");
    file
}

#[test]
fn two_sweeps_into_one_folder_do_not_mix() {
    let dir = scratch("chassis_sim_sweep_lock");
    let file = sweep_file(
        &dir,
        "lock",
        "",
        "[[axis]]\nkey = \"manoeuvre.duration_s\"\nvalues = [2.0, 2.5, 3.0, 3.5]\n",
    );
    let out = dir.join("out");
    let mut first = chassis_sim()
        .args([
            "sweep",
            path(&file),
            "--out",
            path(&out),
            "--jobs",
            "1",
            "-q",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawns");
    // Wait until the first sweep holds the folder.
    let began = Instant::now();
    while !out.join("sweep.json").is_file() && began.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(20));
    }
    let second = run(&["sweep", path(&file), "--out", path(&out), "-q"]);
    let still_running = first.try_wait().expect("waitable").is_none();
    let status = first.wait().expect("ends");
    assert!(status.success());
    assert!(
        still_running,
        "the first sweep ended before the second started: make it longer"
    );
    assert_eq!(second.status.code(), Some(2), "{}", stderr(&second));
    assert!(
        stderr(&second).contains("another sweep"),
        "{}",
        stderr(&second)
    );
}

#[test]
fn a_sweep_run_again_over_failed_cases_still_reports_them() {
    let dir = scratch("chassis_sim_sweep_failed");
    // A case that cannot run: its chassis file is malformed (loads as a scenario, refused at
    // the run). Every case of this sweep is such a case: bad input, exit 2.
    let bad_chassis = dir.join("bad_chassis.toml");
    std::fs::write(&bad_chassis, "this is not a chassis").expect("write");
    let all_bad = sweep_file(
        &dir,
        "all_bad",
        &format!(", \"chassis={}\"", path(&bad_chassis)),
        "[[axis]]\nkey = \"manoeuvre.duration_s\"\nvalues = [0.2, 0.3]\n",
    );
    let o = run(&[
        "sweep",
        path(&all_bad),
        "--out",
        path(&dir.join("all_bad")),
        "-q",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("no case of the sweep could run"),
        "{}",
        stderr(&o)
    );

    // Half the cases bad: exit 1, and again 1 when run over the same folder.
    let good_chassis = repo("assets/chassis/forest_6wl.toml");
    let half = sweep_file(
        &dir,
        "half",
        "",
        &format!(
            "[[axis]]\nkey = \"chassis\"\nvalues = [\"{}\", \"{}\"]\n",
            path(&good_chassis),
            path(&bad_chassis)
        ),
    );
    let out = dir.join("half");
    for round in 0..2 {
        let o = run(&["sweep", path(&half), "--out", path(&out), "-q"]);
        assert_eq!(o.status.code(), Some(1), "round {round}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("could not run"),
            "round {round}: {}",
            stderr(&o)
        );
    }
}

#[test]
fn a_sweep_with_a_font_that_is_not_one_stops_before_running() {
    let dir = scratch("chassis_sim_sweep_font");
    let file = sweep_file(
        &dir,
        "font",
        "",
        "[[axis]]\nkey = \"manoeuvre.duration_s\"\nvalues = [0.2]\n",
    );
    for font in [dir.join("missing.ttf"), file.clone()] {
        let out = dir.join("out");
        let o = run(&[
            "sweep",
            path(&file),
            "--out",
            path(&out),
            "--font",
            path(&font),
            "-q",
        ]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains(path(&font)), "{}", stderr(&o));
        assert!(!out.join("results.csv").exists());
    }
}
