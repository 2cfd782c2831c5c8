//! The check's machine-readable reports: `check.json` (the [`CheckOutcome`] as is) and `check.xml`
//! (JUnit XML: one test case per scenario, which CI systems display). Both are replaced
//! atomically, so an interrupted check leaves the previous reports whole.

use super::{CheckError, CheckOutcome, Verdict};
use sim::record::write_atomically;
use std::fs;
use std::path::{Path, PathBuf};

/// The JSON report's file name in the report folder.
pub const JSON_FILE: &str = crate::batch::CHECK_REPORT_FILE;
/// The JUnit XML report's file name.
pub const JUNIT_FILE: &str = "check.xml";

/// Write both reports into `dir` (created if needed); returns their paths.
pub fn write_reports(outcome: &CheckOutcome, dir: &Path) -> Result<(PathBuf, PathBuf), CheckError> {
    let write_err = |path: &Path| {
        let path = path.to_path_buf();
        move |source| CheckError::Write { path, source }
    };
    fs::create_dir_all(dir).map_err(write_err(dir))?;
    let json_path = dir.join(JSON_FILE);
    let mut json = serde_json::to_vec_pretty(outcome)
        .map_err(|e| std::io::Error::other(e.to_string()))
        .map_err(write_err(&json_path))?;
    json.push(b'\n');
    write_atomically(&json_path, &json).map_err(write_err(&json_path))?;
    let xml_path = dir.join(JUNIT_FILE);
    write_atomically(&xml_path, junit_xml(outcome).as_bytes()).map_err(write_err(&xml_path))?;
    Ok((json_path, xml_path))
}

/// The report as JUnit XML: a `testsuite` of one `testcase` per scenario; a failed expectation
/// is a `failure`, a scenario that could not be checked an `error`.
pub fn junit_xml(outcome: &CheckOutcome) -> String {
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(&format!(
        "<testsuites name=\"chassis-sim check\" tests=\"{}\" failures=\"{}\" errors=\"{}\" time=\"{:.3}\">\n",
        outcome.scenarios.len(),
        outcome.failed,
        outcome.errors,
        outcome.wall_s
    ));
    x.push_str(&format!(
        "  <testsuite name=\"scenarios\" tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"0\" time=\"{:.3}\">\n",
        outcome.scenarios.len(),
        outcome.failed,
        outcome.errors,
        outcome.wall_s
    ));
    for s in &outcome.scenarios {
        x.push_str(&format!(
            "    <testcase classname=\"{}\" name=\"{}\" time=\"{:.3}\"",
            escape(&s.file),
            escape(&s.name),
            s.wall_s
        ));
        let detail: Vec<String> = s
            .checks
            .iter()
            .map(|c| {
                let actual = c
                    .actual
                    .as_ref()
                    .map_or_else(|| "none".to_owned(), ToString::to_string);
                let mark = if c.passed { "ok  " } else { "FAIL" };
                format!("{mark} {} = {actual}, expected {}", c.figure, c.expected)
            })
            .chain(s.golden.iter().flat_map(|g| g.mismatches.clone()))
            .collect();
        let message = s.first_failure().unwrap_or_default();
        match s.verdict {
            Verdict::Pass => x.push_str(" />\n"),
            Verdict::Fail | Verdict::Error => {
                let tag = if s.verdict == Verdict::Fail {
                    "failure"
                } else {
                    "error"
                };
                x.push_str(">\n");
                x.push_str(&format!(
                    "      <{tag} message=\"{}\">{}</{tag}>\n",
                    escape(&message),
                    escape(&detail.join("\n"))
                ));
                x.push_str("    </testcase>\n");
            }
        }
    }
    x.push_str("  </testsuite>\n</testsuites>\n");
    x
}

fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\n' && c != '\t' => {}
            c => out.push(c),
        }
    }
    out
}
