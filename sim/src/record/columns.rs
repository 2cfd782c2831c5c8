//! The time series' columns: names with units, and one row's values in the same order.
//!
//! Indices and ratios are dimensionless (no unit suffix); angles are written in degrees; an
//! absent value (LTR with no load, the polygon with fewer than two loaded contacts) is NaN.
//! Tyre numbers and counts are written as numbers too, so every cell is an f64.

use crate::metrics::{CylinderSample, Metrics};
use chassis_model::{CylinderId, Tyre};

/// Bits of a `cyl_<name>_sat` cell.
pub const SAT_FORCE: u8 = 1;
pub const SAT_SPEED: u8 = 2;
pub const SAT_STROKE: u8 = 4;

/// Names of the metric columns, in row order.
pub fn metric_columns() -> Vec<String> {
    let mut c: Vec<String> = [
        "time_s",
        "index_whole",
        "index_front",
        "index_rear",
        "index_polygon_min",
        "index_polygon_static",
        "polygon_edge_from_tyre",
        "polygon_edge_to_tyre",
        "loaded_wheel_count",
        "force_angle_polygon_n_m",
        "force_angle_whole_n_m",
        "ltr",
        "ltr_front",
        "ltr_rear",
    ]
    .map(String::from)
    .to_vec();
    c.extend(Tyre::ALL.map(|t| format!("load_w{}_n", t.number)));
    c.extend(
        [
            "roll_front_deg",
            "pitch_front_deg",
            "roll_rate_front_deg_s",
            "roll_rear_deg",
            "pitch_rear_deg",
            "roll_rate_rear_deg_s",
            "cm_x_m",
            "cm_y_m",
            "cm_z_m",
            "cm_ax_m_s2",
            "cm_ay_m_s2",
            "cm_az_m_s2",
            "speed_m_s",
            "articulation_deg",
            "heading_off_contour_deg",
            "body_ground_contact",
        ]
        .map(String::from),
    );
    for id in CylinderId::ALL {
        let n = id.name();
        c.extend([
            format!("cyl_{n}_length_m"),
            format!("cyl_{n}_rate_m_s"),
            format!("cyl_{n}_force_n"),
            format!("cyl_{n}_stop_force_n"),
            format!("cyl_{n}_sat"),
        ]);
    }
    c
}

fn sat_bits(c: &CylinderSample) -> u8 {
    let s = c.saturation;
    [
        (s.force, SAT_FORCE),
        (s.speed, SAT_SPEED),
        (s.stroke, SAT_STROKE),
    ]
    .iter()
    .filter(|(on, _)| *on)
    .fold(0, |bits, (_, bit)| bits | bit)
}

/// Append one row's metric values to `out`, in [`metric_columns`] order.
pub fn metric_values(m: &Metrics, out: &mut Vec<f64>) {
    let opt = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let p = m.polygon.as_ref();
    out.extend([
        m.time_s,
        m.index_whole.index,
        m.index_front.index,
        m.index_rear.index,
        opt(p.map(|p| p.edge.index)),
        opt(m.polygon_static.as_ref().map(|p| p.edge.index)),
        opt(p.map(|p| f64::from(p.from.number))),
        opt(p.map(|p| f64::from(p.to.number))),
        m.unloaded.iter().filter(|&&u| !u).count() as f64,
        opt(p.map(|p| p.edge.force_angle_n_m)),
        m.index_whole.force_angle_n_m,
        opt(m.ltr),
        opt(m.ltr_front),
        opt(m.ltr_rear),
    ]);
    out.extend(m.load_n);
    for a in [&m.front, &m.rear] {
        out.extend([
            a.roll_rad.to_degrees(),
            a.pitch_rad.to_degrees(),
            a.roll_rate_rad_s.to_degrees(),
        ]);
    }
    out.extend(m.cm_m.coords.iter().copied());
    out.extend(m.cm_accel_m_s2.iter().copied());
    out.extend([
        m.speed_m_s,
        m.articulation_rad.to_degrees(),
        m.heading_off_contour_rad.to_degrees(),
        f64::from(u8::from(m.body_ground_contact)),
    ]);
    for c in &m.cylinders {
        out.extend([
            c.length_m,
            c.rate_m_s,
            c.force_n,
            c.stop_force_n,
            f64::from(sat_bits(c)),
        ]);
    }
}
