//! The optimal accepting lasso of a [`Graph`] under generalized Büchi
//! acceptance: a path from an initial vertex to an anchor `v` (the prefix),
//! then a cycle from `v` back to `v` whose arcs together meet every
//! acceptance set, minimising `prefix duration + β · cycle duration`.
//!
//! One best-first (Dijkstra) search over two kinds of search states finds
//! the exact optimum:
//!
//! * prefix states `u`, reached at cost `den·d` after `d` ticks;
//! * cycle states `(w, mask, anchor)`: the cycle left `anchor`, is now at `w`
//!   and has met the sets in `mask`; each cycle arc costs `num·delay`.
//!
//! From a prefix state in an accepting component, each arc inside that
//! component starts a cycle anchored there; a cycle state `(anchor, full,
//! anchor)` is a complete lasso. Costs are non-negative, so the first complete
//! lasso popped is optimal among all lassos (`β = num/den`). Cycles never
//! leave the anchor's strongly connected component, and a cycle is only
//! searched from its first vertex in the order of (distance from the initial
//! vertices, index): every closed walk has exactly one such vertex, and
//! entering the walk there is cheapest, so cycle states at earlier vertices
//! are pruned without losing the optimum. The search is A*: a cycle state's
//! priority adds a consistent lower bound on the rest of its cycle, from two
//! distances per acceptance set inside the components (`CycleBounds`): to
//! an arc of each set it still misses and from there back to the anchor, and
//! back to the anchor at all by the triangle inequality. The bound depends
//! on the anchor, so an anchor whose cheapest conceivable lasso costs more
//! than the optimum starts no cycle, and a cycle that strays from its way
//! back is not expanded: on one cycle of `n` vertices (a ring) the bound is
//! exact and the search expands `O(n)` states.
//!
//! # Work
//! The work is proportional to the search states cheaper than the optimum
//! (by cost plus bound), `O(A log V)` beyond them. No bound makes this
//! linear in every graph: with every arc in the set and the initial vertex
//! joined to all others by arcs of duration 0, the optimum is a
//! minimum-weight cycle, for which no algorithm near-linear in the arcs is
//! known (in weighted directed graphs it is as hard as all-pairs shortest
//! paths); the search can then expand up to one cycle search per anchor.
//!
//! The prefix states need no search of their own: their costs are `den`
//! times the shortest durations from the initial vertices, which the order
//! above needs anyway. One Dijkstra pass (`shortest_paths`) gives them, with
//! the arc that first reached each vertex and the order in which they
//! settle; the search then merges that order with its heap of cycle states
//! by the heap's own order (priority, cost, state), so it expands exactly
//! the states, in exactly the order, of one search over both kinds, and
//! returns the same lasso, ties included (a unit test compares it with that
//! search on random graphs with ties and zero durations). Only cycle states
//! are stored in hash tables and pass through the heap.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use mitl::graph::{accepting_components, tarjan, Arc, Graph, StateMap};

use crate::budget::{
    graph_bytes, table_bytes, table_growth, vec_bytes, vec_growth, Budget, Exceeded,
};

/// The weight β of the cycle, as a ratio `num/den` with `num, den > 0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cost {
    /// Numerator of β.
    pub num: u64,
    /// Denominator of β.
    pub den: u64,
}

impl Cost {
    /// β = 1: the lasso's prefix plus one pass of its cycle.
    pub const MAKESPAN: Cost = Cost { num: 1, den: 1 };

    /// The scaled cost `den·prefix + num·cycle` of a lasso.
    pub fn of(&self, prefix: u64, cycle: u64) -> u128 {
        u128::from(self.den) * u128::from(prefix) + u128::from(self.num) * u128::from(cycle)
    }
}

/// An accepting lasso: the arcs taken, as `(vertex, index into succ[vertex])`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Lasso {
    /// The prefix, from an initial vertex to (not including) the anchor.
    pub prefix: Vec<(u32, usize)>,
    /// The cycle, from the anchor back to it; never empty.
    pub cycle: Vec<(u32, usize)>,
    /// The anchor vertex (where the cycle starts and ends).
    pub anchor: u32,
    /// The duration of the prefix, in ticks.
    pub prefix_ticks: u64,
    /// The duration of one pass of the cycle, in ticks.
    pub cycle_ticks: u64,
}

/// Where the search ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Search {
    /// The optimal lasso, with the number of search states expanded.
    Found(Lasso, usize),
    /// No accepting lasso exists.
    Empty,
    /// The search would have stored more search states, or more bytes,
    /// than its budget allows.
    Exhausted(Exceeded),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
