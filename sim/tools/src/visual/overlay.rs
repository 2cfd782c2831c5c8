//! The text beside the 3D view: each logged step's time, speed, articulation, roll, stability
//! indices and angles, the lifted tyres and the barrels' colour scale, as a short markdown
//! document on the timeline (so it reads what the scene shows at the time cursor).

use super::paths;
use super::sdk as rerun;
use super::series::stability_angle_deg;
use chassis_model::Tyre;
use rerun::RecordingStream;
use sim::metrics::Metrics;

/// The overlay of one logged step. Numbers are written as the CSV's values rounded: time and
/// speed to 0.01, angles to 0.1°, indices to 0.001.
pub(crate) fn text(m: &Metrics, force_scale_n: f64) -> String {
    let edge = |name: &str, e: &chassis_model::stability::EdgeStability| {
        format!(
            "{name} {:.1}° ({:.3})",
            stability_angle_deg(e.index),
            e.index
        )
    };
    let lifted: Vec<String> = Tyre::ALL
        .iter()
        .filter(|t| m.unloaded[t.index()])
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
        m.time_s,
        m.speed_m_s,
        m.articulation_rad.to_degrees(),
        m.front.roll_rad.to_degrees(),
        m.rear.roll_rad.to_degrees(),
        edge("whole", &m.index_whole),
        edge("front", &m.index_front),
        edge("rear", &m.index_rear),
        0.5 * force_scale_n / 1000.0,
        force_scale_n / 1000.0,
    )
}

/// Overlays collected since the last flush.
#[derive(Debug, Default)]
pub(super) struct OverlayBuffer {
    times: Vec<f64>,
    texts: Vec<String>,
}

impl OverlayBuffer {
    pub fn push(&mut self, m: &Metrics, force_scale_n: f64) {
        self.times.push(m.time_s);
        self.texts.push(text(m, force_scale_n));
    }

    /// The document's format, once.
    pub fn log_format(rec: &RecordingStream) -> rerun::RecordingStreamResult<()> {
        rec.log_static(
            paths::OVERLAY,
            &rerun::TextDocument::update_fields().with_media_type(rerun::MediaType::markdown()),
        )
    }

    pub fn flush(&mut self, rec: &RecordingStream) -> rerun::RecordingStreamResult<()> {
        if self.times.is_empty() {
            return Ok(());
        }
        rec.send_columns(
            paths::OVERLAY,
            [rerun::TimeColumn::new_duration_secs(
                paths::TIMELINE,
                self.times.drain(..),
            )],
            rerun::TextDocument::update_fields()
                .with_many_text(std::mem::take(&mut self.texts))
                .columns_of_unit_batches()?,
        )?;
        Ok(())
    }
}
