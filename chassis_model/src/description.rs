//! The chassis description as written in the asset file (serde), before validation.
//!
//! Coordinates: every body frame has x forward, y left, z up when the machine stands straight.
//! The rear frame's origin is the waist centre W (where the steering, pitch and roll axes of the
//! waist meet); the front frame's origin coincides with W at zero waist angles. A leg's frame has
//! its origin on the leg's hinge axis and is parallel to its parent's frame at swing angle zero.
//! Points of the swing mechanisms are given in the plane of the leg, as `[x, z]`.

use serde::{Deserialize, Serialize};

/// The whole description file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChassisDescription {
    pub name: String,
    /// Total mass of the machine at full load; the body masses must add up to it.
    pub full_load_mass_kg: f64,
    pub geometry: Geometry,
    pub wheel: Wheel,
    pub rear_frame: FrameBody,
    pub front_frame: FrameBody,
    pub waist: Waist,
    pub rear_leg: RearLeg,
    pub front_leg: FrontLeg,
    pub bogie: Bogie,
    pub hydraulics: Hydraulics,
    pub drive: Drive,
    pub nominal_pose: NominalPose,
    pub tyres: Tyres,
    /// How this machine departs from the one described above, for the values an engineer does
    /// not know exactly (a sweep draws them as `chassis_set.variation.*`); none by default.
    #[serde(default, skip_serializing_if = "Variation::is_nominal")]
    pub variation: Variation,
}

/// The machine's departure from its description: the load's mass and the height of its centre
/// of mass on the front frame. Applied once when the chassis is built
/// ([`crate::Chassis::from_description`]): the description it holds then carries the changed
/// masses and this section back at its default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Variation {
    /// The machine's total mass as a multiple of `full_load_mass_kg`. The difference is load:
    /// it is shared between the two frames in proportion to their masses, each frame's mass and
    /// moments of inertia scaled by one factor, its centre of mass where it was.
    pub total_mass_scale: f64,
    /// How far the front frame's centre of mass (where the front load rides) is raised, m.
    pub front_cm_height_offset_m: f64,
}

impl Default for Variation {
    fn default() -> Self {
        Variation {
            total_mass_scale: 1.0,
            front_cm_height_offset_m: 0.0,
        }
    }
}

