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

/// Counts the units done and the total of the current stage, for a face
/// that shows them from another thread (Python polls it while the work
/// runs): a new stage starts its count again from 0.
#[derive(Debug, Default)]
pub struct Counter {
    done: std::sync::atomic::AtomicU64,
    total: std::sync::atomic::AtomicU64,
}

impl Counter {
    /// `(done, total)` of the current stage so far (`total` 0 before the
    /// work gives it).
    pub fn get(&self) -> (u64, u64) {
        use std::sync::atomic::Ordering::Relaxed;
        (self.done.load(Relaxed), self.total.load(Relaxed))
    }
}

impl Progress for Counter {
    fn stage(&self, _unit: &str) {
        self.done.store(0, std::sync::atomic::Ordering::Relaxed);
    }
    fn start(&self, total: u64) {
        self.total
            .store(total, std::sync::atomic::Ordering::Relaxed);
    }
    fn advance(&self, n: u64) {
        self.done.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
    }
}

/// Reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_counter_counts_each_stage_from_zero() {
        let c = Counter::default();
        assert_eq!(c.get(), (0, 0));
        c.start(10);
        c.advance(3);
        c.advance(4);
        assert_eq!(c.get(), (7, 10));
        c.stage("reversals");
        c.start(2);
        c.advance(1);
        assert_eq!(c.get(), (1, 2));
    }
}
