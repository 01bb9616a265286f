//! Reading what users write: time values, timed words, WTS files, runs,
//! and the locations that error messages point at.

pub mod file_or;
pub mod formula_text;
pub mod location;
pub mod log;
pub mod number;
pub mod run_spec;
pub mod semantics_value;
pub mod word_file;
pub mod wts_file;

pub use location::{Located, Source};
