//! The scenario's typed error: every message names the file, and where it can the key path.

/// One thing wrong with a scenario, at one key path (`manoeuvre.speed_m_s`): the same type
/// the chassis description and the controller configuration report with.
pub use chassis_model::Problem;

/// Why a scenario could not be loaded. `file` is the scenario's name as the user gave it.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("{file}: cannot read the scenario file")]
    Read {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}:{line}:{column}: TOML syntax error: {message}")]
    Syntax {
        file: String,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{file}: bad override `--set {arg}`: {message}")]
    Override {
        file: String,
        arg: String,
        message: String,
    },
    /// The file parsed as TOML but its content is wrong: wrong types, unknown or missing keys,
    /// values out of range, inconsistent fields. Every problem found is listed, one per line.
    #[error("{}", list(.file, .problems))]
    Invalid {
        file: String,
        problems: Vec<Problem>,
    },
    #[error("cannot print the resolved scenario: {message}")]
    Serialize { message: String },
}

impl ScenarioError {
    /// The problems of an [`ScenarioError::Invalid`] error (empty for other kinds).
    pub fn problems(&self) -> &[Problem] {
        match self {
            Self::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }
}

fn list(file: &str, problems: &[Problem]) -> String {
    problems
        .iter()
        .map(|p| format!("{file}: {p}"))
        .collect::<Vec<_>>()
        .join("\n")
}
