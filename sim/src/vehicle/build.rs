//! Building the vehicle's bodies, colliders and joints.

use super::convert;
use chassis_model::description::WaistAxis;
use chassis_model::{BodyId, Chassis, CylinderId, Kinematics, LegKind, Pose, Tyre};
use nalgebra::{Isometry3, Point3};
use rapier3d::prelude::*;

/// Collision group of the vehicle: its bodies never collide with each other.
const VEHICLE: Group = Group::GROUP_1;

/// The engine-side model of the machine's drives and tyres: the steering servo's gains (a
/// numerical choice that makes the waist as rigid as the engine allows) and the tyre values,
/// which are the chassis description's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactModel {
    /// Steering servo: N·m/rad and N·m·s/rad.
    pub steering_stiffness_n_m_rad: f32,
    pub steering_damping_n_m_s_rad: f32,
    /// Parking brake: a servo on the wheel's spin angle holding the angle at which the brake
    /// went on, N·m/rad and N·m·s/rad, up to the brake's torque.
    pub brake_stiffness_n_m_rad: f32,
    pub brake_damping_n_m_s_rad: f32,
    /// Stopping a turning wheel: a speed servo to zero, N·m·s/rad, up to the same torque.
    pub brake_stopping_damping_n_m_s_rad: f32,
    pub brake_max_torque_n_m: f32,
    /// Tyre radial stiffness and damping, and the travel before the rim bottoms out.
    pub tyre_stiffness_n_m: f32,
    pub tyre_damping_n_s_m: f32,
    pub tyre_travel_m: f32,
}

impl ContactModel {
    pub fn for_chassis(chassis: &Chassis) -> Self {
        let w = &chassis.description().wheel;
        Self {
            steering_stiffness_n_m_rad: 5.0e6,
            steering_damping_n_m_s_rad: 2.0e5,
            brake_stiffness_n_m_rad: 1.0e6,
            brake_damping_n_m_s_rad: 1.0e2,
            brake_stopping_damping_n_m_s_rad: 1.0e6,
            brake_max_torque_n_m: w.brake_torque_n_m as f32,
            tyre_stiffness_n_m: w.radial_stiffness_n_m as f32,
            tyre_damping_n_s_m: w.radial_damping_n_s_m as f32,
            tyre_travel_m: w.radial_travel_m as f32,
        }
    }
}

/// Handles of everything the step loop touches, in model order.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Every body, in [`BodyId::all`] order.
    pub bodies: Vec<(BodyId, RigidBodyHandle)>,
    pub wheel_colliders: [ColliderHandle; 6],
    /// Rear and front frame boxes (a frame touching the ground is a rollover).
    pub frame_colliders: [ColliderHandle; 2],
    pub waist: ImpulseJointHandle,
    /// The waist's yaw, pitch and roll ranges (the chassis description's), rad; `None` for a
    /// locked axis.
    pub waist_ranges_rad: [Option<[f64; 2]>; 3],
    /// Leg hinges, in [`CylinderId::ALL`] order.
    pub hinges: [ImpulseJointHandle; 6],
    /// Each cylinder's base B in its parent's frame and rod end C in its leg's frame.
    pub cylinder_mounts: [(Point3<f64>, Point3<f64>); 6],
    /// Wheel spin joints, in tyre order.
    pub wheels: [ImpulseJointHandle; 6],
}

impl Vehicle {
    /// A body's handle: its place in [`BodyId::rigid`] order, which `bodies` follows. A
    /// cylinder's barrel and rod are not bodies of the engine.
    pub fn body(&self, id: BodyId) -> RigidBodyHandle {
        let slot = match id {
            BodyId::RearFrame => 0,
            BodyId::FrontFrame => 1,
            BodyId::Leg(c) => 2 + c.index(),
            BodyId::Wheel(t) => 2 + CylinderId::ALL.len() + t.index(),
            BodyId::Barrel(_) | BodyId::Rod(_) => unreachable!("a cylinder has no body"),
        };
        let (placed, handle) = self.bodies[slot];
        debug_assert_eq!(placed, id, "the bodies are in BodyId::rigid order");
        handle
    }
}

fn find_body(bodies: &[(BodyId, RigidBodyHandle)], id: BodyId) -> RigidBodyHandle {
    bodies
        .iter()
        .find(|(b, _)| *b == id)
        .map(|(_, h)| *h)
        .unwrap_or_else(|| unreachable!("every body is built"))
}