enum Node {
    Prefix(u32),
    Cycle { at: u32, mask: u64, anchor: u32 },
}

/// A cycle search state's key: `(at, mask, anchor)`.
type CycleKey = (u32, u64, u32);

/// The cycle search states stored, with their best cost and the move that
/// reached them, in one hash table (few of the `|V|² · 2^k` are met; the
/// prefix states are [`ShortestPaths`]).
#[derive(Default)]
struct CycleTable(StateMap<CycleKey, (u128, (Node, usize))>);

impl CycleTable {
    /// The cycle states stored.
    fn len(&self) -> usize {
        self.0.len()
    }

    /// The best cost found for the cycle state `node` and the state and arc
    /// it was reached from, if it was reached.
    fn get(&self, node: Node) -> Option<(u128, (Node, usize))> {
        match node {
            Node::Prefix(_) => None,
            Node::Cycle { at, mask, anchor } => self.0.get(&(at, mask, anchor)).copied(),
        }
    }

    /// The best cost found for the cycle state `node`, if it was reached.
    fn cost(&self, node: Node) -> Option<u128> {
        self.get(node).map(|(cost, _)| cost)
    }

    /// Records the cycle state `node` reached at `cost` by `parent` (its
    /// state and arc).
    fn insert(&mut self, node: Node, cost: u128, parent: (Node, usize)) {
        if let Node::Cycle { at, mask, anchor } = node {
            self.0.insert((at, mask, anchor), (cost, parent));
        }
    }

    /// The state and arc the cycle state `node` was reached from.
    fn parent(&self, node: Node) -> Option<(Node, usize)> {
        self.get(node).map(|(_, parent)| parent)
    }

    /// The bytes of its table.
    fn bytes(&self) -> usize {
        table_bytes::<CycleKey, (u128, (Node, usize))>(self.0.capacity())
    }

    /// The growth of its table when `more` states are added.
    fn growth(&self, more: usize) -> usize {
        table_growth::<CycleKey, (u128, (Node, usize))>(self.0.len(), self.0.capacity(), more)
    }
}

/// The optimal accepting lasso of `graph` whose cycle meets every set of
/// `full`, for the cycle weight `beta`, storing at most `budget.max_states`
/// search states and at most `budget.max_bytes` bytes with the graph it
/// searches (checked before each expansion, see [`crate::budget`]).
///
/// # Complexity
/// `O(A log V)` for the `A` arcs (Tarjan's components, the shortest
/// durations and `2k` passes for the bounds of `k` acceptance sets), plus
/// `O(k · C log C)` for the `C` cycle states whose cost plus bound is below
/// the optimum (and their arcs); at most `|V|² · 2^k` of those (see the
/// module docs), `O(V)` on a ring and far fewer than `|V|²` in the
/// benchmarks. The state limit counts the prefix states settled and the
/// cycle states stored.
pub fn optimal_lasso(graph: &Graph, full: u64, beta: Cost, budget: Budget) -> Search {
    let comp = tarjan(graph);
    let accepting = accepting_components(graph, &comp, full);
    if !accepting.iter().any(|&a| a) {
        return Search::Empty;
    }
    let prefix = shortest_paths(graph);
    let bounds = CycleBounds::new(graph, &comp, &prefix.dist, full);
    // The graph and the tables above, held throughout the search.
    let fixed = graph_bytes(graph)
        + vec_bytes::<usize>(comp.len())
        + bounds.bytes()
        + prefix.bytes()
        + vec_bytes::<bool>(accepting.len());
    let mut cycles = CycleTable::default();
    let mut heap: BinaryHeap<Reverse<(u128, u128, Node)>> = BinaryHeap::new();
    // Prefix states are settled in the order of `prefix.settled`, merged
    // with the heap of cycle states by the heap's own order (a prefix
    // state's priority is its cost): the order of one search over both.
    let mut settled = 0;
    let mut expanded = 0;
    loop {
        let next_prefix = prefix.settled.get(settled).map(|&v| {
            let c = u128::from(beta.den) * prefix.dist[v as usize];
            (c, c, Node::Prefix(v))
        });
        let (cost, node) = match (next_prefix, heap.peek()) {
            (Some(p), top) if top.is_none_or(|Reverse(t)| p <= *t) => {
                settled += 1;
                (p.1, p.2)
            }
            (_, Some(_)) => {
                let Some(Reverse((_, cost, node))) = heap.pop() else {
                    unreachable!("the heap has a top")
                };
                if cycles.cost(node).is_some_and(|c| c < cost) {
                    continue;
                }
                (cost, node)
            }
            (_, None) => break,
        };
        expanded += 1;
        if let Node::Cycle { at, mask, anchor } = node {
            if at == anchor && mask & full == full {
                return Search::Found(rebuild(graph, &prefix, &cycles, node), expanded);
            }
        }
        cycle_moves(
            graph,
            (&comp, &accepting, &prefix.dist),
            node,
            beta,
            |next, arc, step| {
                let c = cost + step;
                let Node::Cycle { at, mask, anchor } = next else {
                    return;
                };
                if cycles.cost(next).is_none_or(|old| c < old) {
                    if let Some(h) = bounds.remaining(at, mask, anchor).map(|d| beta.of(0, d)) {
                        cycles.insert(next, c, (node, arc));
                        heap.push(Reverse((c + h, c, next)));
                    }
                }
            },
        );
        let stored = settled + cycles.len();
        if stored > budget.max_states {
            return Search::Exhausted(Exceeded::States(budget.max_states));
        }
        // The next expansion adds at most one entry per arc.
        let more = graph.succ[node_vertex(node) as usize].len().max(1) * 2;
        let held =
            fixed + cycles.bytes() + vec_bytes::<Reverse<(u128, u128, Node)>>(heap.capacity());
        let growth = cycles.growth(more)
            + vec_growth::<Reverse<(u128, u128, Node)>>(heap.len(), heap.capacity(), more);
        if held + growth > budget.max_bytes {
            return Search::Exhausted(Exceeded::Bytes {
                limit: budget.max_bytes,
                states: stored,
            });
        }
    }
    Search::Empty
}

