//! Interrupting a long computation from outside it, one call at a time.
//!
//! A front end that lets its user stop a call (the Python module on
//! Ctrl-C) makes one [`Token`] per call and runs the call on a pool of its
//! own whose workers carry that token
//! ([`run::threads::thread_pool`](crate::run::threads::thread_pool)), or
//! on one thread under [`Token::within`]. Cancelling the token from
//! another thread ([`Token::cancel`]) makes the run layer (before each
//! chunk), the time integrator (at each step), Levenberg-Marquardt (at each
//! iteration) and the coil field (at each point) of that call return
//! [`Error::Cancelled`], and the call unwinds as from any other error,
//! leaving no partial output behind. Other calls in the same process, with
//! tokens of their own, run on: two callers cannot stop each other.
//!
//! The computations look for the token of the call their thread works for
//! with [`check`]; a thread that carries no token is never stopped. A
//! cancelled token stays cancelled: the next call takes a fresh one.

use crate::error::{Error, Result};
use std::cell::RefCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// The stop switch of one call: cancelled once, from any thread, and seen
/// by every thread that carries it (clones share the switch).
#[derive(Clone, Debug, Default)]
pub struct Token(Arc<AtomicBool>);

thread_local! {
    /// The token of the call this thread works for, if any.
    static CURRENT: RefCell<Option<Token>> = const { RefCell::new(None) };
}

impl Token {
    /// A token not cancelled.
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks the call that carries this token to stop at its next check.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// True once [`Token::cancel`] was called on this token or a clone.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// True if `other` is this token or a clone of it (the same switch).
    pub fn is_same(&self, other: &Token) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }

    /// [`Error::Cancelled`] once this token is cancelled.
    ///
    /// # Errors
    /// [`Error::Cancelled`] when [`Token::is_cancelled`].
    pub fn check(&self) -> Result<()> {
        if self.is_cancelled() {
            Err(Error::Cancelled)
        } else {
            Ok(())
        }
    }

    /// Runs `f` on the calling thread as work of this token's call
    /// ([`check`] there sees this token), then gives the thread back the
    /// token it had before, also when `f` panics. Work that `f` hands to
    /// other threads carries the token only if they do (a pool of
    /// [`thread_pool`](crate::run::threads::thread_pool)).
    pub fn within<T>(&self, f: impl FnOnce() -> T) -> T {
        let _restore = Restore(set_current(Some(self.clone())));
        f()
    }

    /// Makes this token the calling thread's for the rest of the thread's
    /// life (a pool's worker, at its start).
    pub(crate) fn adopt(&self) {
        set_current(Some(self.clone()));
    }
}

/// Puts `token` as the calling thread's and returns the one it replaces.
fn set_current(token: Option<Token>) -> Option<Token> {
    CURRENT.with(|c| c.replace(token))
}

/// Gives the thread back its previous token when dropped.
struct Restore(Option<Token>);

impl Drop for Restore {
    fn drop(&mut self) {
        set_current(self.0.take());
    }
}

/// [`Error::Cancelled`] once the token of the call this thread works for
/// is cancelled; `Ok` on a thread that carries none. The long computations
/// call it at each step.
///
/// # Errors
/// [`Error::Cancelled`] when this thread's token is cancelled.
pub fn check() -> Result<()> {
    CURRENT.with(|c| c.borrow().as_ref().map_or(Ok(()), Token::check))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_token_stops_only_the_work_that_carries_it() {
        let token = Token::new();
        let other = Token::new();
        token.clone().cancel();
        assert!(token.is_cancelled() && !other.is_cancelled());
        assert!(matches!(token.check(), Err(Error::Cancelled)));
        check().unwrap();
        assert!(matches!(token.within(check), Err(Error::Cancelled)));
        other.within(check).unwrap();
        // Nested: the inner token holds inside, the outer one comes back.
        let (inner, after) = token.within(|| (other.within(check), check()));
        inner.unwrap();
        assert!(after.is_err());
        check().unwrap();
        std::thread::spawn(move || token.within(|| std::thread::spawn(check).join()))
            .join()
            .unwrap()
            .unwrap()
            .unwrap();
    }

    #[test]
    fn the_previous_token_comes_back_after_a_panic() {
        let token = Token::new();
        token.cancel();
        let panicked = std::panic::catch_unwind(|| token.within(|| panic!("in the call"))).is_err();
        assert!(panicked);
        check().unwrap();
    }
}
