//! The machine standing still at one pose on level ground: which tyres touch, the support
//! polygon of those, the paper's index about its tilt axis with the energy stability margin,
//! and the least stable edge of the polygon. Everything in the rear frame's coordinates, the
//! ground the plane under the lowest tyre, normal +z.
//!
//! ```
//! use chassis_model::{Chassis, Pose, Side, standing};
//! let chassis = Chassis::default_asset().expect("the shipped chassis is valid");
//! let s = standing::analyse(&chassis, &Pose::nominal(&chassis), Side::Right);
//! assert_eq!(s.touching.len(), 6);
//! assert!(s.paper_axis.index > 0.0, "standing on level ground is stable");
//! ```

use crate::stability::{
    EdgeStability, edge_stability, energy_stability_margin, min_polygon_stability, support_polygon,
};
use crate::{Chassis, Configuration, GRAVITY_M_S2, Kinematics, Pose, Side, Tyre};
use nalgebra::{Point3, Vector3};

/// A tyre within this of the lowest contact counts as touching the ground, m.
pub const CONTACT_TOLERANCE_M: f64 = 1e-3;

/// The analysis of one standing pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Standing {
    pub configuration: Configuration,
    /// Tyre contacts in tyre order.
    pub contacts: [Point3<f64>; 6],
    /// The ground's height: the lowest contact's z.
    pub ground_z_m: f64,
    /// Indices (tyre order) of the tyres touching the ground.
    pub touching: Vec<usize>,
    /// Indices (tyre order) of the support polygon's corners, counter-clockwise from above.
    pub support_polygon: Vec<usize>,
    /// The paper's tilt axis for the downhill side: its two tyres.
    pub tilt_axis: [Tyre; 2],
    /// The index about the tilt axis, under the machine's weight.
    pub paper_axis: EdgeStability,
    /// The energy stability margin about the tilt axis, m.
    pub energy_margin_m: f64,
    /// The least stable edge of the support polygon: its tyres' indices and its stability.
    pub polygon_min: Option<(usize, usize, EdgeStability)>,
}

/// Analyse the machine at `pose`, its tilt axis on the `downhill` side, on level ground.
pub fn analyse(chassis: &Chassis, pose: &Pose, downhill: Side) -> Standing {
    analyse_under(chassis, pose, downhill, &(-GRAVITY_M_S2 * Vector3::z()))
}

/// [`analyse`] on a side slope: the ground is still the plane under the lowest tyre, the weight
/// tilted as the slope tilts it ([`crate::steering::SideSlope::gravity`]), the tilt axis on the
/// downhill side.
pub fn analyse_on_slope(
    chassis: &Chassis,
    pose: &Pose,
    slope: &crate::steering::SideSlope,
) -> Standing {
    analyse_under(chassis, pose, slope.uphill.opposite(), &slope.gravity())
}

/// [`analyse`] under the acceleration of gravity `gravity` in the rear frame's coordinates.
fn analyse_under(
    chassis: &Chassis,
    pose: &Pose,
    downhill: Side,
    gravity: &Vector3<f64>,
) -> Standing {
    let configuration = Kinematics::new(chassis).configuration(pose);
    let up = Vector3::z();
    let contacts = configuration.contacts(chassis.wheel_radius(), &up);
    let ground_z_m = contacts.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
    let touching: Vec<usize> = (0..6)
        .filter(|&i| contacts[i].z - ground_z_m < CONTACT_TOLERANCE_M)
        .collect();
    let on_ground: Vec<Point3<f64>> = touching.iter().map(|&i| contacts[i]).collect();
    let hull: Vec<usize> = support_polygon(&on_ground, &up)
        .into_iter()
        .map(|j| touching[j])
        .collect();
    let weight = gravity * configuration.whole.mass_kg;
    let cm = configuration.whole.cm();
    let centroid = Point3::from(
        hull.iter()
            .map(|&i| contacts[i].coords)
            .sum::<Vector3<f64>>()
            / hull.len().max(1) as f64,
    );
    let tilt_axis = chassis.tilt_axis(downhill);
    let [a, b] = tilt_axis.map(|t| contacts[t.index()]);
    let paper_axis = edge_stability(&a, &b, &centroid, &cm, &weight);
    let energy_margin_m = energy_stability_margin(&a, &b, &centroid, &cm, &weight);
    let polygon_min = min_polygon_stability(&contacts, &hull, &cm, &weight);
    Standing {
        configuration,
        contacts,
        ground_z_m,
        touching,
        support_polygon: hull,
        tilt_axis,
        paper_axis,
        energy_margin_m,
        polygon_min,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::steering::{SideSlope, TurnDirection, static_analysis};

    #[test]
    fn on_the_slope_the_index_is_the_static_analysis_one() {
        let chassis = Chassis::default_asset().expect("the shipped chassis");
        let slope = SideSlope {
            slope_rad: 30f64.to_radians(),
            uphill: Side::Left,
            gravity_m_s2: GRAVITY_M_S2,
        };
        let on_slope = analyse_on_slope(&chassis, &Pose::nominal(&chassis), &slope);
        let level = analyse(&chassis, &Pose::nominal(&chassis), Side::Right);
        let row = &static_analysis(&chassis, &slope, TurnDirection::Uphill, &[0.0])[0];
        assert!((on_slope.paper_axis.index - row.index_paper_axis).abs() < 1e-9);
        // The slope takes its angle off the tip angle: tan(γ_level − 30°).
        let expected = (level.paper_axis.angle_rad - slope.slope_rad).tan();
        assert!((on_slope.paper_axis.index - expected).abs() < 1e-9);
        assert_eq!(on_slope.touching, level.touching);
    }
}
