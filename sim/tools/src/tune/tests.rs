use super::*;
use std::fmt::Write as _;
use std::path::Path;

const HEADER: &str = "case,controller.kp,manoeuvre.speed_m_s,status,rollover,min_index,\
                      min_index_polygon,speed_given_up_m_s,result_hash,error";

/// A results table of `(kp, speed, status, rollover, polygon index, speed given up)` rows,
/// with or without the speed-given-up column.
fn table(rows: &[(&str, &str, &str, &str, &str, &str)], speed_column: bool) -> String {
    let header = if speed_column {
        HEADER.to_owned()
    } else {
        HEADER.replace(",speed_given_up_m_s", "")
    };
    let mut s = format!("{header}\n");
    for (i, (kp, v, status, roll, index, given_up)) in rows.iter().enumerate() {
        let speed = if speed_column {
            format!(",{given_up}")
        } else {
            String::new()
        };
        let _ = writeln!(s, "{i},{kp},{v},{status},{roll},0.1,{index}{speed},abc,");
    }
    s
}

fn by_kp() -> Vec<String> {
    vec!["controller.kp".to_owned()]
}

fn ranked(text: &str) -> Ranking {
    rank(Path::new("sweep/results.csv"), text, None, &by_kp()).expect("ranks")
}

fn order_of(r: &Ranking) -> Vec<&str> {
    r.candidates.iter().map(|c| c.values[0].as_str()).collect()
}

fn error(text: &str, by: &[String]) -> String {
    rank(Path::new("sweep/results.csv"), text, None, by)
        .expect_err("refused")
        .to_string()
}

#[test]
fn fewer_rollovers_rank_first_whatever_the_index() {
    let r = ranked(&table(
        &[
            ("1", "4", "ok", "false", "0.50", "0.1"),
            ("2", "4", "ok", "false", "0.20", "0.1"),
            ("1", "6", "ok", "true", "0.45", "0.1"),
            ("2", "6", "ok", "false", "0.25", "0.1"),
        ],
        true,
    ));
    assert_eq!(order_of(&r), ["2", "1"]);
    assert_eq!(r.candidates[0].rollovers, 0);
    assert_eq!(r.candidates[1].rollovers, 1);
    assert_eq!(r.candidates[1].decided_by, Decided::Rollovers);
    assert_eq!(r.cases_per_candidate, 2);
    assert_eq!(r.training_axes, ["manoeuvre.speed_m_s"]);
}

#[test]
fn the_least_index_over_the_cases_decides_equal_rollovers() {
    // kp=1 has the larger mean index, kp=3 the larger least one.
    let r = ranked(&table(
        &[
            ("1", "4", "ok", "false", "0.90", "0.0"),
            ("2", "4", "ok", "false", "0.30", "0.0"),
            ("3", "4", "ok", "false", "0.40", "0.5"),
            ("1", "6", "ok", "false", "0.10", "0.0"),
            ("2", "6", "ok", "false", "0.20", "0.0"),
            ("3", "6", "ok", "false", "0.35", "0.5"),
        ],
        true,
    ));
    assert_eq!(order_of(&r), ["3", "2", "1"]);
    assert_eq!(r.candidates[0].least_index, Some(0.35));
    assert_eq!(r.candidates[1].decided_by, Decided::LeastIndex);
    assert_eq!(r.candidates[2].least_index, Some(0.10));
}

#[test]
fn indices_within_the_tolerance_tie_and_the_speed_given_up_decides() {
    let r = ranked(&table(
        &[
            ("1", "4", "ok", "false", "0.3008", "0.40"),
            ("2", "4", "ok", "false", "0.3000", "0.10"),
            ("1", "6", "ok", "false", "0.5", "0.40"),
            ("2", "6", "ok", "false", "0.5", "0.30"),
        ],
        true,
    ));
    assert_eq!(order_of(&r), ["2", "1"]);
    assert_eq!(r.candidates[0].mean_speed_given_up_m_s, Some(0.2));
    assert_eq!(r.candidates[1].decided_by, Decided::SpeedGivenUp);

    // Past the tolerance the index decides, however much speed it gives up.
    let r = ranked(&table(
        &[
            ("1", "4", "ok", "false", "0.3020", "0.40"),
            ("2", "4", "ok", "false", "0.3000", "0.10"),
        ],
        true,
    ));
    assert_eq!(order_of(&r), ["1", "2"]);
    assert_eq!(r.candidates[1].decided_by, Decided::LeastIndex);
}

#[test]
fn near_ties_do_not_chain_past_the_tolerance_from_the_best() {
    // 0.2995 is within 1e-3 of 0.3000, 0.2989 of 0.2995 but not of 0.3000: it is ranked
    // below both however little speed it gives up.
    let r = ranked(&table(
        &[
            ("a", "4", "ok", "false", "0.3000", "0.3"),
            ("b", "4", "ok", "false", "0.2995", "0.2"),
            ("c", "4", "ok", "false", "0.2989", "0.0"),
        ],
        true,
    ));
    assert_eq!(order_of(&r), ["b", "a", "c"]);
    assert_eq!(r.candidates[2].decided_by, Decided::LeastIndex);
}

