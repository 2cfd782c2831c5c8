//! Sweeps as an engineer runs them: in shards merged back, interrupted and resumed, with cases
//! that cannot run among those that can. Every case here is a short drive_turn (2.5 s) of the
//! paper's machine, so the physics is the real one and each comparison is of real results.

use chassis_tests::repo;
use sim_tools::sweep::{self, CaseStatus, Options, Progress, Shard, Sweep};
use std::path::{Path, PathBuf};

/// A fresh folder under the system's temporary folder.
fn scratch(name: &str) -> PathBuf {
    chassis_tests::scratch(&format!("chassis_sweep_{name}"))
}

/// 2 speeds × 2 slopes (45° is the largest a scenario accepts, so 50° cases cannot run) × 2
/// Monte-Carlo friction draws: 8 cases, 4 of them run.
fn sweep_file(dir: &Path) -> Sweep {
    let base = repo("scenarios/paper/drive_turn_30deg_9ms.toml");
    let text = format!(
        r#"
name = "test sweep"
base = "{}"
set = ["manoeuvre.accel_m_s2=4", "manoeuvre.turn_start_s=1.0", "manoeuvre.duration_s=2.5",
       "manoeuvre.articulation_rate_deg_s=20"]

[[axis]]
key = "manoeuvre.speed_m_s"
name = "speed"
values = [3.0, 6.0]

[[axis]]
key = "terrain.slope_deg"
name = "slope"
values = [30, 50]

[monte_carlo]
samples = 2
seed = 11
vary."terrain.friction" = {{ type = "uniform", low = 0.6, high = 0.9 }}

[map]
x = "speed"
y = "slope"
"#,
        base.display()
    );
    let file = dir.join("sweep.toml");
    std::fs::write(&file, text).expect("sweep file");
    Sweep::load(&file).expect("valid sweep")
}

