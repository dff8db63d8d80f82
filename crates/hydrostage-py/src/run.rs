//! Long calls: the GIL released, Ctrl-C honoured.
//!
//! The work runs on a scoped thread (and rayon's pool under it) while the calling thread,
//! without the GIL, waits for it and every [`POLL`] takes the GIL for a moment to run
//! Python's signal handlers (`PyErr_CheckSignals` acts only on the main thread, which is the
//! caller's when Ctrl-C matters). A pending `KeyboardInterrupt` raises the cancel flag,
//! which the study's own hooks read (a sweep's flights are skipped, a Monte Carlo's sink
//! breaks, an optimisation's objective fails); once the work has wound down the caller gets
//! the `KeyboardInterrupt`. Only the hooks every study already takes are used.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

use pyo3::prelude::*;

/// How often the waiting thread looks for signals.
const POLL: Duration = Duration::from_millis(50);

/// Set when the caller was interrupted; read by the work's hooks.
#[derive(Debug, Default)]
pub struct Cancel(AtomicBool);

impl Cancel {
    /// Whether the work should stop.
    pub fn is_set(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    fn set(&self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// Runs `work` with the GIL released; an interrupt seen while it runs sets `cancel` and is
/// returned (as the `KeyboardInterrupt` or whatever the signal handler raised) after `work`
/// returns.
pub fn interruptible<T, W>(py: Python<'_>, cancel: &Cancel, work: W) -> PyResult<T>
where
    T: Send,
    W: FnOnce() -> T + Send,
{
    py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = mpsc::channel();
            let worker = scope.spawn(move || {
                // The receiver outlives the worker (it is joined below), so this cannot fail.
                let _ = tx.send(work());
            });
            let mut interrupted: Option<PyErr> = None;
            loop {
                match rx.recv_timeout(POLL) {
                    Ok(value) => {
                        return match interrupted {
                            Some(e) => Err(e),
                            None => Ok(value),
                        }
                    }
                    Err(RecvTimeoutError::Timeout) => {
                        if interrupted.is_none() {
                            if let Err(e) = Python::attach(|py| py.check_signals()) {
                                cancel.set();
                                interrupted = Some(e);
                            }
                        }
                    }
                    Err(RecvTimeoutError::Disconnected) => {
                        // The worker died without sending: it panicked. Re-raise its panic
                        // here, where PyO3 turns it into a PanicException.
                        return match worker.join() {
                            Err(panic) => std::panic::resume_unwind(panic),
                            Ok(()) => Err(pyo3::exceptions::PyRuntimeError::new_err(
                                "the study's thread ended without a result",
                            )),
                        };
                    }
                }
            }
        })
    })
}
