//! The sanity watchdog, at every log tick after the metrics: a run whose machine is no longer
//! where a machine can be stops as failed, with what happened and when, like a divergence.
//! Nothing of this kind happens in a sound run; it catches a scenario whose ground cannot carry
//! the machine (a heightfield too small to stand on, a surface the engine cannot resolve) before
//! it reports a free fall as a normal run.
//!
//! - **Through the ground**: the machine's centre of mass more than [`BELOW_GROUND_M`] under
//!   the ground surface (vertically) at a place the ground covers: it fell through the terrain.
//! - **Off the edge**: the same depth under the surface's plane where the ground has no extent
//!   (off a heightfield's edge): the machine drove or slid off the ground, which is a scenario
//!   whose ground is too small, not a surface the engine let it through.
//! - **No contact**: no tyre carries load and no other body touches the ground for longer than
//!   [`AIRBORNE_LIMIT_S`]: longer than any jump of this machine (2 s in the air is a fall of
//!   about 20 m, or a jump 5 m high).

use crate::metrics::Sample;
use crate::terrain::Terrain;

/// How far the centre of mass may be under the ground surface, m. Standing, it is about 0.8 m
/// above it; a metre under, every tyre and frame is under the surface.
pub const BELOW_GROUND_M: f64 = 1.0;

/// The longest time with nothing touching the ground, s.
pub const AIRBORNE_LIMIT_S: f64 = 2.0;

/// What the watchdog found wrong with the machine: where its centre of mass was (world x and
/// y, m) and how far under (`depth_m`) or above (`height_m`) the ground's surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum WatchdogProblem {
    /// Under the surface at a place the ground covers.
    ThroughTheGround { depth_m: f64, x_m: f64, y_m: f64 },
    /// Under the surface's plane beyond the ground's extent.
    OffTheEdge { depth_m: f64, x_m: f64, y_m: f64 },
    /// Nothing touching the ground since `since_s`; `covered` whether the ground has extent
    /// under the centre of mass.
    NoContact {
        since_s: f64,
        height_m: f64,
        x_m: f64,
        y_m: f64,
        covered: bool,
    },
}

impl std::fmt::Display for WatchdogProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            WatchdogProblem::ThroughTheGround { depth_m, x_m, y_m } => write!(
                f,
                "the machine fell through the ground: its centre of mass is {depth_m:.2} m below \
                 the surface at x = {x_m:.2} m, y = {y_m:.2} m"
            ),
            WatchdogProblem::OffTheEdge { depth_m, x_m, y_m } => write!(
                f,
                "the machine fell off the ground's edge: its centre of mass is {depth_m:.2} m \
                 below the surface's level at x = {x_m:.2} m, y = {y_m:.2} m{OUTSIDE}"
            ),
            WatchdogProblem::NoContact {
                since_s,
                height_m,
                x_m,
                y_m,
                covered,
            } => write!(
                f,
                "the machine lost all contact with the ground at t = {since_s:.3} s and has not \
                 touched it for {AIRBORNE_LIMIT_S} s (longer than any jump): its centre of mass \
                 is {height_m:.2} m above the surface at x = {x_m:.2} m, y = {y_m:.2} m{}",
                if covered { "" } else { OUTSIDE }
            ),
        }
    }
}

/// What a message adds about a place the ground has no extent.
const OUTSIDE: &str = ", outside the ground's extent";

/// The watchdog's memory: since when nothing has touched the ground.
#[derive(Debug, Default)]
pub(super) struct Watchdog {
    airborne_since_s: Option<f64>,
}

