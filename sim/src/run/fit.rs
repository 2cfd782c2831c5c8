//! The controller fitted to the machine on its slope, before the run: what the legs can reach
//! there and how strongly they move the stability measures. A target the legs cannot reach is a
//! warning (the loop would drive the cylinders to their ends and hold them there); gains that
//! make the loop unstable are an error, with the key.
//!
//! The machine is analysed standing ([`chassis_model::standing::analyse_on_slope`]) at its
//! assembly pose, and with the rear and front pairs moved differentially by an offset (the
//! downhill cylinder longer, the uphill one shorter, each bogie following its front leg the
//! other way), as every controller here drives them.
//!
//! The loop's gain is judged in discrete time: a loop that answers the error with a cylinder
//! rate `k e` integrates it, so with the plant's gain `K` (the measure's change per metre of
//! offset) and the control period `T` the error decays by the factor `1 − k K T` per tick;
//! `k K T ≥ 2` diverges, and `k K T > 1` overshoots every tick.

use crate::scenario::{ControllerConfig, Problem, Scenario};
use chassis_model::kinematics::Kinematics;
use chassis_model::standing::analyse_on_slope;
use chassis_model::steering::SideSlope;
use chassis_model::{Chassis, CylinderId, LegKind, Pose, Side, Tyre};
use controllers::anti_rollover::Law;

/// The differential offset by which the plant's gain is taken, m.
const PROBE_M: f64 = 0.005;

/// What the legs can do on the slope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    /// The paper's index about the downhill axis, at the assembly pose and with the pairs at
    /// the largest offset the strokes allow.
    pub index_at_rest: f64,
    pub index_reachable: f64,
    /// The support polygon's weakest edge as the angle γ, the same two ways, rad.
    pub gamma_at_rest_rad: f64,
    pub gamma_reachable_rad: f64,
    /// Their change per metre of offset at the assembly pose.
    pub index_per_m: f64,
    pub gamma_per_m: f64,
}

/// The pose with the rear and front pairs at a differential offset `u` (m) about the assembly
/// pose, `None` if a length leaves its stroke.
fn offset_pose(chassis: &Chassis, uphill: Side, u: f64) -> Option<Pose> {
    let nominal = Pose::nominal(chassis);
    let mut pose = nominal;
    for kind in [LegKind::Rear, LegKind::Front] {
        let m = chassis.mechanism(kind);
        let (lo, hi) = m.stroke_limits();
        for (side, sign) in [(uphill.opposite(), 1.0), (uphill, -1.0)] {
            let id = CylinderId::new(kind, side);
            let length = m.length(nominal.swing(id)) + sign * u;
            if !(lo - 1e-9..=hi + 1e-9).contains(&length) {
                return None;
            }
            pose.set_swing(id, m.swing_from_length(length)?);
        }
    }
    for side in [Side::Left, Side::Right] {
        let front = CylinderId::new(LegKind::Front, side);
        let bogie = CylinderId::new(LegKind::Bogie, side);
        let swing = nominal.swing(bogie) + nominal.swing(front) - pose.swing(front);
        pose.set_swing(bogie, swing);
    }
    Some(pose)
}

/// The largest differential offset the strokes allow about the assembly pose, to the
/// millimetre below: the least room of a downhill cylinder to extend or an uphill one to
/// retract, over the rear and front pairs.
fn largest_offset_m(chassis: &Chassis, uphill: Side) -> f64 {
    let nominal = Pose::nominal(chassis);
    let room = [LegKind::Rear, LegKind::Front]
        .into_iter()
        .flat_map(|kind| {
            let m = chassis.mechanism(kind);
            let (lo, hi) = m.stroke_limits();
            let length = |side| m.length(nominal.swing(CylinderId::new(kind, side)));
            [hi - length(uphill.opposite()), length(uphill) - lo]
        })
        .fold(f64::INFINITY, f64::min);
    ((room + 1e-9) * 1e3).floor().max(0.0) * 1e-3
}

/// The room each levelled pair (rear, front) has from the assembly pose, m: the most its
/// differential offset can move either way before one of its two cylinders meets a stroke end.
fn levelling_room_m(chassis: &Chassis, uphill: Side) -> [(LegKind, f64); 2] {
    let nominal = Pose::nominal(chassis);
    [LegKind::Rear, LegKind::Front].map(|kind| {
        let m = chassis.mechanism(kind);
        let (lo, hi) = m.stroke_limits();
        let length = |side| m.length(nominal.swing(CylinderId::new(kind, side)));
        let (down, up) = (length(uphill.opposite()), length(uphill));
        let raise = (hi - down).min(up - lo);
        let lower = (down - lo).min(hi - up);
        (kind, raise.max(lower))
    })
}

