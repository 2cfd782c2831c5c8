use super::*;
use sim::metrics::LiftoffEvent;

fn context<'a>(scenario: &'a Scenario, chassis: &'a Chassis) -> Context<'a> {
    Context {
        scenario,
        chassis,
        source: "drive_turn.toml",
        files: vec![PathBuf::from("out/summary.json")],
    }
}

fn event(tyre: u8, time_s: f64) -> LiftoffEvent {
    LiftoffEvent {
        time_s,
        tyre,
        confirmed_s: time_s + 0.05,
    }
}

/// The default scenario: 30° slope rising to the left, the turn at 8 s.
fn default_run() -> (Scenario, Chassis) {
    (
        Scenario::load_default(&[]).expect("the default scenario"),
        Chassis::default_asset().expect("the shipped chassis"),
    )
}

#[test]
fn a_rolled_run_says_when_which_frame_and_which_tyres() {
    let (scenario, chassis) = default_run();
    let mut s = Summary::new();
    s.complete();
    s.rollover = true;
    s.rollover_time_s = Some(11.88);
    s.rollover_cause = Some("roll_limit:front_frame".into());
    s.min_index = Some(0.044);
    s.min_index_time_s = Some(11.2);
    s.min_index_polygon = Some(0.031);
    s.min_index_polygon_time_s = Some(11.3);
    s.min_index_polygon_edge = Some("6-4".into());
    // Onset order differs from confirmation order: the uphill front tyre lifts first.
    s.liftoff_events = vec![event(3, 9.1), event(1, 0.35), event(4, 11.5)];
    s.max_cylinder_force_n = Some(16_900.0);
    s.max_cylinder_force_cylinder = Some("front_left".into());
    let text = describe(&s, &context(&scenario, &chassis));
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[1],
        format!(
            "ROLLED OVER at 11.88 s: the front frame rolled past {:.0}° from the slope",
            scenario.rollover.roll_limit_deg
        )
    );
    let line = |label: &str| {
        lines
            .iter()
            .find(|l| l.trim_start().starts_with(label))
            .unwrap_or_else(|| panic!("no line {label} in\n{text}"))
            .to_string()
    };
    assert!(line("least stable index").contains("0.044 (γ = 2.5°) at 11.20 s"));
    assert!(line("least stable index").contains("2-6 axis"), "{text}");
    assert!(line("least polygon index").ends_with("at 11.30 s, edge 6-4"));
    assert!(line("first lift-off").ends_with("tyre 1 (left front, uphill) at 0.35 s"));
    assert!(
        line("first downhill lift-off").ends_with("tyre 4 (right middle, downhill) at 11.50 s")
    );
    assert!(
        line("first after turn start")
            .ends_with("tyre 3 (left middle, uphill) at 9.10 s (the turn starts at 8.00 s)")
    );
    s.tyre_unloaded_fraction = vec![0.97, 0.0, 0.1, 0.0, 0.0, 0.0];
    let text = describe(&s, &context(&scenario, &chassis));
    assert!(
        text.contains("time unloaded            tyre 1 97 %, tyre 3 10 %\n"),
        "{text}"
    );
    let rating = chassis.ratings().max_push_n;
    assert!(line("peak cylinder force").contains(&format!(
        "16.9 kN (front left), {:.0} % of the {:.0} kN thrust rating",
        1.69e6 / rating,
        rating / 1e3
    )));
    assert!(line("files").ends_with("out/summary.json"));
}

#[test]
fn an_upright_run_says_so_and_names_no_lift_off() {
    let (scenario, chassis) = default_run();
    let mut s = Summary::new();
    s.complete();
    let text = describe(&s, &context(&scenario, &chassis));
    assert!(
        text.lines().nth(1) == Some("UPRIGHT: no rollover in 16.00 s"),
        "{text}"
    );
    assert!(text.contains("first lift-off           none"), "{text}");
}

#[test]
fn a_failed_run_leads_with_the_failure() {
    let (scenario, chassis) = default_run();
    let mut s = Summary::new();
    s.fail("stopped at t = 3.000 s: the machine fell through the ground");
    let text = describe(&s, &context(&scenario, &chassis));
    assert_eq!(
        text.lines().nth(1),
        Some("FAILED: stopped at t = 3.000 s: the machine fell through the ground")
    );
}

#[test]
fn the_cylinders_range_reserve_and_the_speed_given_up_are_read_out() {
    let (scenario, chassis) = default_run();
    let mut s = Summary::new();
    s.complete();
    s.min_cylinder_length_m = Some(0.5038);
    s.max_cylinder_length_m = Some(0.6346);
    s.min_stroke_reserve_m = Some(0.0017);
    s.speed_given_up_m_s = Some(1.0332);
    let text = describe(&s, &context(&scenario, &chassis));
    assert!(
        text.contains(
            "cylinder lengths         50.4..63.5 cm, least stroke left while driving straight 1.7 mm"
        ),
        "{text}"
    );
    assert!(
        text.contains("speed given up           1.03 m/s below"),
        "{text}"
    );
}

#[test]
fn a_stall_a_runaway_spinning_and_sliding_wheels_and_a_slide_on_the_brakes_are_read_out() {
    let (scenario, chassis) = default_run();
    let mut s = Summary::new();
    s.complete();
    s.min_speed_m_s = Some(-0.42);
    s.max_overspeed_m_s = Some(0.31);
    s.stalled_time_s = Some(9.5);
    s.runaway_time_s = Some(12.25);
    s.wheel_spin_s = Some(5.45);
    s.wheel_slide_s = Some(2.38);
    s.spin_out_time_s = Some(11.37);
    s.max_sideslip_m_s = Some(4.62);
    let text = describe(&s, &context(&scenario, &chassis));
    for line in [
        "spun out                 at 11.37 s: the rear axle slid sideways, at up to 4.6 m/s",
        "forward speed            -0.42 m/s least, 0.31 m/s over its target at most (below zero: it ran backwards)",
        "drive                    stalled at 9.50 s, held on its brakes; ran away at 12.25 s",
        "wheels spun, slid        5.45 s, 2.38 s",
    ] {
        assert!(text.contains(line), "{line}\n{text}");
    }
    s.min_speed_m_s = Some(-0.004);
    let text = describe(&s, &context(&scenario, &chassis));
    assert!(
        !text.contains("ran backwards"),
        "a machine rocking at a standstill: {text}"
    );
    s.creep_m_s = Some(3.63);
    let text = describe(&s, &context(&scenario, &chassis));
    assert!(
        text.contains("creep                    3.63 m/s: sliding, not held"),
        "{text}"
    );
    s.creep_m_s = Some(2.4e-6);
    let text = describe(&s, &context(&scenario, &chassis));
    assert!(
        text.contains("creep                    0.002 mm/s"),
        "{text}"
    );
}
