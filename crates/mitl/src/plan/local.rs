//! The local Büchi WTS `T_i ⊗ A_i` of one agent (Def. 5.4), explored from
//! its initial states.
//!
//! A state `(π, s, ν)` is the agent arriving in region `π` with its TBA in
//! location `s` and clock ticks `ν`, before reading the letter `L(π)`. A
//! transition reads `L(π)` by an enabled edge of `A_i` (guard and source
//! invariant on `ν`, target invariant after the resets), then takes a
//! transition `π → π'` of `T_i`: every clock not reset advances by its weight,
//! capped at `c_max + 1` ticks, above every constant, so strict and non-strict
//! guards stay distinguishable (the "∞" of Def. 5.4). The transition carries
//! the acceptance marks of the TBA edge (generalized Büchi on edges).
//!
//! Reading the letter of the state being left (rather than of the state
//! entered, as Def. 5.5 words it) makes the first letter `L(π_init)` at time
//! 0 part of the word, as Def. 2.13 asks.

use crate::graph::{can_reach_accepting, Arc, Graph, StateMap};
use crate::tba::automaton::{LocId, Tba};
use crate::tba::ticked::{atom_mask, full_mask, Ticked};
use crate::wts::{StateId, Wts};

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

/// The exploration stopped at the state limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Exhausted(pub usize);

impl LocalProduct {
    /// Explores `wts ⊗ tba`, with times in ticks of `1/scale`, storing at
    /// most `max_states` states; `tick` is called with the count every 65,536 states.
    ///
    /// # Errors
    /// [`Exhausted`] when the limit is reached.
    pub(crate) fn build(
        wts: &Wts,
        tba: &Tba,
        scale: i128,
        max_states: usize,
        tick: &mut dyn FnMut(usize),
    ) -> Result<LocalProduct, Exhausted> {
        let ticked = Ticked::new(tba, scale);
        let cap = ticks(&tba.largest_constant(), scale) + 1;
        let weights: Vec<u64> = wts
            .transitions()
            .iter()
            .map(|t| ticks(&t.weight, scale))
            .collect();
        let letters: Vec<u64> = (0..wts.num_states())
            .map(|s| atom_mask(tba, wts.label(StateId(s))))
            .collect();
        let mut ids: StateMap<Box<[u64]>, u32> = StateMap::default();
        let mut keys: Vec<Box<[u64]>> = Vec::new();
        let mut graph = Graph::default();
        let start = vec![0u64; tba.clocks().len()];
        for &pi in wts.initial() {
            for &s in tba.initial() {
                let id = intern(&mut ids, &mut keys, key(pi, s, &start));
                graph.initial.push(id);
            }
        }
        let mut moves = Vec::new();
        let mut next = 0;
        while next < keys.len() {
            let (pi, loc) = (StateId(keys[next][0] as usize), LocId(keys[next][1] as u32));
            let clocks = keys[next][2..].to_vec();
            let (mut arcs, mut origins) = (Vec::new(), Vec::new());
            for edge in &ticked.by_source[loc.index()] {
                for &t in wts.outgoing_indices(pi) {
                    let tr = &wts.transitions()[t];
                    let Some(v) = ticked.step(loc, edge, letters[pi.0], &clocks, (weights[t], cap))
                    else {
                        continue;
                    };
                    let to = intern(&mut ids, &mut keys, key(tr.to, edge.target, &v));
                    arcs.push(Arc {
                        to,
                        delay: weights[t],
                        marks: edge.marks,
                    });
                    origins.push(MoveOrigin {
                        transition: t,
                        edge: edge.index,
                    });
                }
            }
            if keys.len() > max_states {
                return Err(Exhausted(max_states));
            }
            graph.succ.push(arcs);
            moves.push(origins);
            next += 1;
            if next % 65_536 == 0 {
                tick(next);
            }
        }
        let origin = keys
            .iter()
            .map(|k| (StateId(k[0] as usize), LocId(k[1] as u32)))
            .collect();
        let sets = tba.acceptance().len();
        let live = can_reach_accepting(&graph, full_mask(sets));
        Ok(LocalProduct {
            graph,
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

fn key(pi: StateId, loc: LocId, clocks: &[u64]) -> Box<[u64]> {
    [pi.0 as u64, u64::from(loc.0)]
        .into_iter()
        .chain(clocks.iter().copied())
        .collect()
}

pub(crate) fn intern(
    ids: &mut StateMap<Box<[u64]>, u32>,
    keys: &mut Vec<Box<[u64]>>,
    k: Box<[u64]>,
) -> u32 {
    if let Some(&id) = ids.get(&k) {
        return id;
    }
    let id = keys.len() as u32;
    ids.insert(k.clone(), id);
    keys.push(k);
    id
}

/// `t` in ticks of `1/scale` (the scale is a common multiple of every denominator).
pub(crate) fn ticks(t: &crate::time::Time, scale: i128) -> u64 {
    t.to_ticks(scale)
        .and_then(|v| u64::try_from(v).ok())
        .expect("the scale is checked to cover every time of the problem")
}
