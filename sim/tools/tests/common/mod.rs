//! What the command-line tests share: `chassis-sim` run from the temporary folder (outside the
//! checkout), its output as text, and paths in the repository.

// Each test file uses the part it needs.
#![allow(dead_code)]

use std::process::{Command, Output};

/// `chassis-sim args`, run from the temporary folder.
pub fn chassis_sim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_chassis-sim"))
        .args(args)
        .current_dir(std::env::temp_dir())
        .output()
        .expect("the binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `path` in the repository, as the command line takes it.
pub fn repo(path: &str) -> String {
    format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))
}
