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

#[cfg(test)]
mod tests {
    use super::*;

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
