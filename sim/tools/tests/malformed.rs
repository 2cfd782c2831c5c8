//! The corpus of malformed inputs (`tests/malformed/<kind>/`): scenarios, chassis descriptions,
//! rule bases in TOML and `.fis`, height files and sweep files, each with one mistake a user
//! makes, run through `chassis-sim` as the user would. Each must be refused with its documented
//! exit code and a message naming the file, the key and the problem, without a panic, a signal
//! or a hang.
//!
//! A corpus file opens with comment lines (`#`, or `%` in a `.fis` file) that say what to
//! expect (`tests/malformed/README.md`):
//!
//! ```text
//! # What the mistake is, in words.
//! #
//! # command: run {file} --out out
//! # exit: 2
//! # stderr: manoeuvre.turn
//! # not in stderr: unit variant
//! ```
//!
//! `{file}` is the corpus file, `{repo}` the repository; arguments are split at spaces, and
//! single quotes keep one with spaces together. Every `stderr:` fragment must be in the error
//! output, and so must the file's name; no `not in stderr:` fragment may be. Whatever a file
//! expects, a panic, a signal, a cause printed twice (`X: Y: Y`) or a number written out to 40
//! digits and more (`1e308` as 309 digits) is a bad answer. Each command runs in a fresh working
//! directory of its own and is killed after a minute.

use std::io::Read;
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// Far beyond any refusal (a fraction of a second); a command still running then has started
/// a run it should have refused, or hangs.
const DEADLINE: Duration = Duration::from_secs(60);

/// The exit code Rust gives a panicking `main`.
const PANIC_EXIT: i32 = 101;

/// What a corpus file expects.
#[derive(Debug)]
struct Expectation {
    file: PathBuf,
    args: Vec<String>,
    exit: i32,
    present: Vec<String>,
    absent: Vec<String>,
}

fn corpus_root() -> PathBuf {
    chassis_tests::repo("tests/malformed")
}

