//! The local Büchi WTS `T_i ⊗ A_i` of one agent (Def. 5.4), explored from
//! its initial states, for any [`LabelledSystem`] `T_i` (a [`Wts`], or a
//! system a client explores on the fly).
//!
//! A state `(π, s, ν)` is the agent arriving in state `π` with its TBA in
//! location `s` and clock ticks `ν`, before reading the letter `L(π)`. A
//! transition reads `L(π)` by an enabled edge of `A_i` (guard and source
//! invariant on `ν`, target invariant after the resets), then takes a
//! transition `π → π'` of `T_i`: every clock not reset advances by its
//! duration, capped at `c_max + 1` ticks, above every constant, so strict
//! and non-strict guards stay distinguishable (the "∞" of Def. 5.4). Clocks
//! that no continuation of the target location tests are set to 0 (they
//! cannot influence acceptance). The transition carries the acceptance
//! marks of the TBA edge (generalized Büchi on edges, Def. 5.5).
//!
//! Reading the letter of the state being left (rather than of the state
//! entered, as Def. 5.5 words it) makes the first letter `L(π_init)` at time
//! 0 part of the word, as Def. 2.13 asks.

use std::collections::BTreeSet;

use mitl::graph::{can_reach_accepting, Arc, Graph, StateMap};
use mitl::tba::automaton::{LocId, Tba};
use mitl::tba::ticked::{atom_mask, full_mask, Ticked};
use mitl::wts::{StateId, Wts};

use crate::budget::{
    alloc_bytes, label_bytes, table_bytes, table_growth, vec_bytes, vec_growth, Budget, Exceeded,
};
use crate::scale::{ticks, TickScale};
use crate::state_index::StateIndex;
use crate::system::LabelledSystem;

/// The reachable product of a labelled system with a TBA (Def. 5.4), with
/// the origin of every state and transition.
pub(crate) struct Explored<S> {
    /// States and transitions, with durations in ticks and acceptance marks.
    pub graph: Graph,
    /// The system's states met, by index.
    pub states: Vec<S>,
    /// Their labels, parallel to `states`.
    pub labels: Vec<BTreeSet<String>>,
    /// The system state index and TBA location of each product state.
    pub origin: Vec<(u32, LocId)>,
    /// Per product transition, in the order of `graph.succ` flattened
    /// (state by state, arc by arc): the index of the system's successor
    /// (in the order of [`LabelledSystem::successors`]) and of the TBA edge.
    pub moves: Vec<(u32, u32)>,
}

impl<S> Explored<S> {
    /// The index in `states` of product state `v`'s system state.
    pub fn system_state(&self, v: u32) -> usize {
        self.origin[v as usize].0 as usize
    }
}

/// The system's states met so far, each expanded at most once: its label,
/// its letter as a mask of the TBA's atoms, its successors by index.
struct Systems<S> {
    ids: StateMap<S, u32>,
    states: Vec<S>,
    labels: Vec<BTreeSet<String>>,
    letters: Vec<u64>,
    successors: Vec<Option<Vec<(u32, u64)>>>,
    /// The bytes of the allocations the labels and successor lists own.
    heap: usize,
}

impl<S: Clone + Eq + std::hash::Hash> Systems<S> {
    fn new() -> Systems<S> {
        Systems {
            ids: StateMap::default(),
            states: Vec::new(),
            labels: Vec::new(),
            letters: Vec::new(),
            successors: Vec::new(),
            heap: 0,
        }
    }

    /// The bytes stored, with the growth of the table when `more` states are added.
    fn bytes(&self, more: usize) -> usize {
        table_bytes::<S, u32>(self.ids.capacity())
            + table_growth::<S, u32>(self.ids.len(), self.ids.capacity(), more)
            + vec_bytes::<S>(self.states.capacity())
            + vec_bytes::<BTreeSet<String>>(self.labels.capacity())
            + vec_bytes::<u64>(self.letters.capacity())
            + vec_bytes::<Option<Vec<(u32, u64)>>>(self.successors.capacity())
            + self.heap
    }

    /// The index of `state`, labelling it when it is new.
    fn intern<Y: LabelledSystem<State = S>>(&mut self, system: &mut Y, tba: &Tba, state: S) -> u32 {
        if let Some(&id) = self.ids.get(&state) {
            return id;
        }
        let id = self.states.len() as u32;
        let label = system.label(&state);
        self.heap += label_bytes(&label);
        self.letters.push(atom_mask(tba, &label));
        self.labels.push(label);
        self.successors.push(None);
        self.ids.insert(state.clone(), id);
        self.states.push(state);
        id
    }

