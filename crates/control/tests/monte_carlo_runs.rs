//! The Monte Carlo runner shared by the guarantee tests (included with
//! `#[path]` by `monte_carlo.rs`, `tube_monte_carlo.rs`, `tube_invariance.rs`
//! and the abstraction crate's `feedback_validation.rs`; compiled alone, it
//! tests itself).
//!
//! Runs are numbered `0..count`; run `i` gets the seed `base + i`, and its
//! outcome depends on that seed only, so a failure printed with its seed is
//! reproduced by `MC_SEED=<seed>` (which then runs that one seed). The runs
//! are spread over `MC_THREADS` threads (default: every core).
#![allow(dead_code)]

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The most runs one batch accepts (`*_RUNS` above it is refused).
pub const MAX_RUNS: usize = 1_000_000;

/// Reads a count from the environment variable `var`, `default` when unset.
///
/// # Panics
/// A value that is not an integer in `1..=MAX_RUNS`, with the variable named.
pub fn count_from_env(var: &str, default: usize) -> usize {
    match std::env::var(var) {
        Err(_) => default,
        Ok(v) => match v.trim().parse::<usize>() {
            Ok(n) if (1..=MAX_RUNS).contains(&n) => n,
            _ => panic!("{var}={v:?}: expected an integer in 1..={MAX_RUNS} (the limit MAX_RUNS of tests/monte_carlo_runs.rs)"),
        },
    }
}

/// The seeds of a batch: `base..base + count`, or only `MC_SEED` when set.
pub fn seeds(base: u64, count: usize) -> Vec<u64> {
    match std::env::var("MC_SEED") {
        Ok(v) => vec![v
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("MC_SEED={v:?}: expected an unsigned integer"))],
        Err(_) => (0..count as u64).map(|i| base + i).collect(),
    }
}

fn threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    count_from_env("MC_THREADS", cores).min(256)
}

/// Runs `run(seed)` for every seed, in parallel, and returns the outcomes
/// in the order of `seeds`.
pub fn parallel<T: Send>(seeds: &[u64], run: impl Fn(u64) -> T + Sync) -> Vec<T> {
    let next = AtomicUsize::new(0);
    let out: Mutex<Vec<Option<T>>> = Mutex::new((0..seeds.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..threads().min(seeds.len()) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(&seed) = seeds.get(i) else { break };
                let outcome = run(seed);
                out.lock().unwrap_or_else(|e| e.into_inner())[i] = Some(outcome);
            });
        }
    });
    out.into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .map(|o| o.unwrap_or_else(|| panic!("a run did not report")))
        .collect()
}

/// The worst of a batch: the largest ratio (or smallest margin) and the
/// seed and disturbance that gave it.
#[derive(Clone, Debug)]
pub struct Worst {
    /// The value.
    pub value: f64,
    /// The run's seed.
    pub seed: u64,
    /// What the run was (its disturbance kind, model, ...).
    pub what: String,
}

impl Worst {
    /// The largest `value` of `items`.
    pub fn largest<'a>(items: impl IntoIterator<Item = (f64, u64, &'a str)>) -> Option<Worst> {
        Self::pick(items, |a, b| a > b)
    }

    /// The smallest `value` of `items`.
    pub fn smallest<'a>(items: impl IntoIterator<Item = (f64, u64, &'a str)>) -> Option<Worst> {
        Self::pick(items, |a, b| a < b)
    }

    fn pick<'a>(
        items: impl IntoIterator<Item = (f64, u64, &'a str)>,
        better: impl Fn(f64, f64) -> bool,
    ) -> Option<Worst> {
        items
            .into_iter()
            .fold(None, |acc: Option<Worst>, (value, seed, what)| match acc {
                Some(w) if !better(value, w.value) => Some(w),
                _ => Some(Worst {
                    value,
                    seed,
                    what: what.to_string(),
                }),
            })
    }
}

impl std::fmt::Display for Worst {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.value != 0.0 && self.value.abs() < 1e-3 {
            write!(f, "{:.3e} (seed {}, {})", self.value, self.seed, self.what)
        } else {
            write!(f, "{:.4} (seed {}, {})", self.value, self.seed, self.what)
        }
    }
}

/// Panics listing every failed run (`Err(message)`) with its seed, after the batch.
pub fn assert_no_failure(name: &str, seeds: &[u64], failures: &[Option<String>]) {
    let failed: Vec<String> = seeds
        .iter()
        .zip(failures)
        .filter_map(|(seed, f)| f.as_ref().map(|m| format!("  seed {seed}: {m}")))
        .collect();
    assert!(
        failed.is_empty(),
        "{name}: {} of {} runs violated the guarantee (rerun one with MC_SEED=<seed>):\n{}",
        failed.len(),
        seeds.len(),
        failed.join("\n")
    );
}

#[test]
fn outcomes_keep_the_order_of_their_seeds() {
    let seeds: Vec<u64> = (10..200).collect();
    let out = parallel(&seeds, |s| s * 3);
    assert_eq!(out, seeds.iter().map(|s| s * 3).collect::<Vec<_>>());
}

#[test]
fn the_worst_is_found_with_its_seed() {
    let items = [(0.5, 1, "a"), (0.9, 2, "b"), (0.7, 3, "c")];
    let w = Worst::largest(items).unwrap_or_else(|| panic!("empty"));
    assert_eq!((w.value, w.seed, w.what.as_str()), (0.9, 2, "b"));
    let w = Worst::smallest(items).unwrap_or_else(|| panic!("empty"));
    assert_eq!((w.value, w.seed), (0.5, 1));
}

#[test]
#[should_panic(expected = "1 of 2 runs violated")]
fn a_failed_run_fails_the_batch() {
    assert_no_failure("t", &[4, 5], &[None, Some("out".into())]);
}
