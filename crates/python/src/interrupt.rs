//! Ctrl-C during a long call. Python runs signal handlers only on its main thread, so the work
//! runs on a helper thread while the calling thread, detached from the interpreter, waits for
//! it and every [`CHECK_EVERY`] attaches for a moment to run the handlers. On KeyboardInterrupt
//! it raises the cancel flag, which the work polls, and re-raises once the work has stopped.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

use pyo3::prelude::*;

/// How often the signal handlers run during a long call.
pub const CHECK_EVERY: Duration = Duration::from_millis(100);
/// The work's view of a cancellation request.
#[derive(Debug)]
pub struct Cancel(AtomicBool);

impl Cancel {
    /// Whether the caller asked the work to stop.
    pub fn requested(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Runs `work` with the interpreter released, answering Ctrl-C within about [`CHECK_EVERY`]
/// plus the time `work` takes to notice [`Cancel::requested`].
pub fn interruptible<T: Send>(py: Python<'_>, work: impl FnOnce(&Cancel) -> T + Send) -> PyResult<T> {
    let cancel = Cancel(AtomicBool::new(false));
    let (result, interrupt) = py.detach(|| {
        std::thread::scope(|scope| {
            let (done, finished) = mpsc::channel();
            let cancel = &cancel;
            scope.spawn(move || {
                // The receiver outlives this thread (the scope waits for it), so `send` only
                // fails if the waiting side is gone, which the scope rules out.
                let _ = done.send(work(cancel));
            });
            let mut interrupt: Option<PyErr> = None;
            loop {
                match finished.recv_timeout(CHECK_EVERY) {
                    Ok(value) => return (Some(value), interrupt),
                    Err(RecvTimeoutError::Disconnected) => return (None, interrupt),
                    Err(RecvTimeoutError::Timeout) if interrupt.is_none() => {
                        if let Err(e) = Python::attach(|py| py.check_signals()) {
                            cancel.0.store(true, Ordering::Relaxed);
                            interrupt = Some(e);
                        }
                    }
                    Err(RecvTimeoutError::Timeout) => {}
                }
            }
        })
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    result.ok_or_else(|| crate::errors::IntegrationError::new_err("the computation panicked (a bug: please report it)"))
}
