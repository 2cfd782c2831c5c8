//! The shipped scenario library (`scenarios/`) under the regression harness (`sim_tools::check`):
//! every file loads and validates, the fast ones run and meet their expectations, golden
//! traces catch a change, and a check gives the same report twice.

use chassis_tests::repo;
use sim::metrics::Summary;
use sim::record::SUMMARY_FILE;
use sim::scenario::Scenario;
use sim_tools::batch;
use sim_tools::check::{self, Options, golden};
use std::path::{Path, PathBuf};

/// A fresh, empty folder for one test.
fn temp_dir(name: &str) -> PathBuf {
    chassis_tests::scratch(&format!("chassis_library_{name}_{}", std::process::id()))
}

/// Simulated seconds (settling included) up to which a shipped scenario runs in `cargo test`;
/// longer ones are loaded and validated here and run by `chassis-sim check scenarios`. The
/// paper's cases (16 s) run; the steady circle (132 s) and the long park do not.
const FAST_SIMULATED_S: f64 = 17.0;

fn simulated_s(s: &Scenario) -> f64 {
    s.duration_s() + s.timing.settle_s
}

fn library() -> Vec<(PathBuf, Scenario)> {
    let files = batch::discover(&[repo("scenarios")]).expect("the library exists");
    batch::load_all(&files).unwrap_or_else(|e| panic!("a shipped scenario is invalid:\n{e}"))
}

#[test]
fn every_shipped_scenario_loads_and_validates() {
    let all = library();
    let count = |dir: &str| {
        all.iter()
            .filter(|(f, _)| f.parent().is_some_and(|p| p.ends_with(dir)))
            .count()
    };
    assert_eq!(
        count("paper"),
        21,
        "the paper's eleven cases and the ten of its speeds' two readings"
    );
    assert!(count("validation") >= 4, "tilt tables, circle, park");
    assert!(count("regression") >= 3);
    assert!(count("examples") >= 4);
    // Every paper, validation and regression scenario says what it must show.
    for (file, s) in &all {
        let in_examples = file.parent().is_some_and(|p| p.ends_with("examples"));
        assert!(
            in_examples || s.expect.as_ref().is_some_and(|e| !e.is_empty()),
            "{} has no [expect] table",
            file.display()
        );
    }
}

/// The library's fast scenarios through the same function `chassis-sim check` uses.
#[test]
fn fast_shipped_scenarios_meet_their_expectations() {
    let fast: Vec<_> = library()
        .into_iter()
        .filter(|(_, s)| simulated_s(s) <= FAST_SIMULATED_S)
        .collect();
    assert!(fast.len() >= 12, "only {} fast scenarios", fast.len());
    let out = temp_dir("fast");
    let report = check::run_all(&fast, &Options::new(&out)).expect("worker threads");
    let lines = report.lines().join("\n");
    assert_eq!(report.exit_code(), 0, "\n{lines}");
    assert!(report.passed >= 12, "\n{lines}");
    // Table 1's waist range holds before any rollover (the steady circle's and the long
    // park's fixed waist never comes near it).
    let mut seen = 0;
    let mut stale = Vec::new();
    for checked in &report.scenarios {
        let file = std::path::Path::new(&checked.file);
        let summary = batch::run_dir(&out, file).join(SUMMARY_FILE);
        let text = std::fs::read_to_string(&summary).expect("summary.json");
        let s: Summary = serde_json::from_str(&text).expect("a run summary");
        let articulation = s
            .max_abs_articulation_deg
            .unwrap_or_else(|| panic!("{}: no articulation", summary.display()));
        assert!(
            articulation <= 30.5,
            "{}: the waist reached {articulation}° against its ±30°",
            summary.display()
        );
        stale.extend(stale_quotes(file, &s));
        seen += 1;
    }
    assert_eq!(seen, report.scenarios.len());
    assert!(
        stale.is_empty(),
        "quoted values that are not the runs':\n{}",
        stale.join("\n")
    );
}

