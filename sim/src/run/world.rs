//! The world of one run: engine, vehicle, terrain, and the hydraulic state of the cylinders and
//! of the drive, built from the scenario and the chassis (the machine placed just above the
//! ground). The stages that change it are in their own files: `actuate` (gravity, wheels,
//! steering, cylinders) and `physics` (the engine's step and what is read back after it).

use super::RunError;
use crate::drive::{DriveSpec, HydrostaticDrive, ServiceBrakeSpec, ServiceBrakes};
use crate::hydraulics::{Cylinder, CylinderSpec};
use crate::scenario::Scenario;
use crate::terrain::{Terrain, insert_ground};
use crate::vehicle::inputs::Brake;
use crate::vehicle::{ContactModel, Vehicle, build_vehicle, convert, inputs, readout};
use chassis_model::{BodyId, Chassis, CylinderId, Kinematics, Pose, Tyre};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

/// Clearance left under the lowest tyre when the machine is placed, m.
const DROP_CLEARANCE_M: f64 = 0.002;

/// Everything that changes during a run.
#[allow(missing_debug_implementations)] // the engine's world has no Debug
pub struct World<'a> {
    pub chassis: &'a Chassis,
    pub terrain: Terrain,
    pub physics: PhysicsWorld,
    pub vehicle: Vehicle,
    pub cylinders: Vec<Cylinder>,
    pub drive: HydrostaticDrive,
    /// The joint coordinates as the engine has them after the last step (measured once per
    /// step, by [`World::observe_cylinders`]; at the start, as the machine was assembled).
    pub joints: Pose,
    /// Mass, CM and CM velocity of the whole machine, the front group and the rear group after
    /// the last step, and the mean CM accelerations over it: the change of momentum per step is
    /// exactly the external force.
    pub groups: [Group; 3],
    /// Those accelerations through the scenario's low-pass filter (`rollover.accel_filter_hz`).
    pub cm_accel: [Vector3<f64>; 3],
    pub(super) accel_filter_hz: f64,
    /// Each wheel's brake, in tyre order.
    pub(super) brakes: [Brake; 6],
    /// When the brakes join the drive: parked, retarding, holding (hill-hold) or released.
    pub service_brakes: ServiceBrakes,
    /// The drive's torque on each wheel in the last step, N·m, positive forward.
    pub wheel_torques_n_m: [f64; 6],
    /// The steering geometry at the assembly pose, for the path curvature the controller sees.
    pub axles: chassis_model::steering::AxleDistances,
    /// The heading the machine started on, rad, in the slope plane from the contour (world x)
    /// toward the slope frame's +y: what a drive_turn's driver holds until the turn.
    pub heading_rad: f64,
}

