//! The sanity watchdog, at every log tick after the metrics: a run whose machine is no longer
//! where a machine can be stops as failed, with what happened and when, like a divergence.
//! Nothing of this kind happens in a sound run; it catches a scenario whose ground cannot carry
//! the machine (a heightfield too small to stand on, a surface the engine cannot resolve) before
//! it reports a free fall as a normal run.
//!
//! - **Below the ground**: the machine's centre of mass more than [`BELOW_GROUND_M`] under the
//!   ground surface (vertically): it fell through the terrain, or off its edge.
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

/// The watchdog's memory: since when nothing has touched the ground.
#[derive(Debug, Default)]
pub(super) struct Watchdog {
    airborne_since_s: Option<f64>,
}

impl Watchdog {
    /// What is wrong with the machine in `sample` on `terrain`, if anything.
    pub(super) fn check(&mut self, sample: &Sample, terrain: &Terrain) -> Option<String> {
        let cm = sample.whole.cm_m;
        let ground_z = terrain.height_at(cm.x, cm.y);
        let edge = if terrain.covers(cm.x, cm.y) {
            ""
        } else {
            ", outside the ground's extent"
        };
        let depth = ground_z - cm.z;
        if depth > BELOW_GROUND_M {
            return Some(format!(
                "the machine fell through the ground: its centre of mass is {depth:.2} m below \
                 the surface at x = {:.2} m, y = {:.2} m{edge}",
                cm.x, cm.y
            ));
        }
        let touching =
            sample.tyres.iter().any(|t| t.load_n > 0.0) || sample.body_ground_contact.is_some();
        if touching {
            self.airborne_since_s = None;
            return None;
        }
        let since = *self.airborne_since_s.get_or_insert(sample.time_s);
        (sample.time_s - since > AIRBORNE_LIMIT_S).then(|| {
            format!(
                "the machine lost all contact with the ground at t = {since:.3} s and has not \
                 touched it for {AIRBORNE_LIMIT_S} s (longer than any jump): its centre of mass \
                 is {:.2} m above the surface at x = {:.2} m, y = {:.2} m{edge}",
                -depth, cm.x, cm.y
            )
        })
    }
}
