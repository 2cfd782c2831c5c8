//! The hydrostatic drive in the physics: at a constant speed the wheel loads are constant and
//! are the free-rolling statics of the machine; in a steady articulated turn every wheel rolls
//! at the speed its own path needs.

use chassis_model::statics::{GroupAt, free_rolling_loads_at};
use chassis_model::{BodyId, Tyre};
use chassis_tests::{chassis, scenario, scratch};
use nalgebra::Vector3;
use sim::metrics::Summary;
use sim::run::{LogTick, ObserverError, RunObserver, RunStart};

/// What one logged step of a straight run shows of the loads and where they act.
#[derive(Debug, Clone)]
struct Step {
    time_s: f64,
    speed_m_s: f64,
    load_n: [f64; 6],
    /// The free-rolling statics for the geometry of this step.
    statics_n: [f64; 6],
}

#[derive(Debug, Default)]
struct Loads(Vec<Step>);

impl RunObserver for Loads {
    fn on_start(&mut self, _: &RunStart<'_>) -> Result<(), ObserverError> {
        Ok(())
    }
    fn on_log_tick(&mut self, tick: &LogTick<'_>) -> Result<(), ObserverError> {
        let s = tick.sample;
        let rear = tick.pose(BodyId::RearFrame);
        // Distances along the heading from the world's origin, on level ground: the heading
        // in the ground plane (the rear frame pitches by a degree on its tyres, and the
        // contacts lie 0.63 m below the CM).
        let forward = rear.rotation * Vector3::x();
        let heading = Vector3::new(forward.x, forward.y, 0.0).normalize();
        let along = |p: &Vector3<f64>| p.dot(&heading);
        let group = |g: &sim::metrics::GroupSample| GroupAt {
            mass_kg: g.mass_kg,
            cm_m: along(&g.cm_m.coords),
        };
        let tyres = s.tyres.map(|t| along(&t.contact_m.coords));
        self.0.push(Step {
            time_s: tick.time_s,
            speed_m_s: s.speed_m_s,
            load_n: s.tyres.map(|t| t.load_n),
            statics_n: free_rolling_loads_at(
                group(&s.rear),
                group(&s.front),
                along(&rear.translation.vector),
                &tyres,
            ),
        });
        Ok(())
    }
    fn on_finish(&mut self, _: &Summary) -> Result<(), ObserverError> {
        Ok(())
    }
}

/// Driving straight on level ground at 2.5 m/s. Locked speed servos on every wheel left the
/// loads drifting for the whole run (the bogies' forward tyres 1227 → 1058 N, the rear ones
/// 2013 → 1523 N over 10 s at this speed) as the wheels wound the driveline up against each
/// other; wheels that share one pressure roll free of each other and the loads settle.
#[test]
fn at_a_constant_speed_the_wheel_loads_are_constant_and_the_free_rolling_statics() {
    let speed = 2.5;
    let accel = 1.0;
    let s = scenario(
        "scenarios/paper/drive_turn_30deg_9ms.toml",
        &[
            "terrain.slope_deg=0".into(),
            format!("manoeuvre.speed_m_s={speed}"),
            format!("manoeuvre.accel_m_s2={accel}"),
            "manoeuvre.articulation_deg=0".into(),
            "manoeuvre.turn_start_s=13.9".into(),
            "manoeuvre.duration_s=14.0".into(),
        ],
    );
    let chassis = chassis();
    let dir = scratch("chassis_drive_constant_speed");
    let mut loads = Loads::default();
    let controller = s.controller.build(std::path::Path::new(".")).expect("none");
    let summary =
        sim::run::run_observed(&s, &chassis, controller, &dir, &mut loads).expect("the run starts");
    assert_eq!(summary.status, sim::metrics::Status::Completed);
    // From 1 s after the acceleration ends to 10 s later, in windows of 0.5 s.
    let from = speed / accel + 1.0;
    let steps: Vec<&Step> = loads
        .0
        .iter()
        .filter(|x| x.time_s > from && x.time_s <= from + 10.0)
        .collect();
    assert!(steps.len() > 900, "{} steps", steps.len());
    assert!(steps.iter().all(|x| (x.speed_m_s - speed).abs() < 0.05));
    let weight_share = chassis.total_mass() * chassis_model::GRAVITY_M_S2 / 6.0;
    let windows: Vec<[f64; 6]> = steps
        .chunks(50)
        .map(|w| {
            let mut mean = [0.0; 6];
            for x in w {
                for (m, l) in mean.iter_mut().zip(&x.load_n) {
                    *m += l / w.len() as f64;
                }
            }
            mean
        })
        .collect();
    for t in Tyre::ALL {
        let i = t.index();
        let (lo, hi) = windows
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), w| {
                (a.min(w[i]), b.max(w[i]))
            });
        assert!(
            hi - lo < 0.01 * weight_share,
            "{}: the 0.5 s mean load ranges over {lo:.1}..{hi:.1} N",
            t.name()
        );
        // At a constant speed the drive gives next to no torque (nothing but the bearings'
        // and the air's losses, which the model leaves out), so no load transfer either.
        let mean = windows.iter().map(|w| w[i]).sum::<f64>() / windows.len() as f64;
        let statics = steps.iter().map(|x| x.statics_n[i]).sum::<f64>() / steps.len() as f64;
        assert!(
            (mean - statics).abs() < 0.05 * statics,
            "{}: {mean:.1} N rolling against {statics:.1} N of free-rolling statics",
            t.name()
        );
        // The paper's machine: "the body weight and load weight are evenly distributed to
        // each wheel-leg".
        assert!(
            (mean - weight_share).abs() < 0.05 * weight_share,
            "{}: {mean:.1} N rolling against an even share of {weight_share:.1} N",
            t.name()
        );
    }
}

