//! The recorder's writer: a thread beside the step loop that turns what the loop collected
//! into the SDK's columns and hands them to the stream, so the loop's thread only collects.
//!
//! Batches go over a channel with room for two, in the order they were collected: a loop that
//! runs ahead of the writer waits for it, so what waits to be written stays bounded. The
//! recording holds what a writer on the loop's own thread would send; only the order in which
//! its chunks reach the file can differ (the events are logged by the loop's thread directly).

use super::overlay::OverlayBuffer;
use super::scene::{SceneBuffer, SceneConfig};
use super::sdk as rerun;
use super::series::SeriesBuffer;
use rerun::RecordingStream;
use std::sync::mpsc;
use std::thread::JoinHandle;

/// What the loop collected between two hand-overs.
#[derive(Debug)]
pub(super) struct Batch {
    pub frames: SceneBuffer,
    pub series: SeriesBuffer,
    pub overlay: OverlayBuffer,
}

impl Batch {
    fn send(mut self, rec: &RecordingStream, scene: &SceneConfig) -> Result<(), WriterError> {
        self.frames.flush(rec, scene)?;
        self.series.flush(rec)?;
        self.overlay.flush(rec)?;
        Ok(())
    }
}

/// Why the writer stopped.
#[derive(Debug, thiserror::Error)]
pub enum WriterError {
    #[error("the recording could not take the run's data: {0}")]
    Stream(#[from] rerun::RecordingStreamError),
    #[error("the recording's writer thread could not start: {0}")]
    Start(std::io::Error),
    #[error("the recording's writer thread stopped unexpectedly (it panicked)")]
    Panicked,
}

/// The writer thread and the channel to it.
#[derive(Debug)]
pub(super) struct Writer {
    to_thread: Option<mpsc::SyncSender<Batch>>,
    thread: Option<JoinHandle<Result<(), WriterError>>>,
}

impl Writer {
    /// Start the thread, writing to `rec` (a handle to the same stream).
    pub fn start(rec: &RecordingStream, scene: SceneConfig) -> Result<Self, WriterError> {
        let (to_thread, batches) = mpsc::sync_channel::<Batch>(2);
        let rec = rec.clone();
        let thread = std::thread::Builder::new()
            .name("recording writer".into())
            .spawn(move || {
                for batch in batches {
                    batch.send(&rec, &scene)?;
                }
                Ok(())
            })
            .map_err(WriterError::Start)?;
        Ok(Self {
            to_thread: Some(to_thread),
            thread: Some(thread),
        })
    }

    /// Hand a batch over. If the writer has stopped on an error, that error is returned here
    /// (and the batch dropped).
    pub fn send(&mut self, batch: Batch) -> Result<(), WriterError> {
        match &self.to_thread {
            Some(to_thread) if to_thread.send(batch).is_ok() => Ok(()),
            _ => self.finish(),
        }
    }

    /// Wait until every batch handed over is in the stream: the writer's error if it had one.
    /// Later calls return `Ok`.
    pub fn finish(&mut self) -> Result<(), WriterError> {
        self.to_thread = None;
        match self.thread.take() {
            Some(thread) => thread.join().unwrap_or(Err(WriterError::Panicked)),
            None => Ok(()),
        }
    }
}

impl Drop for Writer {
    /// A recorder dropped on an error still leaves everything it collected in the stream.
    fn drop(&mut self) {
        let _ = self.finish();
    }
}
