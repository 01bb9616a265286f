//! Mutated `tube-nmpc` scenarios (see `harness/mod.rs`, docs/fuzzing.md).
//! Valid runs are shortened to 5 periods, horizons to 12 steps.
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
    include_str!("../../scenarios/thesis/ch4-tube-nmpc.toml"),
    include_str!("../../scenarios/thesis/appD-second-order.toml"),
    include_str!("../../scenarios/thesis/appE-vehicle.toml"),
];

fuzz_target!(|data: &[u8]| {
    let Some(text) = harness::mutated(SEEDS, data) else { return };
    let Ok(mut t) = toml::from_str::<toml::Table>(&text) else { return };
    harness::cap_duration(&mut t, "sampling", 5.0, false);
    harness::cap(&mut t, "simulation", "horizon", 12.0);
    harness::cap(&mut t, "simulation", "substeps", 4.0);
    harness::cap(&mut t, "simulation", "outputs_per_period", 20.0);
    harness::run(&toml::to_string(&t).expect("toml"), None);
});
