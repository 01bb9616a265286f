// The marmot library's modules a scenario target runs, and the shared
// harness, included by every scenario target at its root.
use marmot::{input, scenario};
#[path = "mod.rs"]
mod harness;
