//! Stability measures as pure functions (the paper's index, the force-angle measure, the energy
//! stability margin, the load transfer ratio, the support polygon).
//!
//! For a tilt axis through contacts P and Q and the centre of mass c, the effective force is
//! f = m·(g − a_c): gravity minus the CM's acceleration (d'Alembert). Looking along the axis, let
//! r be the perpendicular from the axis to c. Split r into h, its part against f, and d, its part
//! across f towards the inside of the support polygon. The paper's index is i = tan γ = d/h
//! (γ between the line of action of f through c and the perpendicular from the axis): positive
//! when f passes inside the axis, zero at tip-over, negative past it. γ is the angle of the
//! force-angle stability measure (Papadopoulos and Rey 1996) for that edge.

use crate::model::Side;
use nalgebra::{Point3, Vector3};

/// The effective force on the CM: f = m·(g − a).
pub fn effective_force(
    mass_kg: f64,
    gravity: &Vector3<f64>,
    cm_accel: &Vector3<f64>,
) -> Vector3<f64> {
    mass_kg * (gravity - cm_accel)
}

/// Stability about one tilt axis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct EdgeStability {
    /// The paper's i = tan γ = d/h.
    pub index: f64,
    /// γ = atan2(d, h), in (−π, π].
    pub angle_rad: f64,
    /// Distance of the force line from the axis, across the force, positive inside.
    pub d_m: f64,
    /// Height of the CM above the axis, against the force.
    pub h_m: f64,
    /// The force-angle measure β = γ · |r| · |f⊥| (N·m), Papadopoulos and Rey's weighting.
    pub force_angle_n_m: f64,
}

impl EdgeStability {
    /// Whether the index measures a margin against tipping about this axis: the CM stands above
    /// it (h > 0, |γ| < 90°). Once the force line through the CM passes below the axis, i = d/h
    /// has left the tangent's branch: it runs through ±∞ as h crosses zero, and a CM inside and
    /// below the axis (a machine lifted off this edge and tipping about the opposite one) reads
    /// as a large negative index that says nothing about this axis.
    pub fn measures_tipping(&self) -> bool {
        self.h_m > 0.0
    }
}

/// Stability about the axis through `p` and `q`. `inside` is any point on the support polygon's
/// side of the axis (its centroid, for instance): it says which way is "inside".
pub fn edge_stability(
    p: &Point3<f64>,
    q: &Point3<f64>,
    inside: &Point3<f64>,
    cm: &Point3<f64>,
    force: &Vector3<f64>,
) -> EdgeStability {
    let u = (q - p).normalize();
    let perp = |v: Vector3<f64>| v - u * u.dot(&v);
    let r = perp(cm - p);
    let f_perp = perp(*force);
    let f_norm = f_perp.norm();
    let w = perp(inside - p);
    if f_norm < 1e-12 {
        // A force along the axis neither tips nor holds: call it neutral-stable.
        return EdgeStability {
            index: f64::INFINITY,
            angle_rad: std::f64::consts::FRAC_PI_2,
            d_m: r.norm(),
            h_m: 0.0,
            force_angle_n_m: 0.0,
        };
    }
    let down = f_perp / f_norm;
    // "Inside" across the force: the inward direction with its component along f removed.
    let across = w - down * down.dot(&w);
    let across = if across.norm() > 1e-12 {
        across.normalize()
    } else {
        // The inside point lies on the force line through the axis; any perpendicular will do.
        u.cross(&down)
    };
    let h = -r.dot(&down);
    let d = r.dot(&across);
    let angle = d.atan2(h);
    EdgeStability {
        index: d / h,
        angle_rad: angle,
        d_m: d,
        h_m: h,
        force_angle_n_m: angle * r.norm() * f_norm,
    }
}

/// The normalised energy stability margin about an axis: how far the CM must rise (under
/// gravity, turning about the axis) before it passes over it. Negative, with the height it has
/// already fallen past the top, when the CM is beyond the axis.
pub fn energy_stability_margin(
    p: &Point3<f64>,
    q: &Point3<f64>,
    inside: &Point3<f64>,
    cm: &Point3<f64>,
    gravity: &Vector3<f64>,
) -> f64 {
    let u = (q - p).normalize();
    let up = -gravity.normalize();
    let r = {
        let v = cm - p;
        v - u * u.dot(&v)
    };
    let up_perp = up - u * u.dot(&up);
    let top = r.norm() * up_perp.norm();
    let margin = top - r.dot(&up);
    let side = edge_stability(p, q, inside, cm, &(-up)).d_m;
    if side >= 0.0 { margin } else { -margin }
}