/// A levelling reserve that leaves no room in either pair: levelling would drive nothing for the
/// whole run, as a gain of 0 would (which the configuration refuses).
fn reserve_leaves_no_room(
    chassis: &Chassis,
    uphill: Side,
    levelling: &controllers::anti_rollover::LevellingConfig,
) -> Option<Problem> {
    let rooms = levelling_room_m(chassis, uphill);
    let most = rooms.iter().map(|r| r.1).fold(0.0, f64::max);
    if !levelling.enabled || levelling.reserve_m < most {
        return None;
    }
    let strokes: Vec<String> = [LegKind::Rear, LegKind::Front, LegKind::Bogie]
        .into_iter()
        .map(|kind| {
            let (lo, hi) = chassis.mechanism(kind).stroke_limits();
            format!("{} {:.3} m", leg_name(kind), hi - lo)
        })
        .collect();
    let room: Vec<String> = rooms
        .iter()
        .map(|(kind, r)| format!("{} {r:.3} m", leg_name(*kind)))
        .collect();
    Some(Problem::new(
        "controller.levelling.reserve_m",
        format!(
            "{} m leaves levelling no stroke to move in: the cylinders' strokes are {}, and from \
             the assembly pose the levelled pairs can move {} at most, so levelling would drive \
             nothing for the whole run (keep the reserve below {most:.3} m, or set \
             levelling.enabled = false)",
            levelling.reserve_m,
            strokes.join(", "),
            room.join(", ")
        ),
    ))
}

/// A leg's name as its cylinders' keys spell it.
fn leg_name(kind: LegKind) -> &'static str {
    match kind {
        LegKind::Rear => "rear",
        LegKind::Front => "front",
        LegKind::Bogie => "bogie",
    }
}

/// The mean roll toward the uphill side of the two frames when the pairs are offset by `u` (m):
/// each frame's downhill wheels lowered against its uphill ones over its track, from the
/// kinematics (every wheel staying on the ground, the small-angle rise of that side). `None` if
/// a length leaves its stroke.
fn roll_for_offset(chassis: &Chassis, uphill: Side, u: f64) -> Option<f64> {
    let k = Kinematics::new(chassis);
    let before = k.configuration(&Pose::nominal(chassis));
    let after = k.configuration(&offset_pose(chassis, uphill, u)?);
    let frame_roll = |tyres: &[Tyre]| {
        let mean = |side: Side, f: &dyn Fn(Tyre) -> f64| {
            let on: Vec<f64> = tyres
                .iter()
                .filter(|t| t.side == side)
                .map(|&t| f(t))
                .collect();
            on.iter().sum::<f64>() / on.len() as f64
        };
        let dz = |t: Tyre| after.wheel_centres[t.index()].z - before.wheel_centres[t.index()].z;
        let y = |t: Tyre| before.wheel_centres[t.index()].y;
        let track = (mean(Side::Left, &y) - mean(Side::Right, &y)).abs();
        (mean(uphill, &dz) - mean(uphill.opposite(), &dz)) / track
    };
    let (front, rear): (Vec<Tyre>, Vec<Tyre>) = Tyre::ALL
        .into_iter()
        .partition(|t| t.frame() == chassis_model::FrameId::Front);
    Some(0.5 * (frame_roll(&front) + frame_roll(&rear)))
}

/// What the legs of `chassis` can reach on a side slope of `slope_rad` rising to `uphill`: the
/// machine standing at its assembly pose, and its measures moved by the frames' roll for the
/// largest offset the strokes allow (the index about the downhill axis and the weakest edge
/// both turn by that roll).
pub fn reach(chassis: &Chassis, slope_rad: f64, uphill: Side) -> Reach {
    let slope = SideSlope {
        slope_rad,
        uphill,
        gravity_m_s2: chassis_model::GRAVITY_M_S2,
    };
    let standing = analyse_on_slope(chassis, &Pose::nominal(chassis), &slope);
    let index_at_rest = standing.paper_axis.index;
    let gamma_at_rest_rad = standing
        .polygon_min
        .map_or(standing.paper_axis.angle_rad, |(_, _, e)| e.angle_rad);
    let largest = largest_offset_m(chassis, uphill);
    let roll = roll_for_offset(chassis, uphill, largest).unwrap_or(0.0);
    let per_m = roll_for_offset(chassis, uphill, PROBE_M).unwrap_or(0.0) / PROBE_M;
    let paper_gamma = index_at_rest.atan();
    Reach {
        index_at_rest,
        index_reachable: (paper_gamma + roll).tan(),
        gamma_at_rest_rad,
        gamma_reachable_rad: gamma_at_rest_rad + roll,
        index_per_m: per_m / paper_gamma.cos().powi(2),
        gamma_per_m: per_m,
    }
}

