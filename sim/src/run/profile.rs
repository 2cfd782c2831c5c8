//! Where a run's time goes, by stage: the loop's own stages timed between them, and the
//! engine's step broken down by rapier's counters (its `profiler` feature, on in this build:
//! rapier's timers read the clock whether or not its counters are on, which costs 0.6 % more
//! instructions in a run and nothing measurable in its wall time). Off unless an observer asks
//! ([`super::RunObserver::times_stages`]): then one clock reading at each stage boundary, and
//! the engine's counters on and read after each of its steps.

use rapier3d::counters::Counters;
use std::time::{Duration, Instant};

/// A run's time by stage, summed over its steps after t = 0 (the settling apart).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StageTimes {
    /// Steps after t = 0.
    pub steps: u64,
    /// The settling before t = 0, whole (its steps are not in `steps`).
    pub settle: Duration,
    /// The control ticks: sensing, metrics for the controller, the controller's update.
    pub control: Duration,
    /// The actuators: targets, the drive and brakes, the steering, the cylinders' hydraulics.
    pub actuate: Duration,
    /// The engine's step (`PhysicsWorld::step`), whole.
    pub engine_step: Duration,
    /// After the engine's step: the finite check, the joints and cylinders read back, the CM
    /// accelerations.
    pub readback: Duration,
    /// The log ticks but for the observer: sensing, metrics, the CSV row, the watchdog, the
    /// manoeuvre's detectors.
    pub log: Duration,
    /// The observer's share of the log ticks (a recording's logging, for one).
    pub observer: Duration,
    /// The engine's step by its own stages.
    pub engine: EngineTimes,
}

impl StageTimes {
    /// The stages of the steps after t = 0, together (the settling apart).
    pub fn in_loop(&self) -> Duration {
        self.control + self.actuate + self.engine_step + self.readback + self.log + self.observer
    }
}

/// The engine's step by rapier's counters, summed over the run's steps after t = 0.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EngineTimes {
    /// Changes made to bodies, colliders and joints since the last step taken in.
    pub user_changes: Duration,
    /// The broad phase (both of its passes).
    pub broad_phase: Duration,
    /// The narrow phase: contact manifolds.
    pub narrow_phase: Duration,
    /// Islands: which bodies are awake and solved together.
    pub islands: Duration,
    /// The bodies' mass properties and positions brought up to date.
    pub body_update: Duration,
    /// The solver's assembly: the island's bodies copied in, the contacts and joints sorted
    /// and coloured, their constraints laid out (rapier's velocity assembly).
    pub assembly: Duration,
    /// The solve: each substep's rows brought up to date, the PGS iterations over them, the
    /// integration, the stabilisation and the velocities written back (rapier's velocity
    /// resolution; its counters do not split it further).
    pub solve: Duration,
    /// The rest of the solver stage, outside those two.
    pub solver_rest: Duration,
    /// Continuous collision detection.
    pub ccd: Duration,
    /// The engine's step as its own timer has it.
    pub step: Duration,
}

impl EngineTimes {
    /// The engine's step as its counters account for it (the rest no counter holds).
    pub fn counted(&self) -> Duration {
        self.user_changes
            + self.broad_phase
            + self.narrow_phase
            + self.islands
            + self.body_update
            + self.assembly
            + self.solve
            + self.solver_rest
            + self.ccd
    }

    /// Add the counters of one engine step.
    fn add(&mut self, c: &Counters) {
        let solver = c.stages.solver_time.time();
        let assembly = c.solver.velocity_assembly_time.time();
        let solve = c.solver.velocity_resolution_time.time();
        let broad = c.cd.broad_phase_time.time() + c.cd.final_broad_phase_time.time();
        self.user_changes += c.stages.user_changes.time();
        self.broad_phase += broad;
        self.narrow_phase += c.cd.narrow_phase_time.time();
        self.islands += c.stages.island_construction_time.time();
        self.body_update += c.stages.update_time.time();
        self.assembly += assembly;
        self.solve += solve;
        self.solver_rest += solver.saturating_sub(assembly + solve);
        self.ccd += c.stages.ccd_time.time();
        self.step += c.step_time.time();
    }
}

/// A stage of the loop, as [`StageClock::lap`] charges it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Stage {
    Settle,
    Control,
    Actuate,
    EngineStep,
    Readback,
    Log,
    Observer,
}

/// The clock of [`StageTimes`]: off (nothing read) unless made with [`StageClock::on`].
#[derive(Debug)]
pub(super) struct StageClock {
    on: Option<(Instant, StageTimes)>,
}

impl StageClock {
    pub(super) fn off() -> Self {
        Self { on: None }
    }

    pub(super) fn on() -> Self {
        Self {
            on: Some((Instant::now(), StageTimes::default())),
        }
    }

    /// Charge the time since the last lap to `stage`.
    pub(super) fn lap(&mut self, stage: Stage) {
        let Some((last, times)) = &mut self.on else {
            return;
        };
        let now = Instant::now();
        let d = now - *last;
        *last = now;
        *match stage {
            Stage::Settle => &mut times.settle,
            Stage::Control => &mut times.control,
            Stage::Actuate => &mut times.actuate,
            Stage::EngineStep => &mut times.engine_step,
            Stage::Readback => &mut times.readback,
            Stage::Log => &mut times.log,
            Stage::Observer => &mut times.observer,
        } += d;
    }

    /// One step after t = 0 done, with the engine's counters of it.
    pub(super) fn step_done(&mut self, counters: &Counters) {
        let Some((_, times)) = &mut self.on else {
            return;
        };
        times.steps += 1;
        times.engine.add(counters);
    }

    pub(super) fn into_times(self) -> Option<StageTimes> {
        self.on.map(|(_, times)| times)
    }
}
