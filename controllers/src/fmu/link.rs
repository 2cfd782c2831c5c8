//! The FMU instance on its own thread.
//!
//! An FMU instance is a C object behind raw pointers: the FMI crate's instance types are not
//! `Send`, while a controller must be (sweeps and checks run scenarios on a thread pool). So the
//! instance is created, called and freed on one thread that owns it, and the controller talks to
//! it over channels: one request and one reply per control tick, in order. The standard allows
//! an instance's functions to be called from any one thread at a time; here it is always the
//! same one. No `unsafe` is needed, and the values are the same as calling in place.

use super::error::FmuError;
use std::path::Path;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::thread::JoinHandle;

/// The calls the controller makes on an initialised co-simulation instance, whatever its FMI
/// version. An error is the message to report: the FMI call and the status it returned.
pub(crate) trait Slave {
    /// From instantiated to stepping: the parameters, then initialisation from t = 0 with no
    /// stop time.
    fn initialize(&mut self) -> Result<(), String>;
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String>;
    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String>;
    fn step(&mut self, time_s: f64, step_s: f64) -> Result<(), String>;
    /// Back to the state after instantiation.
    fn reset(&mut self) -> Result<(), String>;

    /// Reset, then initialise again.
    fn restart(&mut self) -> Result<(), String> {
        self.reset()?;
        self.initialize()
    }
}

/// Opens the FMU and returns an initialised instance; runs on the instance's thread.
pub(crate) type Open = Box<dyn FnOnce() -> Result<Box<dyn Slave>, FmuError> + Send>;

/// The [`Open`] that instantiates with `instantiate` (the FMI call it makes is `call`) and
/// initialises the instance.
pub(crate) fn open_with<S, F>(fmu: &Path, call: &'static str, instantiate: F) -> Open
where
    S: Slave + 'static,
    F: FnOnce() -> Result<S, String> + Send + 'static,
{
    let fmu = fmu.to_path_buf();
    Box::new(move || {
        let error = |call, message| FmuError::Call {
            fmu: fmu.clone(),
            call,
            message,
        };
        let mut slave = instantiate().map_err(|m| error(call, m))?;
        slave.initialize().map_err(|m| error("initialising", m))?;
        Ok(Box::new(slave) as Box<dyn Slave>)
    })
}

enum Request {
    Step {
        time_s: f64,
        step_s: f64,
        inputs: Vec<f64>,
    },
    Restart,
}

/// The controller's end of the channel to its instance.
#[derive(Debug)]
pub(crate) struct Link {
    requests: Option<Sender<Request>>,
    replies: Receiver<Result<Vec<f64>, String>>,
    thread: Option<JoinHandle<()>>,
}

impl Link {
    /// Starts the instance's thread and waits until the instance is initialised (or failed).
    /// Each step sets the inputs `input_vrs` and reads the outputs `output_vrs`.
    pub fn start(
        fmu: &Path,
        open: Open,
        input_vrs: Vec<u32>,
        output_vrs: Vec<u32>,
    ) -> Result<Self, FmuError> {
        let (request_tx, request_rx) = channel::<Request>();
        let (reply_tx, reply_rx) = channel();
        let (ready_tx, ready_rx) = channel();
        let thread = std::thread::Builder::new()
            .name(format!("fmu {}", fmu.display()))
            .spawn(move || {
                let vrs = (input_vrs, output_vrs);
                serve(open, vrs, ready_tx, request_rx, reply_tx)
            })
            .map_err(|e| FmuError::Call {
                fmu: fmu.to_path_buf(),
                call: "starting the FMU's thread",
                message: e.to_string(),
            })?;
        let link = Link {
            requests: Some(request_tx),
            replies: reply_rx,
            thread: Some(thread),
        };
        match ready_rx.recv() {
            Ok(Ok(())) => Ok(link),
            Ok(Err(e)) => Err(e),
            Err(_) => Err(FmuError::Call {
                fmu: fmu.to_path_buf(),
                call: "opening the FMU",
                message: "its thread stopped before it was ready".into(),
            }),
        }
    }

    /// Sets the inputs, steps from `time_s` over `step_s` and reads the outputs.
    pub fn step(&self, time_s: f64, step_s: f64, inputs: Vec<f64>) -> Result<Vec<f64>, String> {
        self.call(Request::Step {
            time_s,
            step_s,
            inputs,
        })
    }

    pub fn restart(&self) -> Result<(), String> {
        self.call(Request::Restart).map(|_| ())
    }

    fn call(&self, request: Request) -> Result<Vec<f64>, String> {
        let gone = || "the FMU's thread has stopped".to_string();
        let tx = self.requests.as_ref().ok_or_else(gone)?;
        tx.send(request).map_err(|_| gone())?;
        self.replies.recv().map_err(|_| gone())?
    }
}

impl Drop for Link {
    /// Closes the channel, so that the thread frees the instance, and waits for it.
    fn drop(&mut self) {
        self.requests = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn serve(
    open: Open,
    (input_vrs, output_vrs): (Vec<u32>, Vec<u32>),
    ready: Sender<Result<(), FmuError>>,
    requests: Receiver<Request>,
    replies: Sender<Result<Vec<f64>, String>>,
) {
    let mut slave = match open() {
        Ok(s) => s,
        Err(e) => {
            let _ = ready.send(Err(e));
            return;
        }
    };
    if ready.send(Ok(())).is_err() {
        return;
    }
    for request in requests {
        let reply = match request {
            Request::Step {
                time_s,
                step_s,
                inputs,
            } => {
                let mut out = vec![0.0; output_vrs.len()];
                slave
                    .set_reals(&input_vrs, &inputs)
                    .and_then(|()| slave.step(time_s, step_s))
                    .and_then(|()| slave.get_reals(&output_vrs, &mut out))
                    .map(|()| out)
            }
            Request::Restart => slave.restart().map(|()| Vec::new()),
        };
        if replies.send(reply).is_err() {
            break;
        }
    }
}
