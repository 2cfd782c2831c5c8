//! The shipped chassis' quasi-static speeds on the paper's slope (`chassis-sim static`): the
//! tables show them beside the paper's bound and the discussion reasons from them.

use chassis_model::steering::{SideSlope, TurnDirection, static_analysis};
use chassis_model::{Chassis, Side};

/// One articulation angle of the shipped chassis' quasi-static analysis on the 30° slope.
#[derive(Debug, Clone, Copy)]
pub(super) struct StaticRow {
    pub articulation_deg: f64,
    /// The paper's bound m·v²/r·h = m·g·l on level ground, m/s.
    pub level_m_s: Option<f64>,
    /// The same with the slope's gravity, least over the support polygon, m/s.
    pub slope_m_s: Option<f64>,
    /// The CM's turning radius, m.
    pub cm_radius_m: Option<f64>,
}

/// The quasi-static speeds of the shipped chassis (`chassis-sim static`) at 25° and 30°.
pub(super) fn statics() -> Vec<StaticRow> {
    let Ok(chassis) = Chassis::default_asset() else {
        return Vec::new();
    };
    let slope = SideSlope {
        slope_rad: 30f64.to_radians(),
        uphill: Side::Left,
        gravity_m_s2: chassis_model::GRAVITY_M_S2,
    };
    static_analysis(&chassis, &slope, TurnDirection::Uphill, &[25.0, 30.0])
        .into_iter()
        .map(|r| StaticRow {
            articulation_deg: r.articulation_deg,
            level_m_s: r.v_level_paper_m_s,
            slope_m_s: r.v_slope_polygon_m_s,
            cm_radius_m: r.cm_radius_m,
        })
        .collect()
}
