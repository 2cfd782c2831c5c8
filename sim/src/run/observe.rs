//! What the step loop tells an observer of the run (the viewer output, for one): the run's fixed
//! description once, every logged step, and the outcome. Plain data and the world's body poses;
//! no viewer type crosses this boundary.

use super::profile::StageTimes;
use super::world::World;
use crate::metrics::{Sample, StepOutcome, Summary};
use crate::scenario::Scenario;
use crate::terrain::Terrain;
use chassis_model::{BodyId, Chassis};
use nalgebra::{Isometry3, Vector3};

/// Why an observer could not take a step's data. It stops the run like a failed CSV write.
pub type ObserverError = Box<dyn std::error::Error + Send + Sync>;

/// The fixed description of a run, given once before the first step.
#[derive(Debug, Clone, Copy)]
pub struct RunStart<'a> {
    pub scenario: &'a Scenario,
    pub chassis: &'a Chassis,
    pub terrain: &'a Terrain,
    /// The time series' column names (`timeseries.csv`'s header), in row order.
    pub columns: &'a [String],
}

/// One logged step, as the time series has it.
#[allow(missing_debug_implementations)] // the world has no Debug
pub struct LogTick<'a> {
    pub time_s: f64,
    pub sample: &'a Sample,
    pub outcome: &'a StepOutcome,
    /// The row's values after the metric columns (targets, controller signals), in column order.
    pub extra: &'a [f64],
    world: &'a World<'a>,
}

impl<'a> LogTick<'a> {
    pub(crate) fn new(
        time_s: f64,
        sample: &'a Sample,
        outcome: &'a StepOutcome,
        extra: &'a [f64],
        world: &'a World<'a>,
    ) -> Self {
        Self {
            time_s,
            sample,
            outcome,
            extra,
            world,
        }
    }

    /// A body's world pose now.
    pub fn pose(&self, id: BodyId) -> Isometry3<f64> {
        self.world.pose(id)
    }

    /// A body's velocity now: its CM's linear velocity and its angular velocity, world. The
    /// cylinders' barrels and rods, drawn but not simulated, have none (zero).
    pub fn velocity(&self, id: BodyId) -> (Vector3<f64>, Vector3<f64>) {
        match id {
            BodyId::Barrel(_) | BodyId::Rod(_) => (Vector3::zeros(), Vector3::zeros()),
            _ => {
                crate::vehicle::readout::body_velocity(&self.world.physics, &self.world.vehicle, id)
            }
        }
    }
}

/// Called by the step loop: [`Self::on_start`] once, [`Self::on_log_tick`] after each logged
/// step's CSV row, [`Self::on_finish`] with the final summary (also for a run that diverged).
/// A run that stops with an error calls no `on_finish`: an observer keeps what it has on drop.
///
/// An observer that answers [`Self::times_stages`] with `true` is given the run's
/// [`StageTimes`] before [`Self::on_finish`] (a benchmark's; the clock reads cost a little).
///
/// Every method does nothing unless an observer says otherwise.
pub trait RunObserver {
    fn on_start(&mut self, _start: &RunStart<'_>) -> Result<(), ObserverError> {
        Ok(())
    }
    fn on_log_tick(&mut self, _tick: &LogTick<'_>) -> Result<(), ObserverError> {
        Ok(())
    }
    fn on_finish(&mut self, _summary: &Summary) -> Result<(), ObserverError> {
        Ok(())
    }
    /// Whether the loop should time its stages for this observer.
    fn times_stages(&self) -> bool {
        false
    }
    /// The run's time by stage, when [`Self::times_stages`] asked for it.
    fn on_stage_times(&mut self, _times: &StageTimes) {}
}

/// Observes nothing: a headless run.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl RunObserver for NoObserver {}

/// Two observers told the same, the first before the second (a recorder and a caller's own).
#[allow(missing_debug_implementations)] // observers need not be Debug
pub struct Both<'a>(pub &'a mut dyn RunObserver, pub &'a mut dyn RunObserver);

impl RunObserver for Both<'_> {
    fn on_start(&mut self, start: &RunStart<'_>) -> Result<(), ObserverError> {
        self.0.on_start(start)?;
        self.1.on_start(start)
    }
    fn on_log_tick(&mut self, tick: &LogTick<'_>) -> Result<(), ObserverError> {
        self.0.on_log_tick(tick)?;
        self.1.on_log_tick(tick)
    }
    fn on_finish(&mut self, summary: &Summary) -> Result<(), ObserverError> {
        self.0.on_finish(summary)?;
        self.1.on_finish(summary)
    }
    fn times_stages(&self) -> bool {
        self.0.times_stages() || self.1.times_stages()
    }
    fn on_stage_times(&mut self, times: &StageTimes) {
        self.0.on_stage_times(times);
        self.1.on_stage_times(times);
    }
}

/// An observer that asks the loop for its stage times and keeps them (a benchmark's).
#[derive(Debug, Default)]
pub struct StageTimer {
    pub times: Option<StageTimes>,
}

impl RunObserver for StageTimer {
    fn times_stages(&self) -> bool {
        true
    }
    fn on_stage_times(&mut self, times: &StageTimes) {
        self.times = Some(times.clone());
    }
}