impl Variation {
    /// Whether this is the machine as described.
    pub fn is_nominal(&self) -> bool {
        *self == Variation::default()
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    /// Track 2a: lateral distance between left and right wheel centres (Table 1).
    pub track_m: f64,
    /// b: waist axis to the front frame's articulation point, the front leg hinge (Table 1).
    pub waist_to_front_pivot_m: f64,
    /// Height of the front leg hinge above W in the front frame.
    pub front_pivot_z_m: f64,
    /// Rear leg hinge `[x, z]` in the rear frame.
    pub rear_pivot_m: [f64; 2],
    /// Lateral distance from the centre plane to the plane in which legs and cylinders swing.
    pub leg_plane_half_width_m: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wheel {
    pub radius_m: f64,
    pub width_m: f64,
    pub mass_kg: f64,
    /// Principal moments about the wheel's centre: `[x, y (axle), z]`.
    pub inertia_kg_m2: [f64; 3],
    /// Tyre-ground Coulomb friction coefficient.
    pub friction: f64,
    /// The tyre's radial spring and damper (N/m, N·s/m) and its travel before the rim
    /// bottoms out (m).
    pub radial_stiffness_n_m: f64,
    pub radial_damping_n_s_m: f64,
    pub radial_travel_m: f64,
    /// The holding torque of each wheel's parking brake, N·m.
    pub brake_torque_n_m: f64,
}

/// A rigid body with mass properties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassProps {
    pub mass_kg: f64,
    /// Centre of mass in the body's frame.
    pub cm_m: [f64; 3],
    /// Principal moments about the centre of mass, along the body frame's axes.
    pub inertia_kg_m2: [f64; 3],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameBody {
    pub inertial: MassProps,
    /// Collision/visual box of the frame: centre and half extents in the frame's coordinates.
    pub box_center_m: [f64; 3],
    pub box_half_extents_m: [f64; 3],
}

/// How one rotation of the waist behaves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)]
pub enum WaistAxis {
    /// Rigid: the angle stays at zero.
    Locked,
    /// Passive between limits.
    Free { min_deg: f64, max_deg: f64 },
    /// Driven to a target between limits, with a rate and a torque limit.
    Actuated {
        min_deg: f64,
        max_deg: f64,
        max_rate_deg_s: f64,
        max_torque_n_m: f64,
    },
}

impl WaistAxis {
    /// The range of angles this axis can take, in degrees.
    pub fn range_deg(&self) -> (f64, f64) {
        match *self {
            WaistAxis::Locked => (0.0, 0.0),
            WaistAxis::Free { min_deg, max_deg }
            | WaistAxis::Actuated {
                min_deg, max_deg, ..
            } => (min_deg, max_deg),
        }
    }
}

/// The waist: yaw (steering, about the rear frame's z), then pitch (about y), then roll (about
/// x), in that order from the rear frame to the front frame, all through W.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Waist {
    pub yaw: WaistAxis,
    pub pitch: WaistAxis,
    pub roll: WaistAxis,
}

/// The hydraulic cylinder of one leg swing: base B on the parent, rod end C on the leg.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderMount {
    /// B, `[x, z]` in the parent body's frame.
    pub base_m: [f64; 2],
    /// C, `[x, z]` in the leg's frame (relative to the hinge, leg at swing angle zero).
    pub rod_end_m: [f64; 2],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RearLeg {
    /// l1, hinge to wheel centre (Table 1).
    pub length_m: f64,
    /// θ1, θ2 range (Table 1): angle of the leg below the rear frame's backward axis.
    pub swing_min_deg: f64,
    pub swing_max_deg: f64,
    pub inertial: MassProps,
    pub cylinder: CylinderMount,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrontLeg {
    /// l2, hinge to the bogie hinge (Table 1).
    pub length_m: f64,
    /// θ3, θ4 range (Table 1): angle of the leg below the front frame's forward axis.
    pub swing_min_deg: f64,
    pub swing_max_deg: f64,
    pub inertial: MassProps,
    pub cylinder: CylinderMount,
}

/// The 人-shaped leg: a bogie hinged at the tip of the front leg, two arms, a wheel on each.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bogie {
    /// l3, hinge to each wheel centre (Table 1).
    pub arm_length_m: f64,
    /// ϕ, angle between the two arms (Table 1).
    pub arm_angle_deg: f64,
    /// θ5, θ6 range (Table 1): angle between the front leg's axis and the bogie's bisector.
    pub swing_min_deg: f64,
    pub swing_max_deg: f64,
    pub inertial: MassProps,
    /// Base on the front leg, rod end on the bogie.
    pub cylinder: CylinderMount,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hydraulics {
    pub bore_m: f64,
    pub rod_m: f64,
    pub supply_pressure_pa: f64,
    pub pump_flow_l_min: f64,
    /// Retracted length minus stroke must be at least this (gland, piston, end eyes).
    pub min_dead_length_m: f64,
    pub barrel_mass_kg: f64,
    pub rod_mass_kg: f64,
    /// Effective bulk modulus of the oil with its hoses, Pa.
    pub bulk_modulus_pa: f64,
    /// Oil in each chamber's hose and valve port, L.
    pub hose_volume_l: f64,
    /// Oil left in each chamber at its stroke end, L.
    pub dead_volume_l: f64,
    /// Viscous damping of the seals and valve, N·s/m.
    pub damping_n_s_m: f64,
    /// Rotational inertia added about every leg hinge, kg·m² (an armature: the reflected
    /// inertia of the drive).
    pub hinge_armature_kg_m2: f64,
    /// First-order lag of each cylinder's proportional valve, s (0: none). Left out, 0.030.
    #[serde(default = "Hydraulics::default_valve_time_constant_s")]
    pub valve_time_constant_s: f64,
    /// Proportional gain of each cylinder's length servo, 1/s (rod speed per metre of length
    /// error). Left out, 5.0.
    #[serde(default = "Hydraulics::default_servo_gain_per_s")]
    pub servo_gain_per_s: f64,
    /// Width of the cushion at each stroke end, m: the speed toward an end tapers to zero over
    /// it. Left out, 0.005.
    #[serde(default = "Hydraulics::default_end_band_m")]
    pub end_band_m: f64,
}

impl Hydraulics {
    /// The valve lag of a description that leaves it out, s: the shipped chassis' value.
    pub const DEFAULT_VALVE_TIME_CONSTANT_S: f64 = 0.030;
    /// The servo gain of a description that leaves it out, 1/s: the shipped chassis' value.
    pub const DEFAULT_SERVO_GAIN_PER_S: f64 = 5.0;
    /// The cushion band of a description that leaves it out, m: the shipped chassis' value.
    pub const DEFAULT_END_BAND_M: f64 = 0.005;

    fn default_valve_time_constant_s() -> f64 {
        Self::DEFAULT_VALVE_TIME_CONSTANT_S
    }

    fn default_servo_gain_per_s() -> f64 {
        Self::DEFAULT_SERVO_GAIN_PER_S
    }

    fn default_end_band_m() -> f64 {
        Self::DEFAULT_END_BAND_M
    }
}

/// The hydrostatic wheel drive: one pump feeding the six wheel motors in parallel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drive {
    /// Each wheel motor's displacement, cm³ per revolution.
    pub motor_displacement_cc_rev: f64,
    /// Relief setting of the drive circuit, Pa: with the displacement, the torque limit.
    pub relief_pressure_pa: f64,
    /// Oil between pump and motors (lines and motor ports), L.
    pub line_volume_l: f64,
    /// Effective bulk modulus of that oil, Pa.
    pub bulk_modulus_pa: f64,
    /// The six motors' leakage together, L/min per MPa of pressure difference.
    pub leakage_l_min_mpa: f64,
    /// The pump's largest flow, L/min.
    pub max_pump_flow_l_min: f64,
    /// Proportional gain of the speed controller on the pump's flow, per unit speed error.
    pub speed_gain: f64,
    /// Its integral gain, 1/s.
    pub speed_integral_per_s: f64,
    /// Slip allowance of each motor's anti-spin valve (0.3: throttled 30 % above the machine's
    /// speed).
    pub anti_spin_slip: f64,
    /// The anti-spin valves' time constant, s.
    pub anti_spin_response_s: f64,
    /// The pump's control slews the speed it follows down no faster than this, m/s²: a
    /// commanded drop in speed is braked at most this hard.
    pub max_decel_m_s2: f64,
    /// The service brakes (the wheel motors' multi-disc brakes, `wheel.brake_torque_n_m`): the
    /// time constant with which their torque follows what is asked of them, s.
    pub brake_response_s: f64,
    /// Driving, the brakes join the drive once the machine runs this much faster than its
    /// target, m/s, with their whole torque this much faster (linear between).
    pub brake_overspeed_start_m_s: f64,
    pub brake_overspeed_full_m_s: f64,
    /// Hill-hold: commanded forward, a machine slower than this with the drive at its relief,
    /// or rolling back faster than this, is stopped and held on its brakes until the drive
    /// carries what they hold, m/s.
    pub hill_hold_speed_m_s: f64,
}

/// The assembly pose: the swing angles at which the machine is built and parked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NominalPose {
    pub rear_swing_deg: f64,
    pub front_swing_deg: f64,
    pub bogie_swing_deg: f64,
}

/// Which tyres form the paper's tilt axis on each side.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tyres {
    /// Tyre numbers (1..6) of the tilt axis when the downhill side is the right side.
    pub tilt_axis_right: [u8; 2],
    /// The same when the downhill side is the left side.
    pub tilt_axis_left: [u8; 2],
}
