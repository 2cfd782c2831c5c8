//! The simulator's tools, over the `sim` library: what the `chassis-sim` command line runs.
//!
//! - [`batch`]: scenario files found under paths, their run folders, and many runs at once on a
//!   pool of worker threads (one physics world per thread), results in input order;
//! - [`check`]: the regression harness: every scenario with an `[expect]` table run, its
//!   summary judged against the bounds and its time series against the golden trace, the JSON
//!   and JUnit report files;
//! - [`sweep`]: a scenario over a grid of overrides and Monte-Carlo draws, resumable from its
//!   case records, in shards and merged; the results table, the summary and the stability map;
//! - [`tune`]: the candidates of a finished sweep (the values of its gain axes) ranked over
//!   its training cases: fewest rollovers, the largest least index, the least speed given up;
//! - [`export`]: the machine as another engine's model (MuJoCo's MJCF), placed, weighed and
//!   jointed as the simulator builds it, for holding the two engines to each other;
//! - [`inspect`]: the machine at one pose (kinematics, standing, level-ground loads) and the
//!   paper's quasi-static analysis, as plain data;
//! - [`paper`]: the paper's cases run and compared with the paper, in markdown with plots;
//! - [`progress`]: a bar on a terminal, a line per finished item in a log;
//! - [`shipped`]: the scenarios and assets embedded in the binary, addressable by name;
//! - [`plot`]: PNG plotting with a TrueType font read at run time;
//! - [`verdict`]: a run's summary in words, what `chassis-sim run` prints;
//! - [`visual`]: the Rerun recorder, an observer of the step loop that logs the 3D scene, the
//!   plots and the events to an `.rrd` file or a live viewer, and the recording read back.
//!
//! ```no_run
//! use sim_tools::check::{self, Options};
//! let files = sim_tools::batch::discover(&["scenarios".into()]).expect("paths exist");
//! let scenarios = sim_tools::batch::load_all(&files).expect("valid scenarios");
//! let outcome = check::run_all(&scenarios, &Options::new("check-report")).expect("threads");
//! std::process::exit(outcome.exit_code());
//! ```

pub mod batch;
pub mod check;
pub mod export;
pub mod inspect;
pub mod paper;
pub mod plot;
pub mod progress;
pub mod shipped;
pub mod sweep;
pub mod tune;
pub mod verdict;
pub mod visual;
