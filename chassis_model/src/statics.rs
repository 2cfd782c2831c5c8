//! The wheel loads of the machine standing or rolling freely on level ground: its two groups as
//! rigid bodies joined at the waist, whose pitch and roll are free, every tyre carrying only a
//! vertical load (wheels free to roll, no drive torque).
//!
//! That makes the loads statically determinate for a machine symmetric about its centre plane:
//! the rear group stands on its two tyres and the waist W, so the moments about W give its tyre
//! loads and the load it hangs on the front group at W; the front group stands on its bogies'
//! forward and rear tyres and carries that load at W, so the moments about W give the split
//! between them. Where the front group's resultant lies behind the bogies' hinges, the forward
//! tyres carry less than the rear ones (`forest_6wl_uneven.toml`: 718 N against 2 634 N); the
//! shipped chassis has its frames' CMs placed so that every tyre carries m·g/6.
//!
//! A machine parked on its brakes is statically indeterminate instead: friction can hold any
//! split the tyres' springs leave it with (the even one of its assembly, for one).
//!
//! ```
//! use chassis_model::{Chassis, Pose, statics};
//! let chassis = Chassis::default_asset().expect("shipped chassis");
//! let loads = statics::free_rolling_loads(&chassis, &Pose::nominal(&chassis));
//! let weight = chassis.total_mass() * chassis_model::GRAVITY_M_S2;
//! assert!((loads.iter().sum::<f64>() - weight).abs() < 1e-6 * weight);
//! ```

use crate::kinematics::{BodyId, Kinematics, Pose};
use crate::model::{Chassis, FrameId, Tyre, WheelMount};

/// One group's mass and its CM's distance along the machine's heading, kg and m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroupAt {
    pub mass_kg: f64,
    pub cm_m: f64,
}

/// Each tyre's vertical load, N, in tyre order: the rear and front groups at their CMs, the
/// waist at `waist_m` and each tyre's contact at `tyre_m` (tyre order), every distance along
/// the machine's heading on level ground, the machine symmetric about its centre plane (each
/// pair's mean distance is used).
pub fn free_rolling_loads_at(
    rear: GroupAt,
    front: GroupAt,
    waist_m: f64,
    tyre_m: &[f64; 6],
) -> [f64; 6] {
    let g = crate::GRAVITY_M_S2;
    let at = |mount: WheelMount| {
        let xs: Vec<f64> = Tyre::ALL
            .iter()
            .filter(|t| t.mount == mount)
            .map(|t| tyre_m[t.index()] - waist_m)
            .collect();
        xs.iter().sum::<f64>() / xs.len() as f64
    };
    let (rear_cm, front_cm) = (rear.cm_m - waist_m, front.cm_m - waist_m);
    // Rear group: two tyres and the waist; moments about W give the tyres' share.
    let x_r = at(WheelMount::RearLeg);
    let rear_each = g * rear.mass_kg * rear_cm / (2.0 * x_r);
    let at_waist = g * rear.mass_kg - 2.0 * rear_each;
    // Front group: forward and rear bogie tyres, the rear group's load at W.
    let (x_f, x_a) = (at(WheelMount::BogieFront), at(WheelMount::BogieRear));
    let carried = g * front.mass_kg + at_waist;
    let front_each = (g * front.mass_kg * front_cm - carried * x_a) / (2.0 * (x_f - x_a));
    let aft_each = 0.5 * carried - front_each;
    Tyre::ALL.map(|t| match t.mount {
        WheelMount::RearLeg => rear_each,
        WheelMount::BogieFront => front_each,
        WheelMount::BogieRear => aft_each,
    })
}

/// [`free_rolling_loads_at`] for the machine at `pose` as the kinematics places it, level.
pub fn free_rolling_loads(chassis: &Chassis, pose: &Pose) -> [f64; 6] {
    let k = Kinematics::new(chassis);
    let config = k.configuration(pose);
    let group = |frame: FrameId| {
        let (mut m, mut mx) = (0.0, 0.0);
        for id in BodyId::all() {
            if id.frame() == frame {
                let (mass, local) = k.body_cm_local(id);
                m += mass;
                mx += mass * (config.body(id) * local).x;
            }
        }
        GroupAt {
            mass_kg: m,
            cm_m: mx / m,
        }
    };
    free_rolling_loads_at(
        group(FrameId::Rear),
        group(FrameId::Front),
        0.0,
        &config.wheel_centres.map(|c| c.x),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's "the body weight and load weight are evenly distributed to each
    /// wheel-leg": the shipped chassis puts m·g/6 on every tyre rolling freely at its nominal
    /// pose (the issue's bound is 5 %; the frames' CMs were placed for it, to the millimetre);
    /// the moments balance.
    #[test]
    fn the_shipped_chassis_rolling_freely_puts_an_even_share_on_every_tyre() {
        let chassis = Chassis::default_asset().expect("shipped chassis");
        let pose = Pose::nominal(&chassis);
        let loads = free_rolling_loads(&chassis, &pose);
        let even = chassis.total_mass() * crate::GRAVITY_M_S2 / 6.0;
        for (tyre, load) in Tyre::ALL.iter().zip(loads) {
            assert!(
                (load / even - 1.0).abs() < 0.05,
                "tyre {}: {load:.1} N against {even:.1} N ({loads:?})",
                tyre.number
            );
        }
        // Moments of the whole machine about W balance its weight's.
        let config = Kinematics::new(&chassis).configuration(&pose);
        let moment: f64 = Tyre::ALL
            .iter()
            .map(|t| loads[t.index()] * config.wheel_centres[t.index()].x)
            .sum();
        let weight_moment = chassis.total_mass() * crate::GRAVITY_M_S2 * config.whole.cm_m[0];
        assert!((moment - weight_moment).abs() < 1e-6 * weight_moment.abs().max(1.0));
    }
}
