//! The text beside the 3D view: each logged step's time, speed, articulation, roll, stability
//! indices and angles, the lifted tyres and the barrels' colour scale, as a short markdown
//! document on the timeline (so it reads what the scene shows at the time cursor).

use super::paths;
use super::sdk as rerun;
use super::series::stability_angle_deg;
use chassis_model::Tyre;
use rerun::RecordingStream;
use sim::metrics::Metrics;

/// What the overlay of one logged step shows, copied from its metrics as the step is logged;
/// the text is written when the batch is sent ([`text`]).
#[derive(Debug, Clone, Copy)]
pub(super) struct OverlayValues {
    time_s: f64,
    speed_m_s: f64,
    articulation_rad: f64,
    front_roll_rad: f64,
    rear_roll_rad: f64,
    /// The whole machine's, the front group's and the rear group's.
    indices: [f64; 3],
    unloaded: [bool; 6],
    force_scale_n: f64,
}

impl OverlayValues {
    pub fn new(m: &Metrics, force_scale_n: f64) -> Self {
        Self {
            time_s: m.time_s,
            speed_m_s: m.speed_m_s,
            articulation_rad: m.articulation_rad,
            front_roll_rad: m.front.roll_rad,
            rear_roll_rad: m.rear.roll_rad,
            indices: [m.index_whole.index, m.index_front.index, m.index_rear.index],
            unloaded: m.unloaded,
            force_scale_n,
        }
    }
}

/// The overlay of one logged step. Numbers are written as the CSV's values rounded: time and
/// speed to 0.01, angles to 0.1°, indices to 0.001.
pub(crate) fn text(v: &OverlayValues) -> String {
    let edge =
        |name: &str, index: f64| format!("{name} {:.1}° ({index:.3})", stability_angle_deg(index));
    let lifted: Vec<String> = Tyre::ALL
        .iter()
        .filter(|t| v.unloaded[t.index()])
        .map(|t| t.number.to_string())
        .collect();
    let lifted = if lifted.is_empty() {
        "none".to_string()
    } else {
        lifted.join(", ")
    };
    format!(
        "**t = {:.2} s** · speed {:.2} m/s · articulation {:.1}°\n\n\
         roll on the slope: front {:.1}°, rear {:.1}°\n\n\
         stability angle γ = atan(index): {} · {} · {}\n\n\
         lifted tyres (red): {lifted}\n\n\
         barrels: blue 0, yellow {:.1} kN, red ≥ {:.1} kN (twice the heaviest static load)",
        v.time_s,
        v.speed_m_s,
        v.articulation_rad.to_degrees(),
        v.front_roll_rad.to_degrees(),
        v.rear_roll_rad.to_degrees(),
        edge("whole", v.indices[0]),
        edge("front", v.indices[1]),
        edge("rear", v.indices[2]),
        0.5 * v.force_scale_n / 1000.0,
        v.force_scale_n / 1000.0,
    )
}

/// Overlays collected since the last flush.
#[derive(Debug, Default)]
pub(super) struct OverlayBuffer {
    values: Vec<OverlayValues>,
}

impl OverlayBuffer {
    pub fn push(&mut self, m: &Metrics, force_scale_n: f64) {
        self.values.push(OverlayValues::new(m, force_scale_n));
    }

    /// The document's format, once.
    pub fn log_format(rec: &RecordingStream) -> rerun::RecordingStreamResult<()> {
        rec.log_static(
            paths::OVERLAY,
            &rerun::TextDocument::update_fields().with_media_type(rerun::MediaType::markdown()),
        )
    }

    pub fn flush(&mut self, rec: &RecordingStream) -> rerun::RecordingStreamResult<()> {
        if self.values.is_empty() {
            return Ok(());
        }
        let values = std::mem::take(&mut self.values);
        rec.send_columns(
            paths::OVERLAY,
            [rerun::TimeColumn::new_duration_secs(
                paths::TIMELINE,
                values.iter().map(|v| v.time_s),
            )],
            rerun::TextDocument::update_fields()
                .with_many_text(values.iter().map(text))
                .columns_of_unit_batches()?,
        )?;
        Ok(())
    }
}
