//! The assembled physics model against the kinematics and against statics.

use super::{ContactModel, build_vehicle, sense};
use chassis_model::{BodyId, Chassis, Kinematics, Pose, Side, Tyre};
use nalgebra::{Isometry3, Translation3};
use rapier3d::prelude::*;

const G: f64 = 9.81;

/// A machine parked along the contour of a plane rising to its left.
struct Parked {
    world: PhysicsWorld,
    vehicle: super::Vehicle,
    chassis: Chassis,
}

/// The scenario's default substeps per step: the settings the holding must hold at.
fn default_substeps() -> usize {
    crate::scenario::Timing::default().solver_iterations as usize
}

/// Parked at the scenario's default step with `substeps` solver substeps.
fn park(slope_deg: f64, substeps: usize, pose: impl FnOnce(&mut Pose)) -> Parked {
    let chassis = Chassis::default_asset().expect("shipped chassis");
    let mut p = Pose::nominal(&chassis);
    pose(&mut p);
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -G as f32);
    world.integration_parameters.dt = crate::scenario::Timing::default().dt_s as f32;
    world.integration_parameters.num_solver_iterations = substeps;
    world.integration_parameters.warmstart_joints = true;
    world.integration_parameters.num_internal_pgs_iterations = super::PGS_ITERATIONS;
    world.integration_parameters.friction_in_bias_pass = super::FRICTION_IN_BIAS_PASS;
    let terrain =
        crate::terrain::Terrain::plane(slope_deg, Side::Left, 0.8).expect("a valid plane");
    crate::terrain::insert_ground(&terrain, &mut world.bodies, &mut world.colliders);
    let tilt = terrain.ground_frame();
    let normal = terrain.normal();
    let config = Kinematics::new(&chassis).configuration(&p);
    let lowest = config
        .wheel_centres
        .iter()
        .map(|c| c.z)
        .fold(f64::INFINITY, f64::min);
    let lift = chassis.wheel_radius() - lowest + 1e-3;
    let world_from_rear = Isometry3::from_parts(Translation3::from(normal * lift), tilt);
    let vehicle = build_vehicle(
        &mut world,
        &chassis,
        &p,
        &world_from_rear,
        &ContactModel::for_chassis(&chassis),
    );
    Parked {
        world,
        vehicle,
        chassis,
    }
}

impl Parked {
    fn run(&mut self, seconds: f64) {
        let steps = (seconds / f64::from(self.world.integration_parameters.dt)).round() as usize;
        for _ in 0..steps {
            self.world.step();
        }
    }

    fn total_load(&self) -> f64 {
        self.vehicle
            .wheel_colliders
            .iter()
            .map(|c| sense::wheel_load_n(&self.world, *c))
            .sum()
    }
}

// Guards the actuator and tyre tuning: with the cylinder servo's damping at 5e5 N·s/m (above
// k·dt) the legs drifted 0.5° in 3 s; rigid tyres let the four-wheel front support rock onto
// three wheels and the sum of the loads missed m·g·cos 30° by 3.5 %.
#[test]
fn parked_on_30_degrees_the_ground_carries_m_g_cos_slope_and_the_cylinders_hold() {
    let mut p = park(30.0, default_substeps(), |_| {});
    let start = sense::measured_pose(&p.world, &p.vehicle);
    p.run(3.0);
    let expected = p.chassis.total_mass() * G * 30f64.to_radians().cos();
    let total = p.total_load();
    assert!(
        (total - expected).abs() < 0.01 * expected,
        "{total} N vs {expected} N"
    );
    let end = sense::measured_pose(&p.world, &p.vehicle);
    for i in 0..6 {
        let drift = (end.swing_rad[i] - start.swing_rad[i]).to_degrees().abs();
        assert!(
            drift < 0.1,
            "leg {i} swung {drift}° with its cylinder holding"
        );
    }
}

// Guards the brakes, the legs' armature and friction in the correcting pass: with brakes that
// held a zero speed rather than an angle the parked machine crept 0.2 mm/s on 30°, and without
// the other two 5-7 mm/s (load migrating from tyre 2 to tyre 4 as the waist folded).
#[test]
fn parked_on_30_degrees_with_brakes_the_machine_creeps_less_than_1_mm_s() {
    let mut p = park(30.0, default_substeps(), |_| {});
    p.run(2.0);
    let at = |p: &Parked| {
        sense::body_pose(&p.world, &p.vehicle, BodyId::RearFrame)
            .translation
            .vector
    };
    let before = at(&p);
    p.run(1.0);
    let creep = (at(&p) - before).norm();
    assert!(creep < 1e-3, "the parked machine creeps {creep} m in 1 s");
}

/// The physics legs sit where the product of exponentials puts them at the joint angles the
/// physics reports: the joints' frames and anchors agree with the kinematics, and joint sag
/// under the parked load stays below a millimetre. (Wheel centres also move by the tyres'
/// radial deflection, which the kinematics does not model; the carriers are compared.)
/// The sag is the iterative solver's joint error and shrinks with the substeps: at the
/// scenario's default 4 it reaches 1.24 mm at tyre 4's carrier; this geometry check uses 8.
#[test]
fn physics_bodies_sit_where_the_product_of_exponentials_puts_them() {
    for (articulation, swing_offset) in [(0.0, 0.0), (20.0, 5.0), (-25.0, -4.0)] {
        let mut p = park(30.0, 8, |pose| {
            pose.articulation_rad = f64::to_radians(articulation);
            for s in &mut pose.swing_rad {
                *s += f64::to_radians(swing_offset) * 0.5;
            }
        });
        p.run(1.0);
        let measured = sense::measured_pose(&p.world, &p.vehicle);
        let k = Kinematics::new(&p.chassis);
        let rear = sense::body_pose(&p.world, &p.vehicle, BodyId::RearFrame);
        for t in Tyre::ALL {
            let carrier = BodyId::Leg(Kinematics::wheel_carrier(t));
            let hub_local = k.body_pose(carrier, &Pose::nominal(&p.chassis)).inverse()
                * k.configuration(&Pose::nominal(&p.chassis)).wheel_centres[t.index()];
            let physics =
                rear.inverse() * (sense::body_pose(&p.world, &p.vehicle, carrier) * hub_local);
            let poe = k.configuration(&measured).wheel_centres[t.index()];
            let err = (physics - poe).norm();
            assert!(err < 1e-3, "{}° {}: {err} m", articulation, t.name());
        }
        // The physics cylinders are the paper's triangles (eqs 7-12) at the measured swings.
        for id in chassis_model::CylinderId::ALL {
            let (length, _) = sense::cylinder_length_rate(&p.world, &p.vehicle, id);
            let triangle = p.chassis.mechanism(id.kind).length(measured.swing(id));
            assert!(
                (length - triangle).abs() < 1e-3,
                "{}: {length} vs {triangle}",
                id.name()
            );
        }
    }
}
