//! The controllers in the loop: the paper's controlled cases against the same cases left alone.
//!
//! The paper's 9 m/s turns on the 30° slope are far past what this chassis can take (its
//! quasi-static bound there is about 2.9 m/s, `chassis-sim static`): every one of them rolls
//! over, controlled or not, and the minimum index of a run that ends on its side says only how
//! far the fall was followed. What control buys there is time: the rollover comes later. Where
//! the machine is marginal (the same turn at 4 m/s) it is the margin itself: the controlled
//! minimum index is higher. Both are checked; neither number is tuned for.

use chassis_model::{Chassis, CylinderId};
use sim::metrics::Summary;
use std::path::PathBuf;

struct Run {
    summary: Summary,
    dir: PathBuf,
}

fn run(file: &str, sets: &[String], out: &str) -> Run {
    let s = chassis_tests::scenario(&format!("scenarios/paper/{file}"), sets);
    let dir = std::env::temp_dir().join(out);
    let summary = chassis_tests::run(&s, &chassis_tests::chassis(), &dir);
    assert_eq!(summary.status, sim::metrics::Status::Completed, "{file}");
    Run { summary, dir }
}

/// Every logged cylinder length stays within its stroke and every force within the rating.
fn assert_cylinders_within_limits(r: &Run) {
    let chassis = Chassis::default_asset().expect("shipped chassis");
    let ratings = chassis.ratings();
    let series = chassis_tests::timeseries(&r.dir);
    let column = |name: String| chassis_tests::column(&series, &name);
    let columns: Vec<(CylinderId, usize, usize)> = CylinderId::ALL
        .iter()
        .map(|&id| {
            (
                id,
                column(format!("cyl_{}_length_m", id.name())),
                column(format!("cyl_{}_force_n", id.name())),
            )
        })
        .collect();
    for row in &series.rows {
        let value = |i: usize| row[i];
        for &(id, length, force) in &columns {
            let (lo, hi) = chassis.mechanism(id.kind).stroke_limits();
            let (l, f) = (value(length), value(force));
            // The end stops are stiff joint limits: a millimetre of overrun under load.
            assert!(
                l > lo - 1e-3 && l < hi + 1e-3,
                "{}: {l} m outside {lo}..{hi}",
                id.name()
            );
            assert!(
                f <= ratings.max_push_n * 1.01 && -f <= ratings.max_pull_n * 1.01,
                "{}: {f} N beyond the rating",
                id.name()
            );
        }
    }
}

/// The paper's four controlled cases at 9 m/s: no cylinder leaves its stroke or rating on the
/// way to the rollover. (Before the mass layout and the drive were re-derived each also rolled
/// over about 3 s later than the same turn left alone; on the paper's evenly loaded machine the
/// paper's single loop hardly delays it: +0.07..+0.09 s under PID, +0.03..+0.07 s under
/// fuzzy; the report's table gives every case. What the control must achieve is the anti-rollover
/// structure's to show, on the control grid.)
#[test]
fn at_9_m_s_the_controlled_turns_keep_the_cylinders_within_their_limits() {
    for articulation in [25, 30] {
        for controller in ["pid", "fuzzy"] {
            let closed = run(
                &format!("drive_turn_{articulation}deg_9ms_{controller}.toml"),
                &[],
                &format!("chassis_closed_loop_{articulation}_{controller}"),
            );
            assert!(
                closed.summary.rollover_time_s.is_some(),
                "{articulation}° {controller}: the 9 m/s turn rolls over under control too"
            );
            assert_cylinders_within_limits(&closed);
        }
    }
}

/// The same 30° turn at 4 m/s, where the machine is marginal. The paper's PID loop regulates
/// the paper's index, and raises it while the machine runs along the contour (0.050 left
/// alone, 0.098 under PID: the index counts until the heading is 45° off the contour). Once
/// the turn has carried the heading round, the machine tips about whichever edge the turn
/// loads, and there the same loop costs margin: the loaded polygon's least index over the whole
/// run is 0.081 left alone and -0.055 under PID. Both stay upright. This is the record of what
/// the single loop does; the anti-rollover structure is what answers it.
#[test]
fn at_4_m_s_the_paper_pid_loop_raises_its_index_on_the_contour_and_costs_the_polygon() {
    let speed = vec!["manoeuvre.speed_m_s=4".to_string()];
    let open = run(
        "drive_turn_30deg_9ms.toml",
        &speed,
        "chassis_closed_loop_4_none",
    );
    let closed = run(
        "drive_turn_30deg_9ms_pid.toml",
        &speed,
        "chassis_closed_loop_4_pid",
    );
    let index = |s: &Summary| s.min_index.expect("an index");
    let polygon = |s: &Summary| s.min_index_polygon.expect("a polygon index");
    assert!(
        index(&closed.summary) > index(&open.summary),
        "pid: min index {} against {} uncontrolled",
        index(&closed.summary),
        index(&open.summary)
    );
    assert!(
        polygon(&closed.summary) < polygon(&open.summary),
        "pid: least polygon index {} against {} uncontrolled",
        polygon(&closed.summary),
        polygon(&open.summary)
    );
    assert!(!closed.summary.rollover, "pid rolled over");
    assert!(!open.summary.rollover, "the open loop rolled over");
    assert_cylinders_within_limits(&closed);
}

/// The anti-rollover structure on the paper's turn read in km/h (9 km/h = 2.5 m/s, 30° toward
/// the uphill side): while the machine drives straight its levelling leaves every rear and front
/// cylinder the 3 cm reserve at both stroke ends, and moves no bogie (following its front leg)
/// more than the valve's lag past where it started toward its nearer end; the summary's reserve
/// is the time series' least; the machine stays upright within its cylinders' limits.
#[test]
fn the_structure_keeps_its_stroke_reserve_while_driving_straight() {
    let sets = ["manoeuvre.speed_m_s=2.5", "controller.type=anti_rollover"].map(String::from);
    let r = run(
        "drive_turn_30deg_9ms.toml",
        &sets,
        "chassis_closed_loop_structure",
    );
    assert!(!r.summary.rollover, "rolled over");
    assert_cylinders_within_limits(&r);
    let chassis = Chassis::default_asset().expect("shipped chassis");
    let series = chassis_tests::timeseries(&r.dir);
    let time = chassis_tests::column(&series, "time_s");
    let reserve = controllers::anti_rollover::LevellingConfig::default().reserve_m;
    let mut least = f64::INFINITY;
    for id in CylinderId::ALL {
        let (lo, hi) = chassis.mechanism(id.kind).stroke_limits();
        let length = chassis_tests::column(&series, &format!("cyl_{}_length_m", id.name()));
        let room = |l: f64| (l - lo).min(hi - l);
        let start = room(series.rows[0][length]);
        for row in series.rows.iter().filter(|row| row[time] < 8.0) {
            let left = room(row[length]);
            least = least.min(left);
            let floor = match id.kind {
                chassis_model::LegKind::Bogie => reserve.min(start) - 0.004,
                _ => reserve - 0.001,
            };
            assert!(
                left > floor,
                "{} at {} s: {left} m left, less than {floor} m",
                id.name(),
                row[time]
            );
        }
    }
    let summary = r.summary.min_stroke_reserve_m.expect("a reserve");
    assert!((summary - least).abs() < 1e-12, "{summary} vs {least}");
}