/// A bound's comment that quotes what the run measured (`# the rated thrust; measured 23.6 kN`)
/// must quote this run: the figure, to the quoted digits (kN read as thousands of newtons).
/// The quotes that do not.
fn stale_quotes(file: &Path, summary: &Summary) -> Vec<String> {
    let mut stale = Vec::new();
    let text = std::fs::read_to_string(repo(&file.display().to_string())).expect("the file");
    let expect = text.split("\n[expect]").nth(1).unwrap_or_default();
    for line in expect.lines() {
        let (Some((key, _)), Some((_, comment))) = (line.split_once('='), line.split_once('#'))
        else {
            continue;
        };
        let Some(quoted) = comment.split("measured ").nth(1) else {
            continue;
        };
        let mut words = quoted.split_whitespace();
        let number = words
            .next()
            .unwrap_or_default()
            .trim_end_matches([',', ';', ')']);
        let scale = if words.next() == Some("kN") { 1e3 } else { 1.0 };
        let Some(Some(value)) = sim::metrics::figure(summary, key.trim()) else {
            panic!(
                "{}: `{}` quotes a measured value of no figure",
                file.display(),
                line.trim()
            );
        };
        let decimals = number.split('.').nth(1).map_or(0, str::len);
        let measured = format!("{:.decimals$}", value / scale);
        if measured != number {
            stale.push(format!(
                "{}: `{}` quotes {number}, the run measured {measured}",
                file.display(),
                line.trim()
            ));
        }
    }
    // The paper cases' prose: "This model rolls over at 13.05 s (minimum index -0.398 before
    // it)", "This model rolls over here too, at 14.71 s".
    for line in text.lines() {
        let Some(rest) = line.split("This model rolls over ").nth(1) else {
            continue;
        };
        let rest = rest
            .trim_start_matches("here too, ")
            .trim_start_matches("at ");
        let mut quotes = vec![("rollover_time_s", rest.split(' ').next())];
        if let Some(index) = rest.split("(minimum index ").nth(1) {
            quotes.push(("min_index", index.split(' ').next()));
        }
        for (figure, number) in quotes {
            let number = number.unwrap_or_default();
            let value = sim::metrics::figure(summary, figure).flatten();
            let decimals = number.split('.').nth(1).map_or(0, str::len);
            let measured = value.map(|v| format!("{v:.decimals$}"));
            if measured.as_deref() != Some(number) {
                stale.push(format!(
                    "{}: `{}` quotes {figure} {number}, the run measured {measured:?}",
                    file.display(),
                    line.trim()
                ));
            }
        }
    }
    stale
}

fn check_dir(dir: &Path, out: &Path, update_golden: bool) -> check::CheckOutcome {
    let files = batch::discover(&[dir.to_path_buf()]).expect("discover");
    let scenarios = batch::load_all(&files).expect("valid");
    let mut opts = Options::new(out);
    opts.update_golden = update_golden;
    check::run_all(&scenarios, &opts).expect("worker threads")
}

