#![allow(clippy::unwrap_used)]

use super::*;
use crate::boundary::Side;

const DT: f64 = 0.01;

/// Standing on a 30° slope rising to the left, mid-stroke, the frames parallel to the ground.
fn on_slope() -> Observation {
    Observation {
        dt_s: DT,
        slope_rad: 30f64.to_radians(),
        uphill_side: Side::Left,
        cylinder_length_m: [0.58; 6],
        cylinder_min_length_m: [0.50; 6],
        cylinder_max_length_m: [0.66; 6],
        leg_swing_rad: [0.8; 6],
        edge_gamma_downhill_rad: 0.5,
        edge_gamma_uphill_rad: 1.0,
        ..Observation::default()
    }
}

fn offset(cmd: &Command, g: LegKind, obs: &Observation) -> f64 {
    let down = CylinderId::new(g, obs.downhill_side());
    let up = CylinderId::new(g, obs.uphill_side);
    let len = |id: CylinderId| match cmd.cylinder(id) {
        CylinderCommand::Length { target_m } => target_m,
        other => panic!("{other:?}"),
    };
    let (d, u) = (len(down) - 0.58, 0.58 - len(up));
    assert!((d - u).abs() < 1e-12, "a differential offset: {d} vs {u}");
    d
}

/// The stability part alone: no levelling, no anticipation, no speed limit.
fn stability_only() -> AntiRolloverConfig {
    AntiRolloverConfig {
        levelling: LevellingConfig {
            enabled: false,
            ..LevellingConfig::default()
        },
        anticipation: AnticipationConfig {
            gain_m_per_g: 0.0,
            ..AnticipationConfig::default()
        },
        ..AntiRolloverConfig::default()
    }
}

fn controller(config: AntiRolloverConfig) -> AntiRolloverController {
    AntiRolloverController::new(config, None).unwrap()
}

#[test]
fn levelling_stops_at_the_reserve_on_a_slope_it_cannot_level() {
    // On 30° the frames lean 30° downhill against gravity; the legs cannot take that out.
    let mut c = controller(AntiRolloverConfig::default());
    let obs = on_slope();
    let mut cmd = Command::hold();
    for _ in 0..2000 {
        cmd = c.update(&obs);
    }
    // Room: 0.08 m up from 0.58 to 0.66 and down to 0.50, less the 0.03 m reserve.
    for g in [LegKind::Rear, LegKind::Front] {
        assert!((offset(&cmd, g, &obs) - 0.05).abs() < 1e-9);
    }
    // The bogies follow their front legs.
    assert!(matches!(
        cmd.cylinder(CylinderId::new(LegKind::Bogie, Side::Left)),
        CylinderCommand::Swing { .. }
    ));
}

#[test]
fn the_stability_part_acts_only_below_the_target_and_on_the_weak_side() {
    let config = stability_only();
    // Both edges above 10°: nothing moves.
    let mut c = controller(config.clone());
    let obs = on_slope();
    for _ in 0..100 {
        let cmd = c.update(&obs);
        assert_eq!(offset(&cmd, LegKind::Rear, &obs), 0.0);
    }
    // The downhill edge at 5°: the downhill side rises.
    let mut c = controller(config.clone());
    let weak_down = Observation {
        edge_gamma_downhill_rad: 5f64.to_radians(),
        ..on_slope()
    };
    let cmd = (0..50).map(|_| c.update(&weak_down)).last().unwrap();
    assert!(offset(&cmd, LegKind::Rear, &weak_down) > 0.0);
    // The uphill edge at 5° (a turn downhill at speed): the downhill side comes down, so the
    // loop never tips the machine over its uphill edge.
    let mut c = controller(config);
    let weak_up = Observation {
        edge_gamma_uphill_rad: 5f64.to_radians(),
        ..on_slope()
    };
    let cmd = (0..50).map(|_| c.update(&weak_up)).last().unwrap();
    assert!(offset(&cmd, LegKind::Front, &weak_up) < 0.0);
}

