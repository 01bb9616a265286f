//! Strong bisimulation on a [`Graph`] with labelled vertices and arcs, by
//! signature refinement: start from the partition by vertex label and split
//! blocks by the set of `(arc label, delay, marks, target block)` of their
//! members until no block splits. Bisimilar vertices have the same labelled,
//! timed, marked paths, so searches on the quotient find the same lassos
//! with the same costs and the same labels.

use mitl::graph::{Arc, Graph, StateMap};

/// An arc as the refinement sees it: `(arc label, delay, marks, target block)`.
type ArcKey = (u64, u64, u64, u32);

/// The coarsest bisimulation of `graph` restricted to the vertices `keep`
/// (arcs to other vertices are ignored), refining the partition by `label`,
/// with `arc_label(v, i)` the label of arc `i` of `v`.
///
/// Returns the block of each kept vertex (`u32::MAX` for the others) and
/// the number of blocks.
pub fn bisimulation(
    graph: &Graph,
    keep: &[bool],
    label: impl Fn(u32) -> u64,
    arc_label: impl Fn(u32, usize) -> u64,
) -> (Vec<u32>, usize) {
    let kept: Vec<u32> = (0..graph.num_vertices() as u32)
        .filter(|&v| keep[v as usize])
        .collect();
    let mut block = vec![u32::MAX; graph.num_vertices()];
    let mut ids: StateMap<(u64, Vec<ArcKey>), u32> = StateMap::default();
    for &v in &kept {
        let next = ids.len() as u32;
        block[v as usize] = *ids.entry((label(v), Vec::new())).or_insert(next);
    }
    let mut count = ids.len();
    loop {
        ids.clear();
        let mut refined = block.clone();
        for &v in &kept {
            let mut sig: Vec<ArcKey> = graph.succ[v as usize]
                .iter()
                .enumerate()
                .filter(|(_, a)| keep[a.to as usize])
                .map(|(i, a)| (arc_label(v, i), a.delay, a.marks, block[a.to as usize]))
                .collect();
            sig.sort_unstable();
            sig.dedup();
            let next = ids.len() as u32;
            refined[v as usize] = *ids
                .entry((u64::from(block[v as usize]), sig))
                .or_insert(next);
        }
        block = refined;
        if ids.len() == count {
            return (block, count);
        }
        count = ids.len();
    }
}

/// The quotient graph: one vertex per block, with the deduplicated arcs of
/// its first member (`representative[b]`), and the blocks of the kept
/// initial vertices as initial vertices. Returns the graph, the
/// representatives and, per quotient vertex, the index of each kept arc in
/// its representative's arcs.
pub fn quotient(
    graph: &Graph,
    keep: &[bool],
    (block, count): (&[u32], usize),
    arc_label: impl Fn(u32, usize) -> u64,
) -> (Graph, Vec<u32>, Vec<Vec<usize>>) {
    let mut representative: Vec<u32> = vec![u32::MAX; count];
    for v in 0..graph.num_vertices() {
        let b = block[v];
        if keep[v] && representative[b as usize] == u32::MAX {
            representative[b as usize] = v as u32;
        }
    }
    let mut out = Graph {
        succ: Vec::with_capacity(count),
        initial: Vec::new(),
    };
    let mut kept_arcs = Vec::with_capacity(count);
    for &rep in &representative {
        let mut seen: Vec<ArcKey> = Vec::new();
        let (mut arcs, mut indices) = (Vec::new(), Vec::new());
        for (i, a) in graph.succ[rep as usize].iter().enumerate() {
            if !keep[a.to as usize] {
                continue;
            }
            let key = (arc_label(rep, i), a.delay, a.marks, block[a.to as usize]);
            if !seen.contains(&key) {
                seen.push(key);
                arcs.push(Arc {
                    to: key.3,
                    delay: a.delay,
                    marks: a.marks,
                });
                indices.push(i);
            }
        }
        out.succ.push(arcs);
        kept_arcs.push(indices);
    }
    for &v in &graph.initial {
        let b = block[v as usize];
        if keep[v as usize] && !out.initial.contains(&b) {
            out.initial.push(b);
        }
    }
    (out, representative, kept_arcs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merges_states_with_equal_futures_only() {
        // 0 -> 1, 0 -> 2; 1 and 2 both loop with delay 1; 3 loops with delay 2.
        let arc = |to, delay| Arc {
            to,
            delay,
            marks: 0,
        };
        let g = Graph {
            succ: vec![
                vec![arc(1, 1), arc(2, 1), arc(3, 1)],
                vec![arc(1, 1)],
                vec![arc(2, 1)],
                vec![arc(3, 2)],
            ],
            initial: vec![0],
        };
        let keep = vec![true; 4];
        let (block, count) = bisimulation(&g, &keep, |_| 0, |_, _| 0);
        assert_eq!(count, 3);
        assert_eq!(block[1], block[2]);
        assert_ne!(block[1], block[3]);
        let (q, reps, _) = quotient(&g, &keep, (&block, count), |_, _| 0);
        assert_eq!(
            q.succ[block[0] as usize].len(),
            2,
            "the two arcs to bisimilar states merge"
        );
        assert_eq!(reps.len(), 3);
    }
}
