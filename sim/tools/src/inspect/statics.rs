//! The paper's section 3 analysis for a chassis, as `chassis-sim static` prints it and the
//! Python package returns it: the static index on a side slope and the quasi-static speed at
//! which a steady articulated turn tips the machine, for articulation angles 0, 5, ….

use anyhow::bail;
use chassis_model::steering::{SideSlope, StaticRow, TurnDirection, static_analysis};
use chassis_model::{Chassis, Side};

/// The paper's own quasi-static bound for its chassis (section 3).
pub const PAPER_BOUND_M_S: f64 = 8.3;

/// The analysis: its rows, from 0° of articulation in 5° steps up to the largest asked for.
#[derive(Debug, Clone)]
pub struct Statics {
    pub chassis: Chassis,
    pub slope_deg: f64,
    pub slope: SideSlope,
    pub turn: TurnDirection,
    pub rows: Vec<StaticRow>,
}

/// The analysis on a side slope of `slope_deg` rising to `uphill`, turning `turn`, up to
/// `articulation_deg` (checked against the waist's steering limit).
pub fn analyse(
    chassis: Chassis,
    slope_deg: f64,
    articulation_deg: f64,
    uphill: Side,
    turn: TurnDirection,
) -> anyhow::Result<Statics> {
    if !(0.0..=45.0).contains(&slope_deg) {
        bail!("--slope-deg: {slope_deg} must lie within 0..45°");
    }
    let (lo, hi) = chassis.waist_axes()[0].range_deg();
    if !(0.0..=hi.min(-lo)).contains(&articulation_deg) {
        bail!(
            "--articulation-deg: {articulation_deg} must lie within 0..{}° (the waist's \
             steering limit)",
            hi.min(-lo)
        );
    }
    let slope = SideSlope {
        slope_rad: slope_deg.to_radians(),
        uphill,
        gravity_m_s2: chassis_model::GRAVITY_M_S2,
    };
    let rows = static_analysis(&chassis, &slope, turn, &angles(articulation_deg));
    Ok(Statics {
        chassis,
        slope_deg,
        slope,
        turn,
        rows,
    })
}

fn angles(max_deg: f64) -> Vec<f64> {
    let mut v: Vec<f64> = (0..)
        .map(|k| 5.0 * k as f64)
        .take_while(|a| *a < max_deg - 1e-9)
        .collect();
    v.push(max_deg);
    v
}

impl Statics {
    /// The analysis as JSON.
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "chassis": self.chassis.source(),
            "slope_deg": self.slope_deg,
            "uphill": self.slope.uphill.name(),
            "rows": self.rows,
            "paper_bound_m_s": PAPER_BOUND_M_S,
        })
    }
}
