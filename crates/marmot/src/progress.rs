//! Progress of long runs on standard error: while a run lasts, a line at
//! most once a second naming its current stage and the time since it
//! started. Runs shorter than a second print nothing; `--quiet` silences it.
//! `MARMOT_PROGRESS_MS` sets another interval (in milliseconds).
//!
//! The stage is process-wide, so that any step of a kind can name what it
//! is doing ([`stage`]) without threading a handle through the libraries.

use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The current stage, set by [`stage`].
static STAGE: Mutex<String> = Mutex::new(String::new());

/// How often a line is printed: `MARMOT_PROGRESS_MS`, or once a second.
fn every() -> Duration {
    std::env::var("MARMOT_PROGRESS_MS")
        .ok()
        .and_then(|v| v.parse().ok())
        .filter(|&ms| ms > 0)
        .map_or(Duration::from_secs(1), Duration::from_millis)
}

/// Names what the run is doing now.
pub fn stage(what: &str) {
    let mut s = STAGE.lock().unwrap_or_else(PoisonError::into_inner);
    s.clear();
    s.push_str(what);
}

/// The printer: stops and joins its thread when dropped.
pub struct Progress {
    done: Arc<(Mutex<bool>, Condvar)>,
    thread: Option<JoinHandle<()>>,
}

impl Progress {
    /// Starts printing `title: stage (N s)` lines, unless `quiet`.
    pub fn start(title: String, quiet: bool) -> Progress {
        let done = Arc::new((Mutex::new(false), Condvar::new()));
        let thread = (!quiet).then(|| {
            let done = Arc::clone(&done);
            std::thread::spawn(move || report(&title, &done))
        });
        Progress { done, thread }
    }
}

fn report(title: &str, done: &(Mutex<bool>, Condvar)) {
    let started = Instant::now();
    let every = every();
    let (lock, signal) = done;
    let mut finished = lock.lock().unwrap_or_else(PoisonError::into_inner);
    loop {
        let (guard, _) = signal
            .wait_timeout_while(finished, every, |f| !*f)
            .unwrap_or_else(PoisonError::into_inner);
        finished = guard;
        if *finished {
            return;
        }
        let what = STAGE.lock().unwrap_or_else(PoisonError::into_inner).clone();
        let what = if what.is_empty() { "running" } else { &what };
        eprintln!("{title}: {what} ({:.1} s)", started.elapsed().as_secs_f64());
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        let (lock, signal) = &*self.done;
        *lock.lock().unwrap_or_else(PoisonError::into_inner) = true;
        signal.notify_all();
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