fn options(out: &Path, jobs: usize) -> Options {
    let mut o = Options::new(out);
    o.jobs = jobs;
    o.progress = Progress::Quiet;
    o
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

const MERGED_FILES: [&str; 5] = [
    "sweep.json",
    "results.csv",
    "summary.md",
    "map.png",
    "map.svg",
];

#[test]
fn sharded_runs_merged_equal_the_unsharded_run_and_failing_cases_do_not_stop_the_others() {
    let dir = scratch("shards");
    let sweep = sweep_file(&dir);
    assert_eq!(sweep.case_count(), 8);

    let whole = dir.join("whole");
    let r = sweep::run(&sweep, &options(&whole, 2)).expect("sweep runs");
    assert_eq!((r.ran, r.skipped, r.errors, r.failed), (8, 0, 4, 0));

    // The four 50° cases are recorded with the problem, named by key; the others ran.
    let records = sweep::read_records(
        &whole,
        &sweep::read_manifest(&whole).expect("manifest").fingerprint,
    )
    .expect("records");
    assert_eq!(records.len(), 8);
    for r in records.values() {
        let slope = &r.case.params[1].1;
        if slope == "50" {
            assert_eq!(r.status, CaseStatus::Error, "case {}", r.case.id);
            let e = r.error.as_deref().unwrap_or_default();
            assert!(e.contains("terrain.slope_deg"), "{e}");
        } else {
            assert_eq!(
                r.status,
                CaseStatus::Ok,
                "case {}: {:?}",
                r.case.id,
                r.error
            );
            assert!(r.result_hash.is_some() && r.figure("min_index").is_some());
        }
    }
    // The two draws differ, and both grid points of a sample share its draw.
    let friction = |id: usize| records[&id].case.params[2].1.clone();
    assert_ne!(friction(0), friction(1));
    assert_eq!(friction(0), friction(2));
    let csv = String::from_utf8(read(&whole.join("results.csv"))).expect("utf-8");
    assert_eq!(csv.lines().count(), 9, "{csv}");
    assert!(csv.lines().next().expect("header").starts_with(
        "case,sample,sample_seed,speed,slope,terrain.friction,status,rollover,min_index"
    ));

    // Three shards, each one thread, each its own folder; merged.
    let mut shard_dirs = Vec::new();
    for k in 1..=3 {
        let out = dir.join(format!("shard{k}"));
        let mut o = options(&out, 1);
        o.shard = Some(Shard { index: k, count: 3 });
        let r = sweep::run(&sweep, &o).expect("shard runs");
        assert_eq!(r.selected, [3, 3, 2][k - 1]);
        shard_dirs.push(out);
    }
    let merged = dir.join("merged");
    let m = sweep::merge(&shard_dirs, &merged, None).expect("merge");
    assert_eq!((m.cases, m.case_count), (8, 8));
    assert!(m.missing.is_empty());
    for f in MERGED_FILES {
        assert!(
            read(&whole.join(f)) == read(&merged.join(f)),
            "{f} differs between the unsharded run and the merged shards"
        );
    }

    // A merge short of a shard says which cases are missing and still writes what it has.
    let partial = sweep::merge(&shard_dirs[..2], &dir.join("partial"), None).expect("merge");
    assert_eq!(partial.cases, 6);
    assert_eq!(partial.missing, vec![2, 5]);
}

#[test]
fn an_interrupted_sweep_resumes_without_rerunning_finished_cases() {
    let dir = scratch("resume");
    let sweep = sweep_file(&dir);
    let out = dir.join("out");

    // Stopped after three cases (as a job killed at its time limit would be, between cases).
    let mut first = options(&out, 1);
    first.max_cases = Some(3);
    let r = sweep::run(&sweep, &first).expect("first part");
    assert_eq!((r.ran, r.left), (3, 5));
    let csv = String::from_utf8(read(&out.join("results.csv"))).expect("utf-8");
    assert_eq!(csv.lines().count(), 4, "a row per finished case: {csv}");
    let before: Vec<(PathBuf, Vec<u8>)> = (0..3)
        .map(|id| {
            let p = sweep::record_path(&out, id);
            let b = read(&p);
            (p, b)
        })
        .collect();

    let r = sweep::run(&sweep, &options(&out, 2)).expect("resumed");
    assert_eq!((r.skipped, r.ran, r.left), (3, 5, 0));
    for (p, b) in &before {
        assert!(
            &read(p) == b,
            "{} was rewritten: its case ran again",
            p.display()
        );
    }

    let fresh = dir.join("fresh");
    sweep::run(&sweep, &options(&fresh, 2)).expect("fresh");
    for f in MERGED_FILES {
        assert!(
            read(&out.join(f)) == read(&fresh.join(f)),
            "{f} differs after resuming"
        );
    }

    // Once finished, running again runs nothing.
    let r = sweep::run(&sweep, &options(&out, 2)).expect("again");
    assert_eq!((r.skipped, r.ran), (8, 0));
}

#[test]
fn a_sweep_told_to_stop_starts_no_further_case_and_goes_on_when_run_again() {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    let dir = scratch("stop");
    let sweep = sweep_file(&dir);
    let out = dir.join("out");

    // The flag set soon after the second case is recorded, on one thread: the case running
    // then finishes, and none starts after it.
    let mut stopped = options(&out, 1);
    let stop = Arc::new(AtomicBool::new(false));
    stopped.stop = Some(stop.clone());
    let watch = {
        let (stop, out) = (stop.clone(), out.clone());
        std::thread::spawn(move || {
            let recorded = || {
                (0..8)
                    .filter(|&id| sweep::record_path(&out, id).exists())
                    .count()
            };
            while recorded() < 2 {
                std::thread::sleep(std::time::Duration::from_millis(2));
            }
            stop.store(true, Ordering::Relaxed);
        })
    };
    let r = sweep::run(&sweep, &stopped).expect("stopped part");
    watch.join().expect("the watching thread");
    assert!(r.ran >= 2 && r.ran < 8, "ran {} of 8", r.ran);
    assert_eq!(r.ran + r.left, 8);

    let r2 = sweep::run(&sweep, &options(&out, 2)).expect("resumed");
    assert_eq!((r2.skipped, r2.ran, r2.left), (r.ran, 8 - r.ran, 0));
    let fresh = dir.join("fresh");
    sweep::run(&sweep, &options(&fresh, 2)).expect("fresh");
    for f in MERGED_FILES {
        assert!(
            read(&out.join(f)) == read(&fresh.join(f)),
            "{f} differs after a stop and a second run"
        );
    }
}

#[test]
fn an_output_folder_of_another_sweep_is_refused_and_left_alone() {
    let dir = scratch("other");
    let sweep = sweep_file(&dir);
    let out = dir.join("out");
    let mut o = options(&out, 1);
    o.only = Some(vec![0]);
    sweep::run(&sweep, &o).expect("one case");
    let results = read(&out.join("results.csv"));

    let mut other = sweep.clone();
    other.axes[0].labels[0] = "three".into();
    let e = sweep::run(&other, &o).expect_err("a different sweep");
    assert!(e.to_string().contains("different sweep"), "{e}");
    assert!(read(&out.join("results.csv")) == results);
}

#[test]
fn the_shipped_paper_sweep_loads_and_every_case_is_a_valid_scenario() {
    let sweep = Sweep::load(repo("scenarios/sweeps/paper_speed_articulation.sweep.toml"))
        .expect("the shipped sweep is valid");
    assert_eq!(sweep.case_count(), 9 * 7 * 3);
    for case in sweep.cases().expect("cases") {
        let s = sweep
            .scenario(&case)
            .unwrap_or_else(|e| panic!("case {}: {e}", case.id));
        assert_eq!(s.terrain.slope_deg(), 30.0);
    }
}
