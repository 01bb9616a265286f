//! The product WTS `T_p` of Def. 6.3, explored on the fly from the initial
//! cell tuple: `(l, l')` is a transition iff `l'_i ∈ Post_i(l_i, pr_i(l))`
//! for every agent, every transition lasts `δt`, and
//! `L_p(l) = ∪_i L_i(l_i)`. Only reachable tuples are ever built.
//!
//! Agent `i`'s successors depend only on its local configuration
//! `pr_i(l) = (l_i, l_j…)`, which many tuples share, so they are cached per
//! configuration.

use std::collections::HashMap;
use std::time::Instant;

use mitl::graph::StateMap;

use crate::cells::CellId;
use crate::coupling::Coupling;
use crate::wts::Abstraction;

/// A state of `T_p`: one cell per agent.
pub type Tuple = Box<[u32]>;

/// `Post_p` with the successor lists of Def. 6.2 cached per local configuration.
pub struct ProductWts<'a, C: Coupling> {
    abstraction: &'a Abstraction<C>,
    cache: Vec<HashMap<Vec<u32>, Vec<u32>>>,
}

impl<'a, C: Coupling> ProductWts<'a, C> {
    /// The product of the agents' WTSs of `abstraction`.
    pub fn new(abstraction: &'a Abstraction<C>) -> ProductWts<'a, C> {
        let agents = abstraction.coupling().graph().agents();
        ProductWts {
            abstraction,
            cache: vec![HashMap::new(); agents],
        }
    }

    /// The abstraction.
    pub fn abstraction(&self) -> &'a Abstraction<C> {
        self.abstraction
    }

    /// The actions `(l_i, l_j…)` of agent `i`'s WTS (Def. 6.2) met so far,
    /// and the transitions they enable.
    pub fn explored(&self, agent: usize) -> (usize, usize) {
        let cache = &self.cache[agent];
        (cache.len(), cache.values().map(Vec::len).sum())
    }

    /// `Post_i(l_i, pr_i(l))`, cached.
    fn post(&mut self, agent: usize, tuple: &[u32]) -> &[u32] {
        let graph = self.abstraction.coupling().graph();
        let config: Vec<u32> = std::iter::once(tuple[agent])
            .chain(graph.neighbours(agent).iter().map(|&j| tuple[j]))
            .collect();
        let abstraction = self.abstraction;
        self.cache[agent].entry(config).or_insert_with_key(|c| {
            let neighbours: Vec<CellId> = c[1..].iter().map(|&l| CellId(l as usize)).collect();
            abstraction
                .successors(agent, CellId(c[0] as usize), &neighbours)
                .into_iter()
                .map(|l| l.0 as u32)
                .collect()
        })
    }

    /// The number of successors of `tuple` in `T_p`, the product of the
    /// agents' successor counts, computed without enumerating them (the
    /// agents' lists are computed and cached). The successors are distinct
    /// tuples, so a count above a state limit proves the limit exceeded.
    pub fn successor_count(&mut self, tuple: &[u32]) -> u128 {
        (0..tuple.len()).fold(1u128, |acc, i| {
            acc.saturating_mul(self.post(i, tuple).len() as u128)
        })
    }

    /// Calls `visit` on every successor of `tuple` in `T_p` (the Cartesian
    /// product of the agents' successor lists); returns their number.
    pub fn successors(&mut self, tuple: &[u32], mut visit: impl FnMut(&[u32])) -> usize {
        let lists: Vec<Vec<u32>> = (0..tuple.len())
            .map(|i| self.post(i, tuple).to_vec())
            .collect();
        if lists.iter().any(Vec::is_empty) {
            return 0;
        }
        let mut index = vec![0usize; lists.len()];
        let mut next: Vec<u32> = lists.iter().map(|l| l[0]).collect();
        let mut count = 0;
        loop {
            visit(&next);
            count += 1;
            let mut axis = lists.len();
            loop {
                if axis == 0 {
                    return count;
                }
                axis -= 1;
                index[axis] += 1;
                if index[axis] < lists[axis].len() {
                    next[axis] = lists[axis][index[axis]];
                    break;
                }
                index[axis] = 0;
                next[axis] = lists[axis][0];
            }
        }
    }
}

