//! The controller boundary: what a controller observes and what it commands. Plain data with
//! units in the field names; nothing from the physics engine or the viewer crosses it.

/// The cylinders, their left/right pairs and the sides, shared with the chassis model:
/// per-cylinder arrays are in [`CylinderId::ALL`] order (`rear_left` .. `bogie_right`), and a
/// [`LegKind`] names the left/right pair of cylinders a controller may act on.
pub use chassis_model::{CylinderId, LegKind, Side};

/// The chassis has six leg-swing cylinders.
pub const NUM_CYLINDERS: usize = 6;

/// Attitude of one frame relative to gravity. Roll is about the frame's forward axis, positive
/// when the left side is up (right-handed, x forward, y left, z up); pitch is about the lateral
/// axis, positive nose down.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrameState {
    pub roll_rad: f64,
    pub pitch_rad: f64,
    pub roll_rate_rad_s: f64,
    pub pitch_rate_rad_s: f64,
}

impl FrameState {
    /// The roll that lowers the downhill side, positive when the frame leans downhill.
    pub fn downhill_lean_rad(&self, uphill: Side) -> f64 {
        match uphill {
            Side::Left => self.roll_rad,
            Side::Right => -self.roll_rad,
        }
    }

    /// Rate of [`Self::downhill_lean_rad`].
    pub fn downhill_lean_rate_rad_s(&self, uphill: Side) -> f64 {
        match uphill {
            Side::Left => self.roll_rate_rad_s,
            Side::Right => -self.roll_rate_rad_s,
        }
    }
}

/// The wheels in the order of [`Observation::wheel_load_n`]: front to back, left before right.
pub const WHEEL_NAMES: [&str; 6] = [
    "bogie_fore_left",
    "bogie_fore_right",
    "bogie_aft_left",
    "bogie_aft_right",
    "rear_left",
    "rear_right",
];

/// What a real machine could measure at one control tick.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Observation {
    /// Simulation time of this tick.
    pub time_s: f64,
    /// Time since the previous tick: the control period. Controllers integrate and
    /// differentiate with it.
    pub dt_s: f64,
    /// Forward speed of the machine.
    pub speed_m_s: f64,
    /// Waist steering angle, positive turning left.
    pub articulation_rad: f64,
    pub front: FrameState,
    pub rear: FrameState,
    /// Anti-rollover index i = tan(gamma): > 0 stable, 0 critical, < 0 tipping.
    pub index_whole: f64,
    pub index_front: f64,
    pub index_rear: f64,
    /// The support polygon's weakest edge on each side, as the bounded angle γ = atan2(d, h)
    /// (rad, in (−π, π]; the paper's index is tan γ): over the edges of the polygon of all six
    /// tyres' contact points whose outward normal points down the slope, and over those pointing
    /// up it, under the weight and the inertial force of the whole machine. Positive: the force
    /// line through the CM falls inside that edge. `π` when no edge faces that side.
    pub edge_gamma_downhill_rad: f64,
    pub edge_gamma_uphill_rad: f64,
    /// Curvature of the path the articulation steers (1/m, positive turning left): the mean of
    /// the front and rear axles' path curvatures for the measured articulation, from the
    /// machine's steering geometry; 0 running straight.
    pub turn_curvature_1_m: f64,
    /// Per cylinder, in [`CylinderId`] order.
    pub cylinder_length_m: [f64; NUM_CYLINDERS],
    pub cylinder_rate_m_s: [f64; NUM_CYLINDERS],
    /// Each leg's hinge angle (its encoder), in [`CylinderId`] order: the swing angle of the
    /// chassis description, a larger swing raising the frame.
    pub leg_swing_rad: [f64; NUM_CYLINDERS],
    /// Stroke limits, so a controller can plan within them.
    pub cylinder_min_length_m: [f64; NUM_CYLINDERS],
    pub cylinder_max_length_m: [f64; NUM_CYLINDERS],
    /// Slope angle of the ground.
    pub slope_rad: f64,
    /// How far the rear frame's heading is off the slope's contour, 0..π/2 rad: the slope
    /// across the machine is `asin(sin(slope) cos(this))`.
    pub heading_off_contour_rad: f64,
    /// The side of the rear frame facing up the slope now: the scenario's uphill side until a
    /// turn carries the heading across the fall line, the other side after it.
    pub uphill_side: Side,
    /// Normal load per wheel in [`WHEEL_NAMES`] order, if the machine has load sensors.
    pub wheel_load_n: Option<[f64; 6]>,
}

