//! Whole runs through the step loop: reproducibility and the files a run leaves behind.

use chassis_model::Chassis;
use sim::scenario::Scenario;
use std::path::PathBuf;

fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios/examples")
        .join(name)
}

fn run(scenario: &Scenario, out: &str) -> sim::metrics::Summary {
    let chassis = Chassis::default_asset().expect("shipped chassis");
    let controller = scenario
        .controller
        .build(std::path::Path::new("."))
        .expect("controller");
    let dir = std::env::temp_dir().join(out);
    sim::run::run(scenario, &chassis, controller, &dir).expect("the run starts")
}

/// Same scenario, same binary, same bits: the hash covers every logged number.
#[test]
fn the_same_scenario_twice_gives_the_same_result_hash() {
    let s = Scenario::load(example("park.toml"), &["manoeuvre.duration_s=1.5".into()])
        .expect("scenario");
    let a = run(&s, "chassis_runs_determinism_a");
    let b = run(&s, "chassis_runs_determinism_b");
    assert_eq!(a.status, sim::metrics::Status::Completed);
    assert!(a.result_hash.is_some());
    assert_eq!(a.result_hash, b.result_hash);
    // A different seed-free change (the slope) must change the numbers.
    let other = Scenario::load(
        example("park.toml"),
        &[
            "manoeuvre.duration_s=1.5".into(),
            "terrain.slope_deg=20".into(),
        ],
    )
    .expect("scenario");
    assert_ne!(
        run(&other, "chassis_runs_determinism_c").result_hash,
        a.result_hash
    );
}

/// A parked machine on the shipped slope: every wheel loaded, nothing rolls, the files are there.
#[test]
fn a_parked_run_writes_its_results_and_stays_upright() {
    let s =
        Scenario::load(example("park.toml"), &["manoeuvre.duration_s=2".into()]).expect("scenario");
    let summary = run(&s, "chassis_runs_park");
    let dir = std::env::temp_dir().join("chassis_runs_park");
    for f in ["timeseries.csv", "summary.json", "scenario.toml"] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    assert!(!summary.rollover);
    let header = std::fs::read_to_string(dir.join("timeseries.csv")).expect("csv");
    let header = header.lines().next().expect("header");
    assert!(header.starts_with("time_s,") && header.contains("load_w1_n"));
    // The resolved scenario reloads to the same scenario.
    let again = Scenario::load(dir.join("scenario.toml"), &[]).expect("resolved scenario reloads");
    assert_eq!(again.manoeuvre, s.manoeuvre);
    assert_eq!(again.terrain, s.terrain);
}
