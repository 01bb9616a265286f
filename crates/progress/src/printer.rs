//! The thread printing progress lines while a run lasts.

use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Prints `title: <snapshot> (N s)` on standard error once per interval
/// (`MARMOT_PROGRESS_MS`, in milliseconds, else a second) until dropped;
/// runs shorter than the interval print nothing.
pub struct Printer {
    done: Arc<(Mutex<bool>, Condvar)>,
    thread: Option<JoinHandle<()>>,
}

impl Printer {
    /// Starts printing, unless `quiet`.
    pub fn start(title: String, quiet: bool) -> Printer {
        let done = Arc::new((Mutex::new(false), Condvar::new()));
        let thread = (!quiet).then(|| {
            let done = Arc::clone(&done);
            std::thread::spawn(move || print_until_done(&title, &done))
        });
        Printer { done, thread }
    }
}

/// How often a line is printed: `MARMOT_PROGRESS_MS`, or once a second.
fn every() -> Duration {
    std::env::var("MARMOT_PROGRESS_MS")
        .ok()
        .and_then(|v| v.parse().ok())
        .filter(|&ms| ms > 0)
        .map_or(Duration::from_secs(1), Duration::from_millis)
}

fn print_until_done(title: &str, done: &(Mutex<bool>, Condvar)) {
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
        let now = crate::snapshot();
        eprintln!("{title}: {now} ({:.1} s)", started.elapsed().as_secs_f64());
    }
}

impl Drop for Printer {
    fn drop(&mut self) {
        let (lock, signal) = &*self.done;
        *lock.lock().unwrap_or_else(PoisonError::into_inner) = true;
        signal.notify_all();
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
