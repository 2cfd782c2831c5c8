//! The run in the Rerun viewer: a recording (`.rrd` file), a live stream to a viewer, or both.
//!
//! [`Recorder`] is a [`RunObserver`]: the step loop hands it the run's description once and
//! every logged step; it logs
//!
//! - once, statically: the ground (a plane's checkered patch, or the heightfield's mesh), every
//!   body's shape in its own frame (`world/machine/<body>`), gravity ("g"), the slope's uphill
//!   direction and a level line beside the machine (`world/follow/...`), the series' names and
//!   colours, the styles and the default layout ([`layout`]: the 3D view following the machine,
//!   the step's numbers and the events under it, the plots beside);
//! - every `output.visual_period_s` (rounded to whole logged steps): each body's pose, the
//!   barrels coloured by |force| on a scale of twice the heaviest static cylinder load, the
//!   tyres black on the ground and red lifted, the contact normal forces as arrows (the
//!   machine's weight is three metres), the support polygon of the loaded contacts, the
//!   downhill tilt axis (2-6), the CM and the line of its effective force m·(g − a) down to the
//!   ground, and the ground point under the CM (`world/follow`, the 3D view's origin);
//! - every logged step: every `timeseries.csv` column on the `sim_time` timeline
//!   (`plots/...`, [`series::groups`]), the stability angles atan(index) in degrees, and the
//!   step's time, speed, articulation, roll and indices as text (`overlay`);
//! - events as a text log (`events`): lift-offs, rollover, saturation setting in, the heading
//!   leaving the contour by 45°, the end of the run and a divergence; the rollover also as a label in the scene
//!   (`world/rollover`) and a point on the stability angles' plot.
//!
//! Temporal data is collected on the step loop's thread and handed, about every two simulated
//! seconds and once more at the end (also when the recorder is dropped on an error), to the
//! recorder's writer thread ([`writer`]), which sends it in columns: the loop's thread only
//! collects. The events are logged by the loop's thread as they happen. The file's footer is
//! written when the recorder is closed or dropped, after the writer has finished.
//!
//! Reproducible content: the recording id is a hash of the resolved scenario and the chassis
//! description, and the `log_time`/`log_tick` timelines are off, so two recordings of the same
//! run hold the same data. The bytes still differ: every row and chunk carries an id made
//! from the wall clock and a random number (rerun's `RowId`/`ChunkId`, `re_tuid`), and the
//! layout's store, which the SDK builds itself from [`rerun::blueprint::Blueprint`], has random
//! store, view and container ids and its own wall-clock `log_time`. [`readback`] reads a
//! recording back for comparisons.

mod layout;
mod overlay;
pub mod paths;
pub mod readback;
mod scene;
pub mod sdk;
pub mod series;
mod shapes;
mod writer;

use self::sdk as rerun;
use chassis_model::{Chassis, CylinderId};
use rerun::RecordingStream;
use rerun::sink::LogSink;
use sim::metrics::{OFF_CONTOUR_RAD, Summary};
use sim::run::{LogTick, ObserverError, Prepared, RunError, RunObserver, RunStart};
use sim::scenario::Scenario;
use sim::stable::Fnv1a;
use std::path::{Path, PathBuf};

#[cfg(test)]
use scene::{force_colour, force_line_foot, force_scale_n, uphill_arrow};
#[cfg(test)]
use shapes::{heightfield_mesh, leg_bars, patch_offset, plane_patch};

pub use scene::LIFTED_TYRE_COLOUR;
pub use shapes::TYRE_COLOUR;

/// The application id every recording carries.
pub const APPLICATION_ID: &str = "chassis-sim";

/// Temporal data is sent after this much simulated time has been collected, s.
const FLUSH_PERIOD_S: f64 = 2.0;

/// The rollover's label stands this far above the CM, m.
const ROLLOVER_LABEL_RISE_M: f64 = 1.5;

/// A saturation flag that comes back within this time of its last report is not reported again.
const SATURATION_QUIET_S: f64 = 1.0;

/// Where a recording goes. Nothing is opened or spawned unless asked.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Targets {
    /// Save to this `.rrd` file.
    pub rrd: Option<PathBuf>,
    /// Start a viewer (the `rerun` executable on PATH) and stream to it.
    pub spawn: bool,
    /// Stream to a running viewer, e.g. `rerun+http://127.0.0.1:9876/proxy`.
    pub connect: Option<String>,
}

