//! An error with its causes, as one line: how a message that goes into a file or a table (a
//! batch's problem, a sweep case's `error`, a check's report) says everything the command
//! line would. Every error of the simulator states only its own failure and hands its cause on
//! as its source, so printing the error alone leaves the cause out.
//!
//! ```
//! use sim::error_chain::ErrorChain;
//! let cause = std::io::Error::new(std::io::ErrorKind::NotFound, "no such file");
//! let e = sim::scenario::ScenarioError::Read { file: "a.toml".into(), source: cause };
//! assert_eq!(ErrorChain(&e).to_string(), "a.toml: cannot read the scenario file: no such file");
//! ```

use std::error::Error;
use std::fmt;

/// Shows an error and each of its sources in turn, `: `-separated.
#[derive(Debug, Clone, Copy)]
pub struct ErrorChain<'a>(pub &'a (dyn Error + 'a));

impl fmt::Display for ErrorChain<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)?;
        let mut cause = self.0.source();
        while let Some(c) = cause {
            write!(f, ": {c}")?;
            cause = c.source();
        }
        Ok(())
    }
}
