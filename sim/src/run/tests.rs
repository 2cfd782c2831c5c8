//! The assembled physics model, stepped by the run's own stages, against the kinematics and
//! against statics.

use super::World;
use crate::scenario::Scenario;
use crate::vehicle::{ContactModel, inputs, readout};
use chassis_model::{BodyId, Chassis, Kinematics, Pose, Tyre};
use controllers::Command;

const G: f64 = 9.81;

/// A machine parked along the contour of the default scenario's 30° slope (rising to its left),
/// its valves closed and its brakes on, stepped by the run's own stages.
struct Parked<'a> {
    w: World<'a>,
    model: ContactModel,
    dt: f64,
    articulation_rad: f64,
}

/// A parked machine: `manoeuvre` is the scenario's manoeuvre table (default: park).
fn park<'a>(chassis: &'a Chassis, manoeuvre: Option<&str>) -> Parked<'a> {
    let text = format!(
        "name = \"parked\"\n[manoeuvre]\n{}\n",
        manoeuvre.unwrap_or("type = \"park\"\nduration_s = 10.0")
    );
    let scenario = Scenario::from_str_with_base(&text, "parked", std::path::Path::new("."), &[])
        .expect("scenario");
    let model = ContactModel::for_chassis(chassis);
    let w = World::new(&scenario, chassis, &model).expect("world");
    Parked {
        w,
        model,
        dt: scenario.timing.dt_s,
        articulation_rad: scenario.target_articulation_rad(0.0),
    }
}

impl Parked<'_> {
    fn run(&mut self, seconds: f64) {
        for _ in 0..(seconds / self.dt).round() as usize {
            self.step(&Command::hold(), |_| {});
        }
    }

    /// One step with the cylinders under `command`; `before_engine` sees the world with every
    /// input set, just before the engine's step.
    fn step(&mut self, command: &Command, before_engine: impl FnOnce(&mut World<'_>)) {
        self.w.drive_wheels(&self.model, None, self.dt);
        let w = &mut self.w;
        inputs::set_articulation(
            &mut w.physics,
            &w.vehicle,
            &self.model,
            &w.joints,
            self.articulation_rad,
        );
        self.w.actuate_cylinders(command, self.dt);
        before_engine(&mut self.w);
        self.w.physics.step();
        self.w.observe_cylinders();
        self.w.after_step(self.dt);
    }

    fn total_load(&self) -> f64 {
        self.w
            .vehicle
            .wheel_colliders
            .iter()
            .map(|c| readout::wheel_load_n(&self.w.physics, *c))
            .sum()
    }
}

// Guards the tyres and the cylinders' oil springs: rigid tyres let the four-wheel front support
// rock onto three wheels and the sum of the loads missed m·g·cos 30° by 3.5 %.
#[test]
fn parked_on_30_degrees_the_ground_carries_m_g_cos_slope_and_the_cylinders_hold() {
    let chassis = Chassis::default_asset().expect("shipped chassis");
    let mut p = park(&chassis, None);
    p.run(1.0);
    let start = readout::measured_pose(&p.w.physics, &p.w.vehicle);
    p.run(3.0);
    let expected = chassis.total_mass() * G * 30f64.to_radians().cos();
    let total = p.total_load();
    assert!(
        (total - expected).abs() < 0.01 * expected,
        "{total} N vs {expected} N"
    );
    let end = readout::measured_pose(&p.w.physics, &p.w.vehicle);
    for i in 0..6 {
        let drift = (end.swing_rad[i] - start.swing_rad[i]).to_degrees().abs();
        assert!(drift < 0.05, "leg {i} swung {drift}° with its valve closed");
    }
}

// Guards the parking brakes: brakes that held a zero speed rather than an angle let the parked
// machine creep 0.2 mm/s on 30°.
#[test]
fn parked_on_30_degrees_with_brakes_the_machine_creeps_less_than_1_mm_s() {
    let chassis = Chassis::default_asset().expect("shipped chassis");
    let mut p = park(&chassis, None);
    p.run(2.0);
    let at = |p: &Parked| {
        readout::body_pose(&p.w.physics, &p.w.vehicle, BodyId::RearFrame)
            .translation
            .vector
    };
    let before = at(&p);
    p.run(1.0);
    let creep = (at(&p) - before).norm();
    assert!(creep < 1e-3, "the parked machine creeps {creep} m in 1 s");
}

