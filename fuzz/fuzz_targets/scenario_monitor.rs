//! Mutated `monitor` scenarios (see `harness/mod.rs`, docs/fuzzing.md).
#![no_main]
#![allow(dead_code, unused_imports, missing_docs, clippy::all)]

use libfuzzer_sys::fuzz_target;
use toml::Table;

include!("harness/modules.rs");

const SEEDS: &[&str] = &[
    include_str!("../../scenarios/thesis/ex2.1-wts-runs.toml"),
    include_str!("../../scenarios/thesis/ex5.1-collective-words.toml"),
];

/// Shortens long but legal runs.
fn shorten(_: &mut Table) {}

fuzz_target!(|data: &[u8]| harness::fuzz(SEEDS, data, shorten, None));
