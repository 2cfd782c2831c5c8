//! The simulator of the six wheel-legged forest chassis, as a library: it builds the physics
//! world from a chassis description and a scenario, steps it (settle, then each step: control
//! tick → actuate → physics step → log tick) and writes the results. Its tools (the
//! `chassis-sim` command line, the regression harness, sweeps, the paper comparison and the
//! Rerun viewer output) are the `sim_tools` package, so embedding the simulator builds none of
//! their dependencies.
//!
//! The pure parts need no physics world:
//! - [`scenario`]: the strict TOML scenario format (layered defaults, file and `--set`
//!   overrides), its validation and the manoeuvre profiles the step loop follows;
//! - [`hydraulics`]: the cylinder model of the actuator stage (servo, valve lag, flow and stroke
//!   limits, the oil spring between the pins and its relief limits);
//! - [`drive`]: the hydrostatic wheel drive (the pump's speed controller, the shared pressure,
//!   each wheel's torque and its anti-spin valve);
//! - [`terrain`]: the slope plane or heightfield, its height and frame queries, the height-file
//!   format and the seeded roughness generator (and, with a rapier world, [`terrain::insert_ground`]);
//! - [`metrics`]: the per-step stability measures, the lift-off, rollover and manoeuvre
//!   detectors and the run summary with its list of figures, from plain sampled data;
//! - [`record`]: the time-series CSV (units in the header, every value hashed) and its reader,
//!   the atomic `summary.json` and the atomic file replacement every rewritten result uses;
//! - [`error_chain`]: an error and its causes as one line, for messages written into files;
//! - [`stable`]: the one hash (FNV-1a) and the one seeded generator (SplitMix64), whose output
//!   never changes with a dependency.
//!
//! [`vehicle`] is the Rapier model of the machine: a tree of fourteen bodies placed by the
//! kinematics, its joints, the cylinders' springs on the leg hinges, and reading joint angles,
//! wheel loads and hinge torques back. [`run`] is the step loop over it, in named
//! stages, and [`run::prepare`], the one way a scenario is made ready to run (its chassis
//! loaded, the scenario checked against the chassis' limits, its controller built).
//!
//! ```
//! let scenario = sim::scenario::Scenario::default_embedded();
//! assert_eq!(scenario.terrain.slope_deg(), 30.0);
//! let speed_at_start = scenario.target_speed_m_s(0.0);
//! assert_eq!(speed_at_start, 0.0);
//! ```

pub mod drive;
pub mod error_chain;
pub mod hydraulics;
pub mod metrics;
pub mod record;
pub mod run;
pub mod scenario;
pub mod stable;
pub mod terrain;
pub mod vehicle;
