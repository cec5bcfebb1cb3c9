//! Running a planner off the Python thread: the job runs on a thread of its own, watched by a
//! [`tpp_trrt::watch::Watch`], while the calling thread releases the GIL and wakes every [`POLL`] to
//! take Ctrl-C (`KeyboardInterrupt`: the watch stops the growth and the call raises at once; the
//! abandoned job winds down on its own thread) and, every [`PROGRESS_PERIOD`], to call `on_progress`
//! (raising from it stops the job and re-raises; returning `False` stops the growth, and the job finishes
//! with what was grown). A panic in the job becomes `da_tpp.InternalError`.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::Arc;
use std::time::{Duration, Instant};

use pyo3::prelude::*;
use pyo3::types::PyBool;
use tpp_trrt::watch::{watch_this_thread, Watch};

use crate::errors;

/// How often the calling thread wakes to take Ctrl-C.
pub const POLL: Duration = Duration::from_millis(20);

/// How often `on_progress` is called while a job runs.
pub const PROGRESS_PERIOD: Duration = Duration::from_millis(100);

/// Stack of the job's thread, bytes.
const JOB_STACK: usize = 8 << 20;

/// What a watched job gave back.
pub struct Watched<T> {
    /// The job's answer.
    pub value: T,
    /// True when `on_progress` returned `False` (the growth was cut short).
    pub stopped: bool,
}

/// Runs `job` on its own thread with the GIL released; see the module docs. `on_progress` is called
/// with `(iterations, connected_pairs, elapsed_s)`.
pub fn run<T, F>(py: Python<'_>, on_progress: Option<&Bound<'_, PyAny>>, job: F) -> PyResult<Watched<T>>
where
    T: Send + 'static,
    F: FnOnce(&Watch) -> T + Send + 'static,
{
    let started = Instant::now();
    let watch = Watch::new();
    let (tx, rx) = mpsc::channel();
    let theirs = Arc::clone(&watch);
    std::thread::Builder::new()
        .name("da-tpp-planner".into())
        // The command line plans on the main thread (8 MiB of stack on Linux); give the job as much.
        .stack_size(JOB_STACK)
        .spawn(move || {
            watch_this_thread(Some(Arc::clone(&theirs)));
            let out = catch_unwind(AssertUnwindSafe(|| job(&theirs)));
            // The caller may have gone (Ctrl-C): nobody to tell.
            let _ = tx.send(out.map_err(|p| errors::panic_message(p.as_ref())));
        })
        .map_err(|e| errors::raise(py, "Error", &format!("cannot start the planner thread: {e}")))?;
    let mut rx = rx;
    let mut next_report = started + PROGRESS_PERIOD;
    let mut stopped = false;
    loop {
        let (back, got) = py.detach(move || {
            let got = rx.recv_timeout(POLL);
            (rx, got)
        });
        rx = back;
        match got {
            Ok(Ok(value)) => return Ok(Watched { value, stopped }),
            Ok(Err(message)) => return Err(errors::raise(py, "InternalError", &message)),
            Err(RecvTimeoutError::Disconnected) => {
                return Err(errors::raise(
                    py,
                    "InternalError",
                    "the planner thread ended without an answer",
                ))
            }
            Err(RecvTimeoutError::Timeout) => {}
        }
        if let Err(e) = py.check_signals() {
            watch.stop();
            return Err(e);
        }
        let Some(callback) = on_progress.filter(|_| !stopped && Instant::now() >= next_report) else {
            continue;
        };
        next_report = Instant::now() + PROGRESS_PERIOD;
        let args = (
            watch.iterations(),
            watch.connected_pairs(),
            started.elapsed().as_secs_f64(),
        );
        match callback.call1(args) {
            Err(e) => {
                watch.stop();
                return Err(e);
            }
            Ok(answer) if answer.cast::<PyBool>().is_ok_and(|b| !b.is_true()) => {
                watch.stop();
                stopped = true;
            }
            Ok(_) => {}
        }
    }
}

/// Panics on the planner thread, for the tests that check a panic becomes `InternalError`.
#[pyfunction]
pub fn panic_in_worker(py: Python<'_>) -> PyResult<()> {
    run(py, None, |_| -> () { panic!("a deliberate panic for the tests") }).map(|_| ())
}
