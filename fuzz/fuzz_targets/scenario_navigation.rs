//! Mutated `navigation` scenarios (see `harness/mod.rs`, docs/fuzzing.md).
//! Runs are shortened: horizons to 10 steps, transitions to 30 s, the
//! execution to 5 s, and a state limit of 200,000.
#![no_main]
#![allow(dead_code, unused_imports, missing_docs, clippy::all)]

use libfuzzer_sys::fuzz_target;
use toml::Table;

include!("harness/modules.rs");

const SEEDS: &[&str] = &[
    include_str!("../../scenarios/thesis/ch7-nexus.toml"),
];

/// Shortens long but legal runs.
fn shorten(t: &mut Table) {
    harness::cap_each(t, "classes", "horizon", 10.0);
    harness::cap_each(t, "classes", "substeps", 2.0);
    harness::set(t, "transitions", "time_limit", 30.0);
    harness::set(t, "execution", "duration", 5.0);
}

fuzz_target!(|data: &[u8]| harness::fuzz(SEEDS, data, shorten, Some(200_000)));
