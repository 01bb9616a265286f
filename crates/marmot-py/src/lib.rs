//! The Rust side of the `marmot` Python package (docs/python.md): a thin
//! layer over the `marmot` library, so that `marmot.run` in Python and
//! `marmot run` on the command line run the same code.
//!
//! The layer itself is plain Rust on [`serde_json::Value`]s (the JSON formats
//! of the command line) and is tested without Python; the PyO3 bindings
//! (module `python`, cargo feature `python`) only convert Python objects to
//! and from those values and raise [`Error`]s as `marmot.MarmotError`.

pub mod agents;
pub mod automaton;
pub mod error;
pub mod formula;
pub mod monitor;
pub mod nmpc;
pub mod scenario;
pub mod signals;
pub mod table_path;
pub mod word;
pub mod wts;

#[cfg(feature = "python")]
mod python;

pub use error::Error;
