//! Mutated `formation` scenarios (see `harness/mod.rs`, docs/fuzzing.md).
//! Valid runs are shortened to 2 s of simulated time.
#![no_main]
#![allow(dead_code, unused_imports, missing_docs, clippy::all)]

use libfuzzer_sys::fuzz_target;
use toml::Table;

include!("harness/modules.rs");

const SEEDS: &[&str] = &[
    include_str!("../../scenarios/thesis/ch3-formation.toml"),
    include_str!("../../scenarios/formation-random-10.toml"),
];

/// Shortens long but legal runs.
fn shorten(t: &mut Table) {
    harness::cap(t, "simulation", "duration", 2.0);
    harness::cap(t, "simulation", "output_rate", 200.0);
    harness::cap(t, "random_team", "agents", 12.0);
}

fuzz_target!(|data: &[u8]| harness::fuzz(SEEDS, data, shorten, None));