/// The problems (errors) and warnings of the scenario's controller on its chassis and slope.
pub fn controller_fit(scenario: &Scenario, chassis: &Chassis) -> (Vec<Problem>, Vec<String>) {
    if matches!(
        scenario.controller,
        ControllerConfig::None {} | ControllerConfig::Fmu(_)
    ) {
        return (Vec::new(), Vec::new());
    }
    let slope_deg = scenario.terrain.slope_deg();
    let r = reach(
        chassis,
        slope_deg.to_radians(),
        scenario.terrain.uphill_side(),
    );
    let t = scenario.timing.control_period_s;
    let mut problems = Vec::new();
    let mut warnings = Vec::new();
    let mut gains: Vec<(&str, f64, f64, String)> = Vec::new();
    let unreachable = |key: &str, target: f64| {
        format!(
            "{key}: the index target {target} is above the {:.3} the legs can reach on this \
             {slope_deg}° slope (at rest {:.3}, every driven cylinder at its stroke end): the \
             loop will drive the cylinders to their ends and hold them there",
            r.index_reachable, r.index_at_rest
        )
    };
    match &scenario.controller {
        ControllerConfig::Pid(c) => {
            if c.measurement.is_index() && c.target > r.index_reachable {
                warnings.push(unreachable("controller.target", c.target));
            }
            if c.measurement.is_index() && c.output == controllers::OutputMode::RateMS {
                gains.push((
                    "controller.kp",
                    c.kp,
                    r.index_per_m,
                    format!("kp = {}", c.kp),
                ));
            }
        }
        ControllerConfig::Fuzzy(c) => {
            if c.measurement.is_index() && c.target > r.index_reachable {
                warnings.push(unreachable("controller.target", c.target));
            }
        }
        ControllerConfig::AntiRollover(c) => {
            let uphill = scenario.terrain.uphill_side();
            problems.extend(reserve_leaves_no_room(chassis, uphill, &c.levelling));
            let target = c.gamma_target_deg.to_radians();
            if target > r.gamma_reachable_rad {
                warnings.push(format!(
                    "controller.gamma_target_deg: {}° is above the {:.1}° the legs can reach on the \
                     weakest edge on this {slope_deg}° slope: the stability part will use the \
                     stroke reserve while the machine drives straight",
                    c.gamma_target_deg,
                    r.gamma_reachable_rad.to_degrees()
                ));
            }
            // Within a degree of the standing machine's own angle the capacity is nil: the
            // contour-holding steering alone slows the machine to its least speed.
            if c.speed_limit.enabled
                && c.speed_limit.gamma_min_deg.to_radians()
                    >= r.gamma_at_rest_rad - 1f64.to_radians()
            {
                warnings.push(format!(
                    "controller.speed_limit.gamma_min_deg: {}° is not a degree below the {:.1}° of \
                     the weakest edge of the machine standing on this {slope_deg}° slope: the \
                     machine will be held at min_speed_m_s whenever it steers toward the uphill \
                     side, however little",
                    c.speed_limit.gamma_min_deg,
                    r.gamma_at_rest_rad.to_degrees()
                ));
            }
            match c.law {
                Law::Pid => gains.push((
                    "controller.pid.kp",
                    c.pid.kp,
                    r.gamma_per_m,
                    format!("kp = {}", c.pid.kp),
                )),
                // The rule base's output against its error input is at most about one universe
                // unit per unit near zero (the shipped tables).
                Law::Fuzzy => gains.push((
                    "controller.fuzzy.ku_m_s",
                    c.fuzzy.ku_m_s * c.fuzzy.ke,
                    r.gamma_per_m,
                    format!("ke · ku_m_s = {}", c.fuzzy.ke * c.fuzzy.ku_m_s),
                )),
                Law::None => {}
            }
        }
        ControllerConfig::None {} | ControllerConfig::Fmu(_) => {}
    }
    // `k` the rate per unit of error (m/s), `per_m` the plant's gain.
    for (key, k, per_m, what) in gains {
        let gain = k * per_m.abs() * t;
        if gain >= 2.0 {
            problems.push(Problem::new(
                key,
                format!(
                    "the loop is unstable: {what} gives a loop gain per control tick of {gain:.2} \
                     (≥ 2 diverges; the legs move the measure by {per_m:.3} per metre here, the \
                     control period is {t} s)"
                ),
            ));
        } else if gain > 1.0 {
            warnings.push(format!(
                "{key}: {what} gives a loop gain per control tick of {gain:.2}: above 1 the loop \
                 overshoots at every tick"
            ));
        }
    }
    (problems, warnings)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    fn scenario(controller: &str) -> Scenario {
        let sets = vec![format!("controller={controller}")];
        Scenario::load_default(&sets).unwrap()
    }

    #[test]
    fn raising_the_downhill_side_raises_the_downhill_index_up_to_what_the_strokes_allow() {
        let chassis = Chassis::default_asset().unwrap();
        let r = reach(&chassis, 30f64.to_radians(), Side::Left);
        assert!(r.index_per_m > 0.0, "{r:?}");
        assert!(r.index_reachable > r.index_at_rest, "{r:?}");
        assert!(r.index_reachable < 0.5, "{r:?}");
    }

    #[test]
    fn the_largest_offset_is_the_last_millimetre_within_the_strokes() {
        let chassis = Chassis::default_asset().unwrap();
        for uphill in [Side::Left, Side::Right] {
            let u = largest_offset_m(&chassis, uphill);
            assert!(u > 0.0);
            assert!(offset_pose(&chassis, uphill, u).is_some(), "{u}");
            assert!(offset_pose(&chassis, uphill, u + 1e-3).is_none(), "{u}");
        }
    }

    #[test]
    fn the_papers_target_on_the_30_degree_slope_is_out_of_reach() {
        let chassis = Chassis::default_asset().unwrap();
        let (problems, warnings) =
            controller_fit(&scenario("{ type = \"pid\", target = 0.5 }"), &chassis);
        assert!(problems.is_empty(), "{problems:?}");
        assert!(
            warnings
                .iter()
                .any(|w| w.starts_with("controller.target: the index target 0.5")),
            "{warnings:?}"
        );
        let (_, warnings) = controller_fit(&scenario("{ type = \"pid\", target = 0.1 }"), &chassis);
        assert!(warnings.is_empty(), "{warnings:?}");
    }

    #[test]
    fn a_gain_that_makes_the_loop_diverge_is_an_error_naming_its_key() {
        let chassis = Chassis::default_asset().unwrap();
        let (problems, _) = controller_fit(
            &scenario("{ type = \"anti_rollover\", pid = { kp = 1e6 } }"),
            &chassis,
        );
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert_eq!(problems[0].key, "controller.pid.kp");
        assert!(problems[0].message.contains("unstable"), "{problems:?}");
        let (problems, warnings) =
            controller_fit(&scenario("{ type = \"anti_rollover\" }"), &chassis);
        assert!(
            problems.is_empty() && warnings.is_empty(),
            "{problems:?} {warnings:?}"
        );
    }

    #[test]
    fn a_levelling_reserve_beyond_every_stroke_is_an_error_naming_the_strokes() {
        let chassis = Chassis::default_asset().unwrap();
        let (problems, _) = controller_fit(
            &scenario("{ type = \"anti_rollover\", levelling = { reserve_m = 0.2 } }"),
            &chassis,
        );
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert_eq!(problems[0].key, "controller.levelling.reserve_m");
        let m = &problems[0].message;
        assert!(
            m.starts_with("0.2 m") && m.contains("rear 0.150 m") && m.contains("bogie 0.051 m"),
            "{m}"
        );
        // Switched off, the reserve is never used; the shipped reserve leaves room.
        for levelling in [
            "{ enabled = false, reserve_m = 0.2 }",
            "{ reserve_m = 0.03 }",
        ] {
            let text = format!("{{ type = \"anti_rollover\", levelling = {levelling} }}");
            let (problems, _) = controller_fit(&scenario(&text), &chassis);
            assert!(problems.is_empty(), "{levelling}: {problems:?}");
        }
    }

    #[test]
    fn the_levelling_room_is_where_a_pairs_cylinder_meets_its_stroke_end() {
        let chassis = Chassis::default_asset().unwrap();
        for (kind, room) in levelling_room_m(&chassis, Side::Left) {
            let (lo, hi) = chassis.mechanism(kind).stroke_limits();
            assert!(room > 0.0 && room < hi - lo, "{kind:?}: {room}");
        }
    }

    #[test]
    fn a_speed_limit_above_the_standing_machines_edge_is_named() {
        let chassis = Chassis::default_asset().unwrap();
        let (_, warnings) = controller_fit(
            &scenario(
                "{ type = \"anti_rollover\", speed_limit = { enabled = true, gamma_min_deg = 30.0 } }",
            ),
            &chassis,
        );
        assert!(
            warnings
                .iter()
                .any(|w| w.starts_with("controller.speed_limit.gamma_min_deg")),
            "{warnings:?}"
        );
    }
}
