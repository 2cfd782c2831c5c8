//! Why a plot could not be drawn: the font, plotters' drawing, or writing the file.

use std::path::{Path, PathBuf};

/// Why a plot could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// No font named and none of the usual ones there.
    #[error(
        "no TrueType font found for the plots (looked for {}); name one with --font FILE",
        looked_for.join(", ")
    )]
    NoFont {
        /// The files tried.
        looked_for: &'static [&'static str],
    },
    #[error("{}: cannot read the font", path.display())]
    ReadFont {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: not a TrueType font", path.display())]
    NotAFont { path: PathBuf },
    /// What plotters reported (its errors carry no cause to chain).
    #[error("{}{message}", path.as_ref().map(|p| format!("{}: ", p.display())).unwrap_or_default())]
    Draw {
        path: Option<PathBuf>,
        message: String,
    },
    #[error("{}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A file error before the path is known; [`PlotError::at`] names it.
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

impl PlotError {
    /// The message with its causes, `outer: cause: ...` (as the command line prints it).
    pub fn with_causes(&self) -> String {
        let mut text = self.to_string();
        let mut cause = std::error::Error::source(self);
        while let Some(c) = cause {
            text.push_str(&format!(": {c}"));
            cause = c.source();
        }
        text
    }

    /// A drawing error of plotters', as its debug text.
    pub fn draw<E: std::fmt::Debug>(e: E) -> Self {
        Self::Draw {
            path: None,
            message: format!("{e:?}"),
        }
    }

    /// The error with the file it concerns (a drawing error too).
    pub fn at(self, file: &Path) -> Self {
        match self {
            Self::Draw {
                path: None,
                message,
            } => Self::Draw {
                path: Some(file.to_path_buf()),
                message,
            },
            e => e.file(file),
        }
    }

    /// A file error with the file it concerns.
    pub fn file(self, file: &Path) -> Self {
        match self {
            Self::Io(source) => Self::Write {
                path: file.to_path_buf(),
                source,
            },
            e => e,
        }
    }
}
