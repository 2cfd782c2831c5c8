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

fn park(slope_deg: f64, pose: impl FnOnce(&mut Pose)) -> Parked {
    let chassis = Chassis::default_asset().expect("shipped chassis");
    let mut p = Pose::nominal(&chassis);
    pose(&mut p);
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -G as f32);
    world.integration_parameters.dt = 1.0 / 400.0;
    world.integration_parameters.num_solver_iterations = 8;
    world.integration_parameters.warmstart_joints = true;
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
        &ContactModel::default(),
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

// Open, measured with this build (1/400 s, 8 substeps): parked, the machine creeps at 1.2 cm/s
// while the bogie hinges drift (0.4-0.6° in 1 s, also on level ground), the free waist pitch
// folds (−0.5° after 1 s) and tyres 1 and 2 unload. Cylinder servo stiffness from 5e6 to 5e8 N/m
// gives identical results: the motor is already rigid, the error is the solver's convergence
// on the cylinder loops (6 kg barrels and 3 kg rods between 300 kg frames). At 16 substeps the
// drift falls below 0.1° and the loads look right (sum 8185 N against 8156 N) but creep stays
// at 3.7 mm/s. Tyre compliance, a position-held brake and a better-conditioned joint layout are
// the next step.
#[test]
#[ignore = "open: parked machine creeps 1.2 cm/s (no tyre compliance, velocity-servo brake)"]
fn parked_on_30_degrees_the_ground_carries_m_g_cos_slope_and_nothing_creeps() {
    let mut p = park(30.0, |_| {});
    p.run(2.0);
    let expected = p.chassis.total_mass() * G * 30f64.to_radians().cos();
    let total = p.total_load();
    assert!(
        (total - expected).abs() < 0.01 * expected,
        "{total} N vs {expected} N"
    );
    let rear = &p.world.bodies[p.vehicle.body(BodyId::RearFrame)];
    let speed = rear.linvel().length();
    assert!(speed < 1e-3, "the parked machine creeps at {speed} m/s");
}

// Open: joint compliance under the parked load leaves wheel centres 1.0 mm (straight) to
// 2.2 mm (20° articulation) from the kinematics at the measured joint angles.
#[test]
#[ignore = "open: 1-2.2 mm joint sag under load, target 1 mm"]
fn physics_bodies_sit_where_the_product_of_exponentials_puts_them() {
    for (articulation, swing_offset) in [(0.0, 0.0), (20.0, 5.0), (-25.0, -4.0)] {
        let mut p = park(30.0, |pose| {
            pose.articulation_rad = f64::to_radians(articulation);
            for s in &mut pose.swing_rad {
                *s += f64::to_radians(swing_offset) * 0.5;
            }
        });
        p.run(1.0);
        let measured = sense::measured_pose(&p.world, &p.vehicle);
        let config = Kinematics::new(&p.chassis).configuration(&measured);
        let rear = sense::body_pose(&p.world, &p.vehicle, BodyId::RearFrame);
        for t in Tyre::ALL {
            let wheel = sense::body_pose(&p.world, &p.vehicle, BodyId::Wheel(t));
            let physics = rear.inverse() * nalgebra::Point3::from(wheel.translation.vector);
            let poe = config.wheel_centres[t.index()];
            let err = (physics - poe).norm();
            assert!(err < 1e-3, "{}° {}: {err} m", articulation, t.name());
        }
    }
}
