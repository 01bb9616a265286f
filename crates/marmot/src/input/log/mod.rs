//! Timed words from logs: samples of named numbers at exact, strictly
//! increasing times ([`Log`]), read from CSV ([`csv`]) or from an MCAP
//! topic ([`mcap`]: JSON, protobuf, and ROS 2's CDR [`cdr`] with
//! `ros2msg` schemas [`ros2msg`]), and propositions defined by predicates over a
//! sample's numbers ([`word`]), which give one letter per sample
//! (Def. 2.10).

pub mod cdr;
pub mod csv;
pub mod fields;
pub mod mcap;
pub mod ros2msg;
pub mod word;

use mitl::Time;

/// The most samples a log may have unless `--max-samples` says otherwise.
pub const DEFAULT_MAX_SAMPLES: usize = 1_000_000;

/// Samples of named numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Log {
    /// The column names, in order.
    pub columns: Vec<String>,
    /// The column that holds the time (in seconds), if one does (CSV).
    pub time_column: Option<usize>,
    /// Each sample's time, exactly, strictly increasing.
    pub times: Vec<Time>,
    /// Each sample's values, one per column.
    pub rows: Vec<Vec<f64>>,
}