impl Targets {
    pub fn any(&self) -> bool {
        self.rrd.is_some() || self.spawn || self.connect.is_some()
    }
}

/// Why a recording could not be opened or finished.
#[derive(Debug, thiserror::Error)]
pub enum VisualError {
    // The causes are written into the messages, not chained: the binary prints the chain.
    #[error("{}: cannot create the recording: {cause}", path.display())]
    File {
        path: PathBuf,
        cause: rerun::sink::FileSinkError,
    },
    #[error("{}: cannot create the recording's folder: {cause}", path.display())]
    Folder { path: PathBuf, cause: String },
    #[error(
        "`{url}` is not a viewer address ({message}); a running viewer listens on rerun+http://127.0.0.1:9876/proxy"
    )]
    Url { url: String, message: String },
    #[error(
        "{url}: no viewer to stream to ({why}); start one with `rerun`, or save the run with --rrd FILE"
    )]
    NoViewer { url: String, why: String },
    #[error("cannot start the Rerun viewer: {0}")]
    Spawn(rerun::SpawnError),
    #[error("recording: {0}")]
    Stream(rerun::RecordingStreamError),
    #[error(transparent)]
    Writer(writer::WriterError),
    #[error("the recording did not reach every target: {0}")]
    Flush(rerun::sink::SinkFlushError),
}

