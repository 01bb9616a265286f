// The `marmot` binary's modules a scenario target runs (it has no library),
// included by every scenario target at its root (paths are relative to
// this file).
#[path = "../../../crates/marmot/src/input/mod.rs"]
mod input;
#[path = "../../../crates/marmot/src/report/mod.rs"]
mod report;
#[path = "../../../crates/marmot/src/scenario/mod.rs"]
mod scenario;
#[path = "mod.rs"]
mod harness;
