//! Mutated `coupled-abstraction` scenarios (see `harness/mod.rs`,
//! docs/fuzzing.md). Runs get a state limit of 20,000 and 6 product steps.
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

const SEEDS: &[&str] = &[include_str!("../../scenarios/thesis/ch6-five-agents.toml")];

fuzz_target!(|data: &[u8]| {
    let Some(text) = harness::mutated(SEEDS, data) else { return };
    let Ok(mut t) = toml::from_str::<toml::Table>(&text) else { return };
    harness::cap(&mut t, "synthesis", "product_steps", 6.0);
    harness::cap(&mut t, "synthesis", "max_product_states", 20_000.0);
    harness::cap(&mut t, "synthesis", "selections", 3.0);
    harness::cap(&mut t, "synthesis", "samples_per_step", 8.0);
    harness::run(&toml::to_string(&t).expect("toml"), Some(20_000));
});
