use super::map::Cell;
use super::results::crossing;
use super::*;

fn sweep(text: &str) -> Result<Sweep, SweepError> {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sweeps");
    Sweep::from_str_with_base(text, "t.toml", &dir)
}

const BASE: &str = "name = \"t\"\nbase = \"../paper/drive_turn_30deg_9ms.toml\"\n";

#[test]
fn ranges_include_both_ends_and_keep_integers() {
    let s = sweep(&format!(
        "{BASE}[[axis]]\nkey = \"manoeuvre.speed_m_s\"\nrange = {{ from = 5.0, to = 9.0, step = 0.5 }}\n\
         [[axis]]\nkey = \"seed\"\nrange = {{ from = 1, to = 7, step = 3 }}\n"
    ))
    .expect("valid");
    assert_eq!(s.axes[0].values.len(), 9);
    assert_eq!(s.axes[0].values[8], "9.0");
    assert_eq!(s.axes[1].values, ["1", "4", "7"]);
    assert_eq!(s.case_count(), 27);
    // The last axis runs fastest.
    let c = s.case(4).expect("case");
    assert_eq!(c.point, vec![1, 1]);
    assert_eq!(
        &c.overrides[..],
        ["manoeuvre.speed_m_s=5.5".to_owned(), "seed=4".to_owned()]
    );
}

#[test]
fn a_range_that_misses_its_end_and_other_mistakes_are_named_by_key() {
    let e = sweep(&format!(
        "{BASE}[[axis]]\nkey = \"a.b\"\nrange = {{ from = 0.0, to = 1.0, step = 0.3 }}\n\
         [[axis]]\nkey = \"c\"\nvalues = [1, 2]\nlabels = [\"one\"]\n\
         [monte_carlo]\nsamples = 0\nseed = 1\nvary.x = {{ type = \"uniform\", low = 2.0, high = 1.0 }}\n\
         [map]\nx = \"a.b\"\ny = \"nothing\"\nfigure = \"speed\"\n"
    ))
    .expect_err("invalid")
    .to_string();
    for needle in [
        "t.toml: axis[0].range: `to` = 1 is not a whole number of steps",
        "t.toml: axis[1].labels: 1 labels for 2 values",
        "t.toml: monte_carlo.samples: must be at least 1",
        "monte_carlo.vary.\"x\": uniform needs finite low < high",
        "t.toml: map.y: `nothing` is not an axis",
        "t.toml: map.figure: unknown figure `speed`",
    ] {
        assert!(e.contains(needle), "missing {needle:?} in:\n{e}");
    }
    let e = sweep(&format!("{BASE}[[axis]]\nkey = \"x\"\nvalue = [1]\n"))
        .expect_err("unknown key")
        .to_string();
    assert!(e.contains("axis[0].value: unknown key"), "{e}");
}

#[test]
fn table_values_become_inline_overrides_with_paths_made_absolute() {
    let s = sweep(&format!(
        "{BASE}[[axis]]\nkey = \"controller\"\nvalues = [{{ type = \"fuzzy\", rule_base = \"../../assets/fuzzy/anti_rollover_e_ec.toml\" }}]\nlabels = [\"fuzzy\"]\n"
    ))
    .expect("valid");
    let c = s.case(0).expect("case");
    let o = &c.overrides[0];
    assert!(o.starts_with("controller={"), "{o}");
    assert!(!o.contains("\"../../"), "path not made absolute: {o}");
    // As written in the description, so it is the same on every machine.
    assert!(
        s.axes[0].values[0].contains("\"../../assets"),
        "{}",
        s.axes[0].values[0]
    );
    let scenario = s.scenario(&c).expect("the override loads");
    assert!(matches!(
        scenario.controller,
        sim::scenario::ControllerConfig::Fuzzy(_)
    ));
    assert!(scenario.expect.is_none(), "a case carries no expectations");
}