fn vehicle_groups() -> InteractionGroups {
    InteractionGroups::new(VEHICLE, !VEHICLE, InteractionTestMode::And)
}

fn mass_properties(
    k: &Kinematics<'_>,
    chassis: &Chassis,
    config: &chassis_model::Configuration,
    body: BodyId,
) -> MassProperties {
    let d = chassis.description();
    let (mass, cm) = k.body_cm_local(body);
    let mut inertia = match body {
        BodyId::RearFrame => d.rear_frame.inertial.inertia_kg_m2,
        BodyId::FrontFrame => d.front_frame.inertial.inertia_kg_m2,
        BodyId::Leg(c) => match c.kind {
            LegKind::Rear => d.rear_leg.inertial.inertia_kg_m2,
            LegKind::Front => d.front_leg.inertial.inertia_kg_m2,
            LegKind::Bogie => d.bogie.inertial.inertia_kg_m2,
        },
        BodyId::Wheel(_) => d.wheel.inertia_kg_m2,
        BodyId::Barrel(_) | BodyId::Rod(_) => unreachable!("cylinders are force elements"),
    };
    if let BodyId::Leg(_) = body {
        // The armature: every leg's hinge is its body's y axis.
        inertia[1] += d.hydraulics.hinge_armature_kg_m2;
    }
    let own = MassProperties::new(
        convert::point(&cm),
        mass as f32,
        Vector::new(inertia[0] as f32, inertia[1] as f32, inertia[2] as f32),
    );
    let body_from_world = config.body(body).inverse();
    CylinderId::ALL
        .iter()
        .flat_map(|id| {
            [
                (Kinematics::cylinder_parent(*id), BodyId::Barrel(*id)),
                (BodyId::Leg(*id), BodyId::Rod(*id)),
            ]
        })
        .filter(|(carrier, _)| *carrier == body)
        .fold(own, |sum, (_, half)| {
            let (m, local) = k.body_cm_local(half);
            let at = body_from_world * (config.body(half) * local);
            sum + MassProperties::new(convert::point(&at), m as f32, Vector::ZERO)
        })
}

/// Build the machine at a pose, with its rear frame at `world_from_rear`. Gravity, ground and
/// stepping are the caller's. The engine's handles follow the order of insertion, so the stages
/// insert in a fixed order: bodies, colliders, then joints from the waist out to the wheels.
pub fn build_vehicle(
    world: &mut PhysicsWorld,
    chassis: &Chassis,
    pose: &Pose,
    world_from_rear: &Isometry3<f64>,
    model: &ContactModel,
) -> Vehicle {
    let kinematics = Kinematics::new(chassis);
    let config = kinematics.configuration(pose);
    let bodies = insert_bodies(world, chassis, &kinematics, &config, world_from_rear);
    let frame_colliders = insert_frame_colliders(world, chassis, &bodies);
    let wheel_colliders = insert_tyres(world, chassis, &bodies);
    let waist = world.impulse_joints.insert(
        find_body(&bodies, BodyId::RearFrame),
        find_body(&bodies, BodyId::FrontFrame),
        waist_joint(chassis, model),
        true,
    );
    let hinges = insert_leg_hinges(world, chassis, &config, &bodies);
    let wheels = insert_wheel_joints(world, &config, model, &bodies);
    Vehicle {
        waist_ranges_rad: waist_ranges_rad(chassis),
        bodies,
        wheel_colliders,
        frame_colliders,
        waist,
        hinges,
        cylinder_mounts: cylinder_mounts(&kinematics, &config, pose),
        wheels,
    }
}

/// Every rigid body, placed by the kinematics at `config` with the rear frame at
/// `world_from_rear`, carrying its share of the cylinders' masses.
fn insert_bodies(
    world: &mut PhysicsWorld,
    chassis: &Chassis,
    kinematics: &Kinematics<'_>,
    config: &chassis_model::Configuration,
    world_from_rear: &Isometry3<f64>,
) -> Vec<(BodyId, RigidBodyHandle)> {
    BodyId::rigid()
        .into_iter()
        .map(|id| {
            let mut b = RigidBodyBuilder::dynamic()
                .pose(convert::pose(&(world_from_rear * config.body(id))))
                .additional_mass_properties(mass_properties(kinematics, chassis, config, id))
                .can_sleep(false);
            if matches!(id, BodyId::Wheel(_)) {
                b = b.allow_fast_rotation(true);
            }
            (id, world.bodies.insert(b))
        })
        .collect()
}