/// The graph vertex of a search state.
fn node_vertex(node: Node) -> u32 {
    match node {
        Node::Prefix(u) => u,
        Node::Cycle { at, .. } => at,
    }
}

/// Rotates the cycle back over the prefix steps it repeats and cuts it to its
/// shortest period, so that a lasso is reported in its shortest form.
pub(crate) fn normalise_lasso<T: PartialEq>(prefix: &mut Vec<T>, cycle: &mut Vec<T>) {
    while !prefix.is_empty() && prefix.last() == cycle.last() {
        prefix.pop();
        cycle.rotate_right(1);
    }
    let period = (1..=cycle.len())
        .find(|&p| {
            cycle.len().is_multiple_of(p) && (p..cycle.len()).all(|i| cycle[i] == cycle[i - p])
        })
        .unwrap_or(cycle.len());
    cycle.truncate(period);
}

/// Calls `visit(next node, arc index, added cost)` for each move from `node`
/// to a cycle state: the cycles a prefix state starts, or the next step of
/// a cycle (the moves between prefix states are [`shortest_paths`]).
fn cycle_moves(
    graph: &Graph,
    (comp, accepting, order): (&[usize], &[bool], &[u128]),
    node: Node,
    beta: Cost,
    mut visit: impl FnMut(Node, usize, u128),
) {
    let from = node_vertex(node);
    let here = comp[from as usize];
    if !accepting[here] {
        return;
    }
    let after = |w: u32, anchor: u32| (order[w as usize], w) >= (order[anchor as usize], anchor);
    let (mask, anchor) = match node {
        Node::Prefix(u) => (0, u),
        Node::Cycle { mask, anchor, .. } => (mask, anchor),
    };
    for (i, arc) in graph.succ[from as usize].iter().enumerate() {
        if comp[arc.to as usize] == here && after(arc.to, anchor) {
            let next = Node::Cycle {
                at: arc.to,
                mask: mask | arc.marks,
                anchor,
            };
            visit(next, i, beta.of(0, arc.delay));
        }
    }
}

/// The distances of one acceptance set along the arcs inside components
/// (the only arcs a cycle takes), `u64::MAX` where none.
struct SetDistances {
    /// The set's bit.
    set: u64,
    /// From each vertex to the end of an arc of the set in its component.
    to: Vec<u64>,
    /// From the end of an arc of the set in its component to each vertex.
    from: Vec<u64>,
}

/// Lower bounds on the rest of a cycle, from the distances of each
/// acceptance set of `full` (two Dijkstra passes per set, `O(A log V)`).
/// With them, which anchors a cycle can return to at all: those entered by
/// an arc from a vertex after them in the search's order, in their own
/// component (a cycle from an anchor visits only vertices after it, see the
/// module docs, so its last arc is one of those). On a ring only the vertex
/// entered first qualifies: the others are entered from their predecessor.
struct CycleBounds {
    sets: Vec<SetDistances>,
    closable: Vec<bool>,
}