/// Golden traces change only on purpose: written by the update switch, then compared, and a
/// trace that moved by more than its tolerance fails, naming the channel.
#[test]
fn golden_trace_fails_on_a_perturbed_trace_and_passes_on_the_original() {
    let dir = temp_dir("golden");
    chassis_tests::tiny_park(
        &dir,
        "hold.toml",
        "[expect.golden]\nfile = \"hold.golden.csv\"\nchannels = [\"cm_z_m\", \"index_whole\"]\n\
         every_s = 0.1\nabs_tol = 1e-4\nchannel_tol = { index_whole = { rel_tol = 1e-3 } }",
    );
    let out = dir.join("out");
    let written = check_dir(&dir, &out, true);
    assert_eq!(written.exit_code(), 0, "{:?}", written.lines());
    assert!(written.scenarios[0].golden_updated.is_some());
    let golden_file = dir.join("hold.golden.csv");
    let original = std::fs::read_to_string(&golden_file).expect("golden written");
    let trace = golden::read(&golden_file).expect("reads back");
    assert_eq!(trace.channels, ["cm_z_m", "index_whole"]);
    assert_eq!(trace.rows.len(), 5, "0.5 s every 0.1 s");

    let again = check_dir(&dir, &out, false);
    assert_eq!(again.exit_code(), 0, "{:?}", again.lines());
    assert!(again.scenarios[0].golden.as_ref().is_some_and(|g| g.passed));

    // Move one CM height by 1 mm, ten times its tolerance.
    let mut perturbed = trace.clone();
    perturbed.rows[2][1] += 1e-3;
    std::fs::write(&golden_file, golden::render(&perturbed, "hold.toml")).expect("write");
    let moved = check_dir(&dir, &out, false);
    assert_eq!(moved.exit_code(), 1, "{:?}", moved.lines());
    let g = moved.scenarios[0].golden.as_ref().expect("compared");
    assert_eq!(g.mismatch_count, 1);
    assert!(
        g.mismatches[0].starts_with("cm_z_m at t = 0.3"),
        "{:?}",
        g.mismatches
    );
    assert!(moved.lines()[0].contains("cm_z_m"), "{:?}", moved.lines());

    std::fs::write(&golden_file, &original).expect("restore");
    assert_eq!(check_dir(&dir, &out, false).exit_code(), 0);
}

/// Two checks of the same files give the same reports, wall times aside, whatever order the
/// threads finish in.
#[test]
fn check_twice_gives_identical_reports() {
    let dir = temp_dir("determinism");
    for (i, expect) in [
        "rollover = false\nfirst_liftoff_s = \"none\"",
        "min_index = { gt = 10.0 }",
        "max_abs_ltr = { lt = 0.99 }\nmax_cylinder_force_n = { lt = 70000 }",
    ]
    .iter()
    .enumerate()
    {
        chassis_tests::tiny_park(&dir, &format!("s{i}.toml"), expect);
    }
    let reports: Vec<(serde_json::Value, String)> = (0..2)
        .map(|k| {
            let out = dir.join(format!("out{k}"));
            let report = check_dir(&dir, &out, false);
            assert_eq!(report.exit_code(), 1, "s1 fails: {:?}", report.lines());
            check::write_reports(&report, &out).expect("written");
            let json = std::fs::read_to_string(out.join("check.json")).expect("json");
            let xml = std::fs::read_to_string(out.join("check.xml")).expect("xml");
            (
                strip_wall_times(serde_json::from_str(&json).expect("JSON")),
                strip_times(&xml),
            )
        })
        .collect();
    assert_eq!(reports[0].0, reports[1].0);
    assert_eq!(reports[0].1, reports[1].1);
    let names: Vec<&str> = reports[0].0["scenarios"]
        .as_array()
        .expect("scenarios")
        .iter()
        .map(|s| s["file"].as_str().expect("file"))
        .collect();
    assert!(names.windows(2).all(|w| w[0] < w[1]), "sorted: {names:?}");
    assert_eq!(reports[0].0["scenarios"][1]["verdict"], "fail");
}

fn strip_wall_times(mut v: serde_json::Value) -> serde_json::Value {
    match &mut v {
        serde_json::Value::Object(map) => {
            map.remove("wall_s");
            for (_, x) in map.iter_mut() {
                *x = strip_wall_times(x.take());
            }
        }
        serde_json::Value::Array(items) => {
            for x in items.iter_mut() {
                *x = strip_wall_times(x.take());
            }
        }
        _ => {}
    }
    v
}

/// JUnit's `time="..."` attributes removed.
fn strip_times(xml: &str) -> String {
    let mut out = String::new();
    let mut rest = xml;
    while let Some(i) = rest.find(" time=\"") {
        out.push_str(&rest[..i]);
        let after = &rest[i + 7..];
        rest = after.find('"').map_or("", |j| &after[j + 1..]);
    }
    out.push_str(rest);
    out
}