/// The physics legs sit where the product of exponentials puts them at the joint angles the
/// physics reports: the joints' frames and anchors agree with the kinematics, and the joints'
/// sag under the parked load (the iterative solver's constraint error) stays below a
/// millimetre. (Wheel centres also move by the tyres' radial deflection, which the kinematics
/// does not model; the carriers are compared.)
#[test]
fn physics_bodies_sit_where_the_product_of_exponentials_puts_them() {
    let chassis = Chassis::default_asset().expect("shipped chassis");
    for articulation in [0.0, 20.0, -25.0] {
        // A steady circle's settling time: parked, articulated.
        let circle = format!(
            "type = \"steady_circle\"\narticulation_deg = {articulation}\nmax_speed_m_s = 1.0\nsettle_s = 5.0"
        );
        let mut p = park(&chassis, (articulation != 0.0).then_some(circle.as_str()));
        p.run(1.0);
        let measured = readout::measured_pose(&p.w.physics, &p.w.vehicle);
        assert!(
            (measured.articulation_rad.to_degrees() - articulation).abs() < 0.2,
            "{articulation}° asked, {}° held",
            measured.articulation_rad.to_degrees()
        );
        let k = Kinematics::new(&chassis);
        let rear = readout::body_pose(&p.w.physics, &p.w.vehicle, BodyId::RearFrame);
        let nominal = Pose::nominal(&chassis);
        for t in Tyre::ALL {
            let carrier = BodyId::Leg(Kinematics::wheel_carrier(t));
            let hub_local = k.body_pose(carrier, &nominal).inverse()
                * k.configuration(&nominal).wheel_centres[t.index()];
            let physics = rear.inverse()
                * (readout::body_pose(&p.w.physics, &p.w.vehicle, carrier) * hub_local);
            let poe = k.configuration(&measured).wheel_centres[t.index()];
            let err = (physics - poe).norm();
            assert!(err < 1e-3, "{}° {}: {err} m", articulation, t.name());
        }
        // The cylinders are the paper's triangles (eqs 7-12) at the measured swings.
        for id in chassis_model::CylinderId::ALL {
            let (b, c) = readout::cylinder_ends(&p.w.physics, &p.w.vehicle, id);
            let length = (c - b).norm();
            let triangle = chassis.mechanism(id.kind).length(measured.swing(id));
            assert!(
                (length - triangle).abs() < 1e-3,
                "{}: {length} vs {triangle}",
                id.name()
            );
        }
    }
}

/// The stops' rows are left out of a step while a joint is clear of both ends of its range
/// (`vehicle::inputs`), and that changes nothing: the machine with its cylinders driving the legs
/// onto their stops and back, and the same machine with every stop's row put back before each
/// step, stay the same to the bit, on the stops and off them.
#[test]
fn leaving_the_stops_rows_out_clear_of_the_ends_changes_nothing() {
    use controllers::CylinderCommand;
    let chassis = Chassis::default_asset().expect("shipped chassis");
    let mut left_out = park(&chassis, None);
    let mut all_rows = park(&chassis, None);
    let built: Vec<_> = all_rows
        .w
        .physics
        .impulse_joints
        .iter()
        .map(|(h, j)| (h, j.data.limit_axes))
        .collect();
    let (mut rows_left_out, mut on_a_stop) = (0_usize, 0_usize);
    for step in 0..2000 {
        // Out for 2 s, in for 3 s.
        let rate = if step < 800 { 0.15 } else { -0.15 };
        let mut command = Command::hold();
        for id in chassis_model::CylinderId::ALL {
            command.set(id, CylinderCommand::Rate { m_s: rate });
        }
        left_out.step(&command, |w| {
            rows_left_out += built
                .iter()
                .map(|(h, axes)| {
                    let now = w
                        .physics
                        .impulse_joints
                        .get(*h)
                        .expect("joint")
                        .data
                        .limit_axes;
                    (axes.bits() & !now.bits()).count_ones() as usize
                })
                .sum::<usize>();
        });
        all_rows.step(&command, |w| {
            for (h, axes) in &built {
                if let Some(j) = w.physics.impulse_joints.get_mut(*h, false) {
                    j.data.limit_axes |= *axes;
                }
            }
        });
        on_a_stop += usize::from(
            all_rows
                .w
                .physics
                .impulse_joints
                .iter()
                .any(|(_, j)| j.data.limits.iter().any(|l| l.impulse != 0.0)),
        );
        for (b, (_, h)) in left_out
            .w
            .vehicle
            .bodies
            .iter()
            .zip(&all_rows.w.vehicle.bodies)
        {
            let (pa, pb) = (
                left_out.w.physics.bodies[b.1].position(),
                all_rows.w.physics.bodies[*h].position(),
            );
            assert!(
                pa.translation.to_array() == pb.translation.to_array()
                    && pa.rotation.to_array() == pb.rotation.to_array(),
                "step {step}: {:?} differs",
                b.0
            );
        }
    }
    assert!(rows_left_out > 0, "no stop's row was ever left out");
    assert!(
        on_a_stop > 100,
        "the legs were on a stop for {on_a_stop} steps only"
    );
}

/// The vehicle finds each of its fourteen bodies by its id, in the model's order.
#[test]
fn every_body_is_found_by_its_id() {
    let chassis = Chassis::default_asset().expect("shipped chassis");
    let p = park(&chassis, None);
    let ids: Vec<BodyId> = p.w.vehicle.bodies.iter().map(|(id, _)| *id).collect();
    assert_eq!(ids, BodyId::rigid());
    for (id, handle) in &p.w.vehicle.bodies {
        assert_eq!(p.w.vehicle.body(*id), *handle, "{id:?}");
    }
}
