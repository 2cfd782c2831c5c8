//! Forward kinematics of every wheel chain by the product of exponentials (paper eqs. 1 and 3).
//!
//! All twists are written in the rear frame's coordinates at the zero configuration (waist
//! straight, every leg at swing angle zero: rear legs pointing straight back, front legs straight
//! forward, bogie bisectors along the front legs). The chains are
//!
//! ```text
//! rear frame ── rear leg (−y hinge) ── rear wheel
//! rear frame ── waist yaw (z) ── pitch (y) ── roll (x) ── front frame
//!                  ── front leg (+y hinge) ── bogie (+y hinge) ── bogie wheels
//! ```
//!
//! so a wheel centre is g(θ) = e^{ξ̂_yaw γ} e^{ξ̂_pitch} e^{ξ̂_roll} e^{ξ̂_leg θ₃} e^{ξ̂_bogie θ₅} g(0)
//! applied to the origin. The same functions give every body's pose, hence each CM.

use crate::model::{Chassis, CylinderId, FrameId, LegKind, Side, Tyre, WheelMount};
use crate::screw::{Twist, product_of_exponentials};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector2, Vector3};

/// The joint coordinates of the machine.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Pose {
    /// Steering (waist yaw): positive turns the front frame to the left.
    pub articulation_rad: f64,
    pub waist_pitch_rad: f64,
    pub waist_roll_rad: f64,
    /// Swing angles in [`CylinderId::ALL`] order.
    pub swing_rad: [f64; 6],
}

impl Pose {
    /// The chassis's assembly pose with the waist straight.
    pub fn nominal(chassis: &Chassis) -> Self {
        let p = &chassis.description().nominal_pose;
        let by_kind = |k: LegKind| match k {
            LegKind::Rear => p.rear_swing_deg,
            LegKind::Front => p.front_swing_deg,
            LegKind::Bogie => p.bogie_swing_deg,
        };
        Self {
            articulation_rad: 0.0,
            waist_pitch_rad: 0.0,
            waist_roll_rad: 0.0,
            swing_rad: CylinderId::ALL.map(|c| by_kind(c.kind).to_radians()),
        }
    }

    pub fn swing(&self, id: CylinderId) -> f64 {
        self.swing_rad[id.index()]
    }

    pub fn set_swing(&mut self, id: CylinderId, rad: f64) {
        self.swing_rad[id.index()] = rad;
    }
}

/// Every rigid body of the machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BodyId {
    RearFrame,
    FrontFrame,
    /// The leg swung by this cylinder (rear leg, front leg or bogie).
    Leg(CylinderId),
    Wheel(Tyre),
    /// Cylinder barrel, frame at the base B, x along B→C.
    Barrel(CylinderId),
    /// Cylinder rod, frame at the rod end C, x along B→C.
    Rod(CylinderId),
}

impl BodyId {
    /// All bodies in model order.
    pub fn all() -> Vec<BodyId> {
        let mut v = vec![BodyId::RearFrame, BodyId::FrontFrame];
        v.extend(CylinderId::ALL.map(BodyId::Leg));
        v.extend(Tyre::ALL.map(BodyId::Wheel));
        v.extend(CylinderId::ALL.map(BodyId::Barrel));
        v.extend(CylinderId::ALL.map(BodyId::Rod));
        v
    }

    /// The bodies of the physics model, in model order: frames, legs and wheels. A cylinder
    /// is a force element between its pins; its barrel and rod are drawn, and their masses
    /// carried by the bodies they are pinned to.
    pub fn rigid() -> Vec<BodyId> {
        let mut v = vec![BodyId::RearFrame, BodyId::FrontFrame];
        v.extend(CylinderId::ALL.map(BodyId::Leg));
        v.extend(Tyre::ALL.map(BodyId::Wheel));
        v
    }

    pub fn frame(self) -> FrameId {
        match self {
            BodyId::RearFrame => FrameId::Rear,
            BodyId::FrontFrame => FrameId::Front,
            BodyId::Leg(c) | BodyId::Barrel(c) | BodyId::Rod(c) => c.frame(),
            BodyId::Wheel(t) => t.frame(),
        }
    }

