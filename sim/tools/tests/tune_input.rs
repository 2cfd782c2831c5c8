//! `chassis-sim tune` (and `merge`, which reads the same `sweep.json`) on sweep folders made by
//! hand with one mistake each: every one is refused with exit code 2, naming the file, the line
//! and column where there is one, the column's name and the problem, and nothing is written.

mod common;

use common::{chassis_sim, stderr, stdout};
use std::path::{Path, PathBuf};
use std::process::Output;

const HEADER: &str = "case,controller.kp,manoeuvre.speed_m_s,status,rollover,min_index_polygon,\
                      speed_given_up_m_s,result_hash,error";

/// Two gains over two speeds: kp=2 keeps the larger least index.
const GOOD_ROWS: [&str; 4] = [
    "0,1,4,ok,false,0.30,0.1,0123456789abcdef,",
    "1,1,6,ok,false,0.20,0.2,0123456789abcdef,",
    "2,2,4,ok,false,0.35,0.1,0123456789abcdef,",
    "3,2,6,ok,false,0.25,0.3,0123456789abcdef,",
];

/// A fresh sweep folder `name` holding `results` as its `results.csv`.
fn folder(name: &str, results: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("chassis_tune_input_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("folder");
    std::fs::write(dir.join("results.csv"), results).expect("results.csv");
    dir
}

/// The good table with row `i` (0-based, below the header) replaced.
fn table_with(i: usize, row: &str) -> String {
    let mut rows: Vec<&str> = GOOD_ROWS.to_vec();
    rows[i] = row;
    format!("{HEADER}\n{}\n", rows.join("\n"))
}

fn tune(dir: &Path, by: &str) -> Output {
    chassis_sim(&["tune", dir.to_str().expect("utf-8"), "--by", by])
}

/// Exit 2, every part in the message, no panic, no 40-digit number, nothing written.
fn refused(o: &Output, dir: &Path, parts: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    for part in parts {
        assert!(e.contains(part), "`{part}` missing from: {e}");
    }
    assert!(!e.contains("panicked"), "{e}");
    assert!(longest_number(&e) < 40, "a number written out in full: {e}");
    assert!(!dir.join("tune.csv").exists() && !dir.join("tune.md").exists());
}

fn longest_number(text: &str) -> usize {
    text.split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0)
}

/// A case that ran to the end with a `NaN` or infinite least index was left out of its
/// candidate's least index, so the candidate was ranked on its other cases as if the bad one
/// were safe; a word in the same place was refused. Both are refused alike now, in either
/// figure the ranking reads.
#[test]
fn a_figure_that_is_not_a_finite_number_is_refused_with_its_line_and_column() {
    for bad in ["NaN", "inf", "-inf", "infinity", "abc"] {
        let problem = if bad == "abc" {
            format!("`{bad}` is not a number")
        } else {
            format!("`{bad}` is not a finite number")
        };
        let dir = folder(
            "index",
            &table_with(1, &format!("1,1,6,ok,false,{bad},0.2,0123456789abcdef,")),
        );
        let o = tune(&dir, "controller.kp");
        refused(
            &o,
            &dir,
            &[
                "results.csv",
                "line 3, column 6 (`min_index_polygon`)",
                &problem,
            ],
        );
        let dir = folder(
            "speed",
            &table_with(2, &format!("2,2,4,ok,false,0.35,{bad},0123456789abcdef,")),
        );
        let o = tune(&dir, "controller.kp");
        refused(
            &o,
            &dir,
            &[
                "results.csv",
                "line 4, column 7 (`speed_given_up_m_s`)",
                &problem,
            ],
        );
    }
}

