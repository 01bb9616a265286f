//! Mutated `monitor` scenarios (see `harness/mod.rs`, docs/fuzzing.md).
#![no_main]
#![allow(dead_code, unused_imports, missing_docs, clippy::all)]

use libfuzzer_sys::fuzz_target;

#[path = "../../crates/marmot/src/input/mod.rs"]
mod input;
#[path = "../../crates/marmot/src/report/mod.rs"]
mod report;
#[path = "../../crates/marmot/src/scenario/mod.rs"]
mod scenario;
#[path = "harness/mod.rs"]
mod harness;

const SEEDS: &[&str] = &[
    include_str!("../../scenarios/thesis/ex2.1-wts-runs.toml"),
    include_str!("../../scenarios/thesis/ex5.1-collective-words.toml"),
];

fuzz_target!(|data: &[u8]| {
    if let Some(text) = harness::mutated(SEEDS, data) {
        harness::run(&text, None);
    }
});
