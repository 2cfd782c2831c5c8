//! The viewer recording of a run (`run --rrd`), read back with rerun's own decoder: what an
//! engineer opens in the viewer must be the run the CSV describes.

use chassis_model::{BodyId, Chassis};
use sim::run::Prepared;
use sim::scenario::Scenario;
use sim_tools::visual::readback::Recording;
use sim_tools::visual::sdk as rerun;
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
            paths::FOLLOW,
            paths::GRAVITY,
            paths::UPHILL,
            paths::OVERLAY,
            paths::EVENTS,
            "plots/stability_angle_deg",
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
    for e in [
        paths::CONTACT_FORCES,
        paths::SUPPORT_POLYGON,
        paths::CM,
        paths::FOLLOW,
    ] {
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
    let mut expected_values = 0;
    for group in sim_tools::visual::series::groups(&header) {
        expected_values += rows.len() * group.columns.len();
        let path = group.path();
        assert_eq!(r.series_names(&path), group.names, "{path}");
        let plotted = r.scalars(&path);
        assert_eq!(plotted.len(), rows.len(), "{path}");
        for ((t, values), row) in plotted.iter().zip(&rows) {
            assert!((t - row[0]).abs() < 1e-9, "{path}: time {t} vs {}", row[0]);
            for (v, &c) in values.iter().zip(&group.columns) {
                let want = group.value(row[c]);
                assert!(same(*v, want), "{path} {}: {v} vs {want}", header[c]);
                compared += 1;
            }
        }
    }
    // Every column once, and the indices once more as angles.
    assert_eq!(compared, expected_values);
    let indices = header.iter().filter(|c| c.starts_with("index_")).count();
    assert_eq!(compared, rows.len() * (header.len() - 1 + indices));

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
    assert!(failure.contains("fell off the ground's edge"), "{failure}");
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
        text.contains("run failed") && text.contains("fell off the ground's edge"),
        "{text}"
    );
    assert!((t - rows[rows.len() - 1][0]).abs() < 1e-9);
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// The row logged at time `t`.
fn row_at(rows: &[Vec<f64>], t: f64) -> &[f64] {
    rows.iter()
        .find(|r| (r[0] - t).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no row at {t}"))
}

/// What an engineer needs to read the default run (the paper's drive on the 30° slope, turning
/// uphill at 8 s and rolling over): a camera that follows the machine, gravity and the slope's
/// rise drawn, lifted tyres coloured, bounded stability angles with the rollover marked, and the
/// numbers of the step beside the scene. The view used to read as flat ground, lose the machine
/// after an orbit, show a lifted tyre only as a missing arrow and plot d/h to ±400.
#[test]
fn the_default_run_shows_the_slope_the_lift_offs_and_the_rollover() {
    let s = Scenario::default_embedded();
    let (summary, dir) = recorded_run(&s, "chassis_recording_default");
    assert!(summary.rollover, "the default run rolls over");
    let rollover_s = summary.rollover_time_s.expect("a rollover time");
    let r = Recording::read(&dir.join("run.rrd")).expect("the recording reads back");
    let (header, rows) = csv(&dir);
    let frame_times = r.times_s(&paths::body(BodyId::RearFrame));
    assert!(frame_times.len() > 500, "{} frames", frame_times.len());

    // The followed point: logged with every frame, on the ground under the CM.
    let translation = rerun::Transform3D::descriptor_translation().component;
    let follow = r.vec3s(paths::FOLLOW, translation);
    assert_eq!(
        follow
            .iter()
            .map(|(t, _)| t.expect("temporal"))
            .collect::<Vec<_>>(),
        frame_times
    );
    let positions = rerun::Points3D::descriptor_positions().component;
    let cms = r.vec3s(paths::CM, positions);
    assert_eq!(cms.len(), follow.len());
    let (cx, cy, cz) = (
        column(&header, "cm_x_m"),
        column(&header, "cm_y_m"),
        column(&header, "cm_z_m"),
    );
    for ((t, at), (_, cm)) in follow.iter().zip(&cms) {
        let (at, cm) = (at[0], cm[0]);
        let row = row_at(&rows, t.expect("temporal"));
        let d = |a: f32, b: f64| (f64::from(a) - b).abs();
        assert!(
            d(at[0], row[cx]) < 1e-4 && d(at[1], row[cy]) < 1e-4,
            "{t:?}"
        );
        assert!(d(cm[2], row[cz]) < 1e-4);
        // Under the CM, on the ground: below it by at most the machine's height.
        let below = f64::from(cm[2] - at[2]);
        assert!(
            (-0.5..3.0).contains(&below),
            "{t:?}: {below} m under the CM"
        );
    }
    // The 3D view looks from the followed point, from behind and downhill (the slope rises to
    // the left, +y), with its camera set.
    let layout = r.layout_entities();
    let origin = rerun::external::re_sdk_types::blueprint::archetypes::ViewBlueprint::descriptor_space_origin().component;
    let scene = layout
        .iter()
        .find(|e| {
            e.matches('/').count() == 1
                && r.layout_texts(e, origin)
                    .iter()
                    .any(|o| o.trim_start_matches('/') == paths::FOLLOW)
        })
        .expect("a view from the followed point");
    let eye =
        rerun::external::re_sdk_types::blueprint::archetypes::EyeControls3D::descriptor_position()
            .component;
    let eye = r.layout_vec3s(&format!("{scene}/EyeControls3D"), eye);
    assert_eq!(eye.len(), 1, "{layout:?}");
    assert!(
        eye[0][0] < -5.0 && eye[0][1] < 0.0 && eye[0][2] > 0.0,
        "{eye:?}"
    );
    assert!(
        layout.iter().any(|e| e.ends_with("/ScalarAxis")),
        "the stability angles' range is set"
    );

    // Gravity down, the slope's rise up its fall line, both labelled.
    let vectors = rerun::Arrows3D::descriptor_vectors().component;
    let labels = rerun::Arrows3D::descriptor_labels().component;
    let g = r.vec3s(paths::GRAVITY, vectors);
    assert_eq!(g.len(), 1);
    assert_eq!(g[0].0, None, "logged once");
    let g = g[0].1[0];
    assert!(g[2] < -1.0 && g[0] == 0.0 && g[1] == 0.0, "{g:?}");
    assert_eq!(r.texts(paths::GRAVITY, labels)[0].1, ["g"]);
    let up = r.vec3s(paths::UPHILL, vectors)[0].1[0];
    let slope = (f64::from(up[2]) / f64::from(up[1]).hypot(f64::from(up[2]))).asin();
    assert!(
        (slope.to_degrees() - 30.0).abs() < 1e-3 && up[1] > 0.0,
        "{up:?}"
    );
    assert_eq!(r.texts(paths::UPHILL, labels)[0].1, ["uphill 30°"]);

    // Every tyre's colour, frame by frame: red below the lift-off threshold, black above.
    let threshold = s.rollover.liftoff_threshold_n;
    let colours = rerun::Cylinders3D::descriptor_colors().component;
    let mut lifted = 0;
    for t in chassis_model::Tyre::ALL {
        let load = column(&header, &format!("load_w{}_n", t.number));
        let frames = r.colours(&paths::body(BodyId::Wheel(t)), colours);
        // A static colour would win over every frame's in the viewer.
        assert!(
            frames.iter().all(|(time, _)| time.is_some()),
            "tyre {}",
            t.number
        );
        assert_eq!(frames.len(), frame_times.len(), "tyre {}", t.number);
        for (time, c) in frames {
            let row = row_at(&rows, time.expect("temporal"));
            let want = if row[load] < threshold {
                lifted += 1;
                sim_tools::visual::LIFTED_TYRE_COLOUR
            } else {
                sim_tools::visual::TYRE_COLOUR
            };
            assert_eq!(c, [want], "tyre {} at {time:?}: {} N", t.number, row[load]);
        }
    }
    assert!(lifted > 100 && lifted < 6 * frame_times.len(), "{lifted}");

    // The stability angles stay within ±90° where the indices do not.
    let angles = r.scalars("plots/stability_angle_deg");
    assert_eq!(angles.len(), rows.len());
    assert!(
        angles
            .iter()
            .flat_map(|(_, v)| v)
            .all(|g| g.is_nan() || g.abs() <= 90.0)
    );
    let index = column(&header, "index_whole");
    assert!(
        rows.iter().any(|r| r[index] < 0.0),
        "the run tips past its axis"
    );

    // The heading leaving the contour, once, at the summary's time.
    let off_contour_s = summary
        .off_contour_time_s
        .expect("the turn leaves the contour");
    let off: Vec<_> = r
        .events()
        .into_iter()
        .filter(|(_, text)| text.contains("off the contour"))
        .collect();
    assert_eq!(off.len(), 1, "{off:?}");
    assert!(
        (off[0].0 - off_contour_s).abs() < 1e-9,
        "{off:?} vs {off_contour_s}"
    );

    // The rollover marked once, at the summary's time, on the whole machine's angle.
    let marker = r.scalars(paths::ROLLOVER_MARKER);
    assert_eq!(marker.len(), 1, "{marker:?}");
    assert!(
        (marker[0].0 - rollover_s).abs() < 1e-9,
        "{} vs {rollover_s}",
        marker[0].0
    );
    let at = row_at(&rows, rollover_s);
    assert_eq!(marker[0].1, [at[index].atan().to_degrees()]);
    let label = r.texts(
        paths::ROLLOVER,
        rerun::Points3D::descriptor_labels().component,
    );
    assert_eq!(label.len(), 1);
    assert!((label[0].0.expect("temporal") - rollover_s).abs() < 1e-9);
    assert!(label[0].1[0].contains("rollover"), "{label:?}");

    // The overlay, every logged step, with that step's numbers.
    let overlay = r.texts(
        paths::OVERLAY,
        rerun::TextDocument::descriptor_text().component,
    );
    assert_eq!(overlay.len(), rows.len());
    let (speed, art, roll) = (
        column(&header, "speed_m_s"),
        column(&header, "articulation_deg"),
        column(&header, "roll_front_deg"),
    );
    for ((t, text), row) in overlay.iter().zip(&rows).step_by(97) {
        assert!((t.expect("temporal") - row[0]).abs() < 1e-9);
        let text = &text[0];
        for want in [
            format!("t = {:.2} s", row[0]),
            format!("speed {:.2} m/s", row[speed]),
            format!("articulation {:.1}°", row[art]),
            format!("front {:.1}°", row[roll]),
            format!(
                "whole {:.1}° ({:.3})",
                row[index].atan().to_degrees(),
                row[index]
            ),
        ] {
            assert!(
                text.contains(&want),
                "at {}: {want:?} not in {text:?}",
                row[0]
            );
        }
    }
}
