//! Progress of long computations, reported to whoever watches (a progress
//! bar, a log, nobody).

/// Receives progress reports from any thread. Every method does nothing by
/// default, so an implementation overrides only what it shows.
pub trait Progress: Sync {
    /// A new stage of the work begins, counting `unit`s (a sweep refines
    /// its `reversals` after its points); the next [`Progress::start`]
    /// gives its total.
    fn stage(&self, _unit: &str) {}
    /// The work about to be done: `total` units (points, samples, robots).
    fn start(&self, _total: u64) {}
    /// `n` more units are finished.
    fn advance(&self, _n: u64) {}
    /// A remark for the user (a resumed run, a long run ahead).
    fn note(&self, _message: &str) {}
    /// The work is over (finished or failed).
    fn finish(&self) {}
}

/// Reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}
