//! Roll and pitch of a frame relative to the ground plane.
//!
//! Take the ground frame G with z along the ground normal n and x along the frame's heading (its
//! x axis projected onto the ground plane). Relative to G the frame is turned by
//! R = Ry(θ)·Rx(φ), no yaw. With x_f, y_f = z_f × x_f and z_f the frame's axes in world:
//!
//! ```text
//! x_f·n = −sin θ          pitch = asin(x_f·n)                 positive nose up (= −θ)
//! y_f·n = sin φ · cos θ   roll  = atan2((z_f × x_f)·n, z_f·n)  positive left side up (= φ)
//! z_f·n = cos φ · cos θ
//! ```
//!
//! Roll comes out in (−180°, 180°], so a machine on its side or upside down still reads right.

use nalgebra::{UnitQuaternion, Vector3};

/// A frame's attitude relative to the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attitude {
    /// About the frame's own x, relative to the ground plane, positive left side up.
    pub roll_rad: f64,
    /// Of the frame's x axis above the ground plane, positive nose up.
    pub pitch_rad: f64,
    /// The component of the angular velocity about the frame's own x axis.
    pub roll_rate_rad_s: f64,
}

impl Attitude {
    /// The attitude of a frame (`world_from_frame`, angular velocity in world) on ground with
    /// unit normal `n` (world).
    pub fn relative_to_ground(
        world_from_frame: &UnitQuaternion<f64>,
        angular_velocity_rad_s: &Vector3<f64>,
        n: &Vector3<f64>,
    ) -> Self {
        let x = world_from_frame * Vector3::x();
        let z = world_from_frame * Vector3::z();
        Self {
            roll_rad: z.cross(&x).dot(n).atan2(z.dot(n)),
            // Clamped: rounding may push |x·n| a hair past 1 at ±90°.
            pitch_rad: x.dot(n).clamp(-1.0, 1.0).asin(),
            roll_rate_rad_s: angular_velocity_rad_s.dot(&x),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-12;

    /// Ground tilted by `slope` about world x, rising to the left (+y): a left-uphill slope.
    fn ground(slope: f64) -> UnitQuaternion<f64> {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), slope)
    }

    #[test]
    fn a_frame_lying_on_the_ground_reads_zero() {
        let g = ground(30f64.to_radians());
        let n = g * Vector3::z();
        // Lying flat on the slope, heading anywhere in the plane.
        for heading_deg in [0.0_f64, 45.0, 90.0, 180.0, -120.0] {
            let frame =
                g * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), heading_deg.to_radians());
            let a = Attitude::relative_to_ground(&frame, &Vector3::zeros(), &n);
            assert!(a.roll_rad.abs() < TOL && a.pitch_rad.abs() < TOL, "{a:?}");
        }
    }

    #[test]
    fn known_rotations_on_a_tilted_ground() {
        let n_slope = 30f64.to_radians();
        let g = ground(n_slope);
        let n = g * Vector3::z();
        for (heading, pitch_up, roll) in [
            (0.0_f64, 0.0_f64, 10.0_f64),
            (0.0, 12.0, 0.0),
            (35.0, -8.0, 20.0),
            (-70.0, 25.0, -40.0),
            (160.0, 5.0, 120.0),
            (10.0, -3.0, -170.0),
        ] {
            let [h, p, r] = [heading, pitch_up, roll].map(f64::to_radians);
            // Heading about n, then nose up (a negative turn about y), then roll about x.
            let frame = g
                * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), h)
                * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -p)
                * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), r);
            let a = Attitude::relative_to_ground(&frame, &Vector3::zeros(), &n);
            assert!(
                (a.roll_rad - r).abs() < TOL,
                "roll {heading} {pitch_up} {roll}: {a:?}"
            );
            assert!(
                (a.pitch_rad - p).abs() < TOL,
                "pitch {heading} {pitch_up} {roll}: {a:?}"
            );
        }
    }

    #[test]
    fn level_world_frame_on_a_slope_rolls_by_the_slope() {
        // A frame level in the world, facing +x along the contour of a left-uphill slope, has
        // its left side low relative to the slope: roll −30°.
        let g = ground(30f64.to_radians());
        let n = g * Vector3::z();
        let a = Attitude::relative_to_ground(&UnitQuaternion::identity(), &Vector3::zeros(), &n);
        assert!((a.roll_rad + 30f64.to_radians()).abs() < TOL);
        assert!(a.pitch_rad.abs() < TOL);
    }

    #[test]
    fn left_side_up_and_nose_up_are_positive() {
        let n = Vector3::z();
        // Turning about +x lifts the left side (+y towards +z).
        let rolled = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.1);
        let a = Attitude::relative_to_ground(&rolled, &Vector3::new(0.3, 0.0, 0.0), &n);
        assert!(a.roll_rad > 0.0 && (a.roll_rate_rad_s - 0.3).abs() < TOL);
        // Turning about −y lifts the nose (+x towards +z).
        let pitched = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -0.1);
        let a = Attitude::relative_to_ground(&pitched, &Vector3::zeros(), &n);
        assert!(a.pitch_rad > 0.0);
    }
}
