//! Every command as a user meets it away from the repository: run from an empty folder outside
//! the checkout, on the scenarios and assets shipped in the binary (written out to a cache
//! folder of each test's own), with the run's verdict in words and the JSON behind `--json`.

use chassis_tests::scratch;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// An empty working folder and a cache folder of its own for the shipped tree.
fn place(name: &str) -> PathBuf {
    let dir = scratch(&format!("chassis_sim_anywhere_{name}"));
    std::fs::create_dir_all(dir.join("work")).expect("a working folder");
    dir
}

fn chassis_sim(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_chassis-sim"))
        .args(args)
        .current_dir(dir.join("work"))
        .env("XDG_CACHE_HOME", dir.join("cache"))
        .stdin(Stdio::null())
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn ok(o: &Output, what: &str) {
    assert!(
        o.status.success(),
        "{what}: exit {:?}\n{}\n{}",
        o.status.code(),
        stdout(o),
        stderr(o)
    );
}

#[test]
fn the_default_run_says_it_rolled_over_and_where_its_files_are() {
    let dir = place("default_run");
    let o = chassis_sim(&dir, &["run"]);
    ok(&o, "run");
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].ends_with("scenarios/paper/drive_turn_30deg_9ms.toml (built in)"),
        "{text}"
    );
    assert!(
        lines[1].starts_with("ROLLED OVER at 14.") && lines[1].contains("rolled past 45°"),
        "{text}"
    );
    for label in [
        "least stable index",
        "first lift-off",
        "first downhill lift-off",
        "first after turn start",
        "peak cylinder force",
        "speed",
    ] {
        assert!(
            lines.iter().any(|l| l.trim_start().starts_with(label)),
            "no {label} in\n{text}"
        );
    }
    assert!(
        text.contains("out/summary.json, out/timeseries.csv, out/scenario.toml"),
        "{text}"
    );
    // The JSON is the file's, times rounded to the 0.01 s log period.
    let o = chassis_sim(&dir, &["run", "--json", "--out", "again"]);
    ok(&o, "run --json");
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("summary JSON");
    let file: serde_json::Value = serde_json::from_slice(
        &std::fs::read(dir.join("work/again/summary.json")).expect("summary.json"),
    )
    .expect("JSON");
    assert_eq!(v["result_hash"], file["result_hash"]);
    let t = v["rollover_time_s"].as_f64().expect("a rollover time");
    assert_eq!(t, (t * 100.0).round() / 100.0, "{t}");
    assert!(
        v["rollover_time_s"].to_string().len() <= 5,
        "{}",
        v["rollover_time_s"]
    );
}

