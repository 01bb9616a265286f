//! Mutated `timed-plan` scenarios (see `harness/mod.rs`, docs/fuzzing.md).
//! Runs get a state limit of 200,000.
#![no_main]
#![allow(dead_code, unused_imports, missing_docs, clippy::all)]

use libfuzzer_sys::fuzz_target;
use toml::Table;

include!("harness/modules.rs");

const SEEDS: &[&str] = &[
    include_str!("../../scenarios/thesis/ex5.1-timed-plan.toml"),
    include_str!("../../scenarios/thesis/sec5.4-recharge-meet.toml"),
];

/// Shortens long but legal runs.
fn shorten(_: &mut Table) {}

fuzz_target!(|data: &[u8]| harness::fuzz(SEEDS, data, shorten, Some(200_000)));
