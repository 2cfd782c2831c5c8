//! The machine as the simulator builds it, gathered as plain data for a writer: each body placed
//! by the kinematics and on the ground as a run places it, with the mass properties the engine
//! holds, its joints and their limits, the cylinders' mounting points and oil springs, the
//! steering servo, the drive's and brakes' torques, the tyres' springs and friction.

use super::ExportError;
use chassis_model::description::WaistAxis;
use chassis_model::{BodyId, Chassis, CylinderId, Kinematics, Pose, Side, Tyre};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use sim::drive::DriveSpec;
use sim::hydraulics::CylinderSpec;
use sim::run::World;
use sim::scenario::{Manoeuvre, Park, PlaneTerrain, Scenario, TerrainConfig, Timing};
use sim::vehicle::readout::{self, Inertial};
use sim::vehicle::{ContactModel, tyre_radial_axis};

/// Everything an export writes, in model order.
#[derive(Debug, Clone)]
pub struct Machine {
    /// The chassis' name and where its description came from.
    pub name: String,
    pub source: String,
    pub total_mass_kg: f64,
    /// The ground: a plane through the origin, `ground_frame` turning world z onto its normal.
    pub slope_deg: f64,
    pub uphill: Side,
    pub ground_frame: UnitQuaternion<f64>,
    pub gravity_m_s2: f64,
    /// The scenarios' default clocks and solver settings.
    pub timing: Timing,
    /// The fourteen bodies, parents before children ([`BodyId::rigid`] order).
    pub bodies: Vec<Body>,
    /// The six cylinders, in [`CylinderId::ALL`] order.
    pub cylinders: Vec<Cylinder>,
    /// The waist's servos (the steering, and any other actuated axis).
    pub waist_servos: Vec<Servo>,
    pub tyre: TyreModel,
    pub drive: DriveSpec,
    pub brakes: Brakes,
}

/// One rigid body.
#[derive(Debug, Clone)]
pub struct Body {
    pub id: BodyId,
    pub name: String,
    pub parent: Option<BodyId>,
    /// In the world for the root (the rear frame), in the parent's frame for every other body.
    pub placement: Isometry3<f64>,
    pub inertial: Inertial,
    pub joints: Vec<Joint>,
    /// The collision shape: a frame's box (it touches the ground only in a rollover) or a tyre.
    pub shape: Option<Shape>,
    /// Named points on the body: the cylinders' pins.
    pub sites: Vec<(String, Point3<f64>)>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    Box {
        centre_m: [f64; 3],
        half_extents_m: [f64; 3],
    },
    Sphere {
        radius_m: f64,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    Free,
    Hinge,
    Slide,
}

/// A joint of a body on its parent, in the body's frame through its origin.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    pub axis: Vector3<f64>,
    /// The joint's coordinate as the machine is assembled (the simulator's own coordinate: a
    /// swing angle, a waist angle, a tyre's deflection).
    pub reference: f64,
    pub range: Option<[f64; 2]>,
    /// A spring to the reference and a damper (the tyres' radial compliance).
    pub stiffness: f64,
    pub damping: f64,
    /// Inertia added to the joint's own coordinate, kg·m² (the legs' hinges).
    pub armature: f64,
}

impl Joint {
    /// A joint through the body's origin with its coordinate zero as assembled: no range, no
    /// spring, no damper, no armature.
    fn new(name: String, kind: JointKind, axis: Vector3<f64>) -> Self {
        Self {
            name,
            kind,
            axis,
            reference: 0.0,
            range: None,
            stiffness: 0.0,
            damping: 0.0,
            armature: 0.0,
        }
    }
}

/// One cylinder: a force element between its base on the parent and its rod end on the leg.
#[derive(Debug, Clone)]
pub struct Cylinder {
    pub id: CylinderId,
    pub base_site: String,
    pub rod_site: String,
    pub hinge: String,
    /// Pin to pin as assembled, m (where the oil's rest length starts), and the stroke ends.
    pub assembled_length_m: f64,
    pub stroke_m: (f64, f64),
    /// The oil columns' stiffness as assembled and at the two ends of the stroke, N/m.
    pub stiffness_n_m: f64,
    pub stiffness_at_ends_n_m: (f64, f64),
    pub spec: CylinderSpec,
}

