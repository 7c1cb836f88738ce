//! The worker threads of a call: how many a caller may ask for, and the
//! pool of that many, for every face alike, carrying the call's
//! [`Token`]. The numbers never depend on it.

use crate::cancel::Token;
use crate::error::{Error, Result};

/// Largest number of worker threads a caller may ask for.
pub const MAX_THREADS: usize = 1024;

/// Checks a number of worker threads: a whole number in
/// `[1, MAX_THREADS]` (the error names `threads`).
pub fn check_threads(n: usize) -> Result<()> {
    if (1..=MAX_THREADS).contains(&n) {
        Ok(())
    } else {
        Err(Error::invalid(
            "threads",
            n as f64,
            format!("a whole number in [1, {MAX_THREADS}]"),
        ))
    }
}

/// A pool of `threads` workers (checked), or of one per core for `None`,
/// for one call: every worker carries `cancel`, so that the work run by
/// the pool's `install` (nested parallel work included) stops once it is
/// cancelled ([`crate::cancel`]), and no other call's does. A face that
/// never cancels passes a fresh token.
///
/// # Errors
/// A bad number ([`check_threads`]), or [`Error::Io`] if the system cannot
/// start the threads.
pub fn thread_pool(threads: Option<usize>, cancel: &Token) -> Result<rayon::ThreadPool> {
    if let Some(n) = threads {
        check_threads(n)?;
    }
    let token = cancel.clone();
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .start_handler(move |_| token.adopt())
        .build()
        .map_err(|e| Error::Io {
            path: "worker threads".into(),
            source: std::io::Error::other(e.to_string()),
        })
}

/// Pools kept between calls, one kind per number of threads (`None`: one
/// per core), for a face that makes many calls (Python): a pool is built
/// once per thread count and reused by the calls that follow, instead of
/// starting `threads` new threads every call. A pool serves one call at a
/// time: a call made while every pool of its count is busy (another
/// thread's) builds one more, which is kept too.
#[derive(Debug, Default)]
pub struct PoolCache {
    idle: std::sync::Mutex<Vec<(Option<usize>, rayon::ThreadPool)>>,
    built: std::sync::atomic::AtomicUsize,
}

impl PoolCache {
    /// An empty cache (usable as a `static`).
    pub const fn new() -> Self {
        PoolCache {
            idle: std::sync::Mutex::new(Vec::new()),
            built: std::sync::atomic::AtomicUsize::new(0),
        }
    }

    /// Runs `work` on a pool of `threads` workers (checked as by
    /// [`thread_pool`]) whose workers all carry `cancel` for this call,
    /// an idle pool of that count if there is one, then keeps the pool.
    ///
    /// # Errors
    /// As [`thread_pool`]; `work`'s own result is returned as it is.
    pub fn install<T: Send>(
        &self,
        threads: Option<usize>,
        cancel: &Token,
        work: impl FnOnce() -> T + Send,
    ) -> Result<T> {
        let taken = self.take(threads);
        let pool = match taken {
            Some(pool) => pool,
            None => {
                let pool = thread_pool(threads, cancel)?;
                self.built
                    .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                pool
            }
        };
        // Every worker takes this call's token before the work starts.
        pool.broadcast(|_| cancel.adopt());
        let out = pool.install(work);
        if let Ok(mut idle) = self.idle.lock() {
            idle.push((threads, pool));
        }
        Ok(out)
    }

    /// An idle pool of `threads` workers, taken out of the cache.
    fn take(&self, threads: Option<usize>) -> Option<rayon::ThreadPool> {
        let mut idle = self.idle.lock().ok()?;
        let at = idle.iter().position(|(n, _)| *n == threads)?;
        Some(idle.swap_remove(at).1)
    }

    /// How many pools this cache has built: one per thread count for calls
    /// made one after another.
    pub fn built(&self) -> usize {
        self.built.load(std::sync::atomic::Ordering::Relaxed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cache_builds_one_pool_per_count_and_each_call_has_its_token() {
        let cache = PoolCache::new();
        let stopped = Token::new();
        stopped.cancel();
        let failed = cache
            .install(Some(2), &stopped, nested_checks_pass)
            .unwrap();
        let passed = cache
            .install(Some(2), &Token::new(), nested_checks_pass)
            .unwrap();
        assert!(!failed && passed);
        assert_eq!(cache.built(), 1);
        cache.install(Some(3), &Token::new(), || ()).unwrap();
        cache.install(None, &Token::new(), || ()).unwrap();
        assert_eq!(cache.built(), 3);
        assert!(cache.install(Some(0), &Token::new(), || ()).is_err());
        assert_eq!(cache.built(), 3);
    }

    #[test]
    fn threads_are_checked_and_pooled() {
        assert!(check_threads(0).unwrap_err().is_input_error());
        assert!(check_threads(MAX_THREADS + 1).is_err());
        check_threads(1).unwrap();
        let token = Token::new();
        assert_eq!(
            thread_pool(Some(3), &token).unwrap().current_num_threads(),
            3
        );
        assert!(thread_pool(Some(0), &token).is_err());
    }

    /// Whether every item of a parallel loop nested in a parallel loop
    /// passes [`crate::cancel::check`].
    fn nested_checks_pass() -> bool {
        use rayon::prelude::*;
        (0..8).into_par_iter().all(|_| {
            (0..8)
                .into_par_iter()
                .all(|_| crate::cancel::check().is_ok())
        })
    }

    #[test]
    fn the_workers_of_a_pool_carry_its_token_and_only_its() {
        let (stopped, running) = (Token::new(), Token::new());
        let a = thread_pool(Some(2), &stopped).unwrap();
        let b = thread_pool(Some(2), &running).unwrap();
        assert!(a.install(nested_checks_pass));
        stopped.cancel();
        assert!(!a.install(nested_checks_pass));
        let every_worker = a.broadcast(|_| crate::cancel::check().is_err());
        assert!(every_worker.into_iter().all(|stopped| stopped));
        assert!(b.install(nested_checks_pass));
        // The caller's thread carries no token: its own work runs.
        crate::cancel::check().unwrap();
    }
}
