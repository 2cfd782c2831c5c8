//! The recorder against its promises: units in the header, bit-exact rows, rows kept when a
//! run stops early, the hash of exactly the logged numbers, an atomic summary.

use super::*;
use crate::hydraulics::Saturation;
use crate::metrics::tests::{EVEN, box_sample, config};
use crate::metrics::{Metrics, ResultHasher, Summary, evaluate};
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

/// A fresh directory of this test's own, removed when dropped.
struct TestDir(PathBuf);

impl TestDir {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("sim-record-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("temp dir");
        Self(dir)
    }

    fn join(&self, file: &str) -> PathBuf {
        self.0.join(file)
    }

    fn files(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .expect("listable")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for TestDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A few rows with awkward numbers in them.
fn rows() -> Vec<Metrics> {
    let c = config();
    (0..5_u32)
        .map(|k| {
            let mut loads = EVEN;
            loads[5] = if k >= 3 { 0.0 } else { 1_234.567_890_123 };
            let accel = Vector3::new(0.1 * f64::from(k), -1.0 / 3.0, 1e-300);
            let mut s = box_sample(f64::from(k).to_radians() * 7.0, accel, loads);
            s.time_s = f64::from(k) * 0.01;
            s.articulation_rad = -0.0;
            s.cylinders[2].saturation = Saturation {
                force: true,
                speed: false,
                stroke: k % 2 == 1,
            };
            evaluate(&c, &s)
        })
        .collect()
}

fn write_rows(path: &Path, rows: &[Metrics]) -> ResultHasher {
    let mut w = TimeseriesWriter::create(path, &["ctrl_u_m_s", "ctrl_error"]).expect("create");
    for (k, m) in rows.iter().enumerate() {
        w.write(m, &[k as f64 * 0.1, f64::NAN]).expect("write");
    }
    w.finish().expect("finish")
}

fn read_back(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).expect("readable");
    let header = r
        .headers()
        .expect("header")
        .iter()
        .map(String::from)
        .collect();
    let rows = r
        .records()
        .map(|rec| {
            rec.expect("a record")
                .iter()
                .map(|cell| cell.parse::<f64>().expect("a number"))
                .collect()
        })
        .collect();
    (header, rows)
}

#[test]
fn header_names_carry_units() {
    let columns = metric_columns();
    assert_eq!(columns[0], "time_s");
    let dimensionless = [
        "index_whole",
        "index_front",
        "index_rear",
        "index_polygon_min",
        "index_polygon_static",
        "polygon_edge_from_tyre",
        "polygon_edge_to_tyre",
        "loaded_wheel_count",
        "ltr",
        "ltr_front",
        "ltr_rear",
        "body_ground_contact",
    ];
    let units = [
        "_s", "_m", "_n", "_deg", "_m_s", "_m_s2", "_n_m", "_deg_s", "_sat",
    ];
    for c in &columns {
        assert!(
            dimensionless.contains(&c.as_str()) || units.iter().any(|u| c.ends_with(u)),
            "{c} has no unit"
        );
    }
    for name in [
        "load_w1_n",
        "load_w6_n",
        "cyl_bogie_right_force_n",
        "cyl_rear_left_sat",
    ] {
        assert!(columns.iter().any(|c| c == name), "{name}");
    }
    let mut unique = columns.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), columns.len(), "column names are unique");
    let mut values = Vec::new();
    metric_values(&rows()[0], &mut values);
    assert_eq!(values.len(), columns.len());
}

#[test]
fn rows_round_trip_bit_for_bit_and_the_hash_is_of_the_logged_numbers() {
    let dir = TestDir::new("round-trip");
    let path = dir.join(TIMESERIES_FILE);
    let rows = rows();
    let hash = write_rows(&path, &rows);
    let (header, parsed) = read_back(&path);
    let mut expected_header = metric_columns();
    expected_header.extend(["ctrl_u_m_s".to_string(), "ctrl_error".to_string()]);
    assert_eq!(header, expected_header);
    assert_eq!(parsed.len(), rows.len());
    let mut rehash = ResultHasher::new();
    for (k, (m, back)) in rows.iter().zip(&parsed).enumerate() {
        let mut values = Vec::new();
        metric_values(m, &mut values);
        values.extend([k as f64 * 0.1, f64::NAN]);
        assert_eq!(values.len(), back.len());
        for (col, (v, b)) in values.iter().zip(back).enumerate() {
            let same = v.to_bits() == b.to_bits() || (v.is_nan() && b.is_nan());
            assert!(same, "row {k} column {}: {v:?} vs {b:?}", header[col]);
        }
        rehash.update_all(back);
    }
    assert_eq!(rehash, hash, "the hash is recomputable from the file");
    assert_eq!(hash.values(), (rows.len() * header.len()) as u64);
    // The saturation bits of cylinder 3 (front_left): force, and stroke on odd rows.
    let sat = header
        .iter()
        .position(|c| c == "cyl_front_left_sat")
        .expect("column");
    assert_eq!(parsed[0][sat], f64::from(SAT_FORCE));
    assert_eq!(parsed[1][sat], f64::from(SAT_FORCE | SAT_STROKE));
}

