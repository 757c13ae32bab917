//! Long calls with the GIL released and Ctrl-C honoured: the work runs on a worker thread
//! within a [`flagella::interrupt`] token while the calling thread waits, checking Python's
//! signal handlers every 50 ms. When a handler raises (Ctrl-C: `KeyboardInterrupt`), the
//! token is requested, the library stops at its next step boundary (a sweep keeping its
//! finished points on disk), and the handler's exception is raised once the worker is done.

use flagella::interrupt::{self, Interrupt};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::mpsc::{channel, RecvTimeoutError};
use std::time::Duration;

/// How often the waiting thread runs the signal handlers.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Runs `work` on a worker thread without the GIL; `Err` is the exception of a signal
/// handler (or a panic of the worker), `Ok` the library's own result.
pub fn interruptible<T, F>(py: Python<'_>, work: F) -> PyResult<flagella::Result<T>>
where
    T: Send,
    F: FnOnce() -> flagella::Result<T> + Send,
{
    let token = Interrupt::new();
    let (signal, joined) = py.detach(|| {
        std::thread::scope(|scope| {
            let (done, finished) = channel::<()>();
            let worker_token = token.clone();
            let worker = scope.spawn(move || {
                let result = interrupt::within(&worker_token, work);
                let _ = done.send(());
                result
            });
            let mut signal: Option<PyErr> = None;
            loop {
                match finished.recv_timeout(SIGNAL_POLL) {
                    Ok(()) | Err(RecvTimeoutError::Disconnected) => break,
                    Err(RecvTimeoutError::Timeout) if signal.is_none() => {
                        if let Err(e) = Python::attach(|py| py.check_signals()) {
                            token.request();
                            signal = Some(e);
                        }
                    }
                    Err(RecvTimeoutError::Timeout) => {}
                }
            }
            (signal, worker.join())
        })
    });
    if let Some(e) = signal {
        return Err(e);
    }
    joined.map_err(|panic| {
        let message = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        PyRuntimeError::new_err(format!("internal error in flagella: {message}"))
    })
}
