//! The simulator of the six wheel-legged forest chassis: it builds the physics world from a
//! chassis description and a scenario, steps it (sense → control → actuate → physics → metrics →
//! record) and writes the results.
//!
//! The pure parts need no physics world:
//! - [`scenario`]: the strict TOML scenario format (layered defaults, file and `--set`
//!   overrides), its validation and the manoeuvre profiles the step loop follows;
//! - [`hydraulics`]: the cylinder model of the actuator stage (servo, valve lag, flow, force and
//!   stroke limits);
//! - [`terrain`]: the slope plane or heightfield, its height and frame queries, the height-file
//!   format and the seeded roughness generator (and, with a rapier world, [`terrain::insert_ground`]);
//! - [`metrics`]: the per-step stability measures, lift-off and rollover detection and the run
//!   summary, from plain sampled data;
//! - [`record`]: the time-series CSV (units in the header, every value hashed) and the atomic
//!   `summary.json`.
//!
//! [`check`] is the regression harness: it runs the scenarios that carry an `[expect]` table
//! and reports which expectations hold; [`report`] runs the paper's cases and writes the
//! comparison with the paper (markdown and PNG plots).
//!
//! [`vehicle`] is the Rapier model of the machine: bodies placed by the kinematics, the joints,
//! and reading joint angles and wheel loads back.
//!
//! ```
//! let scenario = sim::scenario::Scenario::default_embedded();
//! assert_eq!(scenario.terrain.slope_deg(), 30.0);
//! let speed_at_start = scenario.target_speed_m_s(0.0);
//! assert_eq!(speed_at_start, 0.0);
//! ```

pub mod check;
pub mod hydraulics;
pub mod metrics;
pub mod plot;
pub mod record;
pub mod report;
pub mod run;
pub mod scenario;
pub mod stable;
pub mod sweep;
pub mod terrain;
pub mod vehicle;
pub mod visual;