#[test]
fn sample_seeds_depend_on_the_sample_only_and_draws_repeat() {
    let text = format!(
        "{BASE}[[axis]]\nkey = \"manoeuvre.speed_m_s\"\nvalues = [5.0, 6.0]\n\
         [monte_carlo]\nsamples = 3\nseed = 42\n\
         vary.\"terrain.friction\" = {{ type = \"normal\", mean = 0.7, sd = 0.1, min = 0.5, max = 0.9 }}\n\
         vary.\"manoeuvre.turn\" = {{ type = \"choice\", values = [\"uphill\", \"downhill\"] }}\n"
    );
    let s = sweep(&text).expect("valid");
    let cases = s.cases().expect("cases");
    assert_eq!(cases.len(), 6);
    for k in 0..3 {
        // Same sample at both speeds: same seed, same draws.
        assert_eq!(cases[k].sample_seed, cases[k + 3].sample_seed);
        assert_eq!(cases[k].params[1..], cases[k + 3].params[1..]);
        assert_eq!(cases[k].sample_seed, Some(sample_seed_of(42, k as u64)));
        let friction: f64 = cases[k].params[2].1.parse().expect("number");
        assert!((0.5..=0.9).contains(&friction), "{friction}");
        assert!(cases[k].overrides.iter().any(|o| o.starts_with("seed=")));
    }
    assert_ne!(cases[0].sample_seed, cases[1].sample_seed);
    assert_eq!(sweep(&text).expect("valid").cases().expect("cases"), cases);
    for c in &cases {
        s.scenario(c).expect("every drawn case loads");
    }
}

#[test]
fn shards_partition_the_cases() {
    let shards: Vec<Shard> = ["1/3", "2/3", "3/3"]
        .iter()
        .map(|s| s.parse().expect("shard"))
        .collect();
    for id in 0..20 {
        assert_eq!(shards.iter().filter(|s| s.holds(id)).count(), 1);
    }
    for bad in ["0/3", "4/3", "3", "a/b"] {
        assert!(bad.parse::<Shard>().is_err(), "{bad}");
    }
}

fn cell(v: f64) -> Cell {
    Cell {
        value: Some(v),
        samples: 1,
        finished: 1,
        ..Cell::default()
    }
}

#[test]
fn the_critical_crossing_and_contour_are_interpolated() {
    let row = [cell(0.3), cell(0.1), cell(-0.1)];
    let x = crossing(&[5.0, 6.0, 7.0], &row, 0.0).expect("crosses");
    assert!((x - 6.5).abs() < 1e-12, "{x}");
    assert!(crossing(&[5.0, 6.0], &[cell(0.2), cell(0.1)], 0.0).is_none());
    // A plane v = 1 - x over a 3×2 grid: the zero contour is the line x = 1.
    let cells = vec![
        vec![cell(1.0), cell(0.0 - 1e-9), cell(-1.0)],
        vec![cell(1.0), cell(0.0 - 1e-9), cell(-1.0)],
    ];
    let segs = map::contour(&[0.0, 1.0, 2.0], &[0.0, 1.0], &cells, 0.0);
    assert_eq!(segs.len(), 1);
    let ((x0, y0), (x1, y1)) = segs[0];
    assert!(
        (x0 - 1.0).abs() < 1e-6 && (x1 - 1.0).abs() < 1e-6,
        "{segs:?}"
    );
    assert!((y0 - y1).abs() > 0.99);
}

#[test]
fn spans_and_ranges_too_wide_for_their_numbers_are_refused_not_overflowed() {
    const I64_RANGE: &str = "from = -9223372036854775808, to = 9223372036854775807";
    for (body, why, needle) in [
        (
            "[monte_carlo]\nsamples = 2\nseed = 1\n\
             vary.\"terrain.friction\" = { type = \"uniform\", low = -1e308, high = 1e308 }\n"
                .to_owned(),
            "the span is not finite",
            "uniform's span high - low",
        ),
        (
            format!("[[axis]]\nkey = \"seed\"\nrange = {{ {I64_RANGE}, step = 1 }}\n"),
            "too many values",
            "axis[0].range: more than 100000 values",
        ),
        (
            format!("[[axis]]\nkey = \"seed\"\nrange = {{ {I64_RANGE}, step = 2 }}\n"),
            "not a whole number of steps",
            "is not a whole number of steps",
        ),
    ] {
        let e = sweep(&format!("{BASE}{body}")).expect_err(why).to_string();
        assert!(e.contains(needle), "{e}");
    }
}
