//! Progress of long runs, process-wide.
//!
//! A run names its current stage ([`stage`]); the loop doing the work says
//! how many steps it will take ([`expect`]) and counts them ([`advance`]).
//! A [`Printer`] prints `title: stage: done/total unit (N s)` on standard
//! error at most once per interval while it lives. The state is
//! process-wide so that the libraries' loops (the periods of a closed loop,
//! the samples of a simulation, the states of a product) can count without
//! a handle threaded through every signature; counting costs one relaxed
//! atomic addition. Runs of one process at a time are what the lines
//! describe: two runs at once in one process share the count.
//!
//! Bench binaries read `--quiet` through [`BenchArgs`], all alike.

mod args;
mod printer;
mod state;

pub use args::BenchArgs;
pub use printer::Printer;
pub use state::{advance, expect, snapshot, stage, Snapshot};