    /// Asks the system for the successors of state `id` once.
    ///
    /// # Panics
    /// On a transition of zero ticks (time must advance, Def. 2.11).
    fn expand<Y: LabelledSystem<State = S>>(
        &mut self,
        system: &mut Y,
        tba: &Tba,
        id: u32,
        scale: TickScale,
    ) {
        if self.successors[id as usize].is_some() {
            return;
        }
        let state = self.states[id as usize].clone();
        let next: Vec<(u32, u64)> = system
            .successors(&state, scale)
            .into_iter()
            .map(|(to, delay)| {
                assert!(delay > 0, "a transition of the system takes zero ticks");
                (self.intern(system, tba, to), delay)
            })
            .collect();
        self.heap += alloc_bytes(vec_bytes::<(u32, u64)>(next.capacity()));
        self.successors[id as usize] = Some(next);
    }
}

/// Explores `system ⊗ tba` (see the module docs) with times in ticks of
/// `1/scale`, storing at most `budget.max_states` states and
/// `budget.max_bytes` bytes (checked before each expansion, see
/// [`crate::budget`]); `tick` is called with the count every 65,536 states.
///
/// # Errors
/// [`Exceeded`] when a limit is reached.
pub(crate) fn explore<Y: LabelledSystem>(
    system: &mut Y,
    tba: &Tba,
    scale: TickScale,
    budget: Budget,
    tick: &mut dyn FnMut(usize),
) -> Result<Explored<Y::State>, Exceeded> {
    let ticked = Ticked::new(tba, scale.get());
    let cap = ticks(&tba.largest_constant(), scale) + 1;
    let mut systems = Systems::new();
    // A state's key: system state, TBA location, clock ticks.
    let mut keys = StateIndex::new(2 + tba.clocks().len());
    let mut graph = Graph::default();
    // The bytes owned by the arc lists.
    let mut heap = 0usize;
    let mut fanout = 1;
    let start = vec![0u64; tba.clocks().len()];
    for pi in system.initial() {
        let pi = systems.intern(system, tba, pi);
        for &s in tba.initial() {
            let id = keys.intern(&key(pi, s, &start));
            graph.initial.push(id);
        }
    }
    let mut moves = Vec::new();
    let mut next = 0;
    // Scratch buffers reused for every state: its clocks, the clocks after
    // an edge, a successor's key, its arcs and their origins.
    let (mut clocks, mut fired, mut target) = (Vec::new(), Vec::new(), Vec::new());
    let (mut arc_buf, mut origin_buf) = (Vec::new(), Vec::new());
    while next < keys.len() {
        let here = keys.key(next as u32);
        let (pi, loc) = (here[0] as u32, LocId(here[1] as u32));
        clocks.clear();
        clocks.extend_from_slice(&here[2..]);
        systems.expand(system, tba, pi, scale);
        let letter = systems.letters[pi as usize];
        let successors = systems.successors[pi as usize]
            .as_deref()
            .unwrap_or_default();
        arc_buf.clear();
        origin_buf.clear();
        for edge in &ticked.by_source[loc.index()] {
            // Whether the edge is enabled, and the clocks after it, do not
            // depend on the successor: fired once, then each successor's
            // duration elapses on a copy.
            if !ticked.fire_into(loc, edge, letter, &clocks, &mut fired) {
                continue;
            }
            for (k, &(to, delay)) in successors.iter().enumerate() {
                target.clear();
                target.extend([u64::from(to), u64::from(edge.target.0)]);
                target.extend_from_slice(&fired);
                ticked.elapse(edge.target, &mut target[2..], (delay, cap));
                let to = keys.intern(&target);
                arc_buf.push(Arc {
                    to,
                    delay,
                    marks: edge.marks,
                });
                origin_buf.push((k as u32, edge.index as u32));
            }
        }
        let arcs = arc_buf.to_vec();
        if keys.len() > budget.max_states {
            return Err(Exceeded::States(budget.max_states));
        }
        fanout = fanout.max(arcs.len());
        heap += alloc_bytes(vec_bytes::<Arc>(arcs.capacity()));
        graph.succ.push(arcs);
        moves.extend_from_slice(&origin_buf);
        next += 1;
        // What is stored, the origins to come, and the growth of the next
        // expansion (at most `fanout` new states, one arc list).
        let held = keys.bytes()
            + vec_bytes::<Vec<Arc>>(graph.succ.capacity())
            + vec_bytes::<(u32, u32)>(moves.capacity())
            + vec_bytes::<(u32, LocId)>(keys.len())
            + heap
            + systems.bytes(fanout);
        let growth = keys.growth(fanout)
            + vec_growth::<Vec<Arc>>(graph.succ.len(), graph.succ.capacity(), 1)
            + vec_growth::<(u32, u32)>(moves.len(), moves.capacity(), fanout);
        if held + growth > budget.max_bytes {
            return Err(Exceeded::Bytes {
                limit: budget.max_bytes,
                states: keys.len(),
            });
        }
        if next % 65_536 == 0 {
            tick(next);
        }
    }
    let origin = (0..keys.len() as u32)
        .map(|v| {
            let k = keys.key(v);
            (k[0] as u32, LocId(k[1] as u32))
        })
        .collect();
    Ok(Explored {
        graph,
        states: systems.states,
        labels: systems.labels,
        origin,
        moves,
    })
}