/// Every corpus file under `dir`, sorted, the README left out.
fn corpus_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut folders = vec![dir.to_path_buf()];
    while let Some(folder) = folders.pop() {
        let entries =
            std::fs::read_dir(&folder).unwrap_or_else(|e| panic!("{}: {e}", folder.display()));
        for entry in entries {
            let path = entry.expect("a folder entry").path();
            if path.is_dir() {
                folders.push(path);
            } else if path.extension().is_some_and(|e| e != "md") {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

/// The expectation in the leading comment lines of `file`.
fn expectation(file: &Path) -> Result<Expectation, String> {
    let text = std::fs::read_to_string(file).map_err(|e| e.to_string())?;
    let comment = if file.extension().is_some_and(|e| e == "fis") {
        '%'
    } else {
        '#'
    };
    let (mut command, mut exit) = (None, None);
    let (mut present, mut absent) = (Vec::new(), Vec::new());
    for line in text.lines() {
        let Some(rest) = line.strip_prefix(comment) else {
            break; // the header ends at the first line that is not a comment
        };
        let rest = rest.trim();
        if let Some(c) = rest.strip_prefix("command:") {
            command = Some(c.trim().to_owned());
        } else if let Some(code) = rest.strip_prefix("exit:") {
            exit = Some(
                code.trim()
                    .parse::<i32>()
                    .map_err(|e| format!("exit: {e}"))?,
            );
        } else if let Some(f) = rest.strip_prefix("stderr:") {
            present.push(f.trim().to_owned());
        } else if let Some(f) = rest.strip_prefix("not in stderr:") {
            absent.push(f.trim().to_owned());
        }
    }
    let command = command.ok_or("no `command:` line in the header")?;
    let exit = exit.ok_or("no `exit:` line in the header")?;
    if present.is_empty() {
        return Err("no `stderr:` line in the header".into());
    }
    let repo = std::fs::canonicalize(chassis_tests::repo("")).map_err(|e| e.to_string())?;
    let path = std::fs::canonicalize(file).map_err(|e| e.to_string())?;
    let args = split_args(&command)?
        .into_iter()
        .map(|a| {
            a.replace("{file}", &path.to_string_lossy())
                .replace("{repo}", &repo.to_string_lossy())
        })
        .collect();
    Ok(Expectation {
        file: path,
        args,
        exit,
        present,
        absent,
    })
}

/// Arguments split at spaces; `'...'` keeps spaces.
fn split_args(command: &str) -> Result<Vec<String>, String> {
    let mut args = Vec::new();
    let mut arg = String::new();
    let (mut quoted, mut started) = (false, false);
    for c in command.chars() {
        match c {
            '\'' => {
                quoted = !quoted;
                started = true;
            }
            ' ' if !quoted => {
                if started {
                    args.push(std::mem::take(&mut arg));
                }
                started = false;
            }
            c => {
                arg.push(c);
                started = true;
            }
        }
    }
    if quoted {
        return Err(format!("an unclosed quote in `{command}`"));
    }
    if started {
        args.push(arg);
    }
    Ok(args)
}

/// What a command did.
#[derive(Debug)]
struct Outcome {
    status: Option<ExitStatus>,
    stderr: String,
}

/// Run the binary with `args` in `dir`; kill it at the deadline (`status` is then `None`).
fn run(args: &[String], dir: &Path) -> Outcome {
    let mut child = Command::new(env!("CARGO_BIN_EXE_chassis-sim"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let mut pipe = child.stderr.take().expect("stderr piped");
    // Read on a thread of its own, so a full pipe never stalls the command.
    let reader = std::thread::spawn(move || {
        let mut bytes = Vec::new();
        let _ = pipe.read_to_end(&mut bytes);
        bytes
    });
    let started = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break Some(status),
            Ok(None) if started.elapsed() > DEADLINE => {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(10)),
            Err(e) => panic!("waiting for the binary: {e}"),
        }
    };
    let stderr = String::from_utf8_lossy(&reader.join().unwrap_or_default()).into_owned();
    Outcome { status, stderr }
}

/// Everything wrong with what `outcome` shows for `e`; empty when it is the good answer.
fn judge(e: &Expectation, outcome: &Outcome) -> Vec<String> {
    let mut wrong = Vec::new();
    let err = &outcome.stderr;
    match outcome.status {
        None => wrong.push(format!("still running after {DEADLINE:?}: killed")),
        Some(s) if s.signal().is_some() => wrong.push(format!(
            "ended by signal {} (an abort or a stack overflow)",
            s.signal().unwrap_or_default()
        )),
        Some(s) if s.code() == Some(PANIC_EXIT) => wrong.push("exit code 101: a panic".into()),
        Some(s) if s.code() != Some(e.exit) => {
            wrong.push(format!("exit code {:?}, expected {}", s.code(), e.exit));
        }
        Some(_) => {}
    }
    if err.contains("panicked") {
        wrong.push("the error output says `panicked`".into());
    }
    let name = e.file.file_name().map(|n| n.to_string_lossy().into_owned());
    for f in name.iter().chain(&e.present) {
        if !err.contains(f.as_str()) {
            wrong.push(format!("`{f}` missing from the error output"));
        }
    }
    for f in &e.absent {
        if err.contains(f.as_str()) {
            wrong.push(format!("`{f}` is in the error output"));
        }
    }
    if let Some(line) = repeated_cause(err) {
        wrong.push(format!("a cause is printed twice: {line}"));
    }
    if let Some(digits) = longest_number(err).filter(|n| *n >= LONG_NUMBER) {
        wrong.push(format!(
            "a number printed with {digits} digits (1e308 written out): write it as the user did"
        ));
    }
    wrong
}

/// Digits in a row from which a number in a message is unreadable; none of the corpus inputs
/// writes one.
const LONG_NUMBER: usize = 40;

/// The longest run of digits in `text`.
fn longest_number(text: &str) -> Option<usize> {
    text.split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
}

/// A line whose `: `-separated parts say the same thing twice (`X: Y: Y`), as when an error
/// prints its source's message and the source is printed again as the next link of the chain.
fn repeated_cause(stderr: &str) -> Option<&str> {
    stderr.lines().find(|line| {
        let parts: Vec<&str> = line.split(": ").map(str::trim).collect();
        parts
            .iter()
            .enumerate()
            .any(|(i, p)| p.len() >= 8 && parts[i + 1..].contains(p))
    })
}

#[test]
fn every_malformed_input_is_refused_with_its_message() {
    let files = corpus_files(&corpus_root());
    assert!(files.len() >= 30, "only {} corpus files", files.len());
    let work = chassis_tests::scratch(&format!("chassis_malformed_{}", std::process::id()));
    let mut failures = Vec::new();
    for (i, file) in files.iter().enumerate() {
        let shown = file
            .strip_prefix(corpus_root())
            .unwrap_or(file)
            .display()
            .to_string();
        let e = match expectation(file) {
            Ok(e) => e,
            Err(m) => {
                failures.push(format!("{shown}: a bad header: {m}"));
                continue;
            }
        };
        let dir = work.join(format!("{i:03}"));
        std::fs::create_dir_all(&dir).expect("a working folder");
        let outcome = run(&e.args, &dir);
        let wrong = judge(&e, &outcome);
        if !wrong.is_empty() {
            failures.push(format!(
                "{shown} ({}):\n  - {}\n  stderr: {}",
                e.args.join(" "),
                wrong.join("\n  - "),
                outcome.stderr.trim().replace('\n', "\n          ")
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&work);
    assert!(
        failures.is_empty(),
        "{} of {} malformed inputs got a bad answer:\n\n{}",
        failures.len(),
        files.len(),
        failures.join("\n\n")
    );
}

#[test]
fn headers_are_split_as_documented() {
    assert_eq!(
        split_args("run {file} --set 'manoeuvre={ type = \"park\" }'  --out out").expect("splits"),
        [
            "run",
            "{file}",
            "--set",
            "manoeuvre={ type = \"park\" }",
            "--out",
            "out"
        ]
    );
    assert!(split_args("run 'unclosed").is_err());
    assert_eq!(
        repeated_cause("a.toml: no such file here: no such file here"),
        Some("a.toml: no such file here: no such file here")
    );
    assert_eq!(
        repeated_cause("error: a.toml: manoeuvre.turn: unknown value"),
        None
    );
    assert_eq!(longest_number("a.toml:12: 1e300 is 1000 m"), Some(4));
}
