//! Mutated `formation` scenarios (see `harness/mod.rs`, docs/fuzzing.md).
//! Valid runs are shortened to 2 s of simulated time.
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
    include_str!("../../scenarios/thesis/ch3-formation.toml"),
    include_str!("../../scenarios/formation-random-10.toml"),
];

fuzz_target!(|data: &[u8]| {
    let Some(text) = harness::mutated(SEEDS, data) else { return };
    let Ok(mut t) = toml::from_str::<toml::Table>(&text) else { return };
    harness::cap(&mut t, "simulation", "duration", 2.0);
    harness::cap(&mut t, "simulation", "output_rate", 200.0);
    harness::cap(&mut t, "random_team", "agents", 12.0);
    harness::run(&toml::to_string(&t).expect("toml"), None);
});