/// Where a local transition comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MoveOrigin {
    /// The index of the WTS transition in [`Wts::transitions`].
    pub transition: usize,
    /// The index of the TBA edge in [`Tba::edges`].
    pub edge: usize,
}

/// The reachable local Büchi WTS, with which states can still reach an
/// accepting cycle ("live").
#[derive(Clone, Debug)]
pub struct LocalProduct {
    /// States and transitions, with durations in ticks and acceptance marks.
    pub graph: Graph,
    /// The WTS state and TBA location of each state.
    origin: Vec<(StateId, LocId)>,
    /// The origin of each transition, parallel to `graph.succ`.
    moves: Vec<Vec<MoveOrigin>>,
    /// Whether each state can reach an accepting cycle.
    live: Vec<bool>,
    /// The number of acceptance sets.
    sets: usize,
}

impl LocalProduct {
    /// Explores `wts ⊗ tba`, with times in ticks of `1/scale`, within
    /// `budget`; `tick` is called with the count every 65,536 states.
    ///
    /// # Errors
    /// [`Exceeded`] when a limit is reached.
    pub(crate) fn build(
        wts: &Wts,
        tba: &Tba,
        scale: TickScale,
        budget: Budget,
        tick: &mut dyn FnMut(usize),
    ) -> Result<LocalProduct, Exceeded> {
        let explored = explore(&mut &*wts, tba, scale, budget, tick)?;
        let origin = explored
            .origin
            .iter()
            .map(|&(s, loc)| (explored.states[s as usize], loc))
            .collect();
        let mut flat = explored.moves.iter();
        let moves = explored
            .graph
            .succ
            .iter()
            .zip(&explored.origin)
            .map(|(arcs, &(s, _))| {
                let outgoing = wts.outgoing_indices(explored.states[s as usize]);
                flat.by_ref()
                    .take(arcs.len())
                    .map(|&(k, edge)| MoveOrigin {
                        transition: outgoing[k as usize],
                        edge: edge as usize,
                    })
                    .collect()
            })
            .collect();
        let sets = tba.acceptance().len();
        let live = can_reach_accepting(&explored.graph, full_mask(sets));
        Ok(LocalProduct {
            graph: explored.graph,
            origin,
            moves,
            live,
            sets,
        })
    }

    /// A local product from its parts (for the bisimulation quotient).
    pub(crate) fn from_parts(
        graph: Graph,
        origin: Vec<(StateId, LocId)>,
        moves: Vec<Vec<MoveOrigin>>,
        live: Vec<bool>,
        sets: usize,
    ) -> LocalProduct {
        LocalProduct {
            graph,
            origin,
            moves,
            live,
            sets,
        }
    }

    /// The WTS state and TBA location of state `v`.
    pub(crate) fn origin(&self, v: u32) -> (StateId, LocId) {
        self.origin[v as usize]
    }

    /// Whether no initial state can reach an accepting cycle: no run of the
    /// WTS satisfies the agent's formula.
    pub fn is_empty(&self) -> bool {
        !self.graph.initial.iter().any(|&v| self.live[v as usize])
    }

    /// Whether state `v` can reach an accepting cycle.
    pub fn is_live(&self, v: u32) -> bool {
        self.live[v as usize]
    }

    /// The number of live states.
    pub fn live_count(&self) -> usize {
        self.live.iter().filter(|&&l| l).count()
    }

    /// The WTS state of state `v`.
    pub fn wts_state(&self, v: u32) -> StateId {
        self.origin[v as usize].0
    }

