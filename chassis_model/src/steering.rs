//! Articulated steering geometry and the paper's quasi-static rollover analysis (section 3).
//!
//! With the waist turned by γ, each frame rolls without side-slip about one instantaneous centre
//! O: the meeting point of the lines through each frame's axle perpendicular to that frame. For
//! a front axle L_f ahead of the waist and a rear axle L_r behind it, the front axle runs on
//! R_front = (L_f·cos γ + L_r)/sin γ and the rear on R_rear = (L_r·cos γ + L_f)/sin γ.

use crate::kinematics::{Configuration, Kinematics, Pose};
use crate::model::{Chassis, CylinderId, LegKind, Side, Tyre};
use crate::stability::{
    EdgeStability, edge_stability, effective_force, min_polygon_stability, support_polygon,
};
use nalgebra::{Point2, Point3, Vector3};

/// Radius of the front axle's path.
pub fn front_turn_radius(l_front: f64, l_rear: f64, articulation_rad: f64) -> f64 {
    (l_front * articulation_rad.cos() + l_rear) / articulation_rad.sin()
}

/// Radius of the rear axle's path.
pub fn rear_turn_radius(l_front: f64, l_rear: f64, articulation_rad: f64) -> f64 {
    (l_rear * articulation_rad.cos() + l_front) / articulation_rad.sin()
}

/// The instantaneous centre of the turn in the rear frame's (x, y), waist at the origin. `None`
/// when the machine runs straight.
pub fn turn_centre(l_front: f64, l_rear: f64, articulation_rad: f64) -> Option<Point2<f64>> {
    if articulation_rad.abs() < 1e-9 {
        return None;
    }
    let t = front_turn_radius(l_front, l_rear, articulation_rad);
    let (s, c) = articulation_rad.sin_cos();
    Some(Point2::new(l_front * c - t * s, l_front * s + t * c))
}

/// The steering geometry of the machine at a pose: axle distances from the waist.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AxleDistances {
    /// Waist to the midpoint of the bogie hinges, along the front frame.
    pub front_m: f64,
    /// Waist to the rear wheel centres, along the rear frame.
    pub rear_m: f64,
}

impl AxleDistances {
    /// Taken from the straight machine at the given pose: the bogies roll about their hinges, so
    /// a front frame on level ground turns as if its axle ran through them.
    pub fn of(chassis: &Chassis, pose: &Pose) -> Self {
        let mut straight = *pose;
        straight.articulation_rad = 0.0;
        straight.waist_pitch_rad = 0.0;
        straight.waist_roll_rad = 0.0;
        let k = Kinematics::new(chassis);
        let bogie = k.body_pose(
            crate::kinematics::BodyId::Leg(CylinderId::new(LegKind::Bogie, Side::Left)),
            &straight,
        );
        let c = k.configuration(&straight);
        Self {
            front_m: bogie.translation.x,
            rear_m: -c.wheel_centres[Tyre::ALL[4].index()].x,
        }
    }
}

/// Which way the machine turns relative to the slope.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TurnDirection {
    Uphill,
    Downhill,
}

/// The paper's side-slope case: the machine along the contour of a plane, uphill on one side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideSlope {
    pub slope_rad: f64,
    pub uphill: Side,
    pub gravity_m_s2: f64,
}

impl SideSlope {
    /// Gravity in the machine's frame standing on the slope (its z along the slope normal).
    pub fn gravity(&self) -> Vector3<f64> {
        let (s, c) = self.slope_rad.sin_cos();
        // Downhill is towards the side opposite the uphill one.
        Vector3::new(0.0, -self.uphill.sign() * s, -c) * self.gravity_m_s2
    }
}

