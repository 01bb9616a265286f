//! The process-wide stage and count.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, PoisonError};

/// The stage's name and the unit of its count.
static STAGE: Mutex<(String, &str)> = Mutex::new((String::new(), ""));
/// Steps done in the current stage.
static DONE: AtomicU64 = AtomicU64::new(0);
/// Steps the current stage will take; 0 when unknown.
static TOTAL: AtomicU64 = AtomicU64::new(0);

/// Names what the run does now; the count starts again from zero, with no
/// total until [`expect`] gives one.
pub fn stage(what: &str) {
    let mut s = STAGE.lock().unwrap_or_else(PoisonError::into_inner);
    s.0.clear();
    s.0.push_str(what);
    s.1 = "";
    DONE.store(0, Ordering::Relaxed);
    TOTAL.store(0, Ordering::Relaxed);
}

/// The current stage counts `unit`s (`"periods"`, `"samples"`, ...), from
/// zero, `total` of them when known.
pub fn expect(total: Option<u64>, unit: &'static str) {
    STAGE.lock().unwrap_or_else(PoisonError::into_inner).1 = unit;
    DONE.store(0, Ordering::Relaxed);
    TOTAL.store(total.unwrap_or(0), Ordering::Relaxed);
}

/// `steps` more steps of the current stage are done.
pub fn advance(steps: u64) {
    DONE.fetch_add(steps, Ordering::Relaxed);
}

/// What a progress line shows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Snapshot {
    /// The stage's name (empty before the first [`stage`]).
    pub stage: String,
    /// The unit counted (empty when the stage counts nothing).
    pub unit: &'static str,
    /// Steps done.
    pub done: u64,
    /// Steps to do, when known.
    pub total: Option<u64>,
}

/// The current stage and count.
pub fn snapshot() -> Snapshot {
    let (stage, unit) = {
        let s = STAGE.lock().unwrap_or_else(PoisonError::into_inner);
        (s.0.clone(), s.1)
    };
    let total = TOTAL.load(Ordering::Relaxed);
    Snapshot {
        stage,
        unit,
        done: DONE.load(Ordering::Relaxed),
        total: (total > 0).then_some(total),
    }
}

impl std::fmt::Display for Snapshot {
    /// `stage: done/total unit`, `stage: done unit`, or `stage`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let stage = if self.stage.is_empty() {
            "running"
        } else {
            &self.stage
        };
        f.write_str(stage)?;
        if self.unit.is_empty() {
            return Ok(());
        }
        match self.total {
            Some(total) => write!(f, ": {}/{total} {}", self.done, self.unit),
            None => write!(f, ": {} {}", self.done, self.unit),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stage_counts_its_steps_against_its_total() {
        stage("closed loop");
        assert_eq!(snapshot().to_string(), "closed loop");
        expect(Some(40), "periods");
        advance(1);
        advance(2);
        assert_eq!(snapshot().to_string(), "closed loop: 3/40 periods");
        expect(None, "states");
        advance(7);
        assert_eq!(snapshot().to_string(), "closed loop: 7 states");
        stage("verification");
        let s = snapshot();
        assert_eq!((s.done, s.total, s.unit), (0, None, ""));
        assert_eq!(s.to_string(), "verification");
    }
}