    /// The origin of transition `arc` of state `v`.
    pub fn move_origin(&self, v: u32, arc: usize) -> MoveOrigin {
        self.moves[v as usize][arc]
    }

    /// The number of acceptance sets (of the agent's TBA).
    pub fn sets(&self) -> usize {
        self.sets
    }
}

fn key(pi: u32, loc: LocId, clocks: &[u64]) -> Box<[u64]> {
    [u64::from(pi), u64::from(loc.0)]
        .into_iter()
        .chain(clocks.iter().copied())
        .collect()
}

#[cfg(test)]
mod tests {
    use std::collections::{BTreeMap, VecDeque};

    use mitl::{parse, translate, Semantics, Time};

    use super::*;

    /// The product built the plain way, independently of [`explore`]: every
    /// (edge, successor) pair stepped by [`Ticked::step`], keys in a B-tree,
    /// states numbered breadth-first.
    fn reference(wts: &Wts, tba: &Tba, scale: TickScale) -> Graph {
        let ticked = Ticked::new(tba, scale.get());
        let cap = ticks(&tba.largest_constant(), scale) + 1;
        let mut ids: BTreeMap<(StateId, LocId, Vec<u64>), u32> = BTreeMap::new();
        let mut queue = VecDeque::new();
        let mut graph = Graph::default();
        let mut number = |key: (StateId, LocId, Vec<u64>), queue: &mut VecDeque<_>| {
            let next = ids.len() as u32;
            *ids.entry(key.clone()).or_insert_with(|| {
                queue.push_back(key);
                next
            })
        };
        for &pi in wts.initial() {
            for &s in tba.initial() {
                let id = number((pi, s, vec![0; tba.clocks().len()]), &mut queue);
                graph.initial.push(id);
            }
        }
        while let Some((pi, loc, clocks)) = queue.pop_front() {
            let letter = atom_mask(tba, wts.label(pi));
            let mut arcs = Vec::new();
            for edge in &ticked.by_source[loc.index()] {
                for t in wts.outgoing(pi) {
                    let delay = ticks(&t.weight, scale);
                    if let Some(v) = ticked.step(loc, edge, letter, &clocks, (delay, cap)) {
                        let to = number((t.to, edge.target, v), &mut queue);
                        arcs.push(Arc {
                            to,
                            delay,
                            marks: edge.marks,
                        });
                    }
                }
            }
            graph.succ.push(arcs);
        }
        graph
    }

    /// A random WTS of 1-5 states labelled from `{p, q}`, weights in halves.
    fn random_wts(next: &mut impl FnMut(u64) -> u64) -> Wts {
        let n = 1 + next(5) as usize;
        let name = |k: usize| format!("s{k}");
        let states = (0..n)
            .map(|k| {
                let mut label = BTreeSet::new();
                for atom in ["p", "q"] {
                    if next(2) == 1 {
                        label.insert(atom.to_string());
                    }
                }
                (name(k), label)
            })
            .collect();
        let transitions = (0..1 + next(3 * n as u64))
            .map(|_| {
                let weight = Time::from_fraction(1 + next(6), 2).expect("time");
                (
                    name(next(n as u64) as usize),
                    None,
                    name(next(n as u64) as usize),
                    weight,
                )
            })
            .collect();
        Wts::new(states, &[name(0)], transitions).expect("wts")
    }

    #[test]
    fn explores_the_same_product_as_stepping_every_pair() {
        let formulas = [
            "G[0,4] !q && F[0,5] p && F[0,3] q",
            "G (p -> F[1,3] q)",
            "F[2,4] p && G F q",
            "p U[1,2] q",
        ];
        let tbas: Vec<Tba> = formulas
            .iter()
            .map(|f| translate(&parse(f).expect("formula"), Semantics::Weak).expect("tba"))
            .collect();
        let mut seed = 0x2545_F491_4F6C_DD1Du64;
        let mut next = |m: u64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % m
        };
        let scale = TickScale::new(2).expect("scale");
        for _ in 0..60 {
            let wts = random_wts(&mut next);
            for tba in &tbas {
                let explored =
                    explore(&mut &wts, tba, scale, Budget::default(), &mut |_| {}).expect("small");
                let expected = reference(&wts, tba, scale);
                assert_eq!(explored.graph.initial, expected.initial);
                assert_eq!(explored.graph.succ, expected.succ);
                let arcs: usize = explored.graph.succ.iter().map(Vec::len).sum();
                assert_eq!(explored.moves.len(), arcs);
            }
        }
    }
}
