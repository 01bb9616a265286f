//! One process per robot: the decentralized controllers of
//! [`control::decentralized`] over Zenoh (peer mode, TCP), with ROS 2
//! messages in CDR as payloads.
//!
//! | module | what |
//! |---|---|
//! | [`keys`] | the key expressions `marmot/<scenario>/<robot>/{state,prediction,status}` |
//! | [`cdr`] | `nav_msgs/Path` and `geometry_msgs/PoseStamped` in CDR |
//! | [`inbox`] | which neighbour trajectory a robot reads at a period (Section 4.3.2), silent neighbours |
//! | [`peer`] | [`ZenohPeer`], the [`control::decentralized::Rendezvous`] over a Zenoh session |
//! | [`timing`] | [`Timing`]: per-period and per-message wall-clock stamps |
//! | [`error`] | [`RuntimeError`] |
//!
//! How to run it, the protocol and the payload layout: `docs/runtime.md`.

#![deny(missing_docs)]

pub mod cdr;
pub mod error;
pub mod inbox;
pub mod keys;
pub mod peer;
pub mod timing;

pub use error::RuntimeError;
pub use keys::Keys;
pub use peer::{loopback_config, Faults, PeerSettings, Traffic, ZenohPeer};
pub use timing::Timing;