impl Observation {
    pub fn downhill_side(&self) -> Side {
        self.uphill_side.opposite()
    }
}

/// What one cylinder is told to do. The actuator model applies force, speed and stroke limits.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum CylinderCommand {
    /// Keep the present length.
    #[default]
    Hold,
    /// Move to this length.
    Length { target_m: f64 },
    /// Move at this rate; positive extends.
    Rate { m_s: f64 },
    /// Swing the leg to this hinge angle: the actuator stage turns it into a length through
    /// the cylinder's mounting triangle.
    Swing { target_rad: f64 },
}

/// A controller's output for one tick; the simulator holds it until the next tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// Per cylinder, in [`CylinderId`] order.
    pub cylinders: [CylinderCommand; NUM_CYLINDERS],
    /// An upper bound on the forward speed, if the controller asks for one.
    pub speed_limit_m_s: Option<f64>,
}

impl Command {
    /// Every cylinder holds, no speed limit.
    pub fn hold() -> Self {
        Self::default()
    }

    pub fn cylinder(&self, id: CylinderId) -> CylinderCommand {
        self.cylinders[id.index()]
    }

    pub fn set(&mut self, id: CylinderId, command: CylinderCommand) {
        self.cylinders[id.index()] = command;
    }

    /// Applies a differential rate `u` (m/s) to the groups: the downhill cylinder of each group
    /// extends at `u`, the uphill one retracts at `u`. Positive `u` raises the downhill side.
    pub fn set_differential_rate(&mut self, groups: &[LegKind], uphill: Side, u_m_s: f64) {
        for &g in groups {
            self.set(
                CylinderId::new(g, uphill.opposite()),
                CylinderCommand::Rate { m_s: u_m_s },
            );
            self.set(
                CylinderId::new(g, uphill),
                CylinderCommand::Rate { m_s: -u_m_s },
            );
        }
    }

    /// Keeps each bogie ("人" leg) at the attitude it had against its front frame when
    /// `neutral_swing_rad` was taken: the bogie's swing follows the front leg's the other way
    /// (a bogie stands level on the front leg when the two swings add up to 90°), so raising or
    /// lowering a front leg keeps both of its bogie's wheels on the ground. A differential
    /// command on the bogie cylinders instead tilts the bogie and lifts one of its wheels.
    pub fn level_bogies(&mut self, obs: &Observation, neutral_swing_rad: &[f64; NUM_CYLINDERS]) {
        for side in [Side::Left, Side::Right] {
            let front = CylinderId::new(LegKind::Front, side).index();
            let bogie = CylinderId::new(LegKind::Bogie, side);
            let target_rad = neutral_swing_rad[bogie.index()] + neutral_swing_rad[front]
                - obs.leg_swing_rad[front];
            self.set(bogie, CylinderCommand::Swing { target_rad });
        }
    }