impl CycleBounds {
    /// The bounds of `graph` with components `comp`, the search's order
    /// given by the shortest durations `order`, for the sets of `full`.
    fn new(graph: &Graph, comp: &[usize], order: &[u128], full: u64) -> CycleBounds {
        let mut closable = vec![false; graph.num_vertices()];
        for (arcs, w) in graph.succ.iter().zip(0u32..) {
            for a in arcs
                .iter()
                .filter(|a| comp[a.to as usize] == comp[w as usize])
            {
                let to = a.to as usize;
                closable[to] |= (order[w as usize], w) >= (order[to], a.to);
            }
        }
        let inside = |v: u32, a: &Arc| comp[a.to as usize] == comp[v as usize];
        let pred = predecessors(graph, comp);
        let sets = (0..64)
            .map(|k| 1u64 << k)
            .filter(|set| full & set != 0)
            .map(|set| {
                let meets = |v: u32, a: &Arc| a.marks & set != 0 && inside(v, a);
                let tails = graph.succ.iter().zip(0..).filter_map(|(arcs, v)| {
                    let d = arcs.iter().filter(|a| meets(v, a)).map(|a| a.delay).min()?;
                    Some((v, d))
                });
                let to = nearest(graph.num_vertices(), tails, |v| pred.of(v).iter().copied());
                let heads = graph.succ.iter().zip(0..).flat_map(|(arcs, v)| {
                    arcs.iter().filter(move |a| meets(v, a)).map(|a| (a.to, 0))
                });
                let from = nearest(graph.num_vertices(), heads, |v| {
                    graph.succ[v as usize]
                        .iter()
                        .filter(move |a| inside(v, a))
                        .map(|a| (a.to, a.delay))
                });
                SetDistances { set, to, from }
            })
            .collect();
        CycleBounds { sets, closable }
    }

    /// A lower bound on the ticks that complete the cycle state `(at, mask,
    /// anchor)` (`None`: no completion, or an anchor no cycle returns to),
    /// the largest of, per set: through
    /// an arc of the set still missing, then back to the anchor (`to[at] +
    /// from[anchor]`), and back to the anchor at all, by the triangle
    /// inequality (`from[anchor] − from[at]`, `to[at] − to[anchor]`).
    /// Consistent (each arc lowers it by at most its duration: meeting a set
    /// trades `to[at] ≤ delay` for `from[anchor] − from[head] = from[anchor]`),
    /// so the search stays exact as an A* search.
    fn remaining(&self, at: u32, mask: u64, anchor: u32) -> Option<u64> {
        let (at, anchor) = (at as usize, anchor as usize);
        if !self.closable[anchor] {
            return None;
        }
        self.sets.iter().try_fold(0u64, |bound, s| {
            let back = (s.from[anchor].saturating_sub(s.from[at]))
                .max(s.to[at].saturating_sub(s.to[anchor]));
            let through = if mask & s.set == 0 {
                if s.to[at] == u64::MAX || s.from[anchor] == u64::MAX {
                    return None;
                }
                s.to[at].saturating_add(s.from[anchor])
            } else {
                0
            };
            Some(bound.max(back).max(through))
        })
    }

    /// The bytes of its arrays.
    fn bytes(&self) -> usize {
        let sets = self.sets.iter();
        sets.map(|s| vec_bytes::<u64>(s.to.capacity()) + vec_bytes::<u64>(s.from.capacity()))
            .sum::<usize>()
            + vec_bytes::<bool>(self.closable.capacity())
    }
}

/// The shortest durations from the `sources` (vertex, starting duration)
/// over the arcs `next(v)` yields as (vertex, duration): Dijkstra's
/// algorithm, `u64::MAX` where unreachable.
fn nearest<I: IntoIterator<Item = (u32, u64)>>(
    n: usize,
    sources: impl Iterator<Item = (u32, u64)>,
    next: impl Fn(u32) -> I,
) -> Vec<u64> {
    let mut dist = vec![u64::MAX; n];
    let mut heap = BinaryHeap::new();
    for (v, d) in sources {
        if d < dist[v as usize] {
            dist[v as usize] = d;
            heap.push(Reverse((d, v)));
        }
    }
    while let Some(Reverse((d, v))) = heap.pop() {
        if d > dist[v as usize] {
            continue;
        }
        for (u, delay) in next(v) {
            let nd = d.saturating_add(delay);
            if nd < dist[u as usize] {
                dist[u as usize] = nd;
                heap.push(Reverse((nd, u)));
            }
        }
    }
    dist
}