#[test]
fn equal_runs_hash_equal_and_one_ulp_differs() {
    let dir = TestDir::new("hash");
    let rows = rows();
    let a = write_rows(&dir.join("a.csv"), &rows);
    let b = write_rows(&dir.join("b.csv"), &rows);
    assert_eq!(a.hex(), b.hex());
    let mut bumped = rows.clone();
    bumped[2].cm_m.y = f64::from_bits(bumped[2].cm_m.y.to_bits() + 1);
    let c = write_rows(&dir.join("c.csv"), &bumped);
    assert_ne!(a.hex(), c.hex());
}

#[test]
fn a_run_that_stops_early_keeps_its_rows() {
    let dir = TestDir::new("early");
    let path = dir.join(TIMESERIES_FILE);
    let rows = rows();
    {
        // Never finished: the run failed after three rows and the writer was dropped.
        let mut w = TimeseriesWriter::create(&path, &[])
            .expect("create")
            .with_flush_every(1000);
        for m in &rows[..3] {
            w.write(m, &[]).expect("write");
        }
    }
    let (_, parsed) = read_back(&path);
    assert_eq!(parsed.len(), 3);
    assert_eq!(parsed[2][0], rows[2].time_s);
    // Regular flushing: rows are on disk while the writer is still open.
    let mut w = TimeseriesWriter::create(&dir.join("open.csv"), &[])
        .expect("create")
        .with_flush_every(2);
    for m in &rows[..4] {
        w.write(m, &[]).expect("write");
    }
    assert_eq!(read_back(&dir.join("open.csv")).1.len(), 4);
    drop(w);
    assert_eq!(dir.files(), vec!["open.csv", TIMESERIES_FILE]);
}

#[test]
fn bad_extra_columns_are_all_reported() {
    let dir = TestDir::new("extra");
    let err = TimeseriesWriter::create(
        &dir.join(TIMESERIES_FILE),
        &["ok_u", "", "with space", "time_s", "ok_u"],
    )
    .expect_err("bad names");
    let RecordError::ExtraColumns { problems } = err else {
        panic!("wrong error: {err}");
    };
    assert_eq!(problems.len(), 4, "{problems:?}");
    assert!(dir.files().is_empty(), "nothing created on bad input");
    let mut w = TimeseriesWriter::create(&dir.join(TIMESERIES_FILE), &["u"]).expect("create");
    let err = w.write(&rows()[0], &[]).expect_err("one value missing");
    assert!(matches!(
        err,
        RecordError::ExtraValues {
            expected: 1,
            got: 0
        }
    ));
    assert_eq!(w.rows(), 0);
}

#[test]
fn summary_json_is_written_atomically_with_nulls() {
    let dir = TestDir::new("summary");
    let path = dir.join(SUMMARY_FILE);
    std::fs::write(&path, "old").expect("an older summary");
    let mut summary = Summary::new();
    for m in &rows() {
        summary.observe(m, &[], None);
    }
    summary.complete();
    summary.steps_per_s = Some(1500.0);
    write_summary(&path, &summary).expect("written");
    assert_eq!(dir.files(), vec![SUMMARY_FILE], "no temporary file left");
    let text = std::fs::read_to_string(&path).expect("readable");
    let json: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    assert_eq!(json["status"], "completed");
    assert_eq!(json["steps"], 5);
    assert_eq!(json["steps_per_s"], 1500.0);
    for absent in [
        "first_liftoff_s",
        "first_liftoff_tyre",
        "rollover_time_s",
        "rollover_cause",
        "failure",
        "tilt_liftoff_deg",
        "circle_liftoff_speed_m_s",
        "realtime_factor",
    ] {
        assert!(json[absent].is_null(), "{absent} is {}", json[absent]);
    }
    assert_eq!(json["rollover"], false);
    assert_eq!(json["liftoff_events"], serde_json::json!([]));
    assert_eq!(json["saturation_counts"]["front_left"]["force"], 5);
    let back: Summary = serde_json::from_str(&text).expect("reads back");
    assert_eq!(back.min_index, summary.min_index);
}

