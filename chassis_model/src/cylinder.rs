//! Cylinder geometry (paper eqs. 7-12) and hydraulic ratings.
//!
//! Each leg swing is driven by a cylinder between a base B on the parent body and a rod end C on
//! the leg; A is the leg's hinge. All three lie in the plane of the leg, so the mechanism is a
//! triangle whose side BC is the cylinder length. The angle at A follows from the law of cosines
//! (eq. 7), and a change of that angle is exactly a change of the leg's swing angle (eq. 9).

use crate::check::Checks;
use crate::description::Hydraulics;
use nalgebra::Vector2;

/// The swing mechanism of one leg: points in the plane of the leg, coordinates `[x, z]` of the
/// parent body's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingMechanism {
    /// A: the leg's hinge.
    pub pivot: Vector2<f64>,
    /// B: the cylinder's base on the parent.
    pub base: Vector2<f64>,
    /// C relative to A with the leg at swing angle zero.
    pub rod_end_at_zero: Vector2<f64>,
    /// +1 when a larger swing angle turns the leg from x towards z in the plane, −1 otherwise.
    pub direction: f64,
    pub swing_min_rad: f64,
    pub swing_max_rad: f64,
}

/// Turn a point of the `[x, z]` plane by `phi` from x towards z.
pub fn rotate_xz(p: Vector2<f64>, phi: f64) -> Vector2<f64> {
    let (s, c) = phi.sin_cos();
    Vector2::new(c * p.x - s * p.y, s * p.x + c * p.y)
}

fn signed_angle(from: Vector2<f64>, to: Vector2<f64>) -> f64 {
    (from.x * to.y - from.y * to.x).atan2(from.dot(&to))
}

impl SwingMechanism {
    /// |AB|.
    pub fn base_distance(&self) -> f64 {
        (self.base - self.pivot).norm()
    }

    /// |AC|, the same at every swing angle.
    pub fn rod_end_distance(&self) -> f64 {
        self.rod_end_at_zero.norm()
    }

    /// C in the parent's frame at a swing angle.
    pub fn rod_end(&self, swing_rad: f64) -> Vector2<f64> {
        self.pivot + rotate_xz(self.rod_end_at_zero, self.direction * swing_rad)
    }

    /// Cylinder length |BC| at a swing angle.
    pub fn length(&self, swing_rad: f64) -> f64 {
        (self.rod_end(swing_rad) - self.base).norm()
    }

    /// Signed angle from AB to AC (x towards z positive).
    fn signed_included_angle(&self, swing_rad: f64) -> f64 {
        signed_angle(self.base - self.pivot, self.rod_end(swing_rad) - self.pivot)
    }

    /// The angle BAC at a swing angle: the paper's θ of eq. 7, in [0, π].
    pub fn included_angle(&self, swing_rad: f64) -> f64 {
        self.signed_included_angle(swing_rad).abs()
    }

    /// Eq. 7: the angle BAC from a cylinder length by the law of cosines. `None` when no triangle
    /// with these sides exists.
    pub fn included_angle_from_length(&self, length_m: f64) -> Option<f64> {
        let (ab, ac) = (self.base_distance(), self.rod_end_distance());
        let c = (ab * ab + ac * ac - length_m * length_m) / (2.0 * ab * ac);
        (-1.0..=1.0).contains(&c).then(|| c.acos())
    }

    /// The swing angle for a cylinder length: the inverse of [`Self::length`] on the branch the
    /// swing range lies on. `None` when the length cannot be reached by any triangle.
    pub fn swing_from_length(&self, length_m: f64) -> Option<f64> {
        let angle = self.included_angle_from_length(length_m)?;
        let mid = 0.5 * (self.swing_min_rad + self.swing_max_rad);
        let signed_mid = self.signed_included_angle(mid);
        // Eq. 9: the change of the included angle is the change of the swing angle.
        let target = angle.copysign(signed_mid);
        Some(mid + (target - signed_mid) / self.direction)
    }

    /// The perpendicular distance from A to the cylinder's line: its lever arm about the hinge.
    /// Torque about the hinge = cylinder force × lever arm; it is also |dL/dθ|.
    pub fn lever_arm(&self, swing_rad: f64) -> f64 {
        let ab = self.base - self.pivot;
        let ac = self.rod_end(swing_rad) - self.pivot;
        (ab.x * ac.y - ab.y * ac.x).abs() / self.length(swing_rad)
    }