/// Why a recorded run could not be carried out.
#[derive(Debug, thiserror::Error)]
pub enum RecordedRunError {
    #[error("the viewer recording")]
    Open(#[source] VisualError),
    #[error(transparent)]
    Run(#[from] RunError),
    #[error("the run finished, but its viewer recording did not")]
    Close(#[source] VisualError),
}

/// Run a prepared scenario into `out_dir` with a recording to `targets`. The targets are opened
/// before the run writes anything, so a bad path or address leaves earlier results be.
pub fn run_recorded(
    prepared: Prepared,
    out_dir: &Path,
    targets: &Targets,
) -> Result<Summary, RecordedRunError> {
    run_recorded_with(prepared, out_dir, targets, &mut sim::run::NoObserver)
}

/// [`run_recorded`], telling `also` what the recorder is told, after it.
pub fn run_recorded_with(
    prepared: Prepared,
    out_dir: &Path,
    targets: &Targets,
    also: &mut dyn sim::run::RunObserver,
) -> Result<Summary, RecordedRunError> {
    let id = recording_id(&prepared.scenario, &prepared.chassis);
    let folder = prepared.output_folder(out_dir)?;
    // A recording saved into the output folder is part of the run's set: written into the
    // staging folder with the rest, so it is replaced with them.
    let mut targets = targets.clone();
    if let Some(inside) = targets.rrd.as_deref().and_then(|r| path_inside(r, out_dir)) {
        targets.rrd = Some(folder.path().join(inside));
    }
    let mut recorder = Recorder::open(&targets, &id).map_err(RecordedRunError::Open)?;
    let summary = prepared.run_in(&folder, &mut sim::run::Both(&mut recorder, also))?;
    recorder.close().map_err(RecordedRunError::Close)?;
    folder.commit().map_err(RunError::from)?;
    Ok(summary)
}

/// `file`'s path relative to `folder` when it lies inside it (`out/run.rrd`, `./out/a/b.rrd`,
/// or through a link), whether or not either exists yet.
fn path_inside(file: &Path, folder: &Path) -> Option<PathBuf> {
    resolved(file)?
        .strip_prefix(resolved(folder)?)
        .ok()
        .map(Path::to_path_buf)
}

/// A path made absolute with its deepest existing ancestor's links resolved, the rest as given.
fn resolved(path: &Path) -> Option<PathBuf> {
    let mut existing = std::path::absolute(path).ok()?;
    let mut rest = Vec::new();
    loop {
        if let Ok(real) = std::fs::canonicalize(&existing) {
            let mut full = real;
            full.extend(rest.iter().rev());
            return Some(full);
        }
        rest.push(existing.file_name()?.to_os_string());
        existing = existing.parent()?.to_path_buf();
    }
}

/// The recording id of a run: a hash of the resolved scenario and the chassis description, so
/// the same run always has the same id and another run another.
pub fn recording_id(scenario: &Scenario, chassis: &Chassis) -> String {
    let text = format!(
        "{}\n{:?}",
        scenario.to_toml_string().unwrap_or_default(),
        chassis.description()
    );
    // Stable across platforms and releases, unlike std's hasher.
    let mut h = Fnv1a::new();
    h.write(text.as_bytes());
    format!("run-{}", h.hex())
}

/// What the recorder keeps from the start of the run.
#[derive(Debug)]
struct Run {
    scene: scene::SceneConfig,
    frames: scene::SceneBuffer,
    series: series::SeriesBuffer,
    overlay: overlay::OverlayBuffer,
    /// The barrels' colour scale, N, set on the first logged step ([`scene::force_scale_n`]).
    force_scale_n: Option<f64>,
    /// Logged steps per 3D frame.
    frame_every: u64,
    /// Logged steps per hand-over to the writer.
    flush_every: u64,
    writer: writer::Writer,
    ticks: u64,
    row: Vec<f64>,
    last_time_s: f64,
    /// Per cylinder: force, speed, stroke, as on the last logged step, and when each last set in.
    saturation: [[bool; 3]; 6],
    saturation_reported_s: [[f64; 3]; 6],
    /// Whether the heading has left the contour by more than 45° (reported once).
    off_contour: bool,
}

/// Records a run for the viewer: see the module docs.
#[allow(missing_debug_implementations)] // the stream has no Debug
pub struct Recorder {
    rec: RecordingStream,
    run: Option<Run>,
}

impl Recorder {
    /// Open the targets: the viewer address is checked, the viewer started and the file created
    /// now, before the run writes anything. `targets` must name at least one.
    pub fn open(targets: &Targets, recording_id: &str) -> Result<Self, VisualError> {
        let mut sinks: Vec<Box<dyn LogSink>> = Vec::new();
        if let Some(url) = &targets.connect {
            sinks.push(Box::new(grpc_sink(url)?));
        }
        if targets.spawn {
            let spawned =
                rerun::spawn(&rerun::SpawnOptions::default()).map_err(VisualError::Spawn)?;
            let url = format!("rerun+http://127.0.0.1:{}/proxy", spawned.port);
            sinks.push(Box::new(grpc_sink(&url)?));
        }
        if let Some(path) = &targets.rrd {
            if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                let folder = |cause: String| VisualError::Folder {
                    path: dir.to_path_buf(),
                    cause,
                };
                if dir.exists() && !dir.is_dir() {
                    return Err(folder("it is a file, not a folder".into()));
                }
                std::fs::create_dir_all(dir).map_err(|e| folder(e.to_string()))?;
            }
            let file = rerun::sink::FileSink::new(path).map_err(|cause| VisualError::File {
                path: path.clone(),
                cause,
            })?;
            sinks.push(Box::new(file));
        }
        let rec = rerun::RecordingStreamBuilder::new(APPLICATION_ID)
            .recording_id(recording_id)
            .enabled(true)
            .set_sinks(sinks)
            .map_err(VisualError::Stream)?;
        rec.set_log_time_enabled(false);
        rec.set_log_tick_enabled(false);
        Ok(Self { rec, run: None })
    }

    /// Send what is left, wait until every target has it, and close: the file gets its footer.
    pub fn close(mut self) -> Result<(), VisualError> {
        self.finish_writing().map_err(VisualError::Writer)?;
        self.rec.flush_blocking().map_err(VisualError::Flush)?;
        Ok(())
    }

    /// Hand what was collected since the last hand-over to the writer.
    fn flush(&mut self) -> Result<(), writer::WriterError> {
        if let Some(run) = &mut self.run {
            let batch = writer::Batch {
                frames: std::mem::replace(&mut run.frames, scene::SceneBuffer::new(&run.scene)),
                series: run.series.take(),
                overlay: std::mem::take(&mut run.overlay),
            };
            run.writer.send(batch)?;
        }
        Ok(())
    }

    /// Hand over what is left and wait until the writer has it in the stream.
    fn finish_writing(&mut self) -> Result<(), writer::WriterError> {
        self.flush()?;
        match &mut self.run {
            Some(run) => run.writer.finish(),
            None => Ok(()),
        }
    }

    fn event(&self, time_s: f64, level: &str, text: String) -> rerun::RecordingStreamResult<()> {
        self.rec.set_duration_secs(paths::TIMELINE, time_s);
        self.rec
            .log(paths::EVENTS, &rerun::TextLog::new(text).with_level(level))
    }

    fn step_events(&mut self, tick: &LogTick<'_>) -> rerun::RecordingStreamResult<()> {
        let t = tick.time_s;
        for l in &tick.outcome.liftoffs {
            let text = format!(
                "tyre {} lifted off (unloaded since t = {:.3} s)",
                l.tyre, l.time_s
            );
            self.event(t, rerun::TextLogLevel::WARN, text)?;
        }
        if let Some(r) = &tick.outcome.rollover {
            let text = format!("rollover: {}", r.cause.code());
            self.event(t, rerun::TextLogLevel::ERROR, text)?;
            self.rollover_markers(r.time_s, &tick.outcome.metrics)?;
        }
        let Some(run) = &mut self.run else {
            return Ok(());
        };
        let mut news = Vec::new();
        if !run.off_contour && tick.outcome.metrics.heading_off_contour_rad > OFF_CONTOUR_RAD {
            run.off_contour = true;
            news.push(
                "the heading is 45° off the contour: from here the polygon index is the \
                 measure, the 2-6/1-5 index no longer the tyres it tips about"
                    .to_owned(),
            );
        }
        for id in CylinderId::ALL {
            let i = id.index();
            let s = tick.sample.cylinders[i].saturation;
            let now = [s.force, s.speed, s.stroke];
            for (k, what) in ["force limit", "pump flow limit", "stroke end"]
                .iter()
                .enumerate()
            {
                let set_in = now[k] && !run.saturation[i][k];
                if set_in && t - run.saturation_reported_s[i][k] >= SATURATION_QUIET_S {
                    run.saturation_reported_s[i][k] = t;
                    news.push(format!("cylinder {}: {what}", id.name()));
                }
            }
            run.saturation[i] = now;
        }
        for text in news {
            self.event(t, rerun::TextLogLevel::INFO, text)?;
        }
        Ok(())
    }
}

impl Recorder {
    /// The rollover, marked where and when it happened: a label over the CM in the scene, a point
    /// on the whole machine's stability angle in its plot.
    fn rollover_markers(
        &self,
        time_s: f64,
        m: &sim::metrics::Metrics,
    ) -> rerun::RecordingStreamResult<()> {
        self.rec.set_duration_secs(paths::TIMELINE, time_s);
        self.rec.log(
            paths::ROLLOVER,
            // Above the CM, so the label stands clear of the machine.
            &rerun::Points3D::new([shapes::arr(
                &(m.cm_m + ROLLOVER_LABEL_RISE_M * nalgebra::Vector3::z()),
            )])
            .with_colors([[230, 30, 30]])
            .with_radii([0.12_f32])
            .with_labels([format!("rollover, t = {time_s:.2} s")]),
        )?;
        self.rec.log(
            paths::ROLLOVER_MARKER,
            &rerun::Scalars::single(series::stability_angle_deg(m.index_whole.index)),
        )
    }
}

fn grpc_sink(url: &str) -> Result<rerun::sink::GrpcSink, VisualError> {
    let bad = |message: String| VisualError::Url {
        url: url.to_string(),
        message,
    };
    let sink = match url.parse::<rerun::external::re_uri::RedapUri>() {
        Ok(rerun::external::re_uri::RedapUri::Proxy(uri)) => rerun::sink::GrpcSink::new(uri),
        Ok(_) => return Err(bad("it names a dataset server, not a viewer's proxy".into())),
        Err(e) => return Err(bad(e.to_string())),
    };
    // The sink connects in the background and, until it has, queues what is logged: with no
    // viewer at the address the queue fills and the run would wait on it for ever. The viewer
    // must answer before the run starts.
    let began = std::time::Instant::now();
    loop {
        match sink.status() {
            rerun::sink::GrpcSinkConnectionState::Connected => return Ok(sink),
            rerun::sink::GrpcSinkConnectionState::Disconnected(why) => {
                let why = why
                    .err()
                    .map_or("it closed the connection".into(), |e| e.to_string());
                return Err(VisualError::NoViewer {
                    url: url.to_owned(),
                    why,
                });
            }
            rerun::sink::GrpcSinkConnectionState::Connecting { .. }
                if began.elapsed() >= VIEWER_CONNECT_TIMEOUT =>
            {
                return Err(VisualError::NoViewer {
                    url: url.to_owned(),
                    why: format!(
                        "no viewer answered within {} s",
                        VIEWER_CONNECT_TIMEOUT.as_secs()
                    ),
                });
            }
            rerun::sink::GrpcSinkConnectionState::Connecting { .. } => {
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
        }
    }
}

/// How long a viewer has to answer `--connect` or `--spawn` before the run is refused.
pub const VIEWER_CONNECT_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(5);

fn boxed(e: impl std::error::Error + Send + Sync + 'static) -> ObserverError {
    Box::new(e)
}

impl RunObserver for Recorder {
    fn on_start(&mut self, start: &RunStart<'_>) -> Result<(), ObserverError> {
        let rec = &self.rec;
        let log_period_s = start.scenario.output.log_period_s;
        let frame_every =
            ((start.scenario.output.visual_period_s / log_period_s).round() as u64).max(1);
        let flush_every = ((FLUSH_PERIOD_S / log_period_s).round() as u64).max(1);
        let series = series::SeriesBuffer::new(start.columns);
        let weight_n = start.chassis.total_mass() * chassis_model::GRAVITY_M_S2;
        layout::send(rec, &series.groups, start.terrain, weight_n).map_err(boxed)?;
        rec.send_recording_name(start.scenario.name.as_str())
            .map_err(boxed)?;
        rec.log_static(paths::WORLD, &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())
            .map_err(boxed)?;
        shapes::log_ground(rec, start.terrain).map_err(boxed)?;
        shapes::log_machine(rec, start.chassis).map_err(boxed)?;
        scene::log_styles(rec).map_err(boxed)?;
        scene::log_markers(rec, start.terrain).map_err(boxed)?;
        overlay::OverlayBuffer::log_format(rec).map_err(boxed)?;
        series.log_names(rec).map_err(boxed)?;
        let scene = scene::SceneConfig::new(start.chassis, start.terrain);
        let writer = writer::Writer::start(rec, scene.clone()).map_err(boxed)?;
        self.run = Some(Run {
            frames: scene::SceneBuffer::new(&scene),
            scene,
            series,
            overlay: overlay::OverlayBuffer::default(),
            force_scale_n: None,
            frame_every,
            flush_every,
            writer,
            ticks: 0,
            row: Vec::with_capacity(start.columns.len()),
            last_time_s: 0.0,
            saturation: [[false; 3]; 6],
            saturation_reported_s: [[f64::NEG_INFINITY; 3]; 6],
            off_contour: false,
        });
        let text = format!("{}: started", start.scenario.name);
        self.event(0.0, rerun::TextLogLevel::INFO, text)
            .map_err(boxed)
    }

    fn on_log_tick(&mut self, tick: &LogTick<'_>) -> Result<(), ObserverError> {
        let Some(run) = &mut self.run else {
            return Ok(());
        };
        run.ticks += 1;
        run.last_time_s = tick.time_s;
        run.row.clear();
        sim::record::metric_values(&tick.outcome.metrics, &mut run.row);
        run.row.extend_from_slice(tick.extra);
        run.series.push(tick.time_s, &run.row);
        let forces = tick.sample.cylinders.map(|c| c.force_n);
        let scale = *run
            .force_scale_n
            .get_or_insert_with(|| scene::force_scale_n(&forces, &run.scene.ratings));
        run.overlay.push(&tick.outcome.metrics, scale);
        if run.ticks.is_multiple_of(run.frame_every) {
            run.frames.push(&run.scene, tick, scale);
        }
        let full = run.ticks.is_multiple_of(run.flush_every);
        self.step_events(tick).map_err(boxed)?;
        if full {
            self.flush().map_err(boxed)?;
        }
        Ok(())
    }

    fn on_finish(&mut self, summary: &Summary) -> Result<(), ObserverError> {
        self.flush().map_err(boxed)?;
        let t = self.run.as_ref().map_or(0.0, |r| r.last_time_s);
        let (level, text) = match &summary.failure {
            Some(f) => (rerun::TextLogLevel::CRITICAL, format!("run failed: {f}")),
            None => (
                rerun::TextLogLevel::INFO,
                format!("run completed: {} steps", summary.steps),
            ),
        };
        self.event(t, level, text).map_err(boxed)
    }
}

impl Drop for Recorder {
    /// A run that stopped on an error still leaves everything it logged, and the file's footer.
    fn drop(&mut self) {
        let _ = self.finish_writing();
    }
}

#[cfg(test)]
mod tests;
