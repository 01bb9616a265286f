//! Consistent runs (Def. 6.4): individual runs are consistent when they are
//! the projections of one run of the product WTS `T_p` (Def. 6.3), that is
//! when at every step each agent's next cell is a successor of its cell
//! given the cells its neighbours actually occupy at that step,
//! `l_i(k+1) ∈ Post_i(l_i(k), pr_i(l(k)))`.
//!
//! Lassos are checked over their joint horizon ([`Horizon`]): every later
//! transition repeats one of those.

use crate::cells::CellId;
use crate::coupling::Coupling;
use crate::synthesis::run::{CellRun, Horizon};
use crate::wts::Abstraction;

/// The first transition that breaks consistency.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Inconsistency {
    /// The agent whose step is not well-posed.
    pub agent: usize,
    /// The step `k` of the transition `k → k+1`.
    pub step: usize,
    /// Its cell at step `k`.
    pub from: CellId,
    /// Its cell at step `k+1`.
    pub to: CellId,
    /// Its neighbours' cells at step `k`.
    pub neighbours: Vec<CellId>,
}

/// The cells of `agent`'s neighbours at step `k` of `runs`.
pub(crate) fn neighbour_cells<C: Coupling>(
    abstraction: &Abstraction<C>,
    agent: usize,
    runs: &[CellRun],
    k: usize,
) -> Vec<CellId> {
    abstraction
        .coupling()
        .graph()
        .neighbours(agent)
        .iter()
        .map(|&j| runs[j].at(k))
        .collect()
}

/// Checks Def. 6.4 for one run per agent (in agent order).
///
/// # Errors
/// The first inconsistent transition, by step then agent.
///
/// # Panics
/// When the number of runs differs from the number of agents.
pub fn check<C: Coupling>(
    abstraction: &Abstraction<C>,
    runs: &[CellRun],
) -> Result<(), Inconsistency> {
    let agents = abstraction.coupling().graph().agents();
    assert_eq!(runs.len(), agents, "one run per agent");
    let horizon = Horizon::of(runs);
    for k in 0..horizon.steps() {
        let next = horizon.next(k);
        for (agent, run) in runs.iter().enumerate() {
            let neighbours = neighbour_cells(abstraction, agent, runs, k);
            let (from, to) = (run.at(k), run.at(next));
            if !abstraction
                .successors(agent, from, &neighbours)
                .contains(&to)
            {
                return Err(Inconsistency {
                    agent,
                    step: k,
                    from,
                    to,
                    neighbours,
                });
            }
        }
    }
    Ok(())
}