/// The arcs into each vertex from its own component, `(source, delay)`, in
/// one array: those into `v` are `arcs[start[v]..start[v + 1]]`.
struct Predecessors {
    start: Vec<usize>,
    arcs: Vec<(u32, u64)>,
}

impl Predecessors {
    fn of(&self, v: u32) -> &[(u32, u64)] {
        &self.arcs[self.start[v as usize]..self.start[v as usize + 1]]
    }
}

/// The reverse of the arcs inside `graph`'s components `comp`, by counting
/// sort on the arcs' targets.
fn predecessors(graph: &Graph, comp: &[usize]) -> Predecessors {
    let n = graph.num_vertices();
    let inside = |v: usize, a: &Arc| comp[a.to as usize] == comp[v];
    let mut start = vec![0usize; n + 1];
    for (v, out) in graph.succ.iter().enumerate() {
        for a in out.iter().filter(|a| inside(v, a)) {
            start[a.to as usize + 1] += 1;
        }
    }
    for v in 0..n {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut arcs = vec![(0u32, 0u64); start[n]];
    for (v, out) in graph.succ.iter().enumerate() {
        for a in out.iter().filter(|a| inside(v, a)) {
            arcs[fill[a.to as usize]] = (v as u32, a.delay);
            fill[a.to as usize] += 1;
        }
    }
    Predecessors { start, arcs }
}

/// The prefix half of the search: Dijkstra's algorithm from the initial
/// vertices, with the durations exact (`u128`).
struct ShortestPaths {
    /// The shortest duration to each vertex (`u128::MAX`: unreachable).
    dist: Vec<u128>,
    /// The vertex and arc that first reached each vertex at that duration
    /// (`u32::MAX`: none, an initial or unreachable vertex).
    parent: Vec<(u32, u32)>,
    /// The reachable vertices in the order settled: by (duration, index),
    /// as a search over prefix states pops them.
    settled: Vec<u32>,
}

impl ShortestPaths {
    /// The bytes of its arrays.
    fn bytes(&self) -> usize {
        vec_bytes::<u128>(self.dist.capacity())
            + vec_bytes::<(u32, u32)>(self.parent.capacity())
            + vec_bytes::<u32>(self.settled.capacity())
    }
}

/// The shortest durations from the initial vertices (see [`ShortestPaths`]).
/// `O(A log V)` for `A` arcs.
fn shortest_paths(graph: &Graph) -> ShortestPaths {
    let n = graph.num_vertices();
    let mut dist = vec![u128::MAX; n];
    let mut parent = vec![(u32::MAX, u32::MAX); n];
    let mut done = vec![false; n];
    let mut settled = Vec::with_capacity(n);
    let mut heap = BinaryHeap::new();
    for &v in &graph.initial {
        if dist[v as usize] == u128::MAX {
            dist[v as usize] = 0;
            heap.push(Reverse((0u128, v)));
        }
    }
    while let Some(Reverse((d, v))) = heap.pop() {
        if std::mem::replace(&mut done[v as usize], true) {
            continue;
        }
        settled.push(v);
        for (i, a) in graph.succ[v as usize].iter().enumerate() {
            let nd = d + u128::from(a.delay);
            if nd < dist[a.to as usize] {
                dist[a.to as usize] = nd;
                parent[a.to as usize] = (v, i as u32);
                heap.push(Reverse((nd, a.to)));
            }
        }
    }
    ShortestPaths {
        dist,
        parent,
        settled,
    }
}

/// The lasso ending at the complete cycle node `goal`: the arcs between
/// prefix nodes form the prefix, the rest (from the arc that starts the
/// cycle) the cycle.
fn rebuild(graph: &Graph, prefix: &ShortestPaths, cycles: &CycleTable, goal: Node) -> Lasso {
    let parent = |node: Node| match node {
        Node::Prefix(v) => {
            let (p, arc) = prefix.parent[v as usize];
            (p != u32::MAX).then_some((Node::Prefix(p), arc as usize))
        }
        Node::Cycle { .. } => cycles.parent(node),
    };
    let mut steps = Vec::new();
    let mut node = goal;
    while let Some((p, arc)) = parent(node) {
        steps.push((p, node, arc));
        node = p;
    }
    steps.reverse();
    let (mut prefix, mut cycle) = (Vec::new(), Vec::new());
    for (from, to, arc) in steps {
        match (from, to) {
            (Node::Prefix(u), Node::Prefix(_)) => prefix.push((u, arc)),
            (Node::Prefix(u), _) | (Node::Cycle { at: u, .. }, _) => cycle.push((u, arc)),
        }
    }
    let ticks = |path: &[(u32, usize)]| -> u64 {
        path.iter()
            .map(|&(v, a)| graph.succ[v as usize][a].delay)
            .sum()
    };
    let anchor = match goal {
        Node::Cycle { anchor, .. } | Node::Prefix(anchor) => anchor,
    };
    Lasso {
        prefix_ticks: ticks(&prefix),
        cycle_ticks: ticks(&cycle),
        prefix,
        cycle,
        anchor,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mitl::graph::Arc;

    /// A budget of `max_states` search states (and the default bytes).
    fn states(max_states: usize) -> Budget {
        Budget {
            max_states,
            ..Budget::default()
        }
    }

    fn graph(n: usize, arcs: &[(u32, u32, u64, u64)]) -> Graph {
        let mut g = Graph {
            succ: vec![Vec::new(); n],
            initial: vec![0],
        };
        for &(a, to, delay, marks) in arcs {
            g.succ[a as usize].push(Arc { to, delay, marks });
        }
        g
    }

    /// Every lasso of at most `len` arcs, by brute force: the independent reference.
    fn brute_force(g: &Graph, full: u64, beta: Cost, len: usize) -> Option<u128> {
        let mut best: Option<u128> = None;
        let mut stack: Vec<Vec<(u32, usize)>> = vec![vec![]];
        while let Some(path) = stack.pop() {
            let at = path
                .last()
                .map_or(g.initial[0], |&(v, a)| g.succ[v as usize][a].to);
            for split in 0..path.len() {
                let (pre, cyc) = path.split_at(split);
                let closes =
                    g.succ[cyc[cyc.len() - 1].0 as usize][cyc[cyc.len() - 1].1].to == cyc[0].0;
                let mask = cyc
                    .iter()
                    .fold(0, |m, &(v, a)| m | g.succ[v as usize][a].marks);
                if closes && mask & full == full {
                    let t = |p: &[(u32, usize)]| {
                        p.iter().map(|&(v, a)| g.succ[v as usize][a].delay).sum()
                    };
                    let c = beta.of(t(pre), t(cyc));
                    best = Some(best.map_or(c, |b: u128| b.min(c)));
                }
            }
            if path.len() < len {
                for a in 0..g.succ[at as usize].len() {
                    let mut p = path.clone();
                    p.push((at, a));
                    stack.push(p);
                }
            }
        }
        best
    }

    fn found(s: Search) -> Lasso {
        match s {
            Search::Found(l, _) => l,
            other => panic!("expected a lasso, got {other:?}"),
        }
    }

    #[test]
    fn prefers_a_short_cycle_far_away_only_when_beta_makes_it_worth() {
        // 0 -1-> 1 with a self-loop of 10 meeting set 0; 0 -5-> 2 with a loop 2 -1-> 2 meeting it.
        let g = graph(
            3,
            &[(0, 1, 1, 0), (1, 1, 10, 1), (0, 2, 5, 0), (2, 2, 1, 1)],
        );
        let l = found(optimal_lasso(&g, 1, Cost::MAKESPAN, states(1000)));
        assert_eq!((l.prefix_ticks, l.cycle_ticks, l.anchor), (5, 1, 2));
        let l = found(optimal_lasso(&g, 1, Cost { num: 1, den: 10 }, states(1000)));
        assert_eq!((l.prefix_ticks, l.cycle_ticks, l.anchor), (1, 10, 1));
    }

    #[test]
    fn a_cycle_must_meet_every_set_and_stay_in_its_component() {
        // Sets 0 and 1 on two loops through 1; leaving to 3 never comes back.
        let g = graph(
            4,
            &[
                (0, 1, 1, 0),
                (1, 2, 1, 1),
                (2, 1, 1, 0),
                (1, 1, 3, 2),
                (1, 3, 1, 3),
                (3, 3, 1, 0),
            ],
        );
        let l = found(optimal_lasso(&g, 0b11, Cost::MAKESPAN, states(1000)));
        assert_eq!((l.prefix_ticks, l.cycle_ticks), (1, 5));
        assert_eq!(l.cycle.first().map(|c| c.0), Some(1));
        assert_eq!(
            optimal_lasso(&g, 0b100, Cost::MAKESPAN, states(1000)),
            Search::Empty
        );
    }

    #[test]
    fn matches_brute_force_on_random_graphs() {
        let mut seed = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = |m: u64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % m
        };
        for _ in 0..300 {
            let n = 1 + next(5) as usize;
            let arcs: Vec<(u32, u32, u64, u64)> = (0..next(7))
                .map(|_| {
                    (
                        next(n as u64) as u32,
                        next(n as u64) as u32,
                        1 + next(4),
                        next(4),
                    )
                })
                .collect();
            let g = graph(n, &arcs);
            let beta = Cost {
                num: 1 + next(3),
                den: 1 + next(3),
            };
            let reference = brute_force(&g, 0b11, beta, 5);
            match optimal_lasso(&g, 0b11, beta, states(100_000)) {
                Search::Found(l, _) => {
                    let cost = beta.of(l.prefix_ticks, l.cycle_ticks);
                    if let Some(r) = reference {
                        assert!(cost <= r, "{arcs:?}: search {cost}, brute force {r}");
                    }
                    if l.prefix.len() + l.cycle.len() <= 5 {
                        assert_eq!(reference, Some(cost), "{arcs:?}");
                    }
                    check_lasso(&g, &l, 0b11);
                }
                Search::Empty => assert_eq!(reference, None, "{arcs:?}"),
                Search::Exhausted(_) => panic!("tiny graph exhausted the search"),
            }
        }
    }

    /// A lasso's arcs, the states expanded and the lasso's cost.
    type Found = (Vec<(u32, usize)>, usize, u128);

    /// The search as one best-first search over prefix and cycle states in
    /// a single heap, every state in a hash map (the version before the
    /// prefix states were settled by [`shortest_paths`]), with the bound
    /// `remaining(at, mask, anchor)` on the rest of a cycle: with
    /// [`CycleBounds::remaining`], the reference for the very lasso chosen,
    /// ties included; with none (`Some(0)`), the search before A*, the
    /// reference for the optimum. Returns the lasso's arcs, the states
    /// expanded and the lasso's cost.
    fn one_heap_search(
        g: &Graph,
        full: u64,
        beta: Cost,
        remaining: impl Fn(u32, u64, u32) -> Option<u64>,
    ) -> Option<Found> {
        use std::collections::HashMap;
        let comp = tarjan(g);
        let accepting = accepting_components(g, &comp, full);
        let mut order = vec![u64::MAX; g.num_vertices()];
        let mut queue = BinaryHeap::new();
        for &v in &g.initial {
            order[v as usize] = 0;
            queue.push(Reverse((0u64, v)));
        }
        while let Some(Reverse((d, v))) = queue.pop() {
            if d <= order[v as usize] {
                for a in &g.succ[v as usize] {
                    if d + a.delay < order[a.to as usize] {
                        order[a.to as usize] = d + a.delay;
                        queue.push(Reverse((d + a.delay, a.to)));
                    }
                }
            }
        }
        let estimate = |node: Node| match node {
            Node::Prefix(_) => Some(0),
            Node::Cycle { at, mask, anchor } => remaining(at, mask, anchor).map(|d| beta.of(0, d)),
        };
        let after = |w: u32, a: u32| (order[w as usize], w) >= (order[a as usize], a);
        let mut best: HashMap<Node, u128> = HashMap::new();
        let mut parent: HashMap<Node, (Node, usize)> = HashMap::new();
        let mut heap = BinaryHeap::new();
        for &v in &g.initial {
            if best.insert(Node::Prefix(v), 0).is_none() {
                heap.push(Reverse((0u128, 0u128, Node::Prefix(v))));
            }
        }
        let mut expanded = 0;
        while let Some(Reverse((_, cost, node))) = heap.pop() {
            if best.get(&node).is_some_and(|&c| c < cost) {
                continue;
            }
            expanded += 1;
            if let Node::Cycle { at, mask, anchor } = node {
                if at == anchor && mask & full == full {
                    let mut arcs = Vec::new();
                    let mut n = node;
                    while let Some(&(p, arc)) = parent.get(&n) {
                        arcs.push((node_vertex(p), arc));
                        n = p;
                    }
                    arcs.reverse();
                    return Some((arcs, expanded, cost));
                }
            }
            let from = node_vertex(node);
            let here = comp[from as usize];
            for (i, arc) in g.succ[from as usize].iter().enumerate() {
                let inside = comp[arc.to as usize] == here;
                let mut next = Vec::new();
                match node {
                    Node::Prefix(u) => {
                        next.push((Node::Prefix(arc.to), beta.of(arc.delay, 0)));
                        if inside && accepting[here] && after(arc.to, u) {
                            let at = arc.to;
                            let start = Node::Cycle {
                                at,
                                mask: arc.marks,
                                anchor: u,
                            };
                            next.push((start, beta.of(0, arc.delay)));
                        }
                    }
                    Node::Cycle { mask, anchor, .. } if inside && after(arc.to, anchor) => {
                        let mask = mask | arc.marks;
                        next.push((
                            Node::Cycle {
                                at: arc.to,
                                mask,
                                anchor,
                            },
                            beta.of(0, arc.delay),
                        ));
                    }
                    Node::Cycle { .. } => {}
                }
                for (n, step) in next {
                    let c = cost + step;
                    if best.get(&n).is_none_or(|&old| c < old) {
                        if let Some(h) = estimate(n) {
                            best.insert(n, c);
                            parent.insert(n, (node, i));
                            heap.push(Reverse((c + h, c, n)));
                        }
                    }
                }
            }
        }
        None
    }

    /// Random graphs of up to `max_n` vertices with few distinct delays (0
    /// included) and marks of 2 sets: many ties.
    fn random_graph(next: &mut impl FnMut(u64) -> u64, max_n: u64) -> (Graph, Cost) {
        let n = 1 + next(max_n) as usize;
        let arcs: Vec<(u32, u32, u64, u64)> = (0..next(4 * n as u64 + 1))
            .map(|_| {
                let (a, b) = (next(n as u64) as u32, next(n as u64) as u32);
                (a, b, next(3), next(4))
            })
            .collect();
        let mut g = graph(n, &arcs);
        g.initial = (0..1 + next(2)).map(|_| next(n as u64) as u32).collect();
        let beta = Cost {
            num: 1 + next(3),
            den: 1 + next(3),
        };
        (g, beta)
    }

    #[test]
    fn chooses_the_lasso_of_one_heap_search_ties_included() {
        let mut seed = 0x0DDB_1A5E_5BAD_5EEDu64;
        let mut next = |m: u64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % m
        };
        let mut found = 0;
        for round in 0..600 {
            let (g, beta) = random_graph(&mut next, if round < 400 { 12 } else { 40 });
            let bounds = CycleBounds::new(&g, &tarjan(&g), &shortest_paths(&g).dist, 0b11);
            let reference = one_heap_search(&g, 0b11, beta, |w, m, a| bounds.remaining(w, m, a));
            let plain = one_heap_search(&g, 0b11, beta, |_, _, _| Some(0));
            match optimal_lasso(&g, 0b11, beta, states(100_000)) {
                Search::Found(l, expanded) => {
                    let path: Vec<(u32, usize)> =
                        l.prefix.iter().chain(&l.cycle).copied().collect();
                    let cost = beta.of(l.prefix_ticks, l.cycle_ticks);
                    assert_eq!(reference, Some((path, expanded, cost)), "{g:?}");
                    assert_eq!(plain.map(|p| p.2), Some(cost), "{g:?}");
                    check_lasso(&g, &l, 0b11);
                    found += 1;
                }
                Search::Empty => assert_eq!((reference, plain), (None, None), "{g:?}"),
                Search::Exhausted(_) => panic!("tiny graph exhausted the search"),
            }
        }
        assert!(found > 100, "only {found} graphs with a lasso");
    }

    /// The lasso is a real path: it starts initially, its arcs chain, the cycle closes and meets every set.
    fn check_lasso(g: &Graph, l: &Lasso, full: u64) {
        let path: Vec<(u32, usize)> = l.prefix.iter().chain(&l.cycle).copied().collect();
        assert!(g.initial.contains(&path[0].0));
        for w in path.windows(2) {
            assert_eq!(g.succ[w[0].0 as usize][w[0].1].to, w[1].0);
        }
        let last = l.cycle[l.cycle.len() - 1];
        assert_eq!(g.succ[last.0 as usize][last.1].to, l.anchor);
        assert_eq!(l.cycle[0].0, l.anchor);
        let mask = l
            .cycle
            .iter()
            .fold(0, |m, &(v, a)| m | g.succ[v as usize][a].marks);
        assert_eq!(mask & full, full);
    }
}
