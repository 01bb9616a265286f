//! What an exploration may store: a number of states and a number of bytes.
//!
//! A state count alone does not bound memory: a state of a product stores
//! its key twice (in the table and in the list of states), its successor
//! list and the origins of its transitions, and the number of transitions
//! per state varies by orders of magnitude between problems. The
//! explorations therefore also count the bytes of what they store, from the
//! containers' actual capacities (`table_bytes`, `vec_bytes`) and the
//! sizes of the allocations their elements own (`alloc_bytes`), and stop
//! *before* a step would take them past the byte budget: each check adds
//! the allocation that the next growth of a full container would make
//! while the old one is still held. The estimate counts what the
//! exploration keeps, not the transient vectors of one step, nor the
//! allocator's unused free lists; `docs/planning.md` compares it with the
//! measured peak resident memory.

use std::mem::size_of;

use mitl::graph::{Arc, Graph};

/// How much one exploration (a product, or the lasso search) may store.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// The most states it may store.
    pub max_states: usize,
    /// The most bytes it may store (estimated, see the module docs).
    pub max_bytes: usize,
}

impl Budget {
    /// The default byte budget: 4 GiB.
    pub const DEFAULT_BYTES: usize = 4 << 30;

    /// The default state limit: 5,000,000.
    pub const DEFAULT_STATES: usize = 5_000_000;
}

impl Default for Budget {
    fn default() -> Budget {
        Budget {
            max_states: Budget::DEFAULT_STATES,
            max_bytes: Budget::DEFAULT_BYTES,
        }
    }
}

/// Which limit of a [`Budget`] an exploration reached.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exceeded {
    /// It would have stored more than this many states.
    States(usize),
    /// It would have stored more than this many bytes, with `states`
    /// states stored when it stopped.
    Bytes {
        /// The byte limit.
        limit: usize,
        /// The states stored when it stopped.
        states: usize,
    },
}

/// The bytes a `Vec<T>` of capacity `capacity` allocates.
pub(crate) fn vec_bytes<T>(capacity: usize) -> usize {
    capacity.saturating_mul(size_of::<T>())
}

/// The bytes the allocator hands out for a request of `n` bytes: `n`
/// rounded up to 16 with an 8-byte header, at least 32 (glibc's malloc);
/// nothing for `n = 0`.
pub(crate) fn alloc_bytes(n: usize) -> usize {
    if n == 0 {
        0
    } else {
        (n + 8).div_ceil(16).max(2) * 16
    }
}

/// The bytes of a hash map from `K` to `V` able to hold `capacity` entries
/// without growing (as [`std::collections::HashMap::capacity`] reports it):
/// its power-of-two buckets at a load of at most 7/8, each with the entry
/// and one control byte.
pub(crate) fn table_bytes<K, V>(capacity: usize) -> usize {
    if capacity == 0 {
        return 0;
    }
    let buckets = (capacity.saturating_mul(8) / 7).next_power_of_two();
    buckets.saturating_mul(size_of::<(K, V)>() + 1) + 16
}

/// The bytes of the new allocation a hash map of `len` entries and
/// `capacity` makes when `more` entries are added: its table doubled, or
/// nothing when they fit.
pub(crate) fn table_growth<K, V>(len: usize, capacity: usize, more: usize) -> usize {
    if len + more <= capacity {
        0
    } else {
        table_bytes::<K, V>((capacity.max(4) * 2).max(len + more))
    }
}

/// The bytes of the new allocation a `Vec<T>` of `len` elements and
/// `capacity` makes when `more` elements are pushed: twice its capacity, or
/// nothing when they fit.
pub(crate) fn vec_growth<T>(len: usize, capacity: usize, more: usize) -> usize {
    if len + more <= capacity {
        0
    } else {
        vec_bytes::<T>((capacity.max(4) * 2).max(len + more))
    }
}

/// The bytes the allocations of a label own: its B-tree nodes (leaves of
/// up to 11 strings) and its strings.
pub(crate) fn label_bytes(label: &std::collections::BTreeSet<String>) -> usize {
    let nodes = label.len().div_ceil(11);
    nodes * alloc_bytes(8 + 11 * size_of::<String>() + 4)
        + label.iter().map(|s| alloc_bytes(s.len())).sum::<usize>()
}

/// The bytes of `graph`'s successor lists and initial vertices.
pub(crate) fn graph_bytes(graph: &Graph) -> usize {
    vec_bytes::<Vec<Arc>>(graph.succ.capacity())
        + graph
            .succ
            .iter()
            .map(|arcs| alloc_bytes(vec_bytes::<Arc>(arcs.capacity())))
            .sum::<usize>()
        + vec_bytes::<u32>(graph.initial.capacity())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_follow_the_containers() {
        assert_eq!(alloc_bytes(0), 0);
        assert_eq!(alloc_bytes(1), 32);
        assert_eq!(alloc_bytes(24), 32);
        assert_eq!(alloc_bytes(25), 48);
        assert_eq!(vec_bytes::<u64>(10), 80);
        let map: std::collections::HashMap<u64, u64> = (0..100).map(|i| (i, i)).collect();
        let estimate = table_bytes::<u64, u64>(map.capacity());
        assert!((100 * 17..=256 * 17 + 16).contains(&estimate), "{estimate}");
        assert_eq!(table_growth::<u64, u64>(3, 7, 4), 0);
        assert!(vec_growth::<u64>(8, 8, 1) >= 128);
    }
}
