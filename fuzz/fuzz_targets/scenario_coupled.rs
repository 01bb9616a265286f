//! Mutated `coupled-abstraction` scenarios (see `harness/mod.rs`,
//! docs/fuzzing.md). Runs get a state limit of 20,000 and 6 product steps.
#![no_main]
#![allow(dead_code, unused_imports, missing_docs, clippy::all)]

use libfuzzer_sys::fuzz_target;
use toml::Table;

include!("harness/modules.rs");

const SEEDS: &[&str] = &[
    include_str!("../../scenarios/thesis/ch6-five-agents.toml"),
];

/// Shortens long but legal runs.
fn shorten(t: &mut Table) {
    harness::cap(t, "synthesis", "product_steps", 6.0);
    harness::cap(t, "synthesis", "max_product_states", 20_000.0);
    harness::cap(t, "synthesis", "selections", 3.0);
    harness::cap(t, "synthesis", "samples_per_step", 8.0);
}

fuzz_target!(|data: &[u8]| harness::fuzz(SEEDS, data, shorten, Some(20_000)));