#[test]
fn without_the_speed_column_ties_keep_the_sweep_order() {
    let text = table(
        &[
            ("3", "4", "ok", "false", "0.4000", ""),
            ("1", "4", "ok", "false", "0.4005", ""),
            ("2", "4", "ok", "false", "0.3000", ""),
        ],
        false,
    );
    let r = ranked(&text);
    assert!(!r.speed_column);
    assert_eq!(order_of(&r), ["3", "1", "2"]);
    assert_eq!(r.candidates[1].decided_by, Decided::Order);
    assert_eq!(r.candidates[0].mean_speed_given_up_m_s, None);
    assert!(objective(false)[2].contains("absent"));
    assert!(r.table().contains("absent") && r.markdown().contains("absent"));
}

#[test]
fn a_candidate_with_a_failed_case_ranks_last() {
    let r = ranked(&table(
        &[
            ("1", "4", "ok", "true", "0.01", "0.5"),
            ("2", "4", "failed", "", "", ""),
            ("3", "4", "ok", "true", "0.02", "0.5"),
            ("1", "6", "ok", "true", "0.01", "0.5"),
            ("2", "6", "ok", "false", "0.90", "0.0"),
            ("3", "6", "error", "", "", ""),
        ],
        true,
    ));
    assert_eq!(order_of(&r), ["1", "2", "3"]);
    let failed = &r.candidates[1];
    assert_eq!((failed.failed, failed.rollovers), (1, 0));
    assert_eq!(failed.least_index, Some(0.90));
    assert_eq!(failed.decided_by, Decided::FailedCases);
    assert_eq!(failed.rollovers_text(), "0/2, 1 failed");
    assert_eq!(r.candidates[2].decided_by, Decided::Rollovers);
}

#[test]
fn unequal_case_counts_are_refused_naming_the_candidate_and_the_counts() {
    let e = error(
        &table(
            &[
                ("1", "4", "ok", "false", "0.3", "0.1"),
                ("2", "4", "ok", "false", "0.3", "0.1"),
                ("1", "6", "ok", "false", "0.3", "0.1"),
            ],
            true,
        ),
        &by_kp(),
    );
    assert!(
        e.contains("sweep/results.csv")
            && e.contains("candidate controller.kp=2 has 1 training cases")
            && e.contains("candidate controller.kp=1 has 2"),
        "{e}"
    );
}

#[test]
fn different_cases_of_the_same_count_are_refused_naming_the_case() {
    let e = error(
        &table(
            &[
                ("1", "4", "ok", "false", "0.3", "0.1"),
                ("1", "6", "ok", "false", "0.3", "0.1"),
                ("2", "4", "ok", "false", "0.3", "0.1"),
                ("2", "8", "ok", "false", "0.3", "0.1"),
            ],
            true,
        ),
        &by_kp(),
    );
    assert!(
        e.contains("candidate controller.kp=2 has no training case manoeuvre.speed_m_s=6"),
        "{e}"
    );
}

#[test]
fn an_unknown_axis_is_refused_naming_the_axes_there_are() {
    let text = table(&[("1", "4", "ok", "false", "0.3", "0.1")], true);
    let e = error(&text, &["controller.kd".to_owned()]);
    assert!(
        e.contains("--by controller.kd: no such axis")
            && e.contains("`controller.kp`, `manoeuvre.speed_m_s`"),
        "{e}"
    );
    // A figure's column is not an axis.
    let e = error(&text, &["min_index".to_owned()]);
    assert!(e.contains("no such axis"), "{e}");
    let e = error(&text, &[]);
    assert!(e.contains("--by"), "{e}");
    let e = error(&text, &[by_kp(), by_kp()].concat());
    assert!(e.contains("named twice"), "{e}");
}

#[test]
fn the_axes_of_sweep_json_leave_drawn_parameters_out() {
    let text = "case,sample,sample_seed,controller.kp,terrain.mu,status,rollover,\
                min_index_polygon\n\
                0,0,11,1,0.61,ok,false,0.3\n1,1,12,1,0.55,ok,false,0.2\n\
                2,0,11,2,0.61,ok,false,0.4\n3,1,12,2,0.55,ok,false,0.1\n";
    let axes = vec!["controller.kp".to_owned()];
    let r = rank(Path::new("results.csv"), text, Some(&axes), &by_kp()).expect("ranks");
    assert!(r.training_axes.is_empty());
    assert_eq!(
        r.cases_per_candidate, 2,
        "the samples are the training cases"
    );
    assert_eq!(order_of(&r), ["1", "2"]);
    let e = rank(
        Path::new("results.csv"),
        text,
        Some(&axes),
        &["terrain.mu".to_owned()],
    )
    .expect_err("a drawn parameter is not an axis")
    .to_string();
    assert!(e.contains("the sweep's axes are `controller.kp`"), "{e}");
}

