//! A sweep on a real Slurm of one node, this machine: `docs/sweep/slurm_local.sh` installs Slurm
//! and munge if they are missing, starts its own munged, slurmctld and slurmd, runs the small
//! smoke sweep as a job array of shards merged by a dependent job, runs the same sweep in one
//! process and compares the results byte for byte; it stops the daemons when done.
//!
//! Ignored by default (root, apt-get, the network for the packages and the ports 6817-6818):
//! `cargo test -p sim_tools --test slurm -- --ignored`. Under half a minute with the packages
//! installed; installing them adds some 12 s. See docs/sweep/README.md.

use std::process::Command;

#[test]
#[ignore = "needs root, apt and a free Slurm port: run with --ignored"]
fn a_sweep_in_slurm_array_shards_merged_equals_the_one_process_run() {
    let script = chassis_tests::repo("docs/sweep/slurm_local.sh");
    let out = Command::new("bash")
        .arg(&script)
        .env("CHASSIS_SIM", env!("CARGO_BIN_EXE_chassis-sim"))
        // The script's own default sweep, scratch folder and shards, whatever the caller's
        // environment says.
        .env_remove("SWEEP")
        .env_remove("SWEEP_SLURM_DIR")
        .env_remove("SWEEP_SLURM_SHARDS")
        .output()
        .unwrap_or_else(|e| panic!("bash {}: {e}", script.display()));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "{} exited {:?}\n--- stdout\n{stdout}\n--- stderr\n{stderr}",
        script.display(),
        out.status.code()
    );
    assert!(
        stdout
            .lines()
            .any(|l| l.starts_with("verdict: identical: results.csv")),
        "no identical verdict:\n{stdout}"
    );
}
