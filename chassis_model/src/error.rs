//! Errors from reading and validating a chassis description.

use std::fmt;
use std::path::PathBuf;

/// One thing wrong with an input file (a chassis description, a scenario, a controller
/// configuration): the dotted key path and what is wrong there.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    pub key: String,
    pub message: String,
}

impl Problem {
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.key, self.message)
    }
}

/// Why a chassis description could not be used. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum ChassisError {
    #[error("{file}: cannot read the chassis description")]
    Read {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}: {key}: {message}")]
    Parse {
        file: String,
        key: String,
        message: String,
    },
    #[error("{file}: the chassis description is not valid:\n{}", bullet_list(.problems))]
    Invalid {
        file: String,
        problems: Vec<Problem>,
    },
}

impl ChassisError {
    /// The problems of an `Invalid` error (empty for the other kinds).
    pub fn problems(&self) -> &[Problem] {
        match self {
            ChassisError::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }
}

/// Problems on one line, `; `-separated, for error messages that stay on one line.
pub fn inline_list(problems: &[Problem]) -> String {
    let lines: Vec<String> = problems.iter().map(ToString::to_string).collect();
    lines.join("; ")
}

/// Problems as an indented bullet list, one per line, for error messages.
pub fn bullet_list(problems: &[Problem]) -> String {
    problems
        .iter()
        .map(|p| format!("  - {p}"))
        .collect::<Vec<_>>()
        .join("\n")
}
