//! Whole runs through the step loop: reproducibility and the files a run leaves behind.

use chassis_tests::{chassis, column, scenario, timeseries};
use sim::scenario::Scenario;

const PARK: &str = "scenarios/examples/park.toml";

fn run(scenario: &Scenario, out: &str) -> sim::metrics::Summary {
    chassis_tests::run(scenario, &chassis(), &std::env::temp_dir().join(out))
}

/// Same scenario, same binary, same bits: the hash covers every logged number.
#[test]
fn the_same_scenario_twice_gives_the_same_result_hash() {
    let s = scenario(PARK, &["manoeuvre.duration_s=1.5".into()]);
    let a = run(&s, "chassis_runs_determinism_a");
    let b = run(&s, "chassis_runs_determinism_b");
    assert_eq!(a.status, sim::metrics::Status::Completed);
    assert!(a.result_hash.is_some());
    assert_eq!(a.result_hash, b.result_hash);
    // A different seed-free change (the slope) must change the numbers.
    let other = scenario(
        PARK,
        &[
            "manoeuvre.duration_s=1.5".into(),
            "terrain.slope_deg=20".into(),
        ],
    );
    assert_ne!(
        run(&other, "chassis_runs_determinism_c").result_hash,
        a.result_hash
    );
}

/// A parked machine on the shipped slope: every wheel loaded, nothing rolls, the files are there.
#[test]
fn a_parked_run_writes_its_results_and_stays_upright() {
    let s = scenario(PARK, &["manoeuvre.duration_s=2".into()]);
    let summary = run(&s, "chassis_runs_park");
    let dir = std::env::temp_dir().join("chassis_runs_park");
    for f in ["timeseries.csv", "summary.json", "scenario.toml"] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    assert!(!summary.rollover);
    let columns = timeseries(&dir).columns;
    assert!(columns[0] == "time_s" && columns.iter().any(|c| c == "load_w1_n"));
    // The resolved scenario reloads to the same scenario.
    let again = Scenario::load(dir.join("scenario.toml"), &[]).expect("resolved scenario reloads");
    assert_eq!(again.manoeuvre, s.manoeuvre);
    assert_eq!(again.terrain, s.terrain);
}

/// Contact quality at speed: once at a steady 9 m/s straight on level ground, every tyre keeps
/// its load on at least 99 % of logged steps. (Rigid tyres unloaded a wheel on 44-68 % of
/// steps at this speed; the radial tyre spring is what keeps them down.)
#[test]
fn at_a_steady_9_m_s_straight_every_wheel_stays_loaded() {
    let s = scenario(
        "scenarios/paper/drive_turn_30deg_9ms.toml",
        &[
            "terrain.slope_deg=0".into(),
            "manoeuvre.articulation_deg=0".into(),
            "manoeuvre.turn_start_s=11".into(),
            "manoeuvre.duration_s=12".into(),
        ],
    );
    let summary = run(&s, "chassis_runs_straight9");
    assert!(!summary.rollover);
    let series = timeseries(&std::env::temp_dir().join("chassis_runs_straight9"));
    let col = |n: &str| column(&series, n);
    let (t, v) = (col("time_s"), col("speed_m_s"));
    let loads: Vec<usize> = (1..=6).map(|k| col(&format!("load_w{k}_n"))).collect();
    let threshold = s.rollover.liftoff_threshold_n;
    let (mut steady, mut unloaded) = (0, 0);
    for r in &series.rows {
        // The acceleration ends at 6 s. The load transfer it causes unloads the bogies' front
        // tyres while the front frame pitches up on the free waist pitch (physics, and in the
        // CSV); that oscillation takes about 2 s to die out, so steady driving starts at 8 s.
        if r[t] >= 8.0 && r[v] > 8.5 {
            steady += 1;
            unloaded += usize::from(loads.iter().any(|&c| r[c] < threshold));
        }
    }
    assert!(steady > 300, "only {steady} steady rows");
    assert!(
        unloaded * 100 <= steady,
        "{unloaded} of {steady} steady steps had a wheel below {threshold} N"
    );
}