#[test]
fn the_stability_offset_is_released_once_both_edges_recover() {
    let config = AntiRolloverConfig {
        levelling: LevellingConfig {
            enabled: false,
            ..LevellingConfig::default()
        },
        release_s: 0.5,
        ..AntiRolloverConfig::default()
    };
    let mut c = controller(config);
    let weak = Observation {
        edge_gamma_downhill_rad: 0.0,
        ..on_slope()
    };
    let held = (0..100).map(|_| c.update(&weak)).last().unwrap();
    let pushed = offset(&held, LegKind::Rear, &weak);
    assert!(pushed > 0.01, "{pushed}");
    let obs = on_slope();
    let after = (0..300).map(|_| c.update(&obs)).last().unwrap();
    assert!(offset(&after, LegKind::Rear, &obs) < 0.01 * pushed);
}

#[test]
fn anticipation_raises_the_downhill_side_for_a_turn_toward_uphill() {
    let config = AntiRolloverConfig {
        levelling: LevellingConfig {
            enabled: false,
            ..LevellingConfig::default()
        },
        ..AntiRolloverConfig::default()
    };
    // 3 m/s on a 10 m radius: 0.9 m/s² toward downhill for a left turn, uphill on the left.
    for (uphill, curvature, sign) in [
        (Side::Left, 0.1, 1.0),
        (Side::Left, -0.1, -1.0),
        (Side::Right, -0.1, 1.0),
    ] {
        let mut c = controller(config.clone());
        let obs = Observation {
            speed_m_s: 3.0,
            turn_curvature_1_m: curvature,
            uphill_side: uphill,
            ..on_slope()
        };
        let cmd = c.update(&obs);
        let expected = 0.05 * 0.9 / GRAVITY_M_S2;
        assert!((offset(&cmd, LegKind::Rear, &obs) - sign * expected).abs() < 1e-12);
    }
}

fn limiting(gamma_min_deg: f64) -> AntiRolloverConfig {
    AntiRolloverConfig {
        speed_limit: SpeedLimitConfig {
            enabled: true,
            gamma_min_deg,
            min_speed_m_s: 0.5,
            horizon_s: 0.5,
            decel_m_s2: 2.0,
            ..SpeedLimitConfig::default()
        },
        ..AntiRolloverConfig::default()
    }
}

/// Turning toward uphill on a 20 m radius at 2 m/s, the downhill (outer) edge at `gamma_deg`.
fn turning(gamma_deg: f64) -> Observation {
    Observation {
        speed_m_s: 2.0,
        turn_curvature_1_m: 0.05,
        edge_gamma_downhill_rad: gamma_deg.to_radians(),
        ..on_slope()
    }
}

#[test]
fn a_turn_whose_outer_edge_holds_gets_no_brake() {
    let mut c = controller(limiting(5.0));
    // Straight: no limit, even with the outer edge below its least angle and falling, and the
    // waist off straight by the hundredths of a degree it wanders while driving.
    assert_eq!(c.update(&on_slope()).speed_limit_m_s, None);
    for k in 0..50 {
        let obs = Observation {
            speed_m_s: 2.0,
            turn_curvature_1_m: 1e-4,
            edge_gamma_downhill_rad: (4.0 - 0.02 * f64::from(k)).to_radians(),
            ..on_slope()
        };
        assert_eq!(c.update(&obs).speed_limit_m_s, None);
    }
    // A turn with the outer edge steady at 6°, a degree above its least: however sharp the
    // turn, the dynamics ask for no brake.
    let mut c = controller(limiting(5.0));
    for _ in 0..100 {
        assert_eq!(c.update(&turning(6.0)).speed_limit_m_s, None);
    }
}