/// Each wheel's longitudinal slip and lateral sliding speed over a logged step: its rolling
/// speed against its centre's speed along its heading, and that centre's speed along its axle.
#[derive(Debug, Default)]
struct Slips {
    /// Per logged step from `from_s` on: (time, speed, the six slips, the six lateral speeds).
    rows: Vec<(f64, f64, [f64; 6], [f64; 6])>,
    radius_m: f64,
    from_s: f64,
}

impl RunObserver for Slips {
    fn on_start(&mut self, start: &RunStart<'_>) -> Result<(), ObserverError> {
        self.radius_m = start.chassis.wheel_radius();
        Ok(())
    }
    fn on_log_tick(&mut self, tick: &LogTick<'_>) -> Result<(), ObserverError> {
        if tick.time_s < self.from_s {
            return Ok(());
        }
        let wheel = |t: Tyre| {
            let id = BodyId::Wheel(t);
            let (v, w) = tick.velocity(id);
            // The wheel body spins: its heading is its axle's, turned into the ground plane.
            let axle = tick.pose(id).rotation * Vector3::y();
            let heading = axle.cross(&Vector3::z()).normalize();
            let across = Vector3::z().cross(&heading);
            let along = v.dot(&heading);
            (
                (w.dot(&axle) * self.radius_m - along) / along,
                v.dot(&across),
            )
        };
        let both = Tyre::ALL.map(wheel);
        self.rows.push((
            tick.time_s,
            tick.sample.speed_m_s,
            both.map(|b| b.0),
            both.map(|b| b.1),
        ));
        Ok(())
    }
    fn on_finish(&mut self, _: &Summary) -> Result<(), ObserverError> {
        Ok(())
    }
}

/// A steady circle at 30° of articulation on level ground, at 1.5 m/s: the inner and outer
/// wheels roll on paths of different radii (the rear outer wheel 57 % faster than the rear
/// inner one here). Six speed servos locked to one speed could only give them that by
/// scrubbing; wheels that share one pressure roll at their own speeds, with a longitudinal slip
/// under 1 %. A bogie's two wheels cannot both: they are parallel, so in a turn one of them
/// slides sideways about the other and slips where it slides (on the paper's machine, with the
/// two evenly loaded, the rear one, 0.26 m/s here; on forest_6wl_uneven.toml, whose forward
/// wheels carried a quarter of the rear ones' load, the forward one, 0.4 m/s).
#[test]
fn in_a_steady_articulated_circle_every_rolling_wheel_turns_at_its_own_speed() {
    let s = scenario(
        "scenarios/paper/drive_turn_30deg_9ms.toml",
        &[
            "terrain.slope_deg=0".into(),
            "manoeuvre.speed_m_s=1.5".into(),
            "manoeuvre.accel_m_s2=0.5".into(),
            "manoeuvre.turn_start_s=0.5".into(),
            "manoeuvre.duration_s=12.0".into(),
        ],
    );
    let chassis = chassis();
    let dir = scratch("chassis_drive_circle_slip");
    // At 1.5 m/s from 3 s and at 30° from 3.5 s: steady from 6 s on.
    let mut slips = Slips {
        from_s: 6.0,
        ..Slips::default()
    };
    let controller = s.controller.build(std::path::Path::new(".")).expect("none");
    let summary =
        sim::run::run_observed(&s, &chassis, controller, &dir, &mut slips).expect("the run starts");
    assert_eq!(summary.status, sim::metrics::Status::Completed);
    assert!(!summary.rollover);
    assert!(slips.rows.len() > 100, "{} steps", slips.rows.len());
    for (time, speed, slip, lateral) in &slips.rows {
        assert!((speed - 1.5).abs() < 0.01, "{speed} m/s at {time} s");
        // Which wheel of each bogie scrubs: the one sliding sideways.
        let scrubs = |t: Tyre| {
            t.mount != chassis_model::WheelMount::RearLeg && lateral[t.index()].abs() > 0.1
        };
        for side in chassis_model::Side::BOTH {
            let bogie: Vec<Tyre> = Tyre::ALL
                .into_iter()
                .filter(|t| t.side == side && t.mount != chassis_model::WheelMount::RearLeg)
                .collect();
            assert_eq!(
                bogie.iter().filter(|t| scrubs(**t)).count(),
                1,
                "{} bogie at {time} s: {lateral:?}",
                side.name()
            );
        }
        for t in Tyre::ALL {
            let i = t.index();
            if scrubs(t) {
                continue;
            } else {
                assert!(
                    lateral[i].abs() < 0.01,
                    "{} at {time} s: {lateral:?}",
                    t.name()
                );
                assert!(slip[i].abs() < 0.01, "{} at {time} s: {slip:?}", t.name());
            }
        }
    }
}