/// The sanity watchdog: a machine that drives off the edge of a small heightfield falls, and the
/// run stops as failed, saying so, instead of completing as a free fall with nothing loaded.
#[test]
fn a_machine_that_falls_off_the_ground_stops_the_run_as_failed() {
    let s = scenario(
        "scenarios/regression/rough_heightfield.toml",
        &[
            "terrain.slope_deg=0".into(),
            "terrain.size_m=[10.0, 6.0]".into(),
            "terrain.cells=[11, 7]".into(),
            "terrain.source={ generator = { rms_height_m = 0.0, correlation_length_m = 1.0 } }"
                .into(),
            "manoeuvre.speed_m_s=3".into(),
            "manoeuvre.accel_m_s2=2".into(),
            "manoeuvre.duration_s=10".into(),
            "manoeuvre.turn_start_s=9".into(),
            "expect={}".into(),
        ],
    );
    let summary = run(&s, "chassis_runs_falls_off");
    assert_eq!(summary.status, sim::metrics::Status::Failed);
    let why = summary.failure.clone().unwrap_or_default();
    assert!(
        why.contains("fell off the ground's edge") && why.contains("outside the ground's extent"),
        "{why}"
    );
    // Stopped within a second or two of leaving the 5 m half-length, not at the end.
    let series = timeseries(&std::env::temp_dir().join("chassis_runs_falls_off"));
    let t_end = series.rows.last().map_or(0.0, |r| r[0]);
    assert!(t_end < 6.0, "stopped at {t_end} s");
}

/// The default run (the paper's 30° turn at 9 m/s) rolls over: it ends the grace period after
/// the rollover, and its extremes are those up to the rollover, not the tumbling's.
#[test]
fn a_rollover_ends_the_run_after_the_grace_period_with_the_extremes_taken_before_it() {
    let s = Scenario::load_default(&[]).expect("the default scenario");
    let summary = run(&s, "chassis_runs_rollover_grace");
    let t_roll = summary.rollover_time_s.expect("the default run rolls over");
    let series = timeseries(&std::env::temp_dir().join("chassis_runs_rollover_grace"));
    let time = column(&series, "time_s");
    let last = series.rows.last().expect("rows")[time];
    let period = s.output.log_period_s;
    assert!(
        (last - (t_roll + s.rollover.grace_s)).abs() <= period + 1e-9,
        "last row at {last} s, rollover at {t_roll} s, grace {} s",
        s.rollover.grace_s
    );
    assert!(last < s.manoeuvre.duration_s(&s.terrain) - 0.5);
    let forces: Vec<usize> = chassis_model::CylinderId::ALL
        .iter()
        .map(|c| column(&series, &format!("cyl_{}_force_n", c.name())))
        .collect();
    let peak = |keep: &dyn Fn(f64) -> bool| {
        series
            .rows
            .iter()
            .filter(|r| keep(r[time]))
            .flat_map(|r| forces.iter().map(move |&i| r[i].abs()))
            .fold(0.0, f64::max)
    };
    let before = peak(&|t| t <= t_roll + 1e-9);
    assert_eq!(summary.max_cylinder_force_n, Some(before));
    // The summary's times are written to the log period's decimals (0.01 s: two).
    let decimals = |t: f64| t.to_string().split('.').nth(1).map_or(0, str::len);
    assert!(decimals(t_roll) <= 2, "{t_roll}");
    for e in &summary.liftoff_events {
        assert!(
            decimals(e.time_s) <= 2 && decimals(e.confirmed_s) <= 2,
            "{e:?}"
        );
    }
}

/// Timing a run's stages reads clocks and nothing else: the same bits as the run untimed, every
/// step after t = 0 counted, the stages' times within the run's wall time, and the engine's own
/// stages inside its step.
#[test]
fn a_run_timed_by_stage_is_the_same_run() {
    let s = scenario(PARK, &["manoeuvre.duration_s=1.5".into()]);
    let plain = run(&s, "chassis_runs_stages_plain");
    let mut timer = sim::run::StageTimer::default();
    let controller = s
        .controller
        .build(std::path::Path::new("."))
        .expect("the scenario's controller");
    let out = std::env::temp_dir().join("chassis_runs_stages_timed");
    let started = std::time::Instant::now();
    let timed = sim::run::run_observed(&s, &chassis(), controller, &out, &mut timer)
        .expect("the run starts");
    let wall = started.elapsed();
    assert_eq!(timed.result_hash, plain.result_hash);
    let t = timer.times.expect("the observer asked for the stage times");
    assert_eq!(t.steps, timed.steps);
    let stages = t.settle + t.in_loop();
    assert!(stages <= wall, "{stages:?} in stages, {wall:?} in all");
    assert!(t.engine_step > t.actuate, "{t:?}");
    let e = t.engine;
    assert!(
        e.step <= t.engine_step && e.solve > std::time::Duration::ZERO,
        "{e:?}"
    );
}