/// The load transfer ratio (ΣFz_right − ΣFz_left) / ΣFz. `None` when nothing carries load.
pub fn load_transfer_ratio(loads_n: &[f64], sides: &[Side]) -> Option<f64> {
    let (mut right, mut left) = (0.0, 0.0);
    for (f, s) in loads_n.iter().zip(sides) {
        match s {
            Side::Right => right += f,
            Side::Left => left += f,
        }
    }
    let total = right + left;
    (total > 0.0).then(|| (right - left) / total)
}

/// An orthonormal pair spanning the plane normal to `n`.
fn plane_basis(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let n = n.normalize();
    let helper = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = (helper - n * n.dot(&helper)).normalize();
    (e1, n.cross(&e1))
}

/// The support polygon: indices of the points on the convex hull of their projection onto the
/// plane normal to `normal`, counter-clockwise seen from the side `normal` points to.
/// Collinear points on an edge are left out.
pub fn support_polygon(points: &[Point3<f64>], normal: &Vector3<f64>) -> Vec<usize> {
    let (e1, e2) = plane_basis(normal);
    let mut idx: Vec<usize> = (0..points.len()).collect();
    let xy: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p.coords.dot(&e1), p.coords.dot(&e2)))
        .collect();
    idx.sort_by(|&a, &b| {
        xy[a]
            .partial_cmp(&xy[b])
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let cross = |o: usize, a: usize, b: usize| {
        (xy[a].0 - xy[o].0) * (xy[b].1 - xy[o].1) - (xy[a].1 - xy[o].1) * (xy[b].0 - xy[o].0)
    };
    // Andrew's monotone chain.
    let mut hull: Vec<usize> = Vec::with_capacity(2 * idx.len());
    for pass in 0..2 {
        let start = hull.len();
        let order: Vec<usize> = if pass == 0 {
            idx.clone()
        } else {
            idx.iter().rev().copied().collect()
        };
        for i in order {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], i) <= 1e-12
            {
                hull.pop();
            }
            hull.push(i);
        }
        hull.pop();
    }
    hull
}

/// Stability about every edge of a support polygon (as from [`support_polygon`]), in edge order:
/// `(from, to, stability)` for the edge from vertex `from` to vertex `to`.
pub fn polygon_stability(
    points: &[Point3<f64>],
    hull: &[usize],
    cm: &Point3<f64>,
    force: &Vector3<f64>,
) -> Vec<(usize, usize, EdgeStability)> {
    if hull.len() < 2 {
        return Vec::new();
    }
    let centroid = Point3::from(
        hull.iter().map(|&i| points[i].coords).sum::<Vector3<f64>>() / hull.len() as f64,
    );
    (0..hull.len())
        .map(|k| {
            let (a, b) = (hull[k], hull[(k + 1) % hull.len()]);
            (
                a,
                b,
                edge_stability(&points[a], &points[b], &centroid, cm, force),
            )
        })
        .collect()
}

/// The least stable edge of a support polygon.
pub fn min_polygon_stability(
    points: &[Point3<f64>],
    hull: &[usize],
    cm: &Point3<f64>,
    force: &Vector3<f64>,
) -> Option<(usize, usize, EdgeStability)> {
    polygon_stability(points, hull, cm, force)
        .into_iter()
        .min_by(|a, b| a.2.angle_rad.total_cmp(&b.2.angle_rad))
}

/// The table angle at which a rigid machine tips about an axis when the table tilts about that
/// axis: tan φ = d/h with gravity normal to the table.
pub fn tilt_table_angle(
    p: &Point3<f64>,
    q: &Point3<f64>,
    inside: &Point3<f64>,
    cm: &Point3<f64>,
    table_normal: &Vector3<f64>,
) -> f64 {
    edge_stability(p, q, inside, cm, &(-table_normal)).angle_rad
}