/// The paper's machine on the 30° slope, the default turn: from the start until the turn no
/// tyre is unloaded, the uphill ones included (before the mass layout was re-derived for even
/// loads, tyre 1 carried nothing for the whole run), accelerating on the S-curve as well.
#[test]
fn on_the_30_degree_slope_every_tyre_carries_load_until_the_turn() {
    let s = scenario("scenarios/paper/drive_turn_30deg_9ms.toml", &[]);
    let turn_start = match &s.manoeuvre {
        sim::scenario::Manoeuvre::DriveTurn(d) => d.turn_start_s,
        _ => unreachable!("the default run is a drive_turn"),
    };
    let dir = scratch("chassis_drive_loaded_before_turn");
    let summary = chassis_tests::run(&s, &chassis(), &dir);
    assert_eq!(summary.status, sim::metrics::Status::Completed);
    let series = chassis_tests::timeseries(&dir);
    let time = chassis_tests::column(&series, "time_s");
    let threshold = s.rollover.liftoff_threshold_n;
    for t in Tyre::ALL {
        let load = chassis_tests::column(&series, &format!("load_w{}_n", t.number));
        let least = series
            .rows
            .iter()
            .filter(|r| r[time] < turn_start)
            .map(|r| r[load])
            .fold(f64::INFINITY, f64::min);
        assert!(
            least > threshold,
            "{}: {least:.0} N before the turn (lift-off below {threshold} N)",
            t.name()
        );
    }
}

/// The paper's turn read as km/h (2.5 m/s, 30° toward uphill on the 30° slope), left alone:
/// from 1 s after the turn starts to the end, wherever no loaded wheel spins or slides, the
/// speed is within 5 % of its target (before the drive was re-derived it ran from 1.97 to
/// 3.36 m/s). In this turn light wheels spin for most of the time (the equal-pressure motors
/// give each the same torque); the steps judged are the others, and there must be some.
#[test]
fn the_9_km_h_turn_holds_its_speed_wherever_the_wheels_grip() {
    let s = scenario("scenarios/paper/drive_turn_30deg_9kmh.toml", &[]);
    let (turn_start, target) = match &s.manoeuvre {
        sim::scenario::Manoeuvre::DriveTurn(d) => (d.turn_start_s, d.speed_m_s),
        _ => unreachable!("a drive_turn"),
    };
    let dir = scratch("chassis_drive_9kmh_speed");
    let summary = chassis_tests::run(&s, &chassis(), &dir);
    assert!(!summary.rollover);
    let series = chassis_tests::timeseries(&dir);
    let col = |name: &str| chassis_tests::column(&series, name);
    let (time, speed, spinning, sliding) = (
        col("time_s"),
        col("speed_m_s"),
        col("wheels_spinning"),
        col("wheels_sliding"),
    );
    let gripping: Vec<&Vec<f64>> = series
        .rows
        .iter()
        .filter(|r| r[time] >= turn_start + 1.0 && r[spinning] == 0.0 && r[sliding] == 0.0)
        .collect();
    assert!(gripping.len() > 50, "{} steps judged", gripping.len());
    for r in gripping {
        assert!(
            (r[speed] - target).abs() < 0.05 * target,
            "{} m/s at {} s",
            r[speed],
            r[time]
        );
    }
}