    /// Applies a differential length offset `u` (m) about the `neutral_m` lengths: the downhill
    /// cylinder of each group goes to `neutral + u`, the uphill one to `neutral - u`, each
    /// clipped to its stroke limits.
    pub fn set_differential_length(
        &mut self,
        groups: &[LegKind],
        obs: &Observation,
        neutral_m: &[f64; NUM_CYLINDERS],
        u_m: f64,
    ) {
        let uphill = obs.uphill_side;
        for &g in groups {
            for (id, offset) in [
                (CylinderId::new(g, uphill.opposite()), u_m),
                (CylinderId::new(g, uphill), -u_m),
            ] {
                let i = id.index();
                let (lo, hi) = (obs.cylinder_min_length_m[i], obs.cylinder_max_length_m[i]);
                let target = neutral_m[i] + offset;
                // min/max rather than clamp: stroke limits that arrive swapped must not panic.
                let target_m = target.min(hi.max(lo)).max(lo.min(hi));
                self.set(id, CylinderCommand::Length { target_m });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_order_names_sides_and_groups() {
        for (i, c) in CylinderId::ALL.into_iter().enumerate() {
            assert_eq!(c.index(), i);
            assert_eq!(CylinderId::from_name(c.name()), Some(c));
            assert_eq!(CylinderId::new(c.kind, c.side), c);
        }
        assert_eq!(CylinderId::ALL[5].side, Side::Right);
        assert_eq!(CylinderId::ALL[2].kind, LegKind::Front);
    }

    #[test]
    fn positive_differential_raises_the_downhill_side() {
        let mut cmd = Command::hold();
        cmd.set_differential_rate(&[LegKind::Rear, LegKind::Bogie], Side::Left, 0.05);
        assert_eq!(
            cmd.cylinder(CylinderId::new(LegKind::Rear, Side::Right)),
            CylinderCommand::Rate { m_s: 0.05 }
        );
        assert_eq!(
            cmd.cylinder(CylinderId::new(LegKind::Rear, Side::Left)),
            CylinderCommand::Rate { m_s: -0.05 }
        );
        assert_eq!(
            cmd.cylinder(CylinderId::new(LegKind::Bogie, Side::Right)),
            CylinderCommand::Rate { m_s: 0.05 }
        );
        assert_eq!(
            cmd.cylinder(CylinderId::new(LegKind::Front, Side::Left)),
            CylinderCommand::Hold
        );
    }

    #[test]
    fn a_bogie_follows_its_front_leg_the_other_way() {
        let neutral = [0.8, 0.8, 0.7, 0.7, 0.9, 0.9];
        let mut obs = Observation {
            leg_swing_rad: neutral,
            ..Observation::default()
        };
        // The left front leg swings 0.05 rad further down, the right one 0.02 rad up.
        obs.leg_swing_rad[2] += 0.05;
        obs.leg_swing_rad[3] -= 0.02;
        let mut cmd = Command::hold();
        cmd.level_bogies(&obs, &neutral);
        let target = |side| match cmd.cylinder(CylinderId::new(LegKind::Bogie, side)) {
            CylinderCommand::Swing { target_rad } => target_rad,
            other => panic!("{other:?}"),
        };
        assert!((target(Side::Left) - 0.85).abs() < 1e-12);
        assert!((target(Side::Right) - 0.92).abs() < 1e-12);
        // Front plus bogie stays what it was: the bogie keeps its attitude to the frame.
        assert!((obs.leg_swing_rad[2] + target(Side::Left) - 1.6).abs() < 1e-12);
        assert_eq!(
            cmd.cylinder(CylinderId::new(LegKind::Front, Side::Left)),
            CylinderCommand::Hold
        );
    }

    #[test]
    fn differential_length_is_clipped_to_the_stroke() {
        let obs = Observation {
            uphill_side: Side::Right,
            cylinder_min_length_m: [0.55; 6],
            cylinder_max_length_m: [0.65; 6],
            ..Observation::default()
        };
        let mut cmd = Command::hold();
        cmd.set_differential_length(&[LegKind::Front], &obs, &[0.6; 6], 0.08);
        // Downhill is the left: it extends, clipped at the 0.65 m stroke end.
        assert_eq!(
            cmd.cylinder(CylinderId::new(LegKind::Front, Side::Left)),
            CylinderCommand::Length { target_m: 0.65 }
        );
        assert_eq!(
            cmd.cylinder(CylinderId::new(LegKind::Front, Side::Right)),
            CylinderCommand::Length { target_m: 0.55 }
        );
    }

    #[test]
    fn downhill_lean_follows_the_roll_sign_convention() {
        // Uphill on the left, the right side low: positive roll (left up) is a downhill lean.
        let f = FrameState {
            roll_rad: 0.1,
            roll_rate_rad_s: -0.2,
            ..FrameState::default()
        };
        assert_eq!(f.downhill_lean_rad(Side::Left), 0.1);
        assert_eq!(f.downhill_lean_rad(Side::Right), -0.1);
        assert_eq!(f.downhill_lean_rate_rad_s(Side::Right), 0.2);
    }
}
