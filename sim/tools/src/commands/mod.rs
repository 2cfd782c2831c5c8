//! One module per subcommand.

pub mod bench;
pub mod check;
pub mod converge;
pub mod export;
pub mod fuzzy_eval;
pub mod kinematics;
pub mod report;
pub mod run;
pub mod static_analysis;
pub mod sweep;
pub mod tune;

pub use sim::run::load_chassis;

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

/// Whoever reads standard output has gone (`chassis-sim run | head -1`).
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Write to standard output. A reader that has closed the pipe is not an error of the command:
/// what it asked for is done (the run's files are written), so the rest of the text is dropped
/// and the command ends with its own exit code. Any other write error is returned.
pub fn stdout(text: std::fmt::Arguments<'_>) -> std::io::Result<()> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    match out.write_fmt(text).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        other => other,
    }
}
