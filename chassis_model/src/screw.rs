//! Screw theory: twists, the exponential map and the product of exponentials (paper eq. 1).
//!
//! A revolute joint is the unit twist ξ = (v, ω) with ω the unit axis and v = −ω × q for any point
//! q on the axis. Its exponential e^{ξ̂θ} is the rigid motion of a body turned by θ about that axis.
//! A chain of joints, all described in the base frame at the zero configuration, places its end
//! body at g(θ) = e^{ξ̂₁θ₁} ⋯ e^{ξ̂ₙθₙ} · g(0) (the space-frame product of exponentials).

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};

/// A twist ξ = (v, ω): linear part `v` and angular part `omega`, in the base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Twist {
    pub v: Vector3<f64>,
    pub omega: Vector3<f64>,
}

impl Twist {
    /// The unit twist of a revolute joint turning about `axis` (normalised here) through `point`.
    pub fn revolute(axis: Vector3<f64>, point: Point3<f64>) -> Self {
        let omega = axis.normalize();
        Self {
            v: -omega.cross(&point.coords),
            omega,
        }
    }

    /// The unit twist of a prismatic joint sliding along `axis` (normalised here).
    pub fn prismatic(axis: Vector3<f64>) -> Self {
        Self {
            v: axis.normalize(),
            omega: Vector3::zeros(),
        }
    }

    /// The twist seen from another frame: Ad_g ξ, for ξ given in the frame `g` maps from.
    pub fn transformed(&self, g: &Isometry3<f64>) -> Self {
        let omega = g.rotation * self.omega;
        let v = g.rotation * self.v + g.translation.vector.cross(&omega);
        Self { v, omega }
    }

    /// The exponential map e^{ξ̂θ}: Rodrigues' formula for the rotation and the closed form
    /// (I − R)(ω × v) + ω ωᵀ v θ for the translation of a unit-ω twist.
    pub fn exp(&self, theta: f64) -> Isometry3<f64> {
        let w_norm = self.omega.norm();
        if w_norm < 1e-12 {
            return Isometry3::from_parts(
                Translation3::from(self.v * theta),
                UnitQuaternion::identity(),
            );
        }
        // Scale to a unit axis so the closed form holds, with the angle scaled to match.
        let w = self.omega / w_norm;
        let v = self.v / w_norm;
        let angle = theta * w_norm;
        let rot = rodrigues(&w, angle);
        let p = (Matrix3::identity() - rot) * w.cross(&v) + w * w.dot(&v) * angle;
        let rotation = UnitQuaternion::from_matrix(&rot);
        Isometry3::from_parts(Translation3::from(p), rotation)
    }
}

/// e^{ω̂θ} = I + sin θ ω̂ + (1 − cos θ) ω̂², for a unit ω.
pub fn rodrigues(w: &Vector3<f64>, theta: f64) -> Matrix3<f64> {
    let k = w.cross_matrix();
    Matrix3::identity() + k * theta.sin() + k * k * (1.0 - theta.cos())
}

/// The product of exponentials e^{ξ̂₁θ₁} ⋯ e^{ξ̂ₙθₙ} · g(0).
pub fn product_of_exponentials(joints: &[(Twist, f64)], g0: &Isometry3<f64>) -> Isometry3<f64> {
    joints
        .iter()
        .fold(Isometry3::identity(), |acc, (xi, theta)| {
            acc * xi.exp(*theta)
        })
        * g0
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn close(a: &Isometry3<f64>, b: &Isometry3<f64>, tol: f64) -> bool {
        (a.translation.vector - b.translation.vector).norm() < tol
            && a.rotation.angle_to(&b.rotation) < tol
    }

    #[test]
    fn zero_angle_is_the_identity() {
        let xi = Twist::revolute(Vector3::new(0.3, -0.2, 0.9), Point3::new(1.0, 2.0, -0.5));
        assert!(close(&xi.exp(0.0), &Isometry3::identity(), 1e-15));
        assert!(close(
            &Twist::prismatic(Vector3::x()).exp(0.0),
            &Isometry3::identity(),
            1e-15
        ));
    }

    #[test]
    fn rotations_are_orthonormal() {
        let w = Vector3::new(1.0, 2.0, -3.0).normalize();
        for k in 0..50 {
            let theta = -7.0 + 0.29 * k as f64;
            let r = rodrigues(&w, theta);
            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
            assert!((r.determinant() - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn rotation_matches_an_axis_angle_built_by_nalgebra() {
        let axis = Vector3::new(-0.4, 0.7, 0.2);
        let q = Point3::new(0.5, -1.0, 2.0);
        let xi = Twist::revolute(axis, q);
        for theta in [-2.5, -0.3, 0.0, 0.1, 1.0, PI, 4.0] {
            let g = xi.exp(theta);
            let rot =
                nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), theta);
            assert!((g.rotation.to_rotation_matrix().matrix() - rot.matrix()).norm() < 1e-12);
            // Points on the axis stay put; any other point turns about it.
            assert!((g * q - q).norm() < 1e-12);
            let p = Point3::new(3.0, 1.0, -1.0);
            let expected = q + rot * (p - q);
            assert!((g * p - expected).norm() < 1e-12);
        }
    }

    #[test]
    fn prismatic_twist_translates() {
        let g = Twist::prismatic(Vector3::new(0.0, 0.0, 2.0)).exp(0.25);
        assert!((g.translation.vector - Vector3::new(0.0, 0.0, 0.25)).norm() < 1e-15);
    }

    #[test]
    fn adjoint_moves_the_axis_with_the_frame() {
        let g = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, -0.4, 0.3));
        let xi_local = Twist::revolute(Vector3::y(), Point3::new(0.5, 0.0, 0.0));
        let xi_world = xi_local.transformed(&g);
        let direct = Twist::revolute(g.rotation * Vector3::y(), g * Point3::new(0.5, 0.0, 0.0));
        assert!((xi_world.omega - direct.omega).norm() < 1e-12);
        assert!((xi_world.v - direct.v).norm() < 1e-12);
        // Conjugation: g e^{ξ̂θ} g⁻¹ = e^{(Ad_g ξ)^ θ}.
        let lhs = g * xi_local.exp(0.7) * g.inverse();
        assert!(close(&lhs, &xi_world.exp(0.7), 1e-12));
    }

    #[test]
    fn two_link_planar_arm_matches_trigonometry() {
        // Shoulder at the origin, elbow at (l1, 0, 0), both turning about +z.
        let (l1, l2) = (0.8, 0.5);
        let joints = [
            (Twist::revolute(Vector3::z(), Point3::origin()), 0.6),
            (
                Twist::revolute(Vector3::z(), Point3::new(l1, 0.0, 0.0)),
                -1.1,
            ),
        ];
        let g0 = Isometry3::translation(l1 + l2, 0.0, 0.0);
        let tip = product_of_exponentials(&joints, &g0) * Point3::origin();
        let (a, b) = (0.6_f64, -1.1_f64);
        let expected = Point3::new(
            l1 * a.cos() + l2 * (a + b).cos(),
            l1 * a.sin() + l2 * (a + b).sin(),
            0.0,
        );
        assert!((tip - expected).norm() < 1e-12);
    }
}