impl<'a> World<'a> {
    pub fn new(
        scenario: &Scenario,
        chassis: &'a Chassis,
        model: &ContactModel,
    ) -> Result<Self, RunError> {
        let terrain = Terrain::from_section(&scenario.terrain, scenario.seed)?;
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::new(0.0, 0.0, -chassis_model::GRAVITY_M_S2 as f32);
        let p = &mut physics.integration_parameters;
        p.dt = scenario.timing.dt_s as f32;
        p.num_solver_iterations = scenario.timing.solver_iterations as usize;
        p.warmstart_joints = true;
        p.num_internal_pgs_iterations = scenario.timing.pgs_iterations as usize;
        p.friction_in_bias_pass = crate::vehicle::FRICTION_IN_BIAS_PASS;
        // No continuous collision detection: nothing here moves far enough in a step to pass
        // through what it would hit (a tyre at 9 m/s moves 2.3 cm per 2.5 ms step), and the
        // engine's automatic CCD of fast bodies never acted in any shipped scenario or the paper
        // sweep (the same result hashes with it off); its checks cost 4 % of a step.
        p.max_ccd_substeps = 0;
        insert_ground(&terrain, &mut physics.bodies, &mut physics.colliders);

        let mut pose = Pose::nominal(chassis);
        pose.articulation_rad = scenario.target_articulation_rad(0.0);
        let heading_rad = terrain.uphill_side().sign() * scenario.heading_deg.to_radians();
        let world_from_rear = placement(chassis, &terrain, &pose, heading_rad);
        let vehicle = build_vehicle(&mut physics, chassis, &pose, &world_from_rear, model);
        let cylinders = CylinderId::ALL
            .iter()
            .map(|id| {
                Cylinder::new(
                    CylinderSpec::from_chassis(chassis, id.kind),
                    chassis.mechanism(id.kind).length(pose.swing(*id)),
                )
                .map_err(|source| RunError::Cylinder {
                    name: id.name(),
                    source,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let drive =
            HydrostaticDrive::new(DriveSpec::from_chassis(chassis)).map_err(RunError::Drive)?;
        // The machine is assembled with its brakes holding, at spin angle zero.
        for t in Tyre::ALL {
            inputs::set_brake(
                &mut physics,
                &vehicle,
                model,
                t,
                Brake::Holding(0.0),
                f64::from(model.brake_max_torque_n_m),
            );
        }
        let groups = groups(&physics, &vehicle);
        let joints = readout::measured_pose(&physics, &vehicle);
        let axles = chassis_model::steering::AxleDistances::of(chassis, &Pose::nominal(chassis));
        Ok(Self {
            chassis,
            terrain,
            physics,
            vehicle,
            cylinders,
            drive,
            joints,
            groups,
            cm_accel: [Vector3::zeros(); 3],
            accel_filter_hz: scenario.rollover.accel_filter_hz,
            brakes: [Brake::Holding(0.0); 6],
            service_brakes: ServiceBrakes::applied(ServiceBrakeSpec::from_chassis(chassis)),
            wheel_torques_n_m: [0.0; 6],
            axles,
            heading_rad,
        })
    }

    pub fn gravity(&self) -> Vector3<f64> {
        convert::to_vec(self.physics.gravity)
    }

    /// A body's world pose, f64.
    pub fn pose(&self, id: BodyId) -> Isometry3<f64> {
        readout::body_pose(&self.physics, &self.vehicle, id)
    }

    /// Each cylinder's stroke limits `(min, max)`, m, in [`CylinderId::ALL`] order: its
    /// hydraulic model's.
    pub fn strokes_m(&self) -> [(f64, f64); 6] {
        CylinderId::ALL.map(|id| {
            let s = self.cylinders[id.index()].spec();
            (s.min_length_m, s.max_length_m)
        })
    }

    /// The torque the six brakes held on their wheels over the last step, N·m, positive
    /// holding the machine back from rolling backwards.
    pub fn brake_torque_n_m(&self) -> f64 {
        Tyre::ALL
            .iter()
            .map(|&t| readout::brake_torque_n_m(&self.physics, &self.vehicle, t))
            .sum()
    }

    /// The machine's forward speed, m/s: the rear frame's velocity along its own x.
    pub fn speed_m_s(&self) -> f64 {
        let rear = self.pose(BodyId::RearFrame);
        let (v, _) = readout::body_velocity(&self.physics, &self.vehicle, BodyId::RearFrame);
        v.dot(&(rear.rotation * Vector3::x()))
    }
}

/// A group of bodies summed: mass, CM and CM velocity, world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Group {
    pub mass_kg: f64,
    pub cm_m: Vector3<f64>,
    pub velocity_m_s: Vector3<f64>,
}

/// The whole machine, the front group and the rear group, in that order.
pub(super) fn groups(physics: &PhysicsWorld, vehicle: &Vehicle) -> [Group; 3] {
    let mut sums = [(0.0, Vector3::zeros(), Vector3::zeros()); 3];
    for (id, h) in &vehicle.bodies {
        let b = &physics.bodies[*h];
        let m = f64::from(b.mass());
        let c = convert::to_vec(b.center_of_mass());
        let (v, _) = readout::body_velocity(physics, vehicle, *id);
        let slot = if id.frame() == chassis_model::FrameId::Front {
            1
        } else {
            2
        };
        for i in [0, slot] {
            sums[i].0 += m;
            sums[i].1 += m * c;
            sums[i].2 += m * v;
        }
    }
    sums.map(|(m, c, v)| Group {
        mass_kg: m,
        cm_m: c / m,
        velocity_m_s: v / m,
    })
}

/// Where to put the rear frame so the machine stands on the ground just above it: aligned
/// with the slope, turned about its normal by `heading_rad` from the contour (positive toward
/// the slope frame's +y), lifted along the normal until no tyre is below the surface.
fn placement(
    chassis: &Chassis,
    terrain: &Terrain,
    pose: &Pose,
    heading_rad: f64,
) -> Isometry3<f64> {
    let config = Kinematics::new(chassis).configuration(pose);
    let tilt =
        terrain.ground_frame() * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), heading_rad);
    let normal = terrain.normal();
    let lowest = config
        .wheel_centres
        .iter()
        .map(|c| c.z)
        .fold(f64::INFINITY, f64::min);
    let base = Isometry3::from_parts(
        Translation3::from(normal * (chassis.wheel_radius() - lowest)),
        tilt,
    );
    // Relief: raise the machine by the most any tyre's contact would sink into the ground.
    let sink = config
        .contacts(chassis.wheel_radius(), &Vector3::z())
        .iter()
        .map(|c| {
            let p = base * c;
            (terrain.height_at(p.x, p.y) - p.z).max(0.0)
        })
        .fold(0.0, f64::max);
    Isometry3::from_parts(
        Translation3::from(base.translation.vector + Vector3::z() * (sink + DROP_CLEARANCE_M)),
        tilt,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use controllers::Command;

    /// Braked while rolling, the machine is first stopped by the drive (its pump at zero flow)
    /// and each wheel then held by its parking brake where it stopped: the machine comes to
    /// rest a little beyond where the brakes went on and stays there, instead of being pulled
    /// back to an angle latched while it still rolled.
    #[test]
    fn brakes_applied_while_rolling_stop_the_wheels_then_hold_them() {
        let scenario = Scenario::default_embedded();
        let chassis = Chassis::default_asset().expect("chassis");
        let model = ContactModel::for_chassis(&chassis);
        let mut w = World::new(&scenario, &chassis, &model).expect("world");
        let dt = scenario.timing.dt_s;
        let steps = |s: f64| (s / dt).round() as usize;
        let run = |w: &mut World<'_>, seconds: f64, speed_m_s: Option<f64>| {
            for _ in 0..steps(seconds) {
                w.drive_wheels(&model, speed_m_s, dt);
                w.actuate_cylinders(&Command::hold(), dt);
                w.physics.step();
                w.observe_cylinders();
                w.after_step(dt);
            }
            w.pose(BodyId::RearFrame).translation.x
        };
        run(&mut w, 0.5, None);
        let braked_at = run(&mut w, 1.5, Some(1.0));
        assert!(w.brakes.iter().all(|b| *b == Brake::Released));
        let stopped = run(&mut w, 1.0, None);
        assert!(
            w.brakes.iter().all(|b| matches!(b, Brake::Holding(_))),
            "{:?}",
            w.brakes
        );
        let later = run(&mut w, 1.0, None);
        assert!(
            stopped > braked_at,
            "{stopped} m after braking at {braked_at} m"
        );
        assert!(
            (later - stopped).abs() < 1.0e-3,
            "{stopped} m, then {later} m"
        );
    }

    /// A non-finite body is reported with its name, so a diverging run can say where it broke.
    #[test]
    fn divergence_names_the_first_bad_body() {
        let scenario = Scenario::default_embedded();
        let chassis = Chassis::default_asset().expect("chassis");
        let mut w =
            World::new(&scenario, &chassis, &ContactModel::for_chassis(&chassis)).expect("world");
        assert_eq!(w.divergence(), None);
        let h = w.vehicle.body(BodyId::Leg(CylinderId::ALL[3]));
        w.physics.bodies[h].set_translation(Vector::new(f32::NAN, 0.0, 0.0), true);
        let report = w.divergence().expect("diverged").to_string();
        assert!(report.contains("leg_front_right"), "{report}");
    }
}
