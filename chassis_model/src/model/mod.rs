//! The validated, frozen chassis: the description plus what follows from it, and the
//! description's validation (`validate`), which reports every problem with its key path.

use crate::cylinder::{CylinderRatings, SwingMechanism};
use crate::description::{ChassisDescription, CylinderMount, MassProps, WaistAxis};
use crate::error::ChassisError;
use nalgebra::Vector2;
use std::path::Path;

mod validate;

/// The shipped chassis description, embedded so the binary works from any directory.
pub const DEFAULT_CHASSIS_TOML: &str = include_str!("../../../assets/chassis/forest_6wl.toml");
/// The name the embedded description reports errors under.
pub const DEFAULT_CHASSIS_NAME: &str = "assets/chassis/forest_6wl.toml";

/// Left or right side of the machine (vehicle frame: y left). Serialised as `"left"` /
/// `"right"`; the default is the left.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Default,
    serde::Serialize,
    serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    #[default]
    Left,
    Right,
}

impl Side {
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// +1 for left, −1 for right: the sign of y on this side.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    pub fn opposite(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

/// Which of the two frames a body or tyre belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FrameId {
    Front,
    Rear,
}

/// The three kinds of leg swing, each with its own left/right pair of cylinders. Serialised as
/// `"rear"`, `"front"`, `"bogie"` (the cylinder groups of controller configurations).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum LegKind {
    Rear,
    /// Front upper legs.
    Front,
    /// The "人"-shaped bogie legs hinged at the tips of the front upper legs.
    Bogie,
}

impl LegKind {
    /// Model order: rear, front, bogie.
    pub const ALL: [LegKind; 3] = [LegKind::Rear, LegKind::Front, LegKind::Bogie];
}

/// One of the six cylinders (and leg swings), in model order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CylinderId {
    pub kind: LegKind,
    pub side: Side,
}

impl CylinderId {
    /// Model order: rear_left, rear_right, front_left, front_right, bogie_left, bogie_right.
    pub const ALL: [CylinderId; 6] = [
        CylinderId::new(LegKind::Rear, Side::Left),
        CylinderId::new(LegKind::Rear, Side::Right),
        CylinderId::new(LegKind::Front, Side::Left),
        CylinderId::new(LegKind::Front, Side::Right),
        CylinderId::new(LegKind::Bogie, Side::Left),
        CylinderId::new(LegKind::Bogie, Side::Right),
    ];

    pub const fn new(kind: LegKind, side: Side) -> Self {
        Self { kind, side }
    }

    /// Position in [`CylinderId::ALL`].
    pub fn index(self) -> usize {
        let k = match self.kind {
            LegKind::Rear => 0,
            LegKind::Front => 2,
            LegKind::Bogie => 4,
        };
        k + usize::from(self.side == Side::Right)
    }

    /// `rear_left`, `front_right`, ...: the name used in logs and files.
    pub fn name(self) -> &'static str {
        [
            "rear_left",
            "rear_right",
            "front_left",
            "front_right",
            "bogie_left",
            "bogie_right",
        ][self.index()]
    }

    /// The cylinder [`CylinderId::name`] gives `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    pub fn frame(self) -> FrameId {
        match self.kind {
            LegKind::Rear => FrameId::Rear,
            LegKind::Front | LegKind::Bogie => FrameId::Front,
        }
    }
}

/// Where a wheel sits on the machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum WheelMount {
    /// At the tip of a rear leg.
    RearLeg,
    /// The forward wheel of a bogie.
    BogieFront,
    /// The wheel of a bogie nearer the waist.
    BogieRear,
}

/// One of the six tyres, numbered 1..6 as in the paper's Fig. 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Tyre {
    /// 1: left front, 2: right front, 3: left middle, 4: right middle, 5: left rear, 6: right rear.
    pub number: u8,
    pub side: Side,
    pub mount: WheelMount,
}

impl Tyre {
    /// Model order is tyre number order.
    pub const ALL: [Tyre; 6] = [
        Tyre::new(1, Side::Left, WheelMount::BogieFront),
        Tyre::new(2, Side::Right, WheelMount::BogieFront),
        Tyre::new(3, Side::Left, WheelMount::BogieRear),
        Tyre::new(4, Side::Right, WheelMount::BogieRear),
        Tyre::new(5, Side::Left, WheelMount::RearLeg),
        Tyre::new(6, Side::Right, WheelMount::RearLeg),
    ];

    const fn new(number: u8, side: Side, mount: WheelMount) -> Self {
        Self {
            number,
            side,
            mount,
        }
    }

