//! Errors of the runtime.
//!
//! Policy: what the network or a peer does wrong at run time (a late or
//! lost trajectory, a neighbour that goes silent) is not an error: the
//! protocol handles it and counts it ([`crate::Faults`]). Errors are what
//! stops an agent from taking part at all: Zenoh refusing the
//! configuration or the session, a neighbour that never shows up before
//! the start deadline, positions that no ROS 2 message can carry, and (when
//! decoding) a malformed payload.

use thiserror::Error;

/// Why an agent could not join or run.
#[derive(Debug, Error)]
pub enum RuntimeError {
    /// Zenoh refused a configuration value, the session or a declaration.
    #[error("zenoh: {0}")]
    Zenoh(String),
    /// Neighbours missing when the start deadline passed.
    #[error("robot {robot}: neighbours {missing:?} did not appear within {seconds} s")]
    Start {
        /// The robot waiting.
        robot: String,
        /// Labels of the neighbours not seen.
        missing: Vec<String>,
        /// The start deadline.
        seconds: f64,
    },
    /// Positions of a dimension a `geometry_msgs/Point` cannot carry.
    #[error("positions of dimension {0}: a geometry_msgs/Point carries 1 to 3 components")]
    Dimension(usize),
    /// A payload could not be recorded (`PeerSettings::record`).
    #[error("cannot record payloads at {path}: {message}")]
    Record {
        /// The file or directory.
        path: String,
        /// Why.
        message: String,
    },
    /// A payload that is not the CDR message expected.
    #[error("malformed payload: {0}")]
    Payload(String),
}

impl RuntimeError {
    pub(crate) fn zenoh(e: impl std::fmt::Display) -> RuntimeError {
        RuntimeError::Zenoh(e.to_string())
    }

    pub(crate) fn record(path: &std::path::Path, e: std::io::Error) -> RuntimeError {
        RuntimeError::Record {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}