/// The table angle at which a rigid machine tips when the table (normal `table_normal` when
/// level) turns about `tilt_axis` by the right-hand rule: the least angle at which gravity's
/// line through the CM leaves the support polygon of `points`. For a table turning about one
/// polygon edge this is `tilt_table_angle` of that edge; it also covers an articulated machine,
/// whose critical edge is not parallel to the table's axis. Searched up to 80° (near 90°
/// gravity lies in the table and the edge angles stop meaning tipping); `None` if the machine
/// still stands there.
pub fn tilt_table_tip_angle(
    points: &[Point3<f64>],
    cm: &Point3<f64>,
    table_normal: &Vector3<f64>,
    tilt_axis: &Vector3<f64>,
) -> Option<f64> {
    let hull = support_polygon(points, table_normal);
    if hull.len() < 3 {
        return None;
    }
    let axis = nalgebra::Unit::new_normalize(*tilt_axis);
    // Gravity in the table's frame: the table turns by φ, so gravity turns by −φ relative to it.
    let least = |phi: f64| {
        let g = nalgebra::Rotation3::from_axis_angle(&axis, -phi) * (-table_normal);
        min_polygon_stability(points, &hull, cm, &g).map_or(f64::NEG_INFINITY, |(_, _, e)| e.index)
    };
    let (mut lo, mut hi) = (0.0, 80f64.to_radians());
    if least(lo) <= 0.0 {
        return Some(0.0);
    }
    if least(hi) > 0.0 {
        return None;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if least(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    /// A box-shaped machine: contacts at (±l, ±a, 0), CM at height h.
    fn rectangle(a: f64, l: f64) -> Vec<Point3<f64>> {
        vec![
            Point3::new(l, a, 0.0),
            Point3::new(l, -a, 0.0),
            Point3::new(-l, a, 0.0),
            Point3::new(-l, -a, 0.0),
        ]
    }

    /// The paper's index about an edge the machine has been lifted off: as the machine tips
    /// about the opposite edge, the CM passes level with this one and d/h runs through ±∞.
    #[test]
    fn the_index_stops_measuring_tipping_once_the_cm_passes_below_the_axis() {
        let (p, q) = (Point3::new(-0.8, 0.0, 0.0), Point3::new(0.8, 0.0, 0.0));
        let inside = Point3::new(0.0, 1.0, 0.0);
        let f = Vector3::new(0.0, 0.0, -960.0 * G);
        let at = |z: f64| edge_stability(&p, &q, &inside, &Point3::new(0.0, 0.5, z), &f);
        let above = at(0.01);
        assert!(above.measures_tipping() && (above.index - 50.0).abs() < 1e-9);
        let below = at(-0.01);
        assert!(!below.measures_tipping());
        assert!((below.index + 50.0).abs() < 1e-9, "{}", below.index);
        // The angle stays continuous through the singularity: just past 90°, inside.
        assert!(below.angle_rad > std::f64::consts::FRAC_PI_2 && below.angle_rad < 1.6);
    }

    #[test]
    fn level_ground_index_is_a_over_h() {
        let (a, h) = (0.513, 0.6);
        let pts = rectangle(a, 0.8);
        let cm = Point3::new(0.0, 0.0, h);
        let f = Vector3::new(0.0, 0.0, -960.0 * G);
        let e = edge_stability(&pts[3], &pts[1], &Point3::origin(), &cm, &f);
        assert!((e.index - a / h).abs() < 1e-12);
        assert!((e.d_m - a).abs() < 1e-12 && (e.h_m - h).abs() < 1e-12);
        // The same from the other end of the axis.
        let e2 = edge_stability(&pts[1], &pts[3], &Point3::origin(), &cm, &f);
        assert!((e2.index - a / h).abs() < 1e-12);
    }

    #[test]
    fn tilted_plane_index_is_tan_of_the_difference() {
        let (a, h) = (0.513, 0.6);
        let pts = rectangle(a, 0.8);
        let cm = Point3::new(0.0, 0.0, h);
        for deg in [0.0_f64, 10.0, 30.0, 40.0, 45.0] {
            let phi = deg.to_radians();
            // Plane rises to the left: gravity has a component towards −y (the right side).
            let g = Vector3::new(0.0, -phi.sin(), -phi.cos()) * G;
            let e = edge_stability(&pts[3], &pts[1], &Point3::origin(), &cm, &(960.0 * g));
            let expected = ((a / h).atan() - phi).tan();
            assert!(
                (e.index - expected).abs() < 1e-12,
                "{deg}: {} vs {expected}",
                e.index
            );
        }
    }

    #[test]
    fn lateral_acceleration_tips_at_a_over_h() {
        let (a, h) = (0.513, 0.6);
        let pts = rectangle(a, 0.8);
        let cm = Point3::new(0.0, 0.0, h);
        let gravity = Vector3::new(0.0, 0.0, -G);
        // Turning left: the CM accelerates towards +y, the effective force leans right.
        let critical = Vector3::new(0.0, G * a / h, 0.0);
        let f = effective_force(960.0, &gravity, &critical);
        let e = edge_stability(&pts[3], &pts[1], &Point3::origin(), &cm, &f);
        assert!(e.index.abs() < 1e-12);
        let beyond = effective_force(960.0, &gravity, &(critical * 1.1));
        assert!(edge_stability(&pts[3], &pts[1], &Point3::origin(), &cm, &beyond).index < 0.0);
    }

    #[test]
    fn load_transfer_ratio_is_plus_minus_one_when_one_side_carries_all() {
        let sides = [Side::Left, Side::Right, Side::Left, Side::Right];
        assert_eq!(
            load_transfer_ratio(&[0.0, 5.0, 0.0, 7.0], &sides),
            Some(1.0)
        );
        assert_eq!(
            load_transfer_ratio(&[3.0, 0.0, 1.0, 0.0], &sides),
            Some(-1.0)
        );
        assert_eq!(
            load_transfer_ratio(&[2.0, 2.0, 1.0, 1.0], &sides),
            Some(0.0)
        );
        assert_eq!(load_transfer_ratio(&[0.0; 4], &sides), None);
    }

    #[test]
    fn support_polygon_is_the_hull_counter_clockwise() {
        let mut pts = rectangle(0.5, 1.0);
        pts.push(Point3::new(0.0, 0.0, 0.0)); // inside
        pts.push(Point3::new(0.0, -0.5, 0.0)); // on an edge
        let hull = support_polygon(&pts, &Vector3::z());
        assert_eq!(hull.len(), 4);
        for k in 0..hull.len() {
            let (a, b, c) = (pts[hull[k]], pts[hull[(k + 1) % 4]], pts[hull[(k + 2) % 4]]);
            assert!((b - a).cross(&(c - b)).z > 0.0);
        }
        // Every edge of a centred CM is stable with the same index as its own a/h or l/h.
        let cm = Point3::new(0.0, 0.0, 0.5);
        let f = Vector3::new(0.0, 0.0, -G);
        let edges = polygon_stability(&pts, &hull, &cm, &f);
        assert_eq!(edges.len(), 4);
        let (_, _, min) = min_polygon_stability(&pts, &hull, &cm, &f).expect("edges");
        assert!((min.index - 1.0).abs() < 1e-12);
    }

    #[test]
    fn energy_margin_of_a_box() {
        let (a, h) = (0.5, 0.5);
        let pts = rectangle(a, 1.0);
        let cm = Point3::new(0.0, 0.0, h);
        let g = Vector3::new(0.0, 0.0, -G);
        let m = energy_stability_margin(&pts[3], &pts[1], &Point3::origin(), &cm, &g);
        assert!((m - ((a * a + h * h).sqrt() - h)).abs() < 1e-12);
    }

    #[test]
    fn tilt_table_angle_is_atan_d_over_h() {
        let pts = rectangle(0.513, 0.8);
        let cm = Point3::new(0.0, 0.0, 0.6);
        let phi = tilt_table_angle(&pts[3], &pts[1], &Point3::origin(), &cm, &Vector3::z());
        assert!((phi.to_degrees() - 40.53).abs() < 0.01);
    }

    #[test]
    fn tilt_table_tip_angle_about_an_edge_is_atan_a_over_h_and_sees_a_skewed_polygon() {
        let (a, h) = (0.513, 0.6);
        let pts = rectangle(a, 0.8);
        let cm = Point3::new(0.0, 0.0, h);
        // Turning about +x lifts the +y side: the machine tips over the −y edge at atan(a/h).
        let phi = tilt_table_tip_angle(&pts, &cm, &Vector3::z(), &Vector3::x()).expect("tips");
        assert!((phi - (a / h).atan()).abs() < 1e-9, "{phi}");
        // One contact of the −y edge moved inwards: the critical edge is skewed and nearer to
        // the CM, so the machine tips earlier, but later than a table turning about that edge
        // itself (only part of the turn about x tilts the machine towards it).
        let mut skewed = pts.clone();
        skewed[1].y = -0.3;
        let phi2 = tilt_table_tip_angle(&skewed, &cm, &Vector3::z(), &Vector3::x()).expect("tips");
        let edge = tilt_table_angle(
            &skewed[1],
            &skewed[3],
            &Point3::origin(),
            &cm,
            &Vector3::z(),
        );
        assert!(phi2 < phi && phi2 > edge, "{phi2} vs {phi} and {edge}");
    }
}