    pub fn name(self) -> String {
        match self {
            BodyId::RearFrame => "rear_frame".into(),
            BodyId::FrontFrame => "front_frame".into(),
            BodyId::Leg(c) => format!("leg_{}", c.name()),
            BodyId::Wheel(t) => t.name().into(),
            BodyId::Barrel(c) => format!("barrel_{}", c.name()),
            BodyId::Rod(c) => format!("rod_{}", c.name()),
        }
    }
}

/// A point of a leg's [x, z] plane on the given side, as a 3D point.
fn in_plane(p: Vector2<f64>, y: f64) -> Point3<f64> {
    Point3::new(p.x, y, p.y)
}

/// The twists and zero-configuration placements of the machine.
#[derive(Debug, Clone)]
pub struct Kinematics<'a> {
    chassis: &'a Chassis,
}

impl<'a> Kinematics<'a> {
    pub fn new(chassis: &'a Chassis) -> Self {
        Self { chassis }
    }

    fn leg_y(&self, side: Side) -> f64 {
        side.sign() * self.chassis.description().geometry.leg_plane_half_width_m
    }

    fn waist_joints(&self, pose: &Pose) -> [(Twist, f64); 3] {
        let o = Point3::origin();
        [
            (Twist::revolute(Vector3::z(), o), pose.articulation_rad),
            (Twist::revolute(Vector3::y(), o), pose.waist_pitch_rad),
            (Twist::revolute(Vector3::x(), o), pose.waist_roll_rad),
        ]
    }

    /// The hinge of a leg in the rear frame's coordinates at the zero configuration.
    pub fn hinge_at_zero(&self, id: CylinderId) -> Point3<f64> {
        let d = self.chassis.description();
        let y = self.leg_y(id.side);
        match id.kind {
            LegKind::Rear => in_plane(Vector2::from(d.geometry.rear_pivot_m), y),
            LegKind::Front => in_plane(self.chassis.mechanism(LegKind::Front).pivot, y),
            LegKind::Bogie => {
                let front = self.chassis.mechanism(LegKind::Front).pivot;
                in_plane(front + Vector2::new(d.front_leg.length_m, 0.0), y)
            }
        }
    }

    /// The hinge axis of a leg: a positive swing turns the leg down.
    pub fn hinge_axis(id: CylinderId) -> Vector3<f64> {
        match id.kind {
            LegKind::Rear => -Vector3::y(),
            LegKind::Front | LegKind::Bogie => Vector3::y(),
        }
    }

    /// The joints from the rear frame out to (and including) a leg's own hinge.
    fn leg_chain(&self, id: CylinderId, pose: &Pose) -> Vec<(Twist, f64)> {
        let hinge = |c: CylinderId| {
            (
                Twist::revolute(Self::hinge_axis(c), self.hinge_at_zero(c)),
                pose.swing(c),
            )
        };
        match id.kind {
            LegKind::Rear => vec![hinge(id)],
            LegKind::Front => {
                let mut v = self.waist_joints(pose).to_vec();
                v.push(hinge(id));
                v
            }
            LegKind::Bogie => {
                let mut v = self.leg_chain(CylinderId::new(LegKind::Front, id.side), pose);
                v.push(hinge(id));
                v
            }
        }
    }

    /// The leg that carries a wheel.
    pub fn wheel_carrier(tyre: Tyre) -> CylinderId {
        let kind = match tyre.mount {
            WheelMount::RearLeg => LegKind::Rear,
            WheelMount::BogieFront | WheelMount::BogieRear => LegKind::Bogie,
        };
        CylinderId::new(kind, tyre.side)
    }

    /// A wheel centre relative to its carrier's hinge, at the zero configuration.
    pub fn wheel_offset_at_zero(&self, tyre: Tyre) -> Vector3<f64> {
        let d = self.chassis.description();
        let lateral =
            tyre.side.sign() * (self.chassis.half_track() - d.geometry.leg_plane_half_width_m);
        match tyre.mount {
            WheelMount::RearLeg => Vector3::new(-d.rear_leg.length_m, lateral, 0.0),
            WheelMount::BogieFront | WheelMount::BogieRear => {
                let half = 0.5 * d.bogie.arm_angle_deg.to_radians();
                let l3 = d.bogie.arm_length_m;
                // At zero the bisector points along +x; the forward arm is turned towards +z.
                let up = if tyre.mount == WheelMount::BogieFront {
                    1.0
                } else {
                    -1.0
                };
                Vector3::new(l3 * half.cos(), lateral, up * l3 * half.sin())
            }
        }
    }

