//! The calls in flight, by client and kind: a newer call of the same
//! client and kind cancels the older one's token, and a call cancels its
//! own when it ends or its request is dropped; the time-domain runs, which
//! outlive their request, as jobs the page polls.

use crate::cancel::Token;
use crate::error::{Error, Result};
use crate::progress::Counter;
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Most time-domain jobs held at once (running or not yet collected).
pub const MAX_JOBS: usize = 32;
/// How long an ended job's answer waits for its client to collect it.
pub const KEEP_ENDED: Duration = Duration::from_secs(600);

/// A client's name for itself: 1 to 64 letters, digits or `-`.
///
/// # Errors
/// Any other text, named `client`.
pub fn check_client(client: &str) -> Result<()> {
    let ok = (1..=64).contains(&client.len())
        && client
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-');
    if ok {
        Ok(())
    } else {
        Err(Error::input("client", "1 to 64 letters, digits or '-'"))
    }
}

/// The token of the latest call of each client and kind.
#[derive(Debug, Default)]
pub struct Calls {
    latest: Mutex<HashMap<(String, &'static str), Token>>,
}

/// A call's token, cancelled and forgotten when the call ends or its
/// request is dropped.
pub struct Running {
    calls: Arc<Calls>,
    key: (String, &'static str),
    /// The call's token.
    pub token: Token,
}

impl Calls {
    /// A new call of `client` of `kind`: cancels the one it supersedes.
    pub fn start(self: &Arc<Self>, client: &str, kind: &'static str) -> Running {
        let key = (client.to_string(), kind);
        let token = Token::new();
        if let Ok(mut latest) = self.latest.lock()
            && let Some(older) = latest.insert(key.clone(), token.clone())
        {
            older.cancel();
        }
        Running {
            calls: self.clone(),
            key,
            token,
        }
    }

    /// Calls in flight.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.latest.lock().map_or(0, |l| l.len())
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        self.token.cancel();
        if let Ok(mut latest) = self.calls.latest.lock()
            && latest
                .get(&self.key)
                .is_some_and(|t| t.is_same(&self.token))
        {
            latest.remove(&self.key);
        }
    }
}

/// A time-domain run: its client, progress and, once done, its answer.
pub struct Job {
    /// The client that started it (only it may read or cancel it).
    pub client: String,
    /// Periods done and the most the run may take.
    pub counter: Arc<Counter>,
    /// The run's token.
    pub token: Token,
    /// The answer (HTTP status and JSON body) once the run ended, and
    /// when it ended.
    pub answer: Mutex<Option<(u16, Vec<u8>, Instant)>>,
}

impl Job {
    /// Keeps the run's answer (`status`, `body`).
    pub fn end(&self, status: u16, body: Vec<u8>) {
        if let Ok(mut a) = self.answer.lock() {
            *a = Some((status, body, Instant::now()));
        }
    }

    /// When the run ended, if it has.
    fn ended(&self) -> Option<Instant> {
        self.answer.lock().ok()?.as_ref().map(|a| a.2)
    }
}

/// The time-domain jobs, by number.
#[derive(Default)]
pub struct Jobs {
    next: AtomicU64,
    jobs: Mutex<HashMap<u64, Arc<Job>>>,
}

impl Jobs {
    /// A new job of `client` (cancelling and dropping the client's earlier
    /// ones), its number.
    ///
    /// # Errors
    /// Already [`MAX_JOBS`] jobs.
    pub fn add(&self, client: &str) -> Result<(u64, Arc<Job>)> {
        let mut jobs = self
            .jobs
            .lock()
            .map_err(|_| Error::input("job", "the job table failed"))?;
        jobs.retain(|_, j| {
            let mine = j.client == client;
            if mine {
                j.token.cancel();
            }
            let stale = j.ended().is_some_and(|t| t.elapsed() > KEEP_ENDED);
            !mine && !stale
        });
        if jobs.len() >= MAX_JOBS {
            // Full: the answer ended longest ago goes, uncollected.
            let oldest = jobs
                .iter()
                .filter_map(|(id, j)| Some((j.ended()?, *id)))
                .min()
                .map(|(_, id)| id);
            match oldest {
                Some(id) => jobs.remove(&id),
                None => {
                    return Err(Error::input(
                        "job",
                        format!("{MAX_JOBS} time-domain runs are running: wait for one to end"),
                    ));
                }
            };
        }
        let id = self.next.fetch_add(1, Ordering::Relaxed) + 1;
        let job = Arc::new(Job {
            client: client.to_string(),
            counter: Arc::new(Counter::default()),
            token: Token::new(),
            answer: Mutex::new(None),
        });
        jobs.insert(id, job.clone());
        Ok((id, job))
    }

    /// The job `id` of `client`, removed from the table if `collect` and
    /// it has ended.
    pub fn get(&self, id: u64, client: &str, collect: bool) -> Option<Arc<Job>> {
        let mut jobs = self.jobs.lock().ok()?;
        let job = jobs.get(&id).filter(|j| j.client == client)?.clone();
        if collect && job.ended().is_some() {
            jobs.remove(&id);
        }
        Some(job)
    }

    /// Jobs held.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.jobs.lock().map_or(0, |j| j.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_newer_call_cancels_the_older_of_its_client_only() {
        let calls = Arc::new(Calls::default());
        let first = calls.start("a", "map");
        let other = calls.start("b", "map");
        let point = calls.start("a", "point");
        let second = calls.start("a", "map");
        assert!(first.token.is_cancelled());
        assert!(!other.token.is_cancelled() && !point.token.is_cancelled());
        assert!(!second.token.is_cancelled());
        drop(first);
        assert_eq!(
            calls.len(),
            3,
            "the older call's end leaves the newer's entry"
        );
        drop((second, other, point));
        assert_eq!(calls.len(), 0);
    }

    #[test]
    fn jobs_belong_to_their_client_and_are_bounded() {
        let jobs = Jobs::default();
        let (id, job) = jobs.add("a").unwrap();
        assert!(jobs.get(id, "b", true).is_none());
        let (_, again) = jobs.add("a").unwrap();
        assert!(job.token.is_cancelled() && !again.token.is_cancelled());
        assert_eq!(jobs.len(), 1);
        let mut held = vec![again];
        for k in 1..MAX_JOBS {
            held.push(jobs.add(&format!("c{k}")).unwrap().1);
        }
        assert!(jobs.add("d").is_err(), "every one running");
        // An ended one makes room, uncollected.
        held[5].end(200, Vec::new());
        jobs.add("d").unwrap();
        assert_eq!(jobs.len(), MAX_JOBS);
        assert!(
            check_client("ok-1").is_ok()
                && check_client("").is_err()
                && check_client("a b").is_err()
        );
    }
}
