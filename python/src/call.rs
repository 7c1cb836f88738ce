//! Running the library's work off the GIL, interruptibly.

use crate::convert::to_py;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::mpsc::{RecvTimeoutError, channel};
use std::time::Duration;
use twotail::cancel::Token;

/// How often a running call looks for Ctrl-C.
const POLL: Duration = Duration::from_millis(50);

/// Runs `work` on a thread of its own, without the GIL, on a pool of its
/// own (`threads` workers, or one per core) that carries a [`Token`] made
/// for this call alone. Every [`POLL`] the calling thread takes the GIL
/// back to look for a signal: on Ctrl-C it cancels that token
/// ([`twotail::cancel`]), waits for the work to unwind and raises
/// `KeyboardInterrupt` (in a terminal and in Jupyter, whose interrupt is a
/// SIGINT too). Only this call stops: the twotail calls of other Python
/// threads, each with its own token, run on. A panic becomes a
/// `RuntimeError`.
pub fn compute<T, F>(py: Python<'_>, threads: Option<usize>, work: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce() -> twotail::Result<T> + Send + 'static,
{
    let token = Token::new();
    let pool = twotail::run::threads::thread_pool(threads, &token).map_err(to_py)?;
    let (done, finished) = channel::<()>();
    // The receiver is not Sync; the closure that waits off the GIL must be.
    let finished = std::sync::Mutex::new(finished);
    let worker = std::thread::Builder::new()
        .name("twotail".into())
        .spawn(move || {
            let result = pool.install(work);
            let _ = done.send(());
            result
        })
        .map_err(|e| PyRuntimeError::new_err(format!("could not start a thread: {e}")))?;
    let wait = || match finished.lock() {
        Ok(rx) => rx.recv_timeout(POLL),
        Err(_) => Err(RecvTimeoutError::Disconnected),
    };
    while let Err(RecvTimeoutError::Timeout) = py.detach(wait) {
        if let Err(interrupt) = py.check_signals() {
            token.cancel();
            let _ = py.detach(|| worker.join());
            return Err(interrupt);
        }
    }
    match py.detach(|| worker.join()) {
        Ok(result) => result.map_err(to_py),
        Err(panic) => Err(PyRuntimeError::new_err(format!(
            "internal error in twotail: {}",
            panic_message(&panic)
        ))),
    }
}

/// The text of a panic's payload.
fn panic_message(panic: &Box<dyn std::any::Any + Send>) -> String {
    let text = panic.downcast_ref::<&str>().map(|s| s.to_string());
    text.or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".into())
}