/// The rear and front frames' boxes, which touch the ground only in a rollover.
fn insert_frame_colliders(
    world: &mut PhysicsWorld,
    chassis: &Chassis,
    bodies: &[(BodyId, RigidBodyHandle)],
) -> [ColliderHandle; 2] {
    let d = chassis.description();
    [BodyId::RearFrame, BodyId::FrontFrame].map(|id| {
        let f = if id == BodyId::RearFrame {
            &d.rear_frame
        } else {
            &d.front_frame
        };
        let h = f.box_half_extents_m;
        let c = ColliderBuilder::cuboid(h[0] as f32, h[1] as f32, h[2] as f32)
            .translation(convert::point(&Point3::from(f.box_center_m)))
            .density(0.0)
            .collision_groups(vehicle_groups());
        world
            .colliders
            .insert_with_parent(c, find_body(bodies, id), &mut world.bodies)
    })
}

/// The tyres: a ball on each wheel with the tyre's friction and no bounce.
fn insert_tyres(
    world: &mut PhysicsWorld,
    chassis: &Chassis,
    bodies: &[(BodyId, RigidBodyHandle)],
) -> [ColliderHandle; 6] {
    let d = chassis.description();
    Tyre::ALL.map(|t| {
        let c = ColliderBuilder::ball(chassis.wheel_radius() as f32)
            .density(0.0)
            .friction(d.wheel.friction as f32)
            .friction_combine_rule(CoefficientCombineRule::Min)
            .restitution(0.0)
            .collision_groups(vehicle_groups());
        world.colliders.insert_with_parent(
            c,
            find_body(bodies, BodyId::Wheel(t)),
            &mut world.bodies,
        )
    })
}

/// Each leg's hinge on its parent, limited to the swing range (the cylinder's stroke ends).
fn insert_leg_hinges(
    world: &mut PhysicsWorld,
    chassis: &Chassis,
    config: &chassis_model::Configuration,
    bodies: &[(BodyId, RigidBodyHandle)],
) -> [ImpulseJointHandle; 6] {
    CylinderId::ALL.map(|id| {
        let parent = Kinematics::cylinder_parent(id);
        let hinge = config.body(BodyId::Leg(id)) * Point3::origin();
        let mechanism = chassis.mechanism(id.kind);
        let axis = Kinematics::hinge_axis(id);
        let joint = RevoluteJointBuilder::new(convert::vec(&axis))
            .local_anchor1(convert::point(&(config.body(parent).inverse() * hinge)))
            .local_anchor2(Vector::ZERO)
            .limits([
                mechanism.swing_min_rad as f32,
                mechanism.swing_max_rad as f32,
            ])
            .contacts_enabled(false);
        world.impulse_joints.insert(
            find_body(bodies, parent),
            find_body(bodies, BodyId::Leg(id)),
            joint,
            true,
        )
    })
}

/// Each tyre's joint on its carrier: spin about the axle (AngY, the drive motor) and a radial
/// spring along the frame's downward normal (LinX, the tyre's compliance); the rest locked.
fn insert_wheel_joints(
    world: &mut PhysicsWorld,
    config: &chassis_model::Configuration,
    model: &ContactModel,
    bodies: &[(BodyId, RigidBodyHandle)],
) -> [ImpulseJointHandle; 6] {
    Tyre::ALL.map(|t| {
        let carrier = BodyId::Leg(Kinematics::wheel_carrier(t));
        let joint = wheel_joint(config, model, t, carrier);
        world.impulse_joints.insert(
            find_body(bodies, carrier),
            find_body(bodies, BodyId::Wheel(t)),
            joint,
            true,
        )
    })
}

