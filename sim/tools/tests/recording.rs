//! The viewer recording of a run (`run --rrd`), read back with rerun's own decoder: what an
//! engineer opens in the viewer must be the run the CSV describes.

use chassis_model::{BodyId, Chassis};
use sim::run::Prepared;
use sim::scenario::Scenario;
use sim_tools::visual::readback::Recording;
use sim_tools::visual::{Targets, paths, recording_id, run_recorded};
use std::path::{Path, PathBuf};

fn paper(name: &str) -> PathBuf {
    chassis_tests::repo("scenarios/paper").join(name)
}

/// Run with a recording into a fresh folder, as `run --rrd` does; the summary, the folder.
fn recorded_run(scenario: &Scenario, out: &str) -> (sim::metrics::Summary, PathBuf) {
    let prepared = Prepared::new(scenario.clone(), None).expect("a scenario that fits");
    let dir = std::env::temp_dir().join(out);
    let _ = std::fs::remove_dir_all(&dir);
    let targets = Targets {
        rrd: Some(dir.join("run.rrd")),
        ..Targets::default()
    };
    let summary = run_recorded(prepared, &dir, &targets).expect("the recorded run");
    (summary, dir)
}

fn csv(dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let series = chassis_tests::timeseries(dir);
    (series.columns, series.rows)
}