#[test]
fn a_failed_summary_write_leaves_the_old_file() {
    let dir = TestDir::new("summary-fail");
    let path = dir.join(SUMMARY_FILE);
    std::fs::write(&path, "{\"old\": true}").expect("an older summary");
    // JSON object keys must be strings: this fails half way through serialising.
    let unserialisable = std::collections::BTreeMap::from([((1, 2), 3)]);
    let err = write_json_atomically(&path, &unserialisable).expect_err("not JSON");
    assert!(matches!(err, RecordError::Json { .. }));
    assert_eq!(
        std::fs::read_to_string(&path).expect("readable"),
        "{\"old\": true}"
    );
    assert_eq!(dir.files(), vec![SUMMARY_FILE]);
}

fn files_of(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("listable")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_run_folder_appears_whole_when_committed_and_not_before() {
    let dir = TestDir::new("run-folder");
    let target = dir.join("out");
    std::fs::create_dir_all(&target).expect("the previous run's folder");
    std::fs::write(target.join(SUMMARY_FILE), "old").expect("old summary");
    std::fs::write(target.join(SCENARIO_FILE), "old").expect("old scenario");
    let folder = RunFolder::begin(&target).expect("a run's folder");
    std::fs::write(folder.path().join(SCENARIO_FILE), "new").expect("new scenario");
    std::fs::write(folder.path().join(TIMESERIES_FILE), "new").expect("new series");
    // Half written: the target is still the previous run's, whole.
    assert_eq!(files_of(&target), vec![SCENARIO_FILE, SUMMARY_FILE]);
    assert_eq!(
        std::fs::read_to_string(target.join(SCENARIO_FILE)).expect("r"),
        "old"
    );
    std::fs::write(folder.path().join(SUMMARY_FILE), "new").expect("new summary");
    folder.commit().expect("swapped in");
    assert_eq!(
        files_of(&target),
        vec![SCENARIO_FILE, SUMMARY_FILE, TIMESERIES_FILE]
    );
    for f in RUN_FILES {
        assert_eq!(std::fs::read_to_string(target.join(f)).expect("r"), "new");
    }
    // Nothing is left beside the target: neither the staging folder nor the old set.
    assert_eq!(files_of(&dir.0), vec!["out"]);
}

#[test]
fn a_run_folder_dropped_before_its_commit_leaves_the_target_as_it_was() {
    let dir = TestDir::new("run-folder-dropped");
    let target = dir.join("out");
    {
        let folder = RunFolder::begin(&target).expect("a new folder");
        std::fs::write(folder.path().join(SCENARIO_FILE), "new").expect("w");
    }
    assert!(!target.exists(), "an uncommitted run made its folder");
    assert!(files_of(&dir.0).is_empty());
}

#[test]
fn a_folder_with_files_a_run_does_not_write_is_refused_untouched() {
    let dir = TestDir::new("run-folder-foreign");
    let target = dir.join("project");
    std::fs::create_dir_all(target.join("src")).expect("a project");
    std::fs::write(target.join("Cargo.toml"), "[package]").expect("w");
    let err = RunFolder::begin(&target).expect_err("not a run's folder");
    let text = err.to_string();
    assert!(
        text.contains("Cargo.toml") && text.contains("src"),
        "{text}"
    );
    assert_eq!(files_of(&target), vec!["Cargo.toml", "src"]);
    assert_eq!(files_of(&dir.0), vec!["project"]);
    // A file where the folder should be, and the current directory by name, too.
    std::fs::write(dir.join("file"), "x").expect("w");
    assert!(RunFolder::begin(&dir.join("file")).is_err());
    assert!(RunFolder::begin(Path::new(".")).is_err());
}

#[test]
fn the_staging_folder_of_a_killed_run_is_cleared_by_the_next() {
    let dir = TestDir::new("run-folder-abandoned");
    // No process has this id (the kernel's pid_max is far below it).
    let dead = dir.join(".out.partial-4000000000-0");
    std::fs::create_dir_all(&dead).expect("an abandoned staging folder");
    let folder = RunFolder::begin(&dir.join("out")).expect("begins");
    if Path::new("/proc/self").exists() {
        assert!(
            !dead.exists(),
            "the dead run's staging folder is still there"
        );
    }
    folder.commit().expect("commits");
}

/// Every kind of value the time series holds reads back from its text as the same bits.
#[test]
fn a_cell_reads_back_as_the_same_bits() {
    let values = [
        0.0,
        -0.0,
        1.0,
        -9.08173618520598e-5,
        8.437499999999999e-5,
        1e-300,
        f64::MIN_POSITIVE,
        5e-324,
        1e16,
        1.2345678901234568e17,
        f64::MAX,
        9.0 / 7.0,
        1340.1332694689495,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let mut cell = ryu::Buffer::new();
    for v in values {
        let back = super::parse_cell(cell.format(v)).expect("a number");
        assert_eq!(
            back.to_bits(),
            v.to_bits(),
            "{v:?} written as {}",
            cell.format(v)
        );
    }
    let nan = super::parse_cell(cell.format(f64::NAN)).expect("NaN");
    assert!(nan.is_nan());
}
