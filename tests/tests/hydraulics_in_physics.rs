//! The hydraulic actuator model inside the physics: a closed valve holds the parked load, the
//! flow limits bound the rod speed, and a cylinder asked for more than its pressure gives stalls.

use chassis_model::{Chassis, CylinderId, LegKind, Side};
use controllers::{Command, Controller, CylinderCommand, Observation};
use sim::scenario::Scenario;

/// A controller that always says the same thing.
#[derive(Debug)]
struct Scripted(Command);

impl Controller for Scripted {
    fn update(&mut self, _obs: &Observation) -> Command {
        self.0
    }
    fn reset(&mut self) {}
    fn name(&self) -> &str {
        "scripted"
    }
}

fn park(seconds: f64) -> Scenario {
    chassis_tests::scenario(
        "scenarios/examples/park.toml",
        &[format!("manoeuvre.duration_s={seconds}")],
    )
}

fn run(
    scenario: &Scenario,
    chassis: &Chassis,
    command: Command,
    out: &str,
) -> (sim::metrics::Summary, Vec<Vec<f64>>, Vec<String>) {
    let dir = std::env::temp_dir().join(out);
    let summary = sim::run::run(scenario, chassis, Box::new(Scripted(command)), &dir).expect("run");
    let series = chassis_tests::timeseries(&dir);
    (summary, series.rows, series.columns)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn closed_valves_hold_the_parked_machine_on_30_degrees() {
    let chassis = Chassis::default_asset().expect("chassis");
    let (summary, rows, header) = run(&park(10.0), &chassis, Command::hold(), "chassis_hyd_hold");
    assert!(!summary.rollover);
    // From 1 s (the machine has landed on its tyres) to 10 s, every cylinder keeps its length.
    let first = rows.iter().position(|r| r[0] >= 1.0).expect("rows");
    for id in CylinderId::ALL {
        let c = column(&header, &format!("cyl_{}_length_m", id.name()));
        let drift = (rows[rows.len() - 1][c] - rows[first][c]).abs();
        assert!(drift < 1e-3, "{}: drifted {drift} m in 9 s", id.name());
    }
}

#[test]
fn rod_speeds_respect_the_pump_flow() {
    let chassis = Chassis::default_asset().expect("chassis");
    let ratings = *chassis.ratings();
    let mut cmd = Command::hold();
    // Ask for 1 m/s, ten times what the pump can feed, on both rear cylinders.
    cmd.set(
        CylinderId::new(LegKind::Rear, Side::Left),
        CylinderCommand::Rate { m_s: 1.0 },
    );
    cmd.set(
        CylinderId::new(LegKind::Rear, Side::Right),
        CylinderCommand::Rate { m_s: -1.0 },
    );
    let (_, rows, header) = run(&park(1.5), &chassis, cmd, "chassis_hyd_flow");
    // Mean rod speeds from the lengths, while each rod is between its stops (the right one
    // reaches full retraction after about 0.3 s, the left one full extension after about 1 s).
    let mean_rate = |name: &str, from: f64, to: f64| {
        let c = column(&header, &format!("cyl_{name}_length_m"));
        let at = |t: f64| {
            rows.iter()
                .find(|r| r[0] >= t)
                .map(|r| (r[0], r[c]))
                .expect("row")
        };
        let ((t0, l0), (t1, l1)) = (at(from), at(to));
        (l1 - l0) / (t1 - t0)
    };
    let extend = mean_rate("rear_left", 0.2, 0.8);
    let retract = -mean_rate("rear_right", 0.05, 0.25);
    let (qe, qr) = (ratings.max_extend_speed_m_s, ratings.max_retract_speed_m_s);
    assert!(
        (0.85 * qe..=1.02 * qe).contains(&extend),
        "extends at {extend} m/s, Q/A = {qe}"
    );
    assert!(
        (0.85 * qr..=1.02 * qr).contains(&retract),
        "retracts at {retract} m/s, Q/A = {qr}"
    );
}

#[test]
fn a_cylinder_asked_to_push_past_its_pressure_limit_stalls() {
    // At 0.1 MPa the rear cylinders can push 503 N, far less than the ~3 kN each carries parked.
    let mut desc = Chassis::default_asset()
        .expect("chassis")
        .description()
        .clone();
    desc.hydraulics.supply_pressure_pa = 1.0e5;
    let weak = Chassis::from_description(desc, "weak supply").expect("valid");
    let mut cmd = Command::hold();
    cmd.set(
        CylinderId::new(LegKind::Rear, Side::Right),
        CylinderCommand::Rate { m_s: 0.05 },
    );
    let (summary, rows, header) = run(&park(2.0), &weak, cmd, "chassis_hyd_stall");
    let length = column(&header, "cyl_rear_right_length_m");
    let first = rows.iter().position(|r| r[0] >= 0.5).expect("rows");
    let gain = rows[rows.len() - 1][length] - rows[first][length];
    // Free it would have extended 75 mm in 1.5 s; stalled it does not extend at all.
    assert!(gain < 1e-3, "the weak cylinder extended {gain} m");
    let sat = summary
        .saturation_counts
        .get(CylinderId::new(LegKind::Rear, Side::Right));
    assert!(sat.force > 0, "no force saturation reported");
}

/// A controller gone wrong (a NaN rate) closes that cylinder's valve rather than poisoning the
/// physics: the run completes and the cylinder holds like its neighbours.
#[test]
fn a_non_finite_command_closes_the_valve() {
    let chassis = Chassis::default_asset().expect("chassis");
    let mut cmd = Command::hold();
    cmd.set(
        CylinderId::new(LegKind::Front, Side::Left),
        CylinderCommand::Rate { m_s: f64::NAN },
    );
    let (summary, rows, header) = run(&park(2.0), &chassis, cmd, "chassis_hyd_nan");
    assert_eq!(summary.status, sim::metrics::Status::Completed);
    let c = column(&header, "cyl_front_left_length_m");
    let first = rows.iter().position(|r| r[0] >= 1.0).expect("rows");
    let drift = (rows[rows.len() - 1][c] - rows[first][c]).abs();
    assert!(
        drift < 1e-3,
        "the cylinder moved {drift} m on a NaN command"
    );
}