fn same(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

/// One second of the paper's drive on the 30° slope: the scene, the plots and the events are
/// there, at their rates, and every plotted value is the CSV's, bit for bit.
#[test]
fn a_recorded_run_reads_back_as_the_csv_has_it() {
    let s = Scenario::load(
        paper("drive_turn_30deg_9ms.toml"),
        &[
            "manoeuvre.duration_s=1.0".into(),
            "manoeuvre.turn_start_s=0.5".into(),
        ],
    )
    .expect("scenario");
    let (summary, dir) = recorded_run(&s, "chassis_recording_readback");
    assert_eq!(summary.status, sim::metrics::Status::Completed);
    let r = Recording::read(&dir.join("run.rrd")).expect("the recording reads back");
    assert!(r.has_footer, "a finished recording has its footer");
    let chassis = Chassis::default_asset().expect("chassis");
    assert_eq!(r.recording_ids, [recording_id(&s, &chassis)]);
    assert!(
        r.blueprint_messages > 0,
        "the default layout is in the file"
    );

    let entities = r.entities();
    let mut expected: Vec<String> = BodyId::all().into_iter().map(paths::body).collect();
    expected.extend(
        [
            paths::WORLD,
            paths::TERRAIN,
            paths::CONTACT_FORCES,
            paths::SUPPORT_POLYGON,
            paths::TILT_AXIS,
            paths::CM,
            paths::EFFECTIVE_FORCE,
            paths::EVENTS,
            "plots/stability_index",
            "plots/ltr",
            "plots/wheel_load_n",
            "plots/cylinder_length_m",
            "plots/cylinder_force_n",
            "plots/saturation",
            "plots/speed_m_s",
            "plots/articulation_deg",
        ]
        .map(String::from),
    );
    for e in &expected {
        assert!(entities.contains(e), "{e} missing from {entities:?}");
    }

    // 3D frames at visual_period_s (0.02 s: 50 in a second), shapes logged once.
    let frame_times = r.times_s(&paths::body(BodyId::RearFrame));
    let frames = (s.duration_s() / s.output.visual_period_s).round() as usize;
    assert_eq!(frame_times.len(), frames);
    assert!((frame_times[0] - s.output.visual_period_s).abs() < 1e-9);
    for e in [paths::CONTACT_FORCES, paths::SUPPORT_POLYGON, paths::CM] {
        assert_eq!(r.times_s(e).len(), frames, "{e}");
    }
    assert_eq!(r.static_rows(&paths::body(BodyId::RearFrame)), 1);

    // Plots at log_period_s, equal to the CSV column by column.
    let (header, rows) = csv(&dir);
    assert_eq!(
        rows.len(),
        (s.duration_s() / s.output.log_period_s).round() as usize
    );
    let mut compared = 0;
    for group in sim_tools::visual::series::groups(&header) {
        let path = group.path();
        assert_eq!(r.series_names(&path), group.names, "{path}");
        let plotted = r.scalars(&path);
        assert_eq!(plotted.len(), rows.len(), "{path}");
        for ((t, values), row) in plotted.iter().zip(&rows) {
            assert!((t - row[0]).abs() < 1e-9, "{path}: time {t} vs {}", row[0]);
            for (v, &c) in values.iter().zip(&group.columns) {
                assert!(same(*v, row[c]), "{path} {}: {v} vs {}", header[c], row[c]);
                compared += 1;
            }
        }
    }
    assert_eq!(compared, rows.len() * (header.len() - 1));

    let events = r.events();
    assert!(events[0].1.contains("started"), "{events:?}");
    assert!(events.last().expect("events").1.contains("run completed"));
}

/// Same run, same data: the recording id and every logged value repeat (the file's bytes do
/// not: rerun stamps each row and chunk with an id made from the wall clock).
#[test]
fn two_recordings_of_the_same_run_hold_the_same_data() {
    let s = Scenario::load(
        paper("drive_turn_30deg_9ms.toml"),
        &[
            "manoeuvre.duration_s=0.3".into(),
            "manoeuvre.turn_start_s=0.1".into(),
        ],
    )
    .expect("scenario");
    let (_, a) = recorded_run(&s, "chassis_recording_same_a");
    let (_, b) = recorded_run(&s, "chassis_recording_same_b");
    let a = Recording::read(&a.join("run.rrd")).expect("a");
    let b = Recording::read(&b.join("run.rrd")).expect("b");
    assert_eq!(a.recording_ids, b.recording_ids);
    let (ca, cb) = (a.content(), b.content());
    assert!(ca.len() > 100, "{} rows", ca.len());
    assert!(ca == cb, "the two recordings' contents differ");
}

/// A run that fails (here: the machine falls past a patch of ground far too small to carry it
/// until the watchdog stops the run) still leaves a finished, readable recording up to the
/// failure, with the failure in its event log.
#[test]
fn a_failed_run_leaves_a_readable_recording() {
    let s = Scenario::load(
        chassis_tests::repo("scenarios/examples/park.toml"),
        &[
            "terrain = { type = \"heightfield\", size_m = [0.5, 0.5], cells = [2, 2], \
             source = { generator = { rms_height_m = 0.0, correlation_length_m = 1.0 } } }"
                .into(),
            "manoeuvre.duration_s=60".into(),
            // Followed past its rollover, which would otherwise end the run.
            "rollover.grace_s=60".into(),
            "timing.dt_s=0.01".into(),
            "timing.control_period_s=0.01".into(),
            "output.log_period_s=0.1".into(),
            "output.visual_period_s=0.1".into(),
        ],
    )
    .expect("scenario");
    let (summary, dir) = recorded_run(&s, "chassis_recording_diverged");
    assert_eq!(summary.status, sim::metrics::Status::Failed);
    let failure = summary.failure.clone().unwrap_or_default();
    assert!(failure.contains("fell through the ground"), "{failure}");
    let r = Recording::read(&dir.join("run.rrd")).expect("the recording reads back");
    assert!(r.has_footer);
    let (_, rows) = csv(&dir);
    let plotted = r.scalars("plots/stability_index");
    assert_eq!(plotted.len(), rows.len());
    assert!(!plotted.is_empty());
    let last = r.times_s(&paths::body(BodyId::RearFrame));
    assert!(last.last().copied().unwrap_or(0.0) >= 0.3);
    let events = r.events();
    let (t, text) = events.last().expect("events");
    assert!(
        text.contains("run failed") && text.contains("fell through the ground"),
        "{text}"
    );
    assert!((t - rows[rows.len() - 1][0]).abs() < 1e-9);
}