#[test]
fn a_falling_outer_edge_is_slowed_for_early_enough_to_stop_at_its_least_angle() {
    let mut c = controller(limiting(5.0));
    // The waist turns in (the curvature grows by 0.05 /m per s) and the outer edge falls at
    // 4°/s from 8°, a control tick at a time.
    let rate = 4f64.to_radians();
    let mut gamma = 8f64.to_radians();
    let mut first = None;
    for tick in 0..100 {
        let obs = Observation {
            edge_gamma_downhill_rad: gamma,
            turn_curvature_1_m: 0.02 + 0.05 * DT * f64::from(tick),
            ..turning(0.0)
        };
        if let Some(limit) = c.update(&obs).speed_limit_m_s {
            first = Some((tick, gamma, obs.turn_curvature_1_m, limit));
            break;
        }
        gamma -= rate * DT;
    }
    let (tick, gamma, kappa, limit) =
        first.expect("a limit before the edge reaches its least angle");
    assert!(
        tick > 0 && gamma > 5f64.to_radians(),
        "limited at {gamma} rad"
    );
    // The limit takes out the lateral acceleration that the predicted fall would cost,
    // v² − v_lim² = Δa / κ, over the horizon and the time to brake.
    let g_n = GRAVITY_M_S2 * 30f64.to_radians().cos();
    let falling = c.state.gamma_rate[0];
    let horizon = AnticipationConfig::default().horizon_s;
    let kappa = kappa.max((kappa + horizon * c.state.curvature_rate).abs());
    let excess = |ahead: f64| g_n * (5f64.to_radians().tan() - (gamma + ahead * falling).tan());
    let v1 = (4.0 - excess(0.5) / kappa).max(0.0).sqrt();
    let ahead = 0.5 + (2.0 - v1) / 2.0;
    let expected = (4.0 - excess(ahead) / kappa).max(0.0).sqrt().max(0.5);
    assert!((limit - expected).abs() < 1e-9, "{limit} vs {expected}");
    assert!(limit < 2.0);
}

#[test]
fn a_limit_is_let_go_once_the_path_is_straight() {
    let mut c = controller(limiting(5.0));
    // A turn whose outer edge is below its least angle: limited.
    let limited = c.update(&turning(3.0)).speed_limit_m_s;
    assert!(limited.is_some_and(|l| l < 2.0), "{limited:?}");
    // Straight again, the machine at the limit: let go once the predicted curvature has
    // settled too (0.35 s of the anticipation's filter), not slewed up with the machine,
    // which would keep it 2 s at 0.5 m/s².
    let straight = Observation {
        speed_m_s: limited.unwrap(),
        ..on_slope()
    };
    let released = (1..=200).find(|_| c.update(&straight).speed_limit_m_s.is_none());
    assert!(
        released.is_some_and(|tick| tick <= 50),
        "released at tick {released:?}"
    );
}

#[test]
fn bad_configurations_are_named() {
    let mut config = AntiRolloverConfig::default();
    config.pid.kp = 0.0;
    config.levelling.gain_per_s = 0.0;
    config.gamma_target_deg = 95.0;
    config.anticipation.horizon_s = -1.0;
    let keys: Vec<String> = config
        .problems("controller")
        .into_iter()
        .map(|p| p.key)
        .collect();
    for key in [
        "controller.pid",
        "controller.levelling.gain_per_s",
        "controller.gamma_target_deg",
        "controller.anticipation.horizon_s",
    ] {
        assert!(keys.iter().any(|k| k == key), "{key} not in {keys:?}");
    }
    let nothing = AntiRolloverConfig {
        law: Law::None,
        ..stability_only()
    };
    let problems = nothing.problems("controller");
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert_eq!(problems[0].key, "controller.law");
    let fuzzy = AntiRolloverConfig {
        law: Law::Fuzzy,
        ..AntiRolloverConfig::default()
    };
    assert!(AntiRolloverController::new(fuzzy, None).is_err());
}

#[test]
fn reset_restores_the_first_tick() {
    let mut c = controller(AntiRolloverConfig::default());
    let obs = on_slope();
    let first = c.update(&obs);
    for _ in 0..100 {
        c.update(&obs);
    }
    c.reset();
    assert_eq!(c.update(&obs), first);
}
