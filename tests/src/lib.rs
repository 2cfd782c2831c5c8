//! What the workspace's integration tests share: paths in the repository, fresh scratch folders,
//! a scenario run headless into a folder, and its time series read back; [`fmu`] builds the
//! controller FMUs of `assets/fmu/` from C for the tests and the examples.

#[cfg(feature = "fmu")]
pub mod fmu;
pub mod mutate;

use chassis_model::Chassis;
use sim::metrics::Summary;
use sim::record::{TIMESERIES_FILE, Timeseries};
use sim::scenario::Scenario;
use std::path::{Path, PathBuf};

/// A path in the repository, as `scenarios/paper/drive_turn_30deg_9ms.toml`.
pub fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(path)
}

/// A scenario file of the repository with `overrides`.
pub fn scenario(path: &str, overrides: &[String]) -> Scenario {
    Scenario::load(repo(path), overrides).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// A fresh, empty folder of this name under the system's temporary folder.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// The shipped chassis.
pub fn chassis() -> Chassis {
    Chassis::default_asset().expect("the shipped chassis is valid")
}

/// Run `scenario` on `chassis` with its own controller into `dir`.
pub fn run(scenario: &Scenario, chassis: &Chassis, dir: &Path) -> Summary {
    let controller = scenario
        .controller
        .build(Path::new("."))
        .expect("the scenario's controller");
    sim::run::run(scenario, chassis, controller, dir).expect("the run starts")
}

/// The time series a run wrote into `dir`.
pub fn timeseries(dir: &Path) -> Timeseries {
    Timeseries::read(&dir.join(TIMESERIES_FILE)).expect("a readable time series")
}

/// The index of a column, which must exist.
pub fn column(series: &Timeseries, name: &str) -> usize {
    series
        .column(name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// A scenario file `file` in `dir`: a park of half a second with the given `[expect]` body.
pub fn tiny_park(dir: &Path, file: &str, expect: &str) -> PathBuf {
    let path = dir.join(file);
    let text = format!(
        "name = \"{file}\"\n[manoeuvre]\ntype = \"park\"\nduration_s = 0.5\n[expect]\n{expect}\n"
    );
    std::fs::write(&path, text).expect("write scenario");
    path
}
