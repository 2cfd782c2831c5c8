//! Errors from loading, building and evaluating a rule base.

use chassis_model::Problem;
use std::path::PathBuf;

/// Why a rule base could not be loaded, built or evaluated. Loading errors name the file and the
/// place in it (a TOML key path, or a `.fis` section, key and line).
#[derive(Debug, thiserror::Error)]
pub enum FisError {
    #[error("{}: cannot read the rule base", file.display())]
    Read {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: unknown rule-base format (expected a .toml or .fis file)", file.display())]
    UnknownFormat { file: PathBuf },
    /// A syntax or type error found while parsing; `location` is a key path (TOML) or
    /// `[Section] Key, line N` (.fis).
    #[error("{file}: {location}: {message}")]
    Parse {
        file: String,
        location: String,
        message: String,
    },
    /// A structurally valid file that describes an unusable system (bad range, unknown term,
    /// ...): every problem found, each at its key.
    #[error("{file}: {}", problem_text(.problems))]
    Invalid {
        file: String,
        problems: Vec<Problem>,
    },
    #[error("the rule base `{fis}` takes {expected} inputs, got {got}")]
    InputCount {
        fis: String,
        expected: usize,
        got: usize,
    },
    #[error("the rule base `{fis}`: input {index} (`{name}`) is not a finite number: {value}")]
    NonFiniteInput {
        fis: String,
        index: usize,
        name: String,
        value: f64,
    },
}

/// The origin used for systems built in memory rather than read from a file.
pub(crate) const IN_MEMORY: &str = "<in memory>";

/// One problem as `key: message`; several as a list under a heading.
fn problem_text(problems: &[Problem]) -> String {
    match problems {
        [one] => one.to_string(),
        _ => format!(
            "the rule base is not valid:\n{}",
            chassis_model::error::bullet_list(problems)
        ),
    }
}

impl FisError {
    pub(crate) fn invalid(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self::invalid_all(vec![Problem::new(key, message)])
    }

    pub(crate) fn invalid_all(problems: Vec<Problem>) -> Self {
        FisError::Invalid {
            file: IN_MEMORY.to_string(),
            problems,
        }
    }

    /// The problems of an `Invalid` error (empty for the other kinds).
    pub fn problems(&self) -> &[Problem] {
        match self {
            FisError::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }

    /// Names the file for an error raised while building from that file's contents.
    pub(crate) fn in_file(self, name: &str) -> Self {
        match self {
            FisError::Invalid { problems, .. } => FisError::Invalid {
                file: name.to_string(),
                problems,
            },
            FisError::Parse {
                location, message, ..
            } => FisError::Parse {
                file: name.to_string(),
                location,
                message,
            },
            other => other,
        }
    }
}