    /// dL/dθ: how fast the cylinder lengthens as the swing angle grows.
    pub fn length_rate(&self, swing_rad: f64) -> f64 {
        let c = self.rod_end(swing_rad);
        let dc = rotate_xz(
            self.rod_end_at_zero,
            self.direction * swing_rad + std::f64::consts::FRAC_PI_2,
        ) * self.direction;
        (c - self.base).dot(&dc) / self.length(swing_rad)
    }

    /// The cylinder lengths at the ends of the swing range: `(at swing_min, at swing_max)`.
    pub fn stroke_ends(&self) -> (f64, f64) {
        (
            self.length(self.swing_min_rad),
            self.length(self.swing_max_rad),
        )
    }

    /// Retracted and extended lengths: the swing range's ends, shortest first.
    pub fn stroke_limits(&self) -> (f64, f64) {
        let (a, b) = self.stroke_ends();
        (a.min(b), a.max(b))
    }

    /// What keeps this mechanism from working over its whole swing range, as a problem at
    /// `key`: the triangle must not fold flat (the inverse of eq. 7 would be ambiguous) and the
    /// cylinder must lengthen monotonically as the leg swings down. The first place it fails is
    /// named; past it the mechanism means nothing.
    pub fn check(&self, c: &mut Checks, key: &str, min_included_angle_rad: f64) {
        if self.base_distance() < 1e-6 || self.rod_end_distance() < 1e-6 {
            c.fail(key, "cylinder base or rod end lies on the hinge axis");
            return;
        }
        let n = 64;
        let first = self.signed_included_angle(self.swing_min_rad);
        for k in 0..=n {
            let swing = self.swing_min_rad
                + (self.swing_max_rad - self.swing_min_rad) * k as f64 / n as f64;
            let a = self.signed_included_angle(swing);
            let folded = a.abs() < min_included_angle_rad
                || a.abs() > std::f64::consts::PI - min_included_angle_rad
                || a.signum() != first.signum();
            if folded {
                c.fail(
                    key,
                    format!(
                        "the mounting triangle folds flat at swing {:.1}° (angle at the hinge \
                         {:.1}°): the cylinder cannot drive the leg over its whole range",
                        swing.to_degrees(),
                        a.abs().to_degrees()
                    ),
                );
                return;
            }
            if self.length_rate(swing) <= 0.0 {
                c.fail(
                    key,
                    format!(
                        "the cylinder shortens as the leg swings down at {:.1}°: extension must \
                         raise the frame (increase the swing angle) over the whole range",
                        swing.to_degrees()
                    ),
                );
                return;
            }
        }
    }
}

/// Eq. 12 for a leg of length `l` whose tip stays on the ground: the rise of its hinge when the
/// swing angle (below the horizontal) goes from `from_rad` to `to_rad`.
pub fn hinge_lift(l: f64, from_rad: f64, to_rad: f64) -> f64 {
    l * (to_rad.sin() - from_rad.sin())
}

/// The inverse of [`hinge_lift`]: the swing angle that lifts the hinge by `dy_m`. `None` when the
/// leg is too short for that lift.
pub fn swing_for_lift(l: f64, from_rad: f64, dy_m: f64) -> Option<f64> {
    let s = from_rad.sin() + dy_m / l;
    (-1.0..=1.0).contains(&s).then(|| s.asin())
}

/// Force and speed ratings of a double-acting cylinder on a pressure-limited, flow-limited supply.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderRatings {
    pub piston_area_m2: f64,
    pub annulus_area_m2: f64,
    /// Stall thrust, p·A_piston.
    pub max_push_n: f64,
    /// Stall pull, p·A_annulus.
    pub max_pull_n: f64,
    /// Free extension speed, Q/A_piston.
    pub max_extend_speed_m_s: f64,
    /// Free retraction speed, Q/A_annulus.
    pub max_retract_speed_m_s: f64,
}