    /// Pose of a body in the rear frame's coordinates (paper eq. 1 for each chain).
    pub fn body_pose(&self, body: BodyId, pose: &Pose) -> Isometry3<f64> {
        match body {
            BodyId::RearFrame => Isometry3::identity(),
            BodyId::FrontFrame => {
                product_of_exponentials(&self.waist_joints(pose), &Isometry3::identity())
            }
            BodyId::Leg(id) => {
                let g0 = Isometry3::from(self.hinge_at_zero(id).coords);
                product_of_exponentials(&self.leg_chain(id, pose), &g0)
            }
            BodyId::Wheel(tyre) => {
                let carrier = Self::wheel_carrier(tyre);
                let g0 = Isometry3::from(
                    self.hinge_at_zero(carrier).coords + self.wheel_offset_at_zero(tyre),
                );
                product_of_exponentials(&self.leg_chain(carrier, pose), &g0)
            }
            BodyId::Barrel(id) | BodyId::Rod(id) => self.cylinder_pose(body, id, pose),
        }
    }

    /// The body a leg is hinged to, which also carries the base of the leg's cylinder: a frame,
    /// or the front leg for a bogie.
    pub fn cylinder_parent(id: CylinderId) -> BodyId {
        match id.kind {
            LegKind::Rear => BodyId::RearFrame,
            LegKind::Front => BodyId::FrontFrame,
            LegKind::Bogie => BodyId::Leg(CylinderId::new(LegKind::Front, id.side)),
        }
    }

    /// The cylinder's base B and rod end C, in the rear frame's coordinates.
    pub fn cylinder_ends(&self, id: CylinderId, pose: &Pose) -> (Point3<f64>, Point3<f64>) {
        let m = self.chassis.mechanism(id.kind);
        let parent = self.body_pose(Self::cylinder_parent(id), pose);
        let leg = self.body_pose(BodyId::Leg(id), pose);
        // A frame's origin is W, on the centre plane; a leg's origin is its hinge, in the leg plane.
        let base_y = match id.kind {
            LegKind::Rear | LegKind::Front => self.leg_y(id.side),
            LegKind::Bogie => 0.0,
        };
        let base = parent * Point3::new(m.base.x, base_y, m.base.y);
        let rod_end = leg * Point3::new(m.rod_end_at_zero.x, 0.0, m.rod_end_at_zero.y);
        (base, rod_end)
    }

    fn cylinder_pose(&self, body: BodyId, id: CylinderId, pose: &Pose) -> Isometry3<f64> {
        let (b, c) = self.cylinder_ends(id, pose);
        let axis = c - b;
        let rot = UnitQuaternion::rotation_between(&Vector3::x(), &axis)
            .unwrap_or_else(UnitQuaternion::identity);
        let origin = if matches!(body, BodyId::Barrel(_)) {
            b
        } else {
            c
        };
        Isometry3::from_parts(Translation3::from(origin.coords), rot)
    }

    /// The cylinder length for a pose (|BC| in 3D; equals the planar mechanism's length).
    pub fn cylinder_length(&self, id: CylinderId, pose: &Pose) -> f64 {
        let (b, c) = self.cylinder_ends(id, pose);
        (c - b).norm()
    }

    /// Centre of mass of a body in its own frame.
    pub fn body_cm_local(&self, body: BodyId) -> (f64, Point3<f64>) {
        let d = self.chassis.description();
        let h = &d.hydraulics;
        let p = |cm: [f64; 3]| Point3::from(cm);
        match body {
            BodyId::RearFrame => (d.rear_frame.inertial.mass_kg, p(d.rear_frame.inertial.cm_m)),
            BodyId::FrontFrame => (
                d.front_frame.inertial.mass_kg,
                p(d.front_frame.inertial.cm_m),
            ),
            BodyId::Leg(id) => {
                let inertial = match id.kind {
                    LegKind::Rear => &d.rear_leg.inertial,
                    LegKind::Front => &d.front_leg.inertial,
                    LegKind::Bogie => &d.bogie.inertial,
                };
                // CMs are written for the left side; the right side is its mirror image.
                let mut cm = p(inertial.cm_m);
                cm.y *= id.side.sign();
                (inertial.mass_kg, cm)
            }
            BodyId::Wheel(_) => (d.wheel.mass_kg, Point3::origin()),
            // A barrel's CM sits half a retracted length from its base, a rod's half a retracted
            // length from its end (the rod is about as long as the barrel).
            BodyId::Barrel(id) => {
                let (lo, _) = self.chassis.mechanism(id.kind).stroke_limits();
                (h.barrel_mass_kg, Point3::new(0.5 * lo, 0.0, 0.0))
            }
            BodyId::Rod(id) => {
                let (lo, _) = self.chassis.mechanism(id.kind).stroke_limits();
                (h.rod_mass_kg, Point3::new(-0.5 * lo, 0.0, 0.0))
            }
        }
    }
}

