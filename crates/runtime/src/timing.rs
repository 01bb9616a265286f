//! What a peer stamps, for the scale study (`docs/benchmarks.md`): per
//! period of the sequential priority procedure (Section 4.3.2) when the
//! robot entered it, when the trajectories it reads were there and when it
//! published its own, and per prediction received when it came. Stamps are
//! wall-clock nanoseconds since the Unix epoch, so that the stamps of the
//! processes of one machine compare (a receive stamp minus the sender's
//! publish stamp of that period is the message latency).

use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};

/// One period of one robot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RoundStamp {
    /// The period `k`.
    pub period: usize,
    /// When the robot entered the period (its wait for the neighbours began).
    pub entered_ns: u64,
    /// When the wait ended: every trajectory read was there, or the deadline passed.
    pub ready_ns: u64,
    /// When its prediction of the period was put (after the solve).
    pub published_ns: u64,
    /// Payload bytes put for the period (the prediction and the position).
    pub bytes: u64,
}

/// One prediction received.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Receipt {
    /// The sender's index.
    pub from: usize,
    /// The period of the prediction.
    pub period: usize,
    /// When the subscriber's callback got it (before any injected delay).
    pub received_ns: u64,
    /// Its payload bytes.
    pub bytes: u64,
}

/// Everything one peer stamped.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Timing {
    /// Per period run by this process, in order.
    pub rounds: Vec<RoundStamp>,
    /// Per prediction received, in the order received.
    pub receipts: Vec<Receipt>,
}

/// Now, in nanoseconds since the Unix epoch (0 if the clock is before it).
pub fn unix_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX))
}
