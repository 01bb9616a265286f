//! Mutated `tube-nmpc` scenarios (see `harness/mod.rs`, docs/fuzzing.md).
//! Valid runs are shortened to 5 periods, horizons to 12 steps.
#![no_main]
#![allow(dead_code, unused_imports, missing_docs, clippy::all)]

use libfuzzer_sys::fuzz_target;
use toml::Table;

include!("harness/modules.rs");

const SEEDS: &[&str] = &[
    include_str!("../../scenarios/thesis/ch4-tube-nmpc.toml"),
    include_str!("../../scenarios/thesis/appD-second-order.toml"),
    include_str!("../../scenarios/thesis/appE-vehicle.toml"),
];

/// Shortens long but legal runs.
fn shorten(t: &mut Table) {
    harness::cap_duration(t, "sampling", 5.0, false);
    harness::cap(t, "simulation", "horizon", 12.0);
    harness::cap(t, "simulation", "substeps", 4.0);
    harness::cap(t, "simulation", "outputs_per_period", 20.0);
}

fuzz_target!(|data: &[u8]| harness::fuzz(SEEDS, data, shorten, None));