#[test]
fn a_table_with_no_case_or_a_bad_field_is_refused() {
    let e = error(&format!("{HEADER}\n"), &by_kp());
    assert!(e.contains("no finished case"), "{e}");
    let e = error(
        &table(&[("1", "4", "ok", "maybe", "0.3", "0.1")], true),
        &by_kp(),
    );
    assert!(e.contains("line 2, column 5 (`rollover`): `maybe`"), "{e}");
    let e = error(
        &table(&[("1", "4", "ok", "false", "high", "0.1")], true),
        &by_kp(),
    );
    assert!(
        e.contains("line 2, column 7 (`min_index_polygon`): `high` is not a number"),
        "{e}"
    );
    let e = error(
        &table(
            &[
                ("1", "4", "ok", "false", "0.3", "0.1"),
                ("1", "4", "ok", "false", "0.3", "0.1"),
            ],
            true,
        ),
        &by_kp(),
    );
    assert!(
        e.contains("candidate controller.kp=1 has training case manoeuvre.speed_m_s=4 twice"),
        "{e}"
    );
    let e = error(
        "case,controller.kp,status,rollover\n0,1,ok,false\n",
        &by_kp(),
    );
    assert!(e.contains("no column `min_index_polygon`"), "{e}");
}

#[test]
fn the_folder_is_read_and_the_files_are_written() {
    let dir = std::env::temp_dir().join(format!("sim_tools_tune_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let e = rank_folder(&dir, &by_kp())
        .expect_err("no folder")
        .to_string();
    assert!(e.contains("no such folder"), "{e}");
    std::fs::create_dir_all(&dir).expect("folder");
    let e = rank_folder(&dir, &by_kp())
        .expect_err("no table")
        .to_string();
    assert!(e.contains("results.csv: no such file"), "{e}");
    std::fs::write(
        dir.join(RESULTS_FILE),
        table(
            &[
                ("1", "4", "ok", "false", "0.3", "0.1"),
                ("2", "4", "ok", "false", "0.4", "0.1"),
            ],
            true,
        ),
    )
    .expect("results");
    let r = rank_folder(&dir, &by_kp()).expect("ranks");
    assert_eq!(r.sweep, None);
    let files = r.write_files(&dir.join(TUNE_STEM)).expect("written");
    assert_eq!(files, [dir.join("tune.csv"), dir.join("tune.md")]);
    let csv = std::fs::read_to_string(&files[0]).expect("tune.csv");
    assert_eq!(csv.lines().nth(1), Some("1,2,1,0,0,0.4,0.1,,true"), "{csv}");
    let md = std::fs::read_to_string(&files[1]).expect("tune.md");
    assert!(md.contains("Best: **controller.kp=2**"), "{md}");
    let json = r.to_json(&files);
    assert_eq!(json["candidates"][0]["values"]["controller.kp"], "2");
    assert_eq!(json["candidates"][0]["best"], true);
    let _ = std::fs::remove_dir_all(&dir);
}

/// With Monte-Carlo draws, the speed given up counts each training case by its worst draw: a
/// candidate that gives up little on most draws and much on one ranks after one that gives up
/// a middling amount on every draw, though its mean over the draws is the smaller.
#[test]
fn the_speed_given_up_ranks_each_case_by_its_worst_draw() {
    let mut text = "case,sample,sample_seed,controller.kp,manoeuvre.speed_m_s,status,rollover,\
                    min_index_polygon,speed_given_up_m_s\n"
        .to_owned();
    // Two cases (speeds 4 and 6) × three draws per candidate, every index alike.
    let given_up = [("1", [0.0, 0.0, 0.9]), ("2", [0.5, 0.5, 0.5])];
    let mut case = 0;
    for (kp, draws) in given_up {
        for speed in ["4", "6"] {
            for (sample, g) in draws.iter().enumerate() {
                let _ = writeln!(
                    text,
                    "{case},{sample},{},{kp},{speed},ok,false,0.2,{g}",
                    10 + sample
                );
                case += 1;
            }
        }
    }
    let axes = vec!["controller.kp".to_owned(), "manoeuvre.speed_m_s".to_owned()];
    let r = rank(Path::new("results.csv"), &text, Some(&axes), &by_kp()).expect("ranks");
    assert_eq!(r.cases_per_candidate, 6);
    assert_eq!(order_of(&r), ["2", "1"]);
    assert_eq!(r.candidates[0].mean_speed_given_up_m_s, Some(0.5));
    assert_eq!(r.candidates[1].mean_speed_given_up_m_s, Some(0.9));
}