/// The figures of a case that diverged are not read: it counts as a failed case whatever they
/// hold.
#[test]
fn a_diverged_case_is_a_failed_case_whatever_its_figures() {
    let dir = folder(
        "diverged",
        &table_with(1, "1,1,6,failed,false,NaN,inf,0123456789abcdef,diverged"),
    );
    let o = tune(&dir, "controller.kp");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("best: controller.kp=2"),
        "{}",
        stdout(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A status the sweep never writes was taken for a failed case; a case that ran to the end
/// without a rollover flag is refused the same way.
#[test]
fn a_status_or_rollover_the_sweep_never_writes_is_refused() {
    let dir = folder("status", &table_with(0, "0,1,4,okay,false,0.30,0.1,ab,"));
    let o = tune(&dir, "controller.kp");
    refused(
        &o,
        &dir,
        &["line 2, column 4 (`status`)", "`okay` is not a status"],
    );
    let dir = folder("rollover", &table_with(3, "3,2,6,ok,maybe,0.25,0.3,ab,"));
    let o = tune(&dir, "controller.kp");
    refused(&o, &dir, &["line 5, column 5 (`rollover`)", "`maybe`"]);
    let dir = folder("no_rollover", &table_with(3, "3,2,6,ok,,0.25,0.3,ab,"));
    let o = tune(&dir, "controller.kp");
    refused(
        &o,
        &dir,
        &[
            "line 5, column 5 (`rollover`)",
            "a case that ran to the end",
        ],
    );
}

/// An empty `results.csv` was reported as a missing column (`status`, or the first `--by`
/// axis where `sweep.json` names the axes).
#[test]
fn an_empty_results_table_is_called_empty() {
    for text in ["", "\n  \n"] {
        let dir = folder("empty", text);
        let o = tune(&dir, "controller.kp");
        refused(&o, &dir, &["results.csv", "the file is empty: no header"]);
        assert!(!stderr(&o).contains("no column"), "{}", stderr(&o));
        std::fs::write(dir.join("sweep.json"), manifest()).expect("sweep.json");
        let o = tune(&dir, "controller.kp");
        refused(&o, &dir, &["results.csv", "the file is empty: no header"]);
    }
}

/// `sweep.json` as a sweep writes it, for the two axes of the good table.
fn manifest() -> String {
    let axis = |key: &str, values: &[&str]| serde_json::json!({"key": key, "name": key, "values": values, "labels": values});
    serde_json::json!({
        "format": 1,
        "fingerprint": "0123456789abcdef",
        "case_count": 4,
        "sweep": {
            "name": "gains by hand",
            "base_as_written": "drive_turn.toml",
            "set_as_written": [],
            "axes": [axis("controller.kp", &["1", "2"]), axis("manoeuvre.speed_m_s", &["4", "6"])],
        }
    })
    .to_string()
}

/// The sweep's name comes from `sweep.json`, read as the sweep reads it; an empty one is
/// called empty by `tune` and by `merge`, which reads the same file.
#[test]
fn sweep_json_is_read_as_the_sweep_reads_it_and_an_empty_one_is_called_empty() {
    let dir = folder("manifest", &table_with(0, GOOD_ROWS[0]));
    std::fs::write(dir.join("sweep.json"), manifest()).expect("sweep.json");
    let o = tune(&dir, "controller.kp");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("gains by hand: "), "{}", stdout(&o));
    let _ = std::fs::remove_file(dir.join("tune.csv"));
    let _ = std::fs::remove_file(dir.join("tune.md"));

    std::fs::write(dir.join("sweep.json"), "").expect("sweep.json");
    let o = tune(&dir, "controller.kp");
    refused(&o, &dir, &["sweep.json", "the file is empty"]);
    let out = dir.join("merged");
    let o = chassis_sim(&[
        "merge",
        dir.to_str().expect("utf-8"),
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("sweep.json: the file is empty"),
        "{}",
        stderr(&o)
    );
    assert!(
        !out.exists(),
        "nothing merged from a folder without a sweep"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--by ""` was reported as `--by : no such axis`.
#[test]
fn an_empty_axis_list_or_name_is_called_empty() {
    let dir = folder("by", &format!("{HEADER}\n{}\n", GOOD_ROWS.join("\n")));
    let o = tune(&dir, "");
    refused(&o, &dir, &["--by: the list of axes is empty"]);
    let o = tune(&dir, "controller.kp,");
    refused(
        &o,
        &dir,
        &["--by controller.kp,: axis 2 of the list has no name"],
    );
    let o = tune(&dir, ",controller.kp");
    refused(
        &o,
        &dir,
        &["--by ,controller.kp: axis 1 of the list has no name"],
    );
    for o in [tune(&dir, ""), tune(&dir, "controller.kp,")] {
        assert!(!stderr(&o).contains("no such axis"), "{}", stderr(&o));
    }
}

/// `1e308` was echoed back as a number of 309 digits: in the printed table and `tune.md` (to
/// the decimals shown) and in `tune.csv`. Numbers are now written as compactly as they read.
#[test]
fn a_huge_figure_is_written_compactly() {
    let dir = folder(
        "huge",
        &table_with(2, "2,2,4,ok,false,1e308,1e308,0123456789abcdef,"),
    );
    let o = tune(&dir, "controller.kp");
    assert!(o.status.success(), "{}", stderr(&o));
    let md = std::fs::read_to_string(dir.join("tune.md")).expect("tune.md");
    let csv = std::fs::read_to_string(dir.join("tune.csv")).expect("tune.csv");
    for text in [stdout(&o), md.clone(), csv.clone()] {
        assert!(
            longest_number(&text) < 40,
            "a number written out in full: {text}"
        );
    }
    assert!(md.contains("5.000e307"), "{md}");
    // The mean of 1e308 and 0.3 is 5e307, exact as written.
    assert!(csv.contains(",0.25,5e307,"), "{csv}");
    let _ = std::fs::remove_dir_all(&dir);

    // A candidate's value is echoed as written.
    let rows = [
        "0,1e308,4,ok,false,0.3,0.1,ab,",
        "1,1e308,6,ok,false,0.3,0.1,ab,",
        "2,2,4,ok,false,0.3,0.1,ab,",
    ];
    let dir = folder("huge_value", &format!("{HEADER}\n{}\n", rows.join("\n")));
    let o = tune(&dir, "controller.kp");
    refused(&o, &dir, &["controller.kp=1e308"]);
}