/// One step of the layered exploration (the analogue of a row of Table 6.1).
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    /// The step `k` (time `k δt`).
    pub step: usize,
    /// The tuples of `T_p` reachable in exactly `k` steps.
    pub states: usize,
    /// The transitions generated from the previous layer.
    pub transitions: usize,
    /// The wall-clock seconds the layer took.
    pub seconds: f64,
    /// Per agent, the cells it occupies in some tuple of the layer, ascending
    /// (the reachable cells of Fig. 6.7).
    pub cells: Vec<Vec<CellId>>,
}

/// The layered exploration of `T_p` from `initial`.
#[derive(Clone, Debug, PartialEq)]
pub struct Layers {
    /// Layer 0 (the initial tuple) to the last one completed.
    pub layers: Vec<Layer>,
    /// The step whose layer exceeded `max_states`, if the exploration stopped there.
    pub stopped_at: Option<usize>,
    /// When the exploration stopped because one tuple alone has more than
    /// `max_states` successors (counted before enumerating them), that count.
    pub successors_over_limit: Option<u128>,
}

/// Explores `T_p` layer by layer from `initial` for `steps` steps, stopping
/// when a layer would hold more than `max_states` tuples. Each tuple's
/// successors are counted before they are enumerated: a tuple with more
/// than `max_states` of them stops the exploration at once.
pub fn explore_layers<C: Coupling>(
    product: &mut ProductWts<'_, C>,
    initial: &[CellId],
    steps: usize,
    max_states: usize,
) -> Layers {
    let agents = initial.len();
    let start: Tuple = initial.iter().map(|l| l.0 as u32).collect();
    let mut current: Vec<Tuple> = vec![start];
    let mut layers = vec![layer(0, &current, 0, 0.0, agents)];
    progress::expect(Some(steps as u64), "layers");
    for step in 1..=steps {
        let clock = Instant::now();
        let mut seen: StateMap<Tuple, ()> = StateMap::default();
        let mut next: Vec<Tuple> = Vec::new();
        let mut transitions = 0;
        let mut full = false;
        for tuple in &current {
            let count = product.successor_count(tuple);
            if count > max_states as u128 {
                return Layers {
                    layers,
                    stopped_at: Some(step),
                    successors_over_limit: Some(count),
                };
            }
            transitions += product.successors(tuple, |t| {
                if full || seen.contains_key(t) {
                    return;
                }
                let t: Tuple = t.into();
                seen.insert(t.clone(), ());
                next.push(t);
                full = next.len() > max_states;
            });
            if full {
                return Layers {
                    layers,
                    stopped_at: Some(step),
                    successors_over_limit: None,
                };
            }
        }
        let seconds = clock.elapsed().as_secs_f64();
        layers.push(layer(step, &next, transitions, seconds, agents));
        progress::advance(1);
        current = next;
    }
    Layers {
        layers,
        stopped_at: None,
        successors_over_limit: None,
    }
}

fn layer(step: usize, tuples: &[Tuple], transitions: usize, seconds: f64, agents: usize) -> Layer {
    let cells = (0..agents)
        .map(|i| {
            let mut c: Vec<CellId> = tuples.iter().map(|t| CellId(t[i] as usize)).collect();
            c.sort_unstable();
            c.dedup();
            c
        })
        .collect();
    Layer {
        step,
        states: tuples.len(),
        transitions,
        seconds,
        cells,
    }
}

/// The whole reachable part of `T_p` from `initial`: the tuples (the
/// initial one first) and the successor indices of each, or `None` when
/// more than `max_states` tuples are reachable (also found by counting one
/// tuple's successors before enumerating them).
pub fn reachable<C: Coupling>(
    product: &mut ProductWts<'_, C>,
    initial: &[CellId],
    max_states: usize,
) -> Option<(Vec<Tuple>, Vec<Vec<u32>>)> {
    let mut ids: StateMap<Tuple, u32> = StateMap::default();
    let start: Tuple = initial.iter().map(|l| l.0 as u32).collect();
    ids.insert(start.clone(), 0);
    let mut tuples = vec![start];
    let mut succ = Vec::new();
    let mut k = 0;
    while k < tuples.len() {
        let mut out = Vec::new();
        let from = tuples[k].clone();
        if product.successor_count(&from) > max_states as u128 {
            return None;
        }
        product.successors(&from, |t| {
            let id = match ids.get(t) {
                Some(&id) => id,
                None => {
                    let id = tuples.len() as u32;
                    ids.insert(t.into(), id);
                    tuples.push(t.into());
                    id
                }
            };
            out.push(id);
        });
        if tuples.len() > max_states {
            return None;
        }
        succ.push(out);
        k += 1;
    }
    Some((tuples, succ))
}
