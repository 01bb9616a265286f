//! Steps 2-3 of Section 6.5.4: individually accepting runs, picked so that
//! they are mutually consistent (Def. 6.4), in at most `R_selec` selections.
//!
//! The whole `T_i` has `|Î|^{N_i+1}` actions, one per neighbour
//! configuration, so an individual run is chosen in the part of `T_i` that
//! a *assumed behaviour of the neighbours* spans: given a lasso run of each
//! neighbour, the WTS whose states are `(l_i, phase)`, `phase` the step on
//! the neighbours' joint lasso, with the transitions
//! `(l_i, k) → (l'_i, k+1)` for `l'_i ∈ Post_i(l_i, (l_j(k)))`. Every such
//! transition is one of `T_i` (Def. 6.2) under the action the neighbours
//! would take; its optimal accepting run is found in the local Büchi WTS
//! with the agent's automaton (Steps 1-2, `progression`).
//!
//! Selection procedure (deterministic for a seed):
//! 1. selection 1: every agent plans assuming its neighbours stay in their
//!    initial cells;
//! 2. selection `r ≥ 2`: the agents re-plan one after the other (Gauss–Seidel),
//!    in an order drawn from `SplitMix64(seed)`, each against the current
//!    runs of its neighbours (an agent without a run counts as staying in
//!    its initial cell); an agent with no accepting run against them keeps
//!    its previous run;
//! 3. after each selection the set of runs is checked for consistency;
//!    the first consistent set is returned.
//!
//! A re-planned agent is consistent with its neighbours' runs *as they
//! were*; a neighbour re-planned later may break that, hence the check.

use dynamics::SplitMix64;
use mitl::{Formula, Semantics, TimedWord};

use crate::cells::CellId;
use crate::coupling::Coupling;
use crate::synthesis::consistency::{self, Inconsistency};
use crate::synthesis::progression::accepting_lasso;
use crate::synthesis::run::{CellRun, Horizon};
use crate::synthesis::{exact, word_of, SynthesisError};
use crate::wts::Abstraction;

/// What one selection found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Selection {
    /// The 1-based number of the selection.
    pub number: usize,
    /// The agents re-planned, in order.
    pub order: Vec<usize>,
    /// Agents that have had no accepting run so far.
    pub unsatisfiable: Vec<usize>,
    /// The first inconsistent transition, if the runs are not consistent.
    pub inconsistency: Option<Inconsistency>,
}

/// Individually accepting, mutually consistent runs with their words.
#[derive(Clone, Debug)]
pub struct Selected {
    /// Each agent's run.
    pub runs: Vec<CellRun>,
    /// Each agent's timed word.
    pub words: Vec<TimedWord>,
}

/// The inputs of the selection.
pub(crate) struct Agents<'a, C: Coupling> {
    pub abstraction: &'a Abstraction<C>,
    pub initial: &'a [CellId],
    pub formulas: &'a [Formula],
    pub semantics: Semantics,
    pub max_states: usize,
}

impl<C: Coupling> Agents<'_, C> {
    /// Runs at most `selections` selections (see the module docs).
    pub fn select(
        &self,
        selections: usize,
        seed: u64,
    ) -> Result<(Option<Selected>, Vec<Selection>), SynthesisError> {
        let n = self.initial.len();
        let mut runs: Vec<Option<(CellRun, TimedWord)>> = vec![None; n];
        let mut history = Vec::new();
        let mut rng = SplitMix64::new(seed);
        for number in 1..=selections {
            let order = if number == 1 {
                (0..n).collect()
            } else {
                shuffled(&mut rng, n)
            };
            let frozen: Vec<CellRun> = self.initial.iter().map(|&l| CellRun::stay(l)).collect();
            for &i in &order {
                let assumed: Vec<CellRun> = match number {
                    1 => frozen.clone(),
                    _ => (0..n)
                        .map(|j| runs[j].as_ref().map_or(frozen[j].clone(), |r| r.0.clone()))
                        .collect(),
                };
                if let Some(run) = self.plan(i, &assumed)? {
                    runs[i] = Some(run);
                }
            }
            let unsatisfiable: Vec<usize> = (0..n).filter(|&i| runs[i].is_none()).collect();
            let inconsistency = if unsatisfiable.is_empty() {
                let cells: Vec<CellRun> = runs.iter().flatten().map(|r| r.0.clone()).collect();
                consistency::check(self.abstraction, &cells).err()
            } else {
                None
            };
            let done = unsatisfiable.is_empty() && inconsistency.is_none();
            history.push(Selection {
                number,
                order,
                unsatisfiable,
                inconsistency,
            });
            if done {
                let (runs, words) = runs.into_iter().flatten().unzip();
                return Ok((Some(Selected { runs, words }), history));
            }
        }
        Ok((None, history))
    }

    /// Agent `i`'s optimal accepting run against the neighbours' runs in
    /// `assumed` (indexed by agent), if any: the local Büchi WTS of the
    /// part of `T_i` those runs span, over states `(cell, phase)`.
    fn plan(
        &self,
        i: usize,
        assumed: &[CellRun],
    ) -> Result<Option<(CellRun, TimedWord)>, SynthesisError> {
        let abs = self.abstraction;
        let neighbours = abs.coupling().graph().neighbours(i);
        let horizon = Horizon::of(neighbours.iter().map(|&j| &assumed[j]));
        let expand = |&(l, k): &(CellId, usize)| {
            let cells: Vec<CellId> = neighbours.iter().map(|&j| assumed[j].at(k)).collect();
            let phase = horizon.next(k);
            let next = abs
                .successors(i, l, &cells)
                .into_iter()
                .map(|to| (to, phase))
                .collect();
            (abs.cells().services(i, l).clone(), next)
        };
        let (found, _) = accepting_lasso(
            &self.formulas[i],
            self.semantics,
            exact(abs.discretization().dt)?,
            (self.initial[i], 0),
            expand,
            self.max_states,
            &format!("local Büchi WTS of agent {}", i + 1),
        )?;
        let Some(found) = found else {
            return Ok(None);
        };
        let path: Vec<CellId> = found.states.iter().map(|s| s.0).collect();
        let run = CellRun {
            prefix: path[..found.cycle_start].to_vec(),
            cycle: path[found.cycle_start..].to_vec(),
        };
        let word = word_of(abs, i, &run)?;
        Ok(Some((run, word)))
    }
}

/// A uniformly random permutation of `0..n` (Fisher–Yates).
fn shuffled(rng: &mut SplitMix64, n: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..n).collect();
    for k in (1..n).rev() {
        order.swap(k, rng.below(k + 1));
    }
    order
}
