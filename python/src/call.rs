//! Running the library's work off the GIL, interruptibly, with progress.

use crate::convert::{Kw, to_py};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::mpsc::{RecvTimeoutError, channel};
use std::sync::{Arc, Mutex};
use std::time::Duration;
use twotail::cancel::Token;
use twotail::progress::Counter;
use twotail::run::threads::PoolCache;

/// How often a running call looks for Ctrl-C and reports progress.
const POLL: Duration = Duration::from_millis(50);

/// The pools of every call, one per thread count, reused.
pub static POOLS: PoolCache = PoolCache::new();

/// Runs `work` on a thread of its own, without the GIL, on a reused pool
/// of the call's `threads=` workers ([`POOLS`]) carrying a [`Token`] of this call
/// alone; every [`POLL`] it takes the GIL back, calls `progress=(done,
/// total)` when the count moved, and on Ctrl-C cancels the token, waits
/// for the work to unwind and raises `KeyboardInterrupt`. A panic becomes
/// a `RuntimeError`.
pub fn compute<T, F>(py: Python<'_>, kw: &Kw<'_, '_>, work: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce(&Counter) -> twotail::Result<T> + Send + 'static,
{
    let (threads, progress) = (kw.get("threads")?, kw.any("progress"));
    let (token, counter) = (Token::new(), Arc::new(Counter::default()));
    let (done, finished) = channel::<()>();
    let finished = Mutex::new(finished);
    let (t, c) = (token.clone(), counter.clone());
    let worker = std::thread::Builder::new()
        .name("twotail".into())
        .spawn(move || {
            let result = POOLS.install(threads, &t, || work(&c)).and_then(|r| r);
            let _ = done.send(());
            result
        })
        .map_err(|e| PyRuntimeError::new_err(format!("could not start a thread: {e}")))?;
    let wait = || {
        finished
            .lock()
            .map_or(Err(RecvTimeoutError::Disconnected), |rx| {
                rx.recv_timeout(POLL)
            })
    };
    let mut shown = (0, 0);
    let mut report = || -> PyResult<()> {
        let now = counter.get();
        match progress.as_ref().filter(|_| now != shown && now.1 > 0) {
            Some(f) => f.call1((now.0.min(now.1), now.1)).map(|_| shown = now),
            None => Ok(()),
        }
    };
    while let Err(RecvTimeoutError::Timeout) = py.detach(wait) {
        if let Err(e) = py.check_signals().and_then(|()| report()) {
            token.cancel();
            let _ = py.detach(|| worker.join());
            return Err(e);
        }
    }
    let result = match py.detach(|| worker.join()) {
        Ok(result) => result.map_err(to_py),
        Err(panic) => Err(PyRuntimeError::new_err(format!(
            "internal error in twotail: {}",
            panic_message(&panic)
        ))),
    }?;
    report()?;
    Ok(result)
}

/// The text of a panic's payload.
fn panic_message(panic: &Box<dyn std::any::Any + Send>) -> String {
    let text = panic.downcast_ref::<&str>().map(|s| s.to_string());
    text.or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".into())
}
