//! Explicit graphs with timed, marked arcs, and the generalized Büchi
//! emptiness test on them: strongly connected components ([`scc`]), with a
//! fast hash map for state tables ([`hash`]).
//!
//! Products are explored into a [`Graph`] (reachable part only) and then
//! searched; the graph does not know what its vertices mean, the products
//! keep that ("products remember their origins"). Lasso acceptance
//! ([`crate::tba::accepts()`]) explores one here; the `planning` crate
//! explores its products into the same type and searches them (the optimal
//! lasso search and bisimulation reduction live there).

pub mod hash;
pub mod scc;

pub use hash::StateMap;
pub use scc::{accepting_components, can_reach_accepting, tarjan};

/// An arc `from → to` taking `delay` ticks and meeting the acceptance sets in `marks`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Arc {
    /// The target vertex.
    pub to: u32,
    /// The duration in ticks (positive in the planning products).
    pub delay: u64,
    /// The acceptance sets met, as a bit mask.
    pub marks: u64,
}

/// A directed graph as successor lists, with a set of initial vertices.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    /// The arcs leaving each vertex.
    pub succ: Vec<Vec<Arc>>,
    /// The initial vertices.
    pub initial: Vec<u32>,
}

impl Graph {
    /// The number of vertices.
    pub fn num_vertices(&self) -> usize {
        self.succ.len()
    }

    /// The number of arcs.
    pub fn num_arcs(&self) -> usize {
        self.succ.iter().map(Vec::len).sum()
    }
}
