//! # mitl
//!
//! The specification language of Marmot: Metric Interval Temporal Logic
//! (thesis Section 2.6) over timed words (Def. 2.10) and the timed runs of
//! weighted transition systems (Defs. 2.11-2.13), with an exact monitor.
//!
//! Everything here is exact: times are rationals ([`Time`]), and the monitor
//! decides satisfaction of infinite lasso words without unrolling guesses.
//! No floating point enters the semantics.
//!
//! The cooperative planning of Chapter 5 built on these (products, the
//! optimal lasso search, `solve`) is the `planning` crate.
#![deny(missing_docs)]

pub mod collective;
pub mod formula;
pub mod graph;
pub mod interval;
pub mod monitor;
mod nnf;
pub mod parse;
pub mod print;
pub mod semantics;
#[cfg(feature = "serde")]
mod serde_format;
#[cfg(feature = "serde")]
mod serde_tba;
#[cfg(feature = "serde")]
mod serde_text;
pub mod tba;
pub mod time;
pub mod word;
pub mod wts;
#[cfg(feature = "serde")]
pub mod wts_file;

pub use formula::Formula;
pub use interval::{Interval, IntervalError, Upper};
pub use monitor::{check, Monitor, MonitorError};
pub use nnf::{nnf, nnf_size};
pub use parse::{parse, ParseError};
pub use semantics::{Semantics, Verdict};
pub use tba::{accepts, translate, Tba};
pub use time::{Time, TimeError};
pub use word::{Cycle, Letter, TimedWord, WordError};
pub use wts::{StateId, Step, TimedRun, Transition, Wts, WtsError};