#[test]
fn a_shipped_scenario_runs_by_name_and_an_upright_run_says_so() {
    let dir = place("by_name");
    let o = chassis_sim(
        &dir,
        &[
            "run",
            "examples/park",
            "--set",
            "manoeuvre.duration_s=1",
            "--out",
            "park",
        ],
    );
    ok(&o, "run examples/park");
    let text = stdout(&o);
    assert!(
        text.lines()
            .next()
            .is_some_and(|l| l.ends_with("scenarios/examples/park.toml (shipped)")),
        "{text}"
    );
    assert!(
        text.contains("\nUPRIGHT: no rollover in 1.00 s\n"),
        "{text}"
    );
    // The resolved scenario of a shipped run can be run again.
    let o = chassis_sim(&dir, &["run", "park/scenario.toml", "--out", "park2"]);
    ok(&o, "rerun of the resolved scenario");
    let o = chassis_sim(&dir, &["run", "paper/no_such_case"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("paper/no_such_case: no such file or folder here")
            && e.contains("paper/drive_turn_30deg_5ms")
            && e.contains("sweeps/smoke_short_turns.sweep.toml"),
        "{e}"
    );
}

#[test]
fn check_runs_shipped_scenarios_with_progress_lines_and_kinds() {
    let dir = place("check");
    let o = chassis_sim(
        &dir,
        &[
            "check",
            "validation/park_30deg",
            "regression/park_hold.toml",
        ],
    );
    ok(&o, "check by name");
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert!(
        lines[0].starts_with("pass  scenarios/regression/park_hold.toml  [")
            && lines[0].contains("]  guard; tightest min_index = ")
            && lines[0].contains("(margin ")
            && lines[0].contains("; golden trace matches"),
        "{out}"
    );
    assert!(
        lines[1].starts_with("pass  scenarios/validation/park_30deg.toml  [")
            && lines[1].contains("]  validation; tightest min_index = "),
        "{out}"
    );
    // Not on a terminal: a line as each scenario finishes, with the count.
    let err = stderr(&o);
    let progress: Vec<&str> = err.lines().filter(|l| l.starts_with('[')).collect();
    assert_eq!(progress.len(), 2, "{err}");
    assert!(
        progress
            .iter()
            .any(|l| l.starts_with("[1/2] pass  scenarios/")),
        "{err}"
    );
    assert!(
        progress
            .iter()
            .any(|l| l.starts_with("[2/2] pass  scenarios/")),
        "{err}"
    );
    assert!(dir.join("work/check-report/check.json").is_file());
    // --shipped wherever it runs; --update-golden has nothing to rewrite there.
    let o = chassis_sim(&dir, &["check", "--shipped", "--update-golden"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--update-golden"), "{}", stderr(&o));
}

#[test]
fn sweeps_resolve_their_paths_against_the_sweep_file() {
    let dir = place("sweep");
    // A shipped sweep by name: its base scenario is found beside it.
    let o = chassis_sim(
        &dir,
        &[
            "sweep",
            "sweeps/smoke_short_turns.sweep.toml",
            "--out",
            "smoke",
            "--max-cases",
            "1",
            "--quiet",
        ],
    );
    ok(&o, "sweep by name");
    assert!(dir.join("work/smoke/results.csv").is_file());
    // A copy elsewhere: the error says what `base` was resolved against.
    let text = std::fs::read(chassis_tests::repo(
        "scenarios/sweeps/smoke_short_turns.sweep.toml",
    ))
    .expect("the shipped sweep");
    std::fs::write(dir.join("work/copy.sweep.toml"), text).expect("a copy");
    let o = chassis_sim(&dir, &["sweep", "copy.sweep.toml", "--out", "copy"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("base")
            && e.contains("\"../paper/drive_turn_30deg_9ms.toml\"")
            && e.contains(&format!("resolved against {}", dir.join("work").display())),
        "{e}"
    );
    assert!(!dir.join("work/copy").exists());
}

#[test]
fn the_analysis_commands_work_on_shipped_files() {
    let dir = place("analysis");
    for args in [
        vec!["static"],
        vec!["kinematics", "--slope-deg", "30"],
        vec![
            "fuzzy-eval",
            "assets/fuzzy/anti_rollover_e_ec.toml",
            "--input",
            "0.1,0.2",
        ],
        vec![
            "converge",
            "examples/park",
            "--set",
            "manoeuvre.duration_s=0.5",
        ],
    ] {
        let o = chassis_sim(&dir, &args);
        ok(&o, &args.join(" "));
        assert!(!stdout(&o).is_empty(), "{args:?}");
    }
}

#[test]
fn the_paper_report_is_written_to_paper_report_here() {
    let dir = place("report");
    let o = chassis_sim(&dir, &["report", "paper"]);
    ok(&o, "report paper");
    assert!(dir.join("work/paper-report/README.md").is_file());
    // The repository's copy is this report of the shipped cases, regenerated whenever they change.
    let read = |p: &Path| std::fs::read_to_string(p).expect("a report");
    assert_eq!(
        read(&dir.join("work/paper-report/README.md")),
        read(&chassis_tests::repo("docs/paper/README.md")),
        "docs/paper is stale: run `chassis-sim report paper --out docs/paper`"
    );
    let err = stderr(&o);
    // The report runs every case of scenarios/paper: the paper's, and the readings of its speeds.
    let cases = std::fs::read_dir(chassis_tests::repo("scenarios/paper"))
        .expect("the paper cases")
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "toml"))
        })
        .count();
    assert_eq!(
        err.lines().filter(|l| l.starts_with('[')).count(),
        cases,
        "a progress line per paper case:\n{err}"
    );
}