/// A position servo on a joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Servo {
    pub name: String,
    pub joint: String,
    pub stiffness: f64,
    pub damping: f64,
    pub range: [f64; 2],
    pub max_torque_n_m: f64,
    pub max_rate_rad_s: f64,
}

/// The tyres' values, the chassis description's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreModel {
    pub radius_m: f64,
    pub friction: f64,
    pub stiffness_n_m: f64,
    pub damping_n_s_m: f64,
    pub travel_m: f64,
    /// The friction of a scenario's ground when it names none.
    pub default_ground_friction: f64,
}

/// The wheel brakes' servos as the simulator sets them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Brakes {
    pub max_torque_n_m: f64,
    /// Stopping a turning wheel: a speed servo to zero.
    pub stopping_damping_n_m_s_rad: f64,
    /// Holding a stopped wheel: a spring on its angle.
    pub holding_stiffness_n_m_rad: f64,
    pub holding_damping_n_m_s_rad: f64,
    pub response_s: f64,
}

/// The joint a wheel spins on, and its radial joint.
pub fn spin_joint(t: Tyre) -> String {
    format!("{}_spin", t.name())
}

pub fn radial_joint(t: Tyre) -> String {
    format!("{}_radial", t.name())
}

pub fn swing_joint(id: CylinderId) -> String {
    format!("swing_{}", id.name())
}

pub fn cylinder_name(id: CylinderId) -> String {
    format!("cyl_{}", id.name())
}

/// The waist's axes in the kinematics' order, with the joint axis of each.
const WAIST: [(&str, [f64; 3]); 3] = [
    ("yaw", [0.0, 0.0, 1.0]),
    ("pitch", [0.0, 1.0, 0.0]),
    ("roll", [1.0, 0.0, 0.0]),
];

/// Steepest slope an export is placed on, degrees: the scenarios'.
pub const MAX_SLOPE_DEG: f64 = sim::scenario::MAX_SLOPE_DEG;

impl Machine {
    /// The machine standing on a plane of `slope_deg` rising to the left, built by the
    /// simulator as a run builds it (parked, at the nominal pose, facing along the contour).
    pub fn assemble(chassis: &Chassis, slope_deg: f64) -> Result<Self, ExportError> {
        if !(slope_deg.is_finite() && (0.0..=MAX_SLOPE_DEG).contains(&slope_deg)) {
            return Err(ExportError::Slope { slope_deg });
        }
        let scenario = parked_on(slope_deg);
        let model = ContactModel::for_chassis(chassis);
        let world = World::new(&scenario, chassis, &model).map_err(ExportError::World)?;
        // The pose `World::new` assembles a parked machine at: nominal, the waist straight.
        let pose = Pose::nominal(chassis);
        let config = Kinematics::new(chassis).configuration(&pose);
        let bodies = BodyId::rigid()
            .into_iter()
            .map(|id| body(chassis, &world, &config, &pose, &model, id))
            .collect();
        let cylinders = CylinderId::ALL
            .iter()
            .map(|&id| cylinder(&world, id))
            .collect();
        let d = chassis.description();
        Ok(Self {
            name: d.name.clone(),
            source: chassis.source().to_string(),
            total_mass_kg: chassis.total_mass(),
            slope_deg,
            uphill: world.terrain.uphill_side(),
            ground_frame: world.terrain.ground_frame(),
            gravity_m_s2: chassis_model::GRAVITY_M_S2,
            timing: scenario.timing.clone(),
            bodies,
            cylinders,
            waist_servos: waist_servos(chassis, &model),
            tyre: TyreModel {
                radius_m: chassis.wheel_radius(),
                friction: d.wheel.friction,
                stiffness_n_m: f64::from(model.tyre_stiffness_n_m),
                damping_n_s_m: f64::from(model.tyre_damping_n_s_m),
                travel_m: f64::from(model.tyre_travel_m),
                default_ground_friction: PlaneTerrain::default().friction,
            },
            drive: *world.drive.spec(),
            brakes: Brakes {
                max_torque_n_m: f64::from(model.brake_max_torque_n_m),
                stopping_damping_n_m_s_rad: f64::from(model.brake_stopping_damping_n_m_s_rad),
                holding_stiffness_n_m_rad: f64::from(model.brake_stiffness_n_m_rad),
                holding_damping_n_m_s_rad: f64::from(model.brake_damping_n_m_s_rad),
                response_s: d.drive.brake_response_s,
            },
        })
    }