impl Watchdog {
    /// What is wrong with the machine in `sample` on `terrain`, if anything.
    pub(super) fn check(&mut self, sample: &Sample, terrain: &Terrain) -> Option<WatchdogProblem> {
        let cm = sample.whole.cm_m;
        let (x_m, y_m) = (cm.x, cm.y);
        let covered = terrain.covers(x_m, y_m);
        let depth_m = terrain.height_at(x_m, y_m) - cm.z;
        if depth_m > BELOW_GROUND_M {
            return Some(if covered {
                WatchdogProblem::ThroughTheGround { depth_m, x_m, y_m }
            } else {
                WatchdogProblem::OffTheEdge { depth_m, x_m, y_m }
            });
        }
        let touching =
            sample.tyres.iter().any(|t| t.load_n > 0.0) || sample.body_ground_contact.is_some();
        if touching {
            self.airborne_since_s = None;
            return None;
        }
        let since_s = *self.airborne_since_s.get_or_insert(sample.time_s);
        (sample.time_s - since_s > AIRBORNE_LIMIT_S).then_some(WatchdogProblem::NoContact {
            since_s,
            height_m: -depth_m,
            x_m,
            y_m,
            covered,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::tests::box_sample;
    use crate::terrain::generate_roughness;
    use chassis_model::Side;
    use nalgebra::{Point3, Vector3};

    /// A flat 10 m × 6 m heightfield: ground from x = -5 to 5 m, y = -3 to 3 m.
    fn small_field() -> Terrain {
        let grid = generate_roughness(1, 0.0, 1.0, [11, 7], [10.0, 6.0]).expect("grid");
        Terrain::heightfield(0.0, Side::Left, 0.8, grid).expect("heightfield")
    }

    /// The machine with its centre of mass at `cm` (nothing touching the ground).
    fn machine_at(cm: Point3<f64>) -> Sample {
        let mut sample = box_sample(0.0, Vector3::zeros(), [0.0; 6]);
        sample.whole.cm_m = cm;
        sample
    }

    /// A machine that slid off a heightfield's edge used to be reported as having fallen
    /// through the ground, which sends the user looking for a hole in a surface the engine
    /// resolved: beyond the ground's extent it fell off the edge, only inside it through.
    #[test]
    fn a_machine_under_the_surface_fell_through_it_inside_the_field_and_off_its_edge_outside() {
        let terrain = small_field();
        let inside = Watchdog::default().check(&machine_at(Point3::new(2.0, 1.0, -1.5)), &terrain);
        assert!(
            matches!(inside, Some(WatchdogProblem::ThroughTheGround { .. })),
            "{inside:?}"
        );
        let text = inside.map(|p| p.to_string()).unwrap_or_default();
        assert_eq!(
            text,
            "the machine fell through the ground: its centre of mass is 1.50 m below the surface \
             at x = 2.00 m, y = 1.00 m"
        );
        let beyond = Watchdog::default().check(&machine_at(Point3::new(7.0, 1.0, -1.5)), &terrain);
        assert!(
            matches!(beyond, Some(WatchdogProblem::OffTheEdge { .. })),
            "{beyond:?}"
        );
        let text = beyond.map(|p| p.to_string()).unwrap_or_default();
        assert!(
            text.contains("fell off the ground's edge")
                && !text.contains("through")
                && text.ends_with("x = 7.00 m, y = 1.00 m, outside the ground's extent"),
            "{text}"
        );
    }

    /// Standing on the ground, or under it by less than the limit, is nothing to report; in
    /// the air for longer than any jump is, with the time contact was lost.
    #[test]
    fn a_machine_long_in_the_air_is_reported_once_the_limit_has_passed() {
        let terrain = small_field();
        let mut standing = box_sample(0.0, Vector3::zeros(), [1570.0; 6]);
        standing.whole.cm_m = Point3::new(0.0, 0.0, -0.5);
        assert_eq!(Watchdog::default().check(&standing, &terrain), None);
        let mut watchdog = Watchdog::default();
        let mut airborne = machine_at(Point3::new(0.0, 0.0, 3.0));
        for t in [1.0, 2.0, 3.0] {
            airborne.time_s = t;
            assert_eq!(watchdog.check(&airborne, &terrain), None, "at {t} s");
        }
        airborne.time_s = 3.1;
        let problem = watchdog.check(&airborne, &terrain);
        assert!(
            matches!(
                problem,
                Some(WatchdogProblem::NoContact { since_s, covered: true, .. }) if since_s == 1.0
            ),
            "{problem:?}"
        );
    }
}
