//! Bad input about the machine and its controller as `chassis-sim` answers it: a levelling
//! reserve no stroke can keep, a loop gain that diverges, an unknown rule base. Each exits with
//! code 2 and a message naming the file, the key and the problem.

mod common;

use common::{chassis_sim, repo, stderr};
use std::process::Output;

/// The anti-rollover structure on the paper's 30° slope, with `set` on top, run into a scratch
/// folder named `out`.
fn run_structure(out: &str, set: &str) -> Output {
    let out = std::env::temp_dir().join(out);
    chassis_sim(&[
        "run",
        &repo("scenarios/paper/drive_turn_30deg_9ms_structure_pid.toml"),
        "--out",
        out.to_str().expect("utf-8"),
        "--set",
        set,
    ])
}

/// A reserve larger than every stroke once left levelling with nothing to do for the whole run,
/// without a word; it is refused before the run like the other settings that drive nothing.
#[test]
fn a_levelling_reserve_larger_than_every_stroke_exits_2_naming_key_value_and_strokes() {
    let o = run_structure(
        "chassis_sim_model_input_reserve",
        "controller.levelling.reserve_m=0.2",
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("drive_turn_30deg_9ms_structure_pid.toml")
            && e.contains("controller.levelling.reserve_m")
            && e.contains("0.2 m")
            && e.contains("rear 0.150 m")
            && e.contains("front 0.120 m"),
        "{e}"
    );
    assert!(!e.contains("panicked"), "{e}");
}

/// The loop-gain error named the chassis only; the scenario that set the gain is named too.
#[test]
fn an_unstable_gain_exits_2_naming_the_scenario_file_and_the_chassis() {
    let o = run_structure("chassis_sim_model_input_kp", "controller.pid.kp=1e6");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("drive_turn_30deg_9ms_structure_pid.toml")
            && e.contains("forest_6wl")
            && e.contains("controller.pid.kp")
            && e.contains("unstable"),
        "{e}"
    );
}

/// An unknown rule base was answered with the shipped scenarios and sweeps; it is answered with
/// the shipped rule bases.
#[test]
fn an_unknown_rule_base_lists_the_shipped_rule_bases() {
    let o = chassis_sim(&["fuzzy-eval", "no_such_rules.toml", "--input", "0,0"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("no_such_rules.toml")
            && e.contains("assets/fuzzy/anti_rollover_e_ec.toml")
            && e.contains("assets/fuzzy/table2_stability_level.fis"),
        "{e}"
    );
    assert!(
        !e.contains("paper/drive_turn") && !e.contains("sweep.toml"),
        "{e}"
    );
}