impl CylinderRatings {
    pub fn from_hydraulics(h: &Hydraulics) -> Self {
        let piston_area_m2 = std::f64::consts::PI * h.bore_m * h.bore_m / 4.0;
        let annulus_area_m2 = piston_area_m2 - std::f64::consts::PI * h.rod_m * h.rod_m / 4.0;
        let flow_m3_s = h.pump_flow_l_min / 1000.0 / 60.0;
        Self {
            piston_area_m2,
            annulus_area_m2,
            max_push_n: h.supply_pressure_pa * piston_area_m2,
            max_pull_n: h.supply_pressure_pa * annulus_area_m2,
            max_extend_speed_m_s: flow_m3_s / piston_area_m2,
            max_retract_speed_m_s: flow_m3_s / annulus_area_m2,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rear_like() -> SwingMechanism {
        SwingMechanism {
            pivot: Vector2::new(-0.55, -0.06),
            base: Vector2::new(-0.933, 0.261),
            rod_end_at_zero: Vector2::new(-0.30, 0.0),
            direction: 1.0,
            swing_min_rad: 33.3_f64.to_radians(),
            swing_max_rad: 67.0_f64.to_radians(),
        }
    }

    fn front_like() -> SwingMechanism {
        SwingMechanism {
            pivot: Vector2::new(0.328, 0.0),
            base: Vector2::new(0.639, 0.391),
            rod_end_at_zero: Vector2::new(0.33, 0.0),
            direction: -1.0,
            swing_min_rad: 26.0_f64.to_radians(),
            swing_max_rad: 51.0_f64.to_radians(),
        }
    }

    #[test]
    fn length_and_its_inverse_agree_over_the_stroke() {
        for m in [rear_like(), front_like()] {
            let mut c = Checks::new();
            m.check(&mut c, "rear_leg.cylinder", 5f64.to_radians());
            assert!(c.is_empty(), "{:?}", c.problems());
            let (lo, hi) = m.stroke_limits();
            for k in 0..=100 {
                let l = lo + (hi - lo) * k as f64 / 100.0;
                let swing = m.swing_from_length(l).expect("reachable");
                assert!((m.length(swing) - l).abs() < 1e-12, "L={l}");
                assert!(swing >= m.swing_min_rad - 1e-9 && swing <= m.swing_max_rad + 1e-9);
            }
        }
    }

    #[test]
    fn included_angle_is_the_law_of_cosines() {
        let m = rear_like();
        for deg in [33.3, 40.0, 55.0, 67.0] {
            let s = f64::to_radians(deg);
            let from_geometry = m.included_angle(s);
            let from_eq7 = m.included_angle_from_length(m.length(s)).expect("triangle");
            assert!((from_geometry - from_eq7).abs() < 1e-12);
        }
        // Eq. 9: Δθ at the hinge equals the change of swing angle.
        let (a, b) = (0.7, 0.9);
        assert!(((m.included_angle(b) - m.included_angle(a)) - (b - a)).abs() < 1e-12);
    }

    #[test]
    fn lever_arm_is_the_derivative_of_length() {
        for m in [rear_like(), front_like()] {
            for deg in [30.0, 40.0, 50.0] {
                let s = f64::to_radians(deg);
                let h = 1e-6;
                let numeric = (m.length(s + h) - m.length(s - h)) / (2.0 * h);
                assert!((numeric - m.length_rate(s)).abs() < 1e-8);
                assert!((numeric.abs() - m.lever_arm(s)).abs() < 1e-8);
            }
        }
    }

    #[test]
    fn lift_and_its_inverse_agree() {
        let l = 0.439;
        let from = 45f64.to_radians();
        for dy in [-0.05, -0.01, 0.0, 0.02, 0.06] {
            let to = swing_for_lift(l, from, dy).expect("reachable");
            assert!((hinge_lift(l, from, to) - dy).abs() < 1e-12);
        }
        assert!(swing_for_lift(l, from, 1.0).is_none());
    }

    #[test]
    fn ratings_of_the_papers_cylinder() {
        let r = CylinderRatings::from_hydraulics(&Hydraulics {
            bore_m: 0.080,
            rod_m: 0.055,
            supply_pressure_pa: 14.0e6,
            pump_flow_l_min: 30.0,
            min_dead_length_m: 0.2,
            barrel_mass_kg: 6.0,
            rod_mass_kg: 3.0,
            bulk_modulus_pa: 0.8e9,
            hose_volume_l: 0.25,
            dead_volume_l: 0.02,
            damping_n_s_m: 2.0e4,
            hinge_armature_kg_m2: 0.0,
            valve_time_constant_s: Hydraulics::DEFAULT_VALVE_TIME_CONSTANT_S,
            servo_gain_per_s: Hydraulics::DEFAULT_SERVO_GAIN_PER_S,
            end_band_m: Hydraulics::DEFAULT_END_BAND_M,
        });
        assert!((r.piston_area_m2 - 5.0265e-3).abs() < 1e-7);
        assert!((r.annulus_area_m2 - 2.6507e-3).abs() < 1e-7);
        // The paper's 70 kN thrust and 37 kN pull are the stall forces at about 14 MPa.
        assert!((r.max_push_n - 70_372.0).abs() < 5.0);
        assert!((r.max_pull_n - 37_110.0).abs() < 5.0);
        assert!((r.max_extend_speed_m_s - 0.0995).abs() < 1e-3);
        assert!((r.max_retract_speed_m_s - 0.1886).abs() < 1e-3);
    }
}