/// A mass and where its centre is.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MassPoint {
    pub mass_kg: f64,
    pub cm_m: [f64; 3],
}

impl MassPoint {
    pub fn cm(&self) -> Point3<f64> {
        Point3::from(self.cm_m)
    }
}

/// The machine placed by the kinematics at one pose, in the rear frame's coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Configuration {
    /// Every body's pose, in [`BodyId::all`] order.
    pub bodies: Vec<(BodyId, Isometry3<f64>)>,
    /// Wheel centres in tyre order.
    pub wheel_centres: [Point3<f64>; 6],
    pub whole: MassPoint,
    /// Everything the front frame carries: frame, front legs, bogies, their wheels and cylinders.
    pub front: MassPoint,
    /// The rear frame with its legs, wheels and cylinders.
    pub rear: MassPoint,
    /// Cylinder lengths in [`CylinderId::ALL`] order.
    pub cylinder_length_m: [f64; 6],
}

impl Kinematics<'_> {
    /// Place every body for a pose and sum the mass distribution.
    pub fn configuration(&self, pose: &Pose) -> Configuration {
        let bodies: Vec<_> = BodyId::all()
            .into_iter()
            .map(|b| (b, self.body_pose(b, pose)))
            .collect();
        let mut sums = [(0.0, Vector3::zeros()); 2];
        for (body, g) in &bodies {
            let (m, cm) = self.body_cm_local(*body);
            let slot = usize::from(body.frame() == FrameId::Rear);
            sums[slot].0 += m;
            sums[slot].1 += m * (g * cm).coords;
        }
        let point = |m: f64, s: Vector3<f64>| MassPoint {
            mass_kg: m,
            cm_m: (s / m).into(),
        };
        let wheel_centres = Tyre::ALL.map(|t| {
            bodies
                .iter()
                .find(|(b, _)| *b == BodyId::Wheel(t))
                .map(|(_, g)| g * Point3::origin())
                .unwrap_or_else(Point3::origin)
        });
        Configuration {
            wheel_centres,
            front: point(sums[0].0, sums[0].1),
            rear: point(sums[1].0, sums[1].1),
            whole: point(sums[0].0 + sums[1].0, sums[0].1 + sums[1].1),
            cylinder_length_m: CylinderId::ALL.map(|c| self.cylinder_length(c, pose)),
            bodies,
        }
    }
}

impl Configuration {
    pub fn body(&self, id: BodyId) -> Isometry3<f64> {
        self.bodies
            .iter()
            .find(|(b, _)| *b == id)
            .map(|(_, g)| *g)
            .unwrap_or_else(Isometry3::identity)
    }