    pub fn body(&self, id: BodyId) -> Option<&Body> {
        self.bodies.iter().find(|b| b.id == id)
    }

    /// The bodies hinged or jointed to `parent`, in model order.
    pub fn children(&self, parent: BodyId) -> impl Iterator<Item = &Body> {
        self.bodies.iter().filter(move |b| b.parent == Some(parent))
    }
}

/// A parked scenario on a plane of `slope_deg` (the default's clocks and solver): what the
/// world is built from.
fn parked_on(slope_deg: f64) -> Scenario {
    let mut s = Scenario::default_embedded();
    s.terrain = TerrainConfig::Plane(PlaneTerrain {
        slope_deg,
        ..PlaneTerrain::default()
    });
    s.manoeuvre = Manoeuvre::Park(Park {
        duration_s: 1.0,
        brakes: true,
    });
    s.heading_deg = 0.0;
    s
}

fn parent_of(id: BodyId) -> Option<BodyId> {
    match id {
        BodyId::RearFrame => None,
        BodyId::FrontFrame => Some(BodyId::RearFrame),
        BodyId::Leg(c) => Some(Kinematics::cylinder_parent(c)),
        BodyId::Wheel(t) => Some(BodyId::Leg(Kinematics::wheel_carrier(t))),
        BodyId::Barrel(_) | BodyId::Rod(_) => unreachable!("cylinders are force elements"),
    }
}

fn body(
    chassis: &Chassis,
    world: &World<'_>,
    config: &chassis_model::Configuration,
    pose: &Pose,
    model: &ContactModel,
    id: BodyId,
) -> Body {
    let parent = parent_of(id);
    let placement = match parent {
        None => world.pose(id),
        Some(p) => config.body(p).inverse() * config.body(id),
    };
    let d = chassis.description();
    let mut sites = Vec::new();
    for (i, c) in CylinderId::ALL.iter().enumerate() {
        let (base, rod_end) = world.vehicle.cylinder_mounts[i];
        if Kinematics::cylinder_parent(*c) == id {
            sites.push((format!("{}_base", cylinder_name(*c)), base));
        }
        if BodyId::Leg(*c) == id {
            sites.push((format!("{}_rod", cylinder_name(*c)), rod_end));
        }
    }
    let frame_box = |f: &chassis_model::description::FrameBody| Shape::Box {
        centre_m: f.box_center_m,
        half_extents_m: f.box_half_extents_m,
    };
    let (joints, shape) = match id {
        BodyId::RearFrame => {
            let free = Joint::new("rear_frame_free".into(), JointKind::Free, Vector3::zeros());
            (vec![free], Some(frame_box(&d.rear_frame)))
        }
        BodyId::FrontFrame => (waist_joints(world, pose), Some(frame_box(&d.front_frame))),
        BodyId::Leg(c) => {
            let m = chassis.mechanism(c.kind);
            let hinge = Joint {
                reference: pose.swing(c),
                range: Some([m.swing_min_rad, m.swing_max_rad]),
                armature: d.hydraulics.hinge_armature_kg_m2,
                ..Joint::new(swing_joint(c), JointKind::Hinge, Kinematics::hinge_axis(c))
            };
            (vec![hinge], None)
        }
        BodyId::Wheel(t) => {
            let travel = f64::from(model.tyre_travel_m);
            let radial = Joint {
                range: Some([-travel, travel]),
                stiffness: f64::from(model.tyre_stiffness_n_m),
                damping: f64::from(model.tyre_damping_n_s_m),
                ..Joint::new(
                    radial_joint(t),
                    JointKind::Slide,
                    tyre_radial_axis(config, t),
                )
            };
            let spin = Joint::new(spin_joint(t), JointKind::Hinge, Vector3::y());
            let shape = Shape::Sphere {
                radius_m: chassis.wheel_radius(),
            };
            (vec![radial, spin], Some(shape))
        }
        BodyId::Barrel(_) | BodyId::Rod(_) => unreachable!("cylinders are force elements"),
    };
    let mut inertial = readout::inertial(&world.physics, &world.vehicle, id);
    if let BodyId::Leg(_) = id {
        // The simulator adds the armature to the leg's inertia about its own y axis, the
        // hinge's; as a body's inertia that breaks the triangle inequality no rigid body breaks
        // (MuJoCo refuses it), so it goes on the hinge as MuJoCo's joint armature instead.
        inertial.inertia_kg_m2[(1, 1)] -= d.hydraulics.hinge_armature_kg_m2;
    }
    Body {
        id,
        name: id.name(),
        parent,
        placement,
        inertial,
        joints,
        shape,
        sites,
    }
}