/// One row of the static analysis.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StaticRow {
    pub articulation_deg: f64,
    pub turn: TurnDirection,
    /// R_front from the formula; `None` straight ahead.
    pub front_radius_m: Option<f64>,
    /// Distance from the turn centre to the whole machine's CM.
    pub cm_radius_m: Option<f64>,
    /// CM height above the ground plane.
    pub cm_height_m: f64,
    /// Static index about the paper's downhill tilt axis.
    pub index_paper_axis: f64,
    /// The least static index over the support polygon and its edge (tyre numbers).
    pub index_polygon_min: f64,
    pub polygon_min_edge: [u8; 2],
    /// The paper's level-ground bound v = sqrt(g·r·d/h), d and h about the paper's axis on level
    /// ground.
    pub v_level_paper_m_s: Option<f64>,
    /// Speed at which the index about the paper's axis reaches zero on the slope.
    pub v_slope_paper_axis_m_s: Option<f64>,
    /// Speed at which the least polygon index reaches zero on the slope.
    pub v_slope_polygon_m_s: Option<f64>,
}

/// Everything the quasi-static analysis needs at one articulation angle.
struct Stance {
    config: Configuration,
    contacts: [Point3<f64>; 6],
    hull: Vec<usize>,
    axles: AxleDistances,
    centre: Option<Point2<f64>>,
}

impl Stance {
    fn new(chassis: &Chassis, pose: &Pose) -> Self {
        let config = Kinematics::new(chassis).configuration(pose);
        let contacts = config.contacts(chassis.wheel_radius(), &Vector3::z());
        let hull = support_polygon(&contacts, &Vector3::z());
        let axles = AxleDistances::of(chassis, pose);
        let centre = turn_centre(axles.front_m, axles.rear_m, pose.articulation_rad);
        Self {
            config,
            contacts,
            hull,
            axles,
            centre,
        }
    }

    fn centroid(&self) -> Point3<f64> {
        Point3::from(self.contacts.iter().map(|p| p.coords).sum::<Vector3<f64>>() / 6.0)
    }

    /// Centripetal acceleration of the CM per unit v² (towards the turn centre, in the plane).
    fn accel_per_v2(&self) -> Option<Vector3<f64>> {
        let o = self.centre?;
        let cm = self.config.whole.cm();
        let to_centre = Vector3::new(o.x - cm.x, o.y - cm.y, 0.0);
        let r = to_centre.norm();
        Some(to_centre / (r * r))
    }

    fn paper_axis(
        &self,
        chassis: &Chassis,
        gravity: &Vector3<f64>,
        accel: &Vector3<f64>,
        downhill: Side,
    ) -> EdgeStability {
        let [a, b] = chassis
            .tilt_axis(downhill)
            .map(|t| self.contacts[t.index()]);
        let f = effective_force(self.config.whole.mass_kg, gravity, accel);
        edge_stability(&a, &b, &self.centroid(), &self.config.whole.cm(), &f)
    }

    fn polygon_min(
        &self,
        gravity: &Vector3<f64>,
        accel: &Vector3<f64>,
    ) -> Option<(usize, usize, EdgeStability)> {
        let f = effective_force(self.config.whole.mass_kg, gravity, accel);
        min_polygon_stability(&self.contacts, &self.hull, &self.config.whole.cm(), &f)
    }
}