    pub fn index(self) -> usize {
        usize::from(self.number - 1)
    }

    pub fn name(self) -> &'static str {
        [
            "w1_left_front",
            "w2_right_front",
            "w3_left_middle",
            "w4_right_middle",
            "w5_left_rear",
            "w6_right_rear",
        ][self.index()]
    }

    pub fn frame(self) -> FrameId {
        match self.mount {
            WheelMount::RearLeg => FrameId::Rear,
            WheelMount::BogieFront | WheelMount::BogieRear => FrameId::Front,
        }
    }
}

/// A validated chassis description. Built once with [`Chassis::from_toml`] or
/// [`Chassis::load`]; never changed afterwards.
#[derive(Debug, Clone, PartialEq)]
pub struct Chassis {
    desc: ChassisDescription,
    source: String,
    rear_mechanism: SwingMechanism,
    front_mechanism: SwingMechanism,
    bogie_mechanism: SwingMechanism,
    ratings: CylinderRatings,
}

impl Chassis {
    /// The shipped chassis.
    pub fn default_asset() -> Result<Self, ChassisError> {
        Self::from_toml(DEFAULT_CHASSIS_TOML, DEFAULT_CHASSIS_NAME)
    }

    /// Read and validate a chassis file.
    pub fn load(path: &Path) -> Result<Self, ChassisError> {
        let text = std::fs::read_to_string(path).map_err(|source| ChassisError::Read {
            file: path.to_path_buf(),
            source,
        })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// Read a chassis file (the shipped one with `None`) with `set` laid over it: each of its
    /// keys replaces the file's at the same path (tables merged key by key), so a scenario
    /// can vary one value of a machine without a copy of its file. An empty `set` is the file
    /// as it is. Errors name the file, said to carry the scenario's `chassis_set`.
    pub fn load_with(path: Option<&Path>, set: &toml::Table) -> Result<Self, ChassisError> {
        let (text, name) = match path {
            Some(p) => (
                std::fs::read_to_string(p).map_err(|source| ChassisError::Read {
                    file: p.to_path_buf(),
                    source,
                })?,
                p.display().to_string(),
            ),
            None => (
                DEFAULT_CHASSIS_TOML.to_owned(),
                DEFAULT_CHASSIS_NAME.to_owned(),
            ),
        };
        if set.is_empty() {
            return Self::from_toml(&text, &name);
        }
        let source = format!("{name} with the scenario's chassis_set");
        let mut table: toml::Table = toml::from_str(&text).map_err(|e| ChassisError::Parse {
            file: name.clone(),
            key: "(syntax)".to_string(),
            message: toml_message(e, &text),
        })?;
        merge(&mut table, set);
        let desc: ChassisDescription = serde_path_to_error::deserialize(toml::Value::Table(table))
            .map_err(|e| ChassisError::Parse {
                file: source.clone(),
                key: format!("chassis_set.{}", e.path()),
                message: e.into_inner().message().to_string(),
            })?;
        Self::from_description(desc, &source)
    }

    /// Parse and validate a description; `source` names it in errors.
    pub fn from_toml(text: &str, source: &str) -> Result<Self, ChassisError> {
        let desc = parse(text, source)?;
        Self::from_description(desc, source)
    }

    /// Validate a description already in memory.
    pub fn from_description(desc: ChassisDescription, source: &str) -> Result<Self, ChassisError> {
        let problems = validate::problems(&desc);
        if !problems.is_empty() {
            return Err(ChassisError::Invalid {
                file: source.to_string(),
                problems,
            });
        }
        let desc = varied(desc);
        Ok(Self {
            rear_mechanism: rear_mechanism(&desc),
            front_mechanism: front_mechanism(&desc),
            bogie_mechanism: bogie_mechanism(&desc),
            ratings: CylinderRatings::from_hydraulics(&desc.hydraulics),
            desc,
            source: source.to_string(),
        })
    }

    pub fn description(&self) -> &ChassisDescription {
        &self.desc
    }

    /// Where the description came from (a path or the embedded asset's name).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Half the track: lateral distance of every wheel centre from the centre plane.
    pub fn half_track(&self) -> f64 {
        0.5 * self.desc.geometry.track_m
    }

    pub fn wheel_radius(&self) -> f64 {
        self.desc.wheel.radius_m
    }

    /// The swing mechanism (cylinder triangle) of one kind of leg; left and right are mirrors.
    pub fn mechanism(&self, kind: LegKind) -> &SwingMechanism {
        match kind {
            LegKind::Rear => &self.rear_mechanism,
            LegKind::Front => &self.front_mechanism,
            LegKind::Bogie => &self.bogie_mechanism,
        }
    }

    pub fn ratings(&self) -> &CylinderRatings {
        &self.ratings
    }

    /// Mass properties of every body, summed.
    pub fn total_mass(&self) -> f64 {
        total_mass(&self.desc)
    }

    /// Tyre numbers of the paper's tilt axis for a given downhill side.
    pub fn tilt_axis(&self, downhill: Side) -> [Tyre; 2] {
        let numbers = match downhill {
            Side::Right => self.desc.tyres.tilt_axis_right,
            Side::Left => self.desc.tyres.tilt_axis_left,
        };
        numbers.map(|n| Tyre::ALL[usize::from(n - 1)])
    }

    /// The waist axes in order yaw, pitch, roll.
    pub fn waist_axes(&self) -> [&WaistAxis; 3] {
        let w = &self.desc.waist;
        [&w.yaw, &w.pitch, &w.roll]
    }
}

/// The description with its [`Variation`](crate::description::Variation) applied and reset: the
/// load's difference shared between the frames in proportion to their masses (mass and moments
/// scaled, centres of mass kept), the front frame's centre of mass raised, the full load the
/// new total.
fn varied(mut d: ChassisDescription) -> ChassisDescription {
    let v = std::mem::take(&mut d.variation);
    if v.is_nominal() {
        return d;
    }
    let total = total_mass(&d);
    let frames = d.rear_frame.inertial.mass_kg + d.front_frame.inertial.mass_kg;
    let k = 1.0 + (v.total_mass_scale - 1.0) * total / frames;
    for frame in [&mut d.rear_frame, &mut d.front_frame] {
        frame.inertial.mass_kg *= k;
        frame.inertial.inertia_kg_m2 = frame.inertial.inertia_kg_m2.map(|i| i * k);
    }
    d.front_frame.inertial.cm_m[2] += v.front_cm_height_offset_m;
    d.full_load_mass_kg = total_mass(&d);
    d
}

/// `set` laid over `base`: tables merged key by key, any other value replaced.
fn merge(base: &mut toml::Table, set: &toml::Table) {
    for (key, value) in set {
        match (base.get_mut(key), value) {
            (Some(toml::Value::Table(inner)), toml::Value::Table(over)) => merge(inner, over),
            _ => {
                base.insert(key.clone(), value.clone());
            }
        }
    }
}

fn parse(text: &str, source: &str) -> Result<ChassisDescription, ChassisError> {
    let de = toml::Deserializer::parse(text).map_err(|e| ChassisError::Parse {
        file: source.to_string(),
        key: "(syntax)".to_string(),
        message: toml_message(e, text),
    })?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let key = e.path().to_string();
        ChassisError::Parse {
            file: source.to_string(),
            key: if key == "." {
                "(top level)".to_string()
            } else {
                key
            },
            message: toml_message(e.into_inner(), text),
        }
    })
}