    /// Tyre contact points on a ground of unit normal `normal`: a round tyre touches the ground
    /// one radius from its centre against the normal.
    pub fn contacts(&self, radius_m: f64, normal: &Vector3<f64>) -> [Point3<f64>; 6] {
        self.wheel_centres.map(|c| c - radius_m * normal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    fn chassis() -> Chassis {
        Chassis::default_asset().expect("shipped chassis is valid")
    }

    /// A pose away from the nominal one, different on each side.
    fn odd_pose() -> Pose {
        Pose {
            articulation_rad: 0.0,
            waist_pitch_rad: 0.0,
            waist_roll_rad: 0.0,
            swing_rad: [40.0, 61.0, 30.0, 47.0, 39.0, 51.0].map(f64::to_radians),
        }
    }

    /// Front-frame points by plane trigonometry: leg hinge, then bogie, then the wheel arms.
    fn front_wheel_by_trig(c: &Chassis, side: Side, forward: bool, pose: &Pose) -> Point3<f64> {
        let d = c.description();
        let t3 = pose.swing(CylinderId::new(LegKind::Front, side));
        let t5 = pose.swing(CylinderId::new(LegKind::Bogie, side));
        let (b, zf) = (
            d.geometry.waist_to_front_pivot_m,
            d.geometry.front_pivot_z_m,
        );
        let (l2, l3) = (d.front_leg.length_m, d.bogie.arm_length_m);
        let hx = b + l2 * t3.cos();
        let hz = zf - l2 * t3.sin();
        let bisector = -(t3 + t5);
        let half = 0.5 * d.bogie.arm_angle_deg.to_radians();
        let arm = if forward {
            bisector + half
        } else {
            bisector - half
        };
        let local = Vector3::new(
            hx + l3 * arm.cos(),
            side.sign() * c.half_track(),
            hz + l3 * arm.sin(),
        );
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), pose.articulation_rad)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), pose.waist_pitch_rad)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), pose.waist_roll_rad);
        Point3::from(r * local)
    }

    fn rear_wheel_by_trig(c: &Chassis, side: Side, pose: &Pose) -> Point3<f64> {
        let d = c.description();
        let t1 = pose.swing(CylinderId::new(LegKind::Rear, side));
        let [x, z] = d.geometry.rear_pivot_m;
        let l1 = d.rear_leg.length_m;
        Point3::new(
            x - l1 * t1.cos(),
            side.sign() * c.half_track(),
            z - l1 * t1.sin(),
        )
    }

    fn check_against_trig(c: &Chassis, pose: &Pose) {
        let config = Kinematics::new(c).configuration(pose);
        for t in Tyre::ALL {
            let expected = match t.mount {
                WheelMount::RearLeg => rear_wheel_by_trig(c, t.side, pose),
                WheelMount::BogieFront => front_wheel_by_trig(c, t.side, true, pose),
                WheelMount::BogieRear => front_wheel_by_trig(c, t.side, false, pose),
            };
            let got = config.wheel_centres[t.index()];
            assert!(
                (got - expected).norm() < 1e-12,
                "{}: {got} vs {expected}",
                t.name()
            );
        }
    }

    #[test]
    fn every_wheel_chain_matches_plane_trigonometry() {
        let c = chassis();
        check_against_trig(&c, &Pose::nominal(&c));
        check_against_trig(&c, &odd_pose());
        let mut turned = odd_pose();
        turned.articulation_rad = 0.4;
        turned.waist_pitch_rad = -0.1;
        turned.waist_roll_rad = 0.2;
        check_against_trig(&c, &turned);
    }

    #[test]
    fn nominal_pose_stands_level_on_six_wheels() {
        let c = chassis();
        let config = Kinematics::new(&c).configuration(&Pose::nominal(&c));
        let z: Vec<f64> = config.wheel_centres.iter().map(|p| p.z).collect();
        let spread =
            z.iter().cloned().fold(f64::MIN, f64::max) - z.iter().cloned().fold(f64::MAX, f64::min);
        assert!(spread < 1e-4, "wheel centre heights {z:?}");
        // Left and right are mirror images.
        for (l, r) in [(0, 1), (2, 3), (4, 5)] {
            let (a, b) = (config.wheel_centres[l], config.wheel_centres[r]);
            assert!((a.x - b.x).abs() < 1e-12 && (a.y + b.y).abs() < 1e-12);
        }
        assert!(config.whole.cm_m[1].abs() < 1e-12);
        assert!((config.whole.mass_kg - 960.0).abs() < 1e-9);
    }

    #[test]
    fn cylinder_length_in_3d_is_the_mechanism_length() {
        let c = chassis();
        let k = Kinematics::new(&c);
        let mut pose = odd_pose();
        pose.articulation_rad = -0.3;
        pose.waist_roll_rad = 0.15;
        for id in CylinderId::ALL {
            let planar = c.mechanism(id.kind).length(pose.swing(id));
            assert!(
                (k.cylinder_length(id, &pose) - planar).abs() < 1e-12,
                "{}",
                id.name()
            );
        }
    }

    #[test]
    fn cm_of_the_whole_is_the_mass_weighted_frames() {
        let c = chassis();
        let config = Kinematics::new(&c).configuration(&odd_pose());
        let (f, r, w) = (config.front, config.rear, config.whole);
        let combined =
            (f.cm().coords * f.mass_kg + r.cm().coords * r.mass_kg) / (f.mass_kg + r.mass_kg);
        assert!((combined - w.cm().coords).norm() < 1e-12);
    }
}
