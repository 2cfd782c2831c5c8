//! The machine's MuJoCo twin (`chassis-sim export mjcf`) against the simulator's own numbers:
//! the shipped machine's tyre loads parked on level ground, each within 2 % of the simulator's
//! (`chassis-sim kinematics --json`), and the straight tilt table's tip angle within 1° of the
//! simulator's run of `scenarios/validation/tilt_table_straight.toml`. MuJoCo runs the models
//! in `tests/mujoco/twin_check.py`, which prints the numbers it compares.
//!
//! Ignored by default (it needs a Python with MuJoCo): with the interpreter of an environment
//! holding `mujoco==4.1.0`,
//! `CHASSIS_SIM_MUJOCO_PYTHON=venv/bin/python cargo test -p sim_tools --test mujoco_twin -- --ignored --nocapture`.

mod common;

use common::{chassis_sim, repo, stderr, stdout};
use sim::scenario::{Manoeuvre, Scenario, Timing};
// How the simulator's parked loads are taken: a park after the default settling, the mean of
// its last part.
use sim_tools::inspect::kinematics::{PARKED_MEAN_S, PARKED_S};
use std::process::Command;

/// The variable naming the Python interpreter that imports `mujoco`.
const PYTHON: &str = "CHASSIS_SIM_MUJOCO_PYTHON";

fn json(args: &[&str]) -> serde_json::Value {
    let o = chassis_sim(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap_or_else(|e| panic!("{args:?}: {e}"))
}

fn export(dir: &std::path::Path, name: &str, args: &[&str]) -> String {
    let file = dir.join(name).to_string_lossy().into_owned();
    let mut all = vec!["export", "mjcf", "--out", file.as_str()];
    all.extend(args);
    let o = chassis_sim(&all);
    assert!(o.status.success(), "{all:?}: {}", stderr(&o));
    file
}

#[test]
#[ignore = "needs a Python with mujoco: run with --ignored and CHASSIS_SIM_MUJOCO_PYTHON"]
fn the_mujoco_twin_stands_and_tips_as_the_simulator_does() {
    let python = std::env::var(PYTHON)
        .unwrap_or_else(|_| panic!("{PYTHON}: the Python interpreter that imports mujoco"));
    let dir = chassis_tests::scratch("chassis_sim_mujoco_twin");

    // (a) The loads parked on level ground.
    let kinematics = json(&["kinematics", "--json"]);
    let loads: Vec<String> = kinematics["level_ground_loads"]["parked_n"]
        .as_array()
        .expect("six parked loads")
        .iter()
        .map(|v| v.as_f64().expect("a load").to_string())
        .collect();
    assert_eq!(loads.len(), 6);
    let level = export(&dir, "level.xml", &[]);

    // (b) The straight tilt table: the simulator's run, and its machine on its starting plane.
    let path = "scenarios/validation/tilt_table_straight.toml";
    let scenario = Scenario::load(repo(path), &[]).expect("the tilt table's scenario");
    let Manoeuvre::TiltTable(table) = &scenario.manoeuvre else {
        panic!("{path}: not a tilt table");
    };
    let out = dir.join("tilt_run").to_string_lossy().into_owned();
    let summary = json(&["run", &repo(path), "--out", &out, "--json"]);
    let sim_tip_deg = summary["tilt_tip_deg"]
        .as_f64()
        .expect("the simulator's tip");
    let chassis = scenario.chassis.as_ref().expect("the scenario's chassis");
    let slope = scenario.terrain.slope_deg().to_string();
    let tilt = export(
        &dir,
        "tilt.xml",
        &[chassis.to_str().expect("utf-8"), "--slope-deg", &slope],
    );

    let script = repo("sim/tools/tests/mujoco/twin_check.py");
    let args: Vec<String> = [
        ("--level", level),
        ("--sim-loads", loads.join(",")),
        ("--settle-s", Timing::default().settle_s.to_string()),
        ("--park-s", PARKED_S.to_string()),
        ("--mean-s", PARKED_MEAN_S.to_string()),
        ("--tilt", tilt),
        ("--sim-tip-deg", sim_tip_deg.to_string()),
        ("--slope-deg", slope),
        ("--rate-deg-s", table.rate_deg_s.to_string()),
        ("--tilt-settle-s", scenario.timing.settle_s.to_string()),
        ("--hold-s", table.settle_s.to_string()),
        ("--max-tilt-deg", table.max_tilt_deg.to_string()),
    ]
    .into_iter()
    .flat_map(|(key, value)| [key.to_string(), value])
    .collect();
    let o = Command::new(&python)
        .arg(&script)
        .args(&args)
        .output()
        .unwrap_or_else(|e| panic!("{python} {script}: {e}"));
    let (text, err) = (stdout(&o), stderr(&o));
    println!("{text}");
    assert!(
        o.status.success(),
        "{script} exited {:?}\n--- stdout\n{text}\n--- stderr\n{err}",
        o.status.code()
    );
}