/// A TOML error's message with its line and column, on one line.
pub(crate) fn toml_message(mut e: toml::de::Error, text: &str) -> String {
    let message = e.message().to_string();
    e.set_input(Some(text));
    match e.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            format!("{message} (line {line})")
        }
        None => message,
    }
}

pub(crate) fn total_mass(d: &ChassisDescription) -> f64 {
    let per_side = d.rear_leg.inertial.mass_kg
        + d.front_leg.inertial.mass_kg
        + d.bogie.inertial.mass_kg
        + 3.0 * (d.hydraulics.barrel_mass_kg + d.hydraulics.rod_mass_kg);
    d.rear_frame.inertial.mass_kg
        + d.front_frame.inertial.mass_kg
        + 2.0 * per_side
        + 6.0 * d.wheel.mass_kg
}

/// All bodies' mass properties, for checks that treat them alike.
pub(crate) fn inertials(d: &ChassisDescription) -> [(&'static str, &MassProps); 5] {
    [
        ("rear_frame.inertial", &d.rear_frame.inertial),
        ("front_frame.inertial", &d.front_frame.inertial),
        ("rear_leg.inertial", &d.rear_leg.inertial),
        ("front_leg.inertial", &d.front_leg.inertial),
        ("bogie.inertial", &d.bogie.inertial),
    ]
}

fn mechanism(
    pivot: Vector2<f64>,
    mount: &CylinderMount,
    direction: f64,
    min_deg: f64,
    max_deg: f64,
) -> SwingMechanism {
    SwingMechanism {
        pivot,
        base: Vector2::from(mount.base_m),
        rod_end_at_zero: Vector2::from(mount.rod_end_m),
        direction,
        swing_min_rad: min_deg.to_radians(),
        swing_max_rad: max_deg.to_radians(),
    }
}

// The rear leg points backwards at swing zero and swings down: from −x towards −z, which in the
// [x, z] plane turns x towards z. The front leg and the bogie point forwards and swing down,
// turning z towards x.
pub(crate) fn rear_mechanism(d: &ChassisDescription) -> SwingMechanism {
    let l = &d.rear_leg;
    let p = d.geometry.rear_pivot_m;
    mechanism(
        Vector2::from(p),
        &l.cylinder,
        1.0,
        l.swing_min_deg,
        l.swing_max_deg,
    )
}

pub(crate) fn front_mechanism(d: &ChassisDescription) -> SwingMechanism {
    let l = &d.front_leg;
    let g = &d.geometry;
    let pivot = Vector2::new(g.waist_to_front_pivot_m, g.front_pivot_z_m);
    mechanism(pivot, &l.cylinder, -1.0, l.swing_min_deg, l.swing_max_deg)
}

/// The bogie's mechanism lives in the front leg's frame: its hinge is the leg's tip.
pub(crate) fn bogie_mechanism(d: &ChassisDescription) -> SwingMechanism {
    let b = &d.bogie;
    let pivot = Vector2::new(d.front_leg.length_m, 0.0);
    mechanism(pivot, &b.cylinder, -1.0, b.swing_min_deg, b.swing_max_deg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_order_names_and_kinds() {
        for (i, c) in CylinderId::ALL.into_iter().enumerate() {
            assert_eq!(c.index(), i);
            assert_eq!(CylinderId::from_name(c.name()), Some(c));
            assert_eq!(CylinderId::new(c.kind, c.side), c);
            assert_eq!(c.kind, LegKind::ALL[i / 2]);
        }
        assert_eq!(CylinderId::from_name("middle_left"), None);
        // Ordering follows model order, as the index does.
        assert!(CylinderId::ALL.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(Side::default(), Side::Left);
    }

    #[test]
    fn a_varied_machine_carries_its_load_on_the_frames() {
        let nominal = Chassis::load_with(None, &toml::Table::new()).expect("shipped chassis");
        let set: toml::Table =
            toml::from_str("[variation]\ntotal_mass_scale = 1.1\nfront_cm_height_offset_m = 0.05")
                .expect("table");
        let varied = Chassis::load_with(None, &set).expect("varied chassis");
        let (n, v) = (nominal.description(), varied.description());
        // The total is the scaled one, and the full load says so (checked again on a reload).
        assert!((varied.total_mass() - 1.1 * nominal.total_mass()).abs() < 1e-9);
        assert_eq!(v.full_load_mass_kg, varied.total_mass());
        // Only the frames carry the difference, each by one factor; the legs are the same.
        let k = v.rear_frame.inertial.mass_kg / n.rear_frame.inertial.mass_kg;
        assert!(
            (v.front_frame.inertial.mass_kg / n.front_frame.inertial.mass_kg - k).abs() < 1e-12
        );
        assert!(
            (v.rear_frame.inertial.inertia_kg_m2[1] / n.rear_frame.inertial.inertia_kg_m2[1] - k)
                .abs()
                < 1e-12
        );
        assert_eq!(v.front_leg, n.front_leg);
        // The front frame's centre of mass is raised, the rear one's is where it was.
        assert!(
            (v.front_frame.inertial.cm_m[2] - n.front_frame.inertial.cm_m[2] - 0.05).abs() < 1e-12
        );
        assert_eq!(v.rear_frame.inertial.cm_m, n.rear_frame.inertial.cm_m);
        // Applied once: the description held has no variation left to apply again.
        assert!(v.variation.is_nominal());
        let again = Chassis::from_description(v.clone(), "again").expect("reloads");
        assert_eq!(again.description(), v);
    }

    #[test]
    fn serde_names_are_snake_case() {
        #[derive(serde::Deserialize)]
        struct Names {
            kinds: Vec<LegKind>,
            side: Side,
        }
        let n: Names = toml::from_str("kinds = [\"rear\", \"front\", \"bogie\"]\nside = \"right\"")
            .expect("snake_case names");
        assert_eq!(n.kinds, LegKind::ALL.to_vec());
        assert_eq!(n.side, Side::Right);
        assert!(toml::from_str::<Names>("kinds = [\"Rear\"]\nside = \"left\"").is_err());
    }
}