/// Tyre `t`'s joint in its `carrier`'s frame: its x axis the frame's downward normal, its y
/// axis the axle.
fn wheel_joint(
    config: &chassis_model::Configuration,
    model: &ContactModel,
    t: Tyre,
    carrier: BodyId,
) -> GenericJoint {
    let centre = config.wheel_centres[t.index()];
    let down = tyre_radial_axis(config, t);
    let axle = nalgebra::Vector3::y();
    let basis = nalgebra::Rotation3::from_basis_unchecked(&[down, axle, down.cross(&axle)]);
    let joint_rot = nalgebra::UnitQuaternion::from_rotation_matrix(&basis);
    let frame1 = Isometry3::from_parts(
        nalgebra::Translation3::from((config.body(carrier).inverse() * centre).coords),
        joint_rot,
    );
    let frame2 = Isometry3::from_parts(nalgebra::Translation3::identity(), joint_rot);
    GenericJointBuilder::new(
        JointAxesMask::LIN_Y | JointAxesMask::LIN_Z | JointAxesMask::ANG_X | JointAxesMask::ANG_Z,
    )
    .local_frame1(convert::pose(&frame1))
    .local_frame2(convert::pose(&frame2))
    .limits(JointAxis::LinX, [-model.tyre_travel_m, model.tyre_travel_m])
    .motor_model(JointAxis::LinX, MotorModel::ForceBased)
    .motor_position(
        JointAxis::LinX,
        0.0,
        model.tyre_stiffness_n_m,
        model.tyre_damping_n_s_m,
    )
    .contacts_enabled(false)
    .build()
}

/// Tyre `t`'s radial direction in its carrier's frame, for the machine assembled at `config`:
/// its frame's downward normal, along which the tyre's spring acts (fixed in the carrier, so a
/// swinging leg turns it with the leg).
pub fn tyre_radial_axis(config: &chassis_model::Configuration, t: Tyre) -> nalgebra::Vector3<f64> {
    let carrier = BodyId::Leg(Kinematics::wheel_carrier(t));
    let frame = if t.frame() == chassis_model::FrameId::Rear {
        BodyId::RearFrame
    } else {
        BodyId::FrontFrame
    };
    config.body(carrier).rotation.inverse()
        * (config.body(frame).rotation * -nalgebra::Vector3::z())
}

/// Each cylinder's base B in its parent's frame and rod end C in its leg's frame.
fn cylinder_mounts(
    kinematics: &Kinematics<'_>,
    config: &chassis_model::Configuration,
    pose: &Pose,
) -> [(Point3<f64>, Point3<f64>); 6] {
    CylinderId::ALL.map(|id| {
        let (b, c) = kinematics.cylinder_ends(id, pose);
        let parent = config.body(Kinematics::cylinder_parent(id));
        let leg = config.body(BodyId::Leg(id));
        (parent.inverse() * b, leg.inverse() * c)
    })
}

/// The waist's yaw, pitch and roll ranges in radians; `None` for a locked axis.
fn waist_ranges_rad(chassis: &Chassis) -> [Option<[f64; 2]>; 3] {
    chassis.waist_axes().map(|a| match a {
        WaistAxis::Locked => None,
        other => {
            let (lo, hi) = other.range_deg();
            Some([lo.to_radians(), hi.to_radians()])
        }
    })
}

/// The waist: linear axes locked; each rotation as the description says.
fn waist_joint(chassis: &Chassis, model: &ContactModel) -> GenericJoint {
    let axes = chassis.waist_axes();
    let joint_axes = [JointAxis::AngZ, JointAxis::AngY, JointAxis::AngX];
    let masks = [
        JointAxesMask::ANG_Z,
        JointAxesMask::ANG_Y,
        JointAxesMask::ANG_X,
    ];
    let mut locked = JointAxesMask::LIN_AXES;
    for (axis, mask) in axes.iter().zip(masks) {
        if matches!(axis, WaistAxis::Locked) {
            locked |= mask;
        }
    }
    let mut b = GenericJointBuilder::new(locked).contacts_enabled(false);
    for (axis, joint_axis) in axes.iter().zip(joint_axes) {
        match **axis {
            WaistAxis::Locked => {}
            WaistAxis::Free { min_deg, max_deg } => {
                b = b.limits(
                    joint_axis,
                    [min_deg.to_radians() as f32, max_deg.to_radians() as f32],
                );
            }
            WaistAxis::Actuated {
                min_deg,
                max_deg,
                max_torque_n_m,
                ..
            } => {
                b = b
                    .limits(
                        joint_axis,
                        [min_deg.to_radians() as f32, max_deg.to_radians() as f32],
                    )
                    .motor_model(joint_axis, MotorModel::ForceBased)
                    .motor_position(
                        joint_axis,
                        0.0,
                        model.steering_stiffness_n_m_rad,
                        model.steering_damping_n_m_s_rad,
                    )
                    .motor_max_force(joint_axis, max_torque_n_m as f32);
            }
        }
    }
    b.build()
}
