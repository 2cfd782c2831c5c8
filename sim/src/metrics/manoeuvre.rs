//! The manoeuvres' own detectors, beside the lift-off and rollover detectors: on a tilt table,
//! the table angle at which the uphill side lifts off and the angle at which the machine tips;
//! on a steady circle, the speed at which the inner side lifts off. A side has lifted off when
//! its tyres together carry less than 1 % of the machine's weight: one tyre of an indeterminate
//! six-wheel support unloads long before the machine tips.

use super::{Metrics, Summary};
use chassis_model::{Side, Tyre};
use std::ops::ControlFlow;

/// How long a tilt table runs on after the machine tipped, s (the start of the fall stays in
/// the record).
pub const TILT_RUN_ON_S: f64 = 0.5;

/// A side carrying less than this share of the weight has lifted off.
const SIDE_LIFTOFF_SHARE: f64 = 0.01;

/// Which manoeuvre is watched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Watch {
    /// The table tilts the ground toward the downhill side; `uphill` lifts off.
    TiltTable { uphill: Side },
    /// A steady turn; the `inner` side (toward the turn) lifts off.
    SteadyCircle { inner: Side },
    /// Nothing of the manoeuvre's own to detect.
    Nothing,
}

/// The detectors of one run's manoeuvre.
#[derive(Debug, Clone, PartialEq)]
pub struct ManoeuvreDetector {
    watch: Watch,
    weight_n: f64,
    tilt_liftoff_deg: Option<f64>,
    tilt_tip_deg: Option<f64>,
    tip_time_s: Option<f64>,
    circle_liftoff_speed_m_s: Option<f64>,
}

impl ManoeuvreDetector {
    /// `weight_n`: the machine's weight, m·g.
    pub fn new(watch: Watch, weight_n: f64) -> Self {
        Self {
            watch,
            weight_n,
            tilt_liftoff_deg: None,
            tilt_tip_deg: None,
            tip_time_s: None,
            circle_liftoff_speed_m_s: None,
        }
    }

    /// One logged step at `time_s`: `table_tilt_rad` is the table's tilt beyond the slope
    /// during the step, `table_deg` the table's angle at its end. Breaks when the experiment is
    /// over: the table tipped the machine [`TILT_RUN_ON_S`] ago.
    pub fn update(
        &mut self,
        time_s: f64,
        table_tilt_rad: f64,
        table_deg: f64,
        m: &Metrics,
    ) -> ControlFlow<()> {
        let lifted = |side: Side| side_load_n(&m.load_n, side) < SIDE_LIFTOFF_SHARE * self.weight_n;
        match self.watch {
            // Only once the table has started to turn: the machine lands at the start.
            Watch::TiltTable { uphill } if table_tilt_rad > 0.0 => {
                if self.tilt_liftoff_deg.is_none() && lifted(uphill) {
                    self.tilt_liftoff_deg = Some(table_deg);
                }
                // The geometric answer measured on the deformed machine: the CM's line of
                // gravity leaves the polygon of the loaded contacts.
                if self.tilt_tip_deg.is_none()
                    && m.polygon_static
                        .as_ref()
                        .is_some_and(|p| p.edge.index <= 0.0)
                {
                    self.tilt_tip_deg = Some(table_deg);
                    self.tip_time_s = Some(time_s);
                }
            }
            Watch::SteadyCircle { inner }
                if self.circle_liftoff_speed_m_s.is_none()
                    && m.speed_m_s > 0.1
                    && lifted(inner) =>
            {
                self.circle_liftoff_speed_m_s = Some(m.speed_m_s);
            }
            _ => {}
        }
        if self
            .tip_time_s
            .is_some_and(|tip| time_s >= tip + TILT_RUN_ON_S)
        {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }

    /// Write what was detected into the summary.
    pub fn finish(&self, summary: &mut Summary) {
        summary.tilt_liftoff_deg = self.tilt_liftoff_deg;
        summary.tilt_tip_deg = self.tilt_tip_deg;
        summary.circle_liftoff_speed_m_s = self.circle_liftoff_speed_m_s;
    }
}

/// The load carried by one side's tyres, N (summed in tyre order).
pub fn side_load_n(load_n: &[f64; 6], side: Side) -> f64 {
    Tyre::ALL
        .iter()
        .filter(|ty| ty.side == side)
        .map(|ty| load_n[ty.index()])
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::evaluate;
    use crate::metrics::tests::{EVEN, box_sample, config};
    use nalgebra::Vector3;

    fn metrics(load_n: [f64; 6], speed_m_s: f64) -> Metrics {
        let mut m = evaluate(&config(), &box_sample(0.0, Vector3::zeros(), EVEN));
        m.load_n = load_n;
        m.speed_m_s = speed_m_s;
        m
    }

    /// The table's lift-off is the uphill side's, counted only once the table turns, and the
    /// experiment stops half a second after the tip.
    #[test]
    fn the_tilt_table_reads_the_uphill_side_and_stops_after_the_tip() {
        let mut d = ManoeuvreDetector::new(Watch::TiltTable { uphill: Side::Left }, 1000.0);
        let uphill_clear = [1.0, 500.0, 1.0, 500.0, 1.0, 0.0];
        let m = metrics(uphill_clear, 0.0);
        // Not yet turning: nothing counts.
        assert!(d.update(0.1, 0.0, 30.0, &m).is_continue());
        assert_eq!(d.tilt_liftoff_deg, None);
        assert!(d.update(0.2, 0.01, 31.0, &m).is_continue());
        assert_eq!(d.tilt_liftoff_deg, Some(31.0));
        // The box stands well inside its polygon: no tip.
        assert_eq!(d.tilt_tip_deg, None);
        d.tip_time_s = Some(1.0);
        assert!(d.update(1.4, 0.02, 32.0, &m).is_continue());
        assert!(d.update(1.5, 0.02, 32.0, &m).is_break());
        let mut s = Summary::new();
        d.finish(&mut s);
        assert_eq!(s.tilt_liftoff_deg, Some(31.0));
    }

    /// The circle's lift-off is the inner side's, at speed.
    #[test]
    fn the_circle_reads_the_inner_side_at_speed() {
        let mut d = ManoeuvreDetector::new(Watch::SteadyCircle { inner: Side::Right }, 1000.0);
        let right_clear = [500.0, 1.0, 500.0, 1.0, 500.0, 1.0];
        assert!(
            d.update(1.0, 0.0, 0.0, &metrics(right_clear, 0.05))
                .is_continue()
        );
        assert_eq!(d.circle_liftoff_speed_m_s, None);
        let left_clear = [1.0, 500.0, 1.0, 500.0, 1.0, 500.0];
        assert!(
            d.update(2.0, 0.0, 0.0, &metrics(left_clear, 3.0))
                .is_continue()
        );
        assert_eq!(d.circle_liftoff_speed_m_s, None);
        assert!(
            d.update(3.0, 0.0, 0.0, &metrics(right_clear, 3.5))
                .is_continue()
        );
        assert_eq!(d.circle_liftoff_speed_m_s, Some(3.5));
    }
}
