//! Interrupting a long computation from outside it.
//!
//! A front end that lets its user stop a call (the Python module on
//! Ctrl-C) calls [`request`] from another thread; the run layer (before
//! each chunk), the time integrator (at each step) and Levenberg-Marquardt
//! (at each iteration) then return [`Error::Cancelled`], and the call
//! unwinds as from any other error, leaving no partial output behind. The
//! request is process-wide, as a signal is, and stays until [`clear`]: a
//! front end clears it before each call.

use crate::error::{Error, Result};
use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Asks every computation in progress to stop at its next check.
pub fn request() {
    REQUESTED.store(true, Ordering::Relaxed);
}

/// Withdraws the request: computations started afterwards run.
pub fn clear() {
    REQUESTED.store(false, Ordering::Relaxed);
}

/// True while a stop is requested.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// [`Error::Cancelled`] while a stop is requested.
pub fn check() -> Result<()> {
    if requested() {
        Err(Error::Cancelled)
    } else {
        Ok(())
    }
}