/// The lowest speed in (0, v_max] at which `angle(v)` falls to zero, by bisection; `Some(0)` when
/// it is not positive at rest, `None` when it stays positive. It takes the tip angle γ, not
/// tan γ: a force that swings past the perpendicular (γ > 90°) makes tan γ negative without
/// tipping anything.
fn critical_speed(index: impl Fn(f64) -> f64) -> Option<f64> {
    const V_MAX: f64 = 100.0;
    if index(0.0) <= 0.0 {
        return Some(0.0);
    }
    // Scan first: the index need not be monotonic over the whole speed range.
    let n = 400;
    let mut lo = 0.0;
    let hi = (1..=n).map(|k| V_MAX * k as f64 / n as f64).find(|&v| {
        let tipped = index(v) <= 0.0;
        if !tipped {
            lo = v;
        }
        tipped
    })?;
    let (mut lo, mut hi) = (lo, hi);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if index(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    Some(0.5 * (lo + hi))
}

/// The paper's section 3 analysis for a chassis: static index on a side slope and the speed at
/// which a steady turn at each articulation angle tips the machine.
pub fn static_analysis(
    chassis: &Chassis,
    slope: &SideSlope,
    turn: TurnDirection,
    articulations_deg: &[f64],
) -> Vec<StaticRow> {
    let downhill = slope.uphill.opposite();
    let g_slope = slope.gravity();
    let g_level = Vector3::new(0.0, 0.0, -slope.gravity_m_s2);
    articulations_deg
        .iter()
        .map(|&deg| {
            // Turning uphill means the front frame swings towards the uphill side.
            let toward = match turn {
                TurnDirection::Uphill => slope.uphill,
                TurnDirection::Downhill => downhill,
            };
            let mut pose = Pose::nominal(chassis);
            pose.articulation_rad = toward.sign() * deg.to_radians();
            let stance = Stance::new(chassis, &pose);
            let zero = Vector3::zeros();
            let per_v2 = stance.accel_per_v2();
            let speed = |f: &dyn Fn(&Vector3<f64>) -> f64| {
                per_v2.and_then(|a| critical_speed(|v| f(&(a * v * v))))
            };
            let paper_static = stance.paper_axis(chassis, &g_slope, &zero, downhill);
            let (pa, pb, poly_static) =
                stance
                    .polygon_min(&g_slope, &zero)
                    .unwrap_or((0, 0, paper_static));
            let level = stance.paper_axis(chassis, &g_level, &zero, downhill);
            let cm_radius = stance.centre.map(|o| {
                let cm = stance.config.whole.cm();
                ((o.x - cm.x).powi(2) + (o.y - cm.y).powi(2)).sqrt()
            });
            let axles = stance.axles;
            StaticRow {
                articulation_deg: deg,
                turn,
                front_radius_m: (deg.abs() > 1e-9).then(|| {
                    front_turn_radius(axles.front_m, axles.rear_m, deg.to_radians().abs())
                }),
                cm_radius_m: cm_radius,
                cm_height_m: stance.config.whole.cm_m[2] - stance.contacts[0].z,
                index_paper_axis: paper_static.index,
                index_polygon_min: poly_static.index,
                polygon_min_edge: [Tyre::ALL[pa].number, Tyre::ALL[pb].number],
                v_level_paper_m_s: cm_radius.map(|r| {
                    (slope.gravity_m_s2 * r * level.d_m / level.h_m)
                        .max(0.0)
                        .sqrt()
                }),
                v_slope_paper_axis_m_s: speed(&|a| {
                    stance.paper_axis(chassis, &g_slope, a, downhill).angle_rad
                }),
                v_slope_polygon_m_s: speed(&|a| {
                    stance
                        .polygon_min(&g_slope, a)
                        .map_or(f64::NEG_INFINITY, |e| e.2.angle_rad)
                }),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turn_centre_is_at_both_radii() {
        let (lf, lr) = (0.7, 0.86);
        for deg in [5.0_f64, 15.0, 30.0, -25.0] {
            let g = deg.to_radians();
            let o = turn_centre(lf, lr, g).expect("turning");
            let rear_axle = Point2::new(-lr, 0.0);
            let front_axle = Point2::new(lf * g.cos(), lf * g.sin());
            assert!(((o - rear_axle).norm() - rear_turn_radius(lf, lr, g).abs()).abs() < 1e-12);
            assert!(((o - front_axle).norm() - front_turn_radius(lf, lr, g).abs()).abs() < 1e-12);
            // The rear axle line is x = −L_r.
            assert!((o.x + lr).abs() < 1e-12);
        }
        assert!(turn_centre(lf, lr, 0.0).is_none());
    }

    #[test]
    fn critical_speed_of_a_known_index() {
        // i(v) = 1 − (v/7)²: zero at 7.
        let v = critical_speed(|v| 1.0 - (v / 7.0).powi(2)).expect("crosses");
        assert!((v - 7.0).abs() < 1e-9);
        assert_eq!(critical_speed(|_| -1.0), Some(0.0));
        assert_eq!(critical_speed(|_| 1.0), None);
    }
}