/// The waist's hinges, yaw then pitch then roll, each one the simulator does not lock.
fn waist_joints(world: &World<'_>, pose: &Pose) -> Vec<Joint> {
    let at = [
        pose.articulation_rad,
        pose.waist_pitch_rad,
        pose.waist_roll_rad,
    ];
    WAIST
        .iter()
        .zip(world.vehicle.waist_ranges_rad)
        .zip(at)
        .filter_map(|(((name, axis), range), reference)| {
            range.map(|r| Joint {
                reference,
                range: Some(r),
                ..Joint::new(
                    format!("waist_{name}"),
                    JointKind::Hinge,
                    Vector3::from(*axis),
                )
            })
        })
        .collect()
}

/// The servo of each actuated waist axis: the steering's gains on the yaw (and a servo holding
/// zero on an actuated pitch or roll, as the simulator builds it), up to the axis' torque.
fn waist_servos(chassis: &Chassis, model: &ContactModel) -> Vec<Servo> {
    WAIST
        .iter()
        .zip(chassis.waist_axes())
        .filter_map(|((name, _), axis)| match *axis {
            WaistAxis::Actuated {
                min_deg,
                max_deg,
                max_rate_deg_s,
                max_torque_n_m,
            } => Some(Servo {
                name: format!("waist_{name}"),
                joint: format!("waist_{name}"),
                stiffness: f64::from(model.steering_stiffness_n_m_rad),
                damping: f64::from(model.steering_damping_n_m_s_rad),
                range: [min_deg.to_radians(), max_deg.to_radians()],
                max_torque_n_m,
                max_rate_rad_s: max_rate_deg_s.to_radians(),
            }),
            WaistAxis::Locked | WaistAxis::Free { .. } => None,
        })
        .collect()
}

fn cylinder(world: &World<'_>, id: CylinderId) -> Cylinder {
    let c = &world.cylinders[id.index()];
    let spec = *c.spec();
    let length = c.state().length_m;
    let name = cylinder_name(id);
    Cylinder {
        id,
        base_site: format!("{name}_base"),
        rod_site: format!("{name}_rod"),
        hinge: swing_joint(id),
        assembled_length_m: length,
        stroke_m: (spec.min_length_m, spec.max_length_m),
        stiffness_n_m: spec.oil_stiffness_n_m(length),
        stiffness_at_ends_n_m: (
            spec.oil_stiffness_n_m(spec.min_length_m),
            spec.oil_stiffness_n_m(spec.max_length_m),
        ),
        spec,
    }
}
