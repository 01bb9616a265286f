//! The products reduced by strong bisimulation ([`crate::bisimulation`])
//! before they are searched.
//!
//! The search and the projection observe of a local state only its WTS
//! state and its transitions (duration, marks, WTS transition, target), and
//! of a global state only what the agents are doing (per agent: WTS state,
//! WTS transition under way, time elapsed in it) and its steps (duration,
//! marks, target). States that agree on that, up to the same equivalence,
//! are bisimilar; merging them leaves every run, its timing, labels, marks
//! and projection unchanged, while the automata's bookkeeping (locations,
//! clock values) that no longer matters disappears. Only states that can
//! still reach an accepting cycle are kept.

use mitl::graph::{can_reach_accepting, StateMap};

use crate::bisimulation::{bisimulation, quotient};
use crate::global::GlobalProduct;
use crate::local::LocalProduct;

impl LocalProduct {
    /// The bisimulation quotient of the live part (see the module docs).
    pub fn reduced(&self) -> LocalProduct {
        let keep: Vec<bool> = (0..self.graph.num_vertices() as u32)
            .map(|v| self.is_live(v))
            .collect();
        let label = |v: u32| self.wts_state(v).0 as u64;
        let arc = |v: u32, i: usize| self.move_origin(v, i).transition as u64;
        let (block, count) = bisimulation(&self.graph, &keep, label, arc);
        let (graph, reps, arcs) = quotient(&self.graph, &keep, (&block, count), arc);
        let origin = reps.iter().map(|&r| self.origin(r)).collect();
        let moves = reps
            .iter()
            .zip(&arcs)
            .map(|(&r, kept)| kept.iter().map(|&i| self.move_origin(r, i)).collect())
            .collect();
        LocalProduct::from_parts(graph, origin, moves, vec![true; count], self.sets())
    }
}

impl GlobalProduct {
    /// The bisimulation quotient of the states that can reach an accepting
    /// cycle meeting every set of `full` (see the module docs).
    pub fn reduced(&self, locals: &[&LocalProduct], full: u64) -> GlobalProduct {
        let keep = can_reach_accepting(&self.graph, full);
        let mut configs: StateMap<Vec<u64>, u64> = StateMap::default();
        let labels: Vec<u64> = (0..self.graph.num_vertices() as u32)
            .map(|v| {
                let config: Vec<u64> = (0..self.agents())
                    .flat_map(|i| {
                        let part = self.agent(v, i);
                        let t = locals[i].move_origin(part.state, part.arc).transition;
                        [
                            locals[i].wts_state(part.state).0 as u64,
                            t as u64,
                            part.elapsed,
                        ]
                    })
                    .collect();
                let next = configs.len() as u64;
                *configs.entry(config).or_insert(next)
            })
            .collect();
        let (block, count) = bisimulation(&self.graph, &keep, |v| labels[v as usize], |_, _| 0);
        let (graph, reps, _) = quotient(&self.graph, &keep, (&block, count), |_, _| 0);
        self.with_states(graph, &reps)
    }
}
