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
//! with the TBA of the agent's formula (Steps 1-2, `buchi`), each
//! transition lasting `δt`.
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

use std::collections::BTreeSet;

use dynamics::SplitMix64;
use mitl::{Time, TimedWord};
use planning::{Budget, LabelledSystem, TickScale};

use crate::cells::CellId;
use crate::coupling::Coupling;
use crate::synthesis::buchi::{step_ticks, Automaton};
use crate::synthesis::consistency::{self, Inconsistency};
use crate::synthesis::run::{CellRun, Horizon};
use crate::synthesis::{exact, SynthesisError};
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
    /// The TBA of each agent's formula (Step 1).
    pub automata: &'a [Automaton],
    /// The state and byte limits of each agent's product and search.
    pub budget: Budget,
    /// The most transitions one agent's search may enumerate.
    pub max_transitions: usize,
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
        progress::expect(Some(selections as u64), "selections");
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
            progress::advance(1);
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
        let mut system = Assumed {
            abstraction: abs,
            agent: i,
            start: self.initial[i],
            cells: neighbours.iter().map(|&j| &assumed[j]).collect(),
            horizon: Horizon::of(neighbours.iter().map(|&j| &assumed[j])),
            dt: exact(abs.discretization().dt)?,
            work: Work {
                transitions: 0,
                states: 0,
                limit: self.max_transitions,
            },
        };
        let what = format!("product of agent {} with its automaton", i + 1);
        let (budget, states_for_work) = self.search_budget();
        let plan = self.automata[i].plan(&mut system, budget, &what);
        let over = |states| SynthesisError::TooManyTransitions {
            what: what.clone(),
            limit: self.max_transitions,
            states,
        };
        if system.work.exceeded() {
            return Err(over(system.work.states));
        }
        let plan = match plan {
            Err(SynthesisError::TooManyStates { limit, .. }) if Some(limit) == states_for_work => {
                return Err(over(limit))
            }
            plan => plan?,
        };
        let Some(found) = plan.run else {
            return Ok(None);
        };
        let path: Vec<CellId> = found.states.iter().map(|s| s.0).collect();
        let run = CellRun {
            prefix: path[..found.cycle_start].to_vec(),
            cycle: path[found.cycle_start..].to_vec(),
        };
        Ok(Some((run, found.word)))
    }
}

impl<C: Coupling> Agents<'_, C> {
    /// The budget of one agent's search: its search (Dijkstra over lasso
    /// states) expands each stored state with up to `D` transitions, `D`
    /// the most cells one step can reach ([`crate::Cells::ball_bound`] of
    /// the radius `λ v_max δt`, counted before any is enumerated), so at
    /// most `max_transitions / D` states keep its work within
    /// `max_transitions`. With that number when it is below `max_states`.
    fn search_budget(&self) -> (Budget, Option<usize>) {
        let abs = self.abstraction;
        let degree = abs.cells().ball_bound(abs.discretization().radius()).max(1);
        let states = (self.max_transitions / degree).max(1);
        if states < self.budget.max_states {
            let budget = Budget {
                max_states: states,
                ..self.budget
            };
            (budget, Some(states))
        } else {
            (self.budget, None)
        }
    }
}

/// Agent `agent`'s part of `T_i` spanned by its neighbours' assumed lasso
/// runs: states `(l_i, phase)`, transitions `(l_i, k) → (l'_i, next(k))`
/// of `δt` for `l'_i ∈ Post_i(l_i, (l_j(k)))` (Def. 6.2).
struct Assumed<'a, C: Coupling> {
    abstraction: &'a Abstraction<C>,
    agent: usize,
    start: CellId,
    /// The neighbours' runs, in the order of the coupling graph.
    cells: Vec<&'a CellRun>,
    horizon: Horizon,
    dt: Time,
    work: Work,
}

/// The transitions a search has enumerated, against its limit: once over
/// it, every state has no successors, so the search ends at once and its
/// result is discarded.
struct Work {
    transitions: usize,
    /// The states whose successors were asked for.
    states: usize,
    limit: usize,
}

impl Work {
    fn exceeded(&self) -> bool {
        self.transitions > self.limit
    }
}

impl<C: Coupling> LabelledSystem for Assumed<'_, C> {
    type State = (CellId, usize);

    fn initial(&mut self) -> Vec<(CellId, usize)> {
        vec![(self.start, 0)]
    }

    fn label(&mut self, &(l, _): &(CellId, usize)) -> BTreeSet<String> {
        self.abstraction.cells().services(self.agent, l).clone()
    }

    fn successors(
        &mut self,
        &(l, k): &(CellId, usize),
        scale: TickScale,
    ) -> Vec<((CellId, usize), u64)> {
        if self.work.exceeded() {
            return Vec::new();
        }
        let dt = step_ticks(self.dt, scale).expect("the automaton's scale covers δt");
        let neighbours: Vec<CellId> = self.cells.iter().map(|r| r.at(k)).collect();
        let phase = self.horizon.next(k);
        let next = self.abstraction.successors(self.agent, l, &neighbours);
        self.work.states += 1;
        self.work.transitions = self.work.transitions.saturating_add(next.len());
        if self.work.exceeded() {
            return Vec::new();
        }
        next.into_iter().map(|to| ((to, phase), dt)).collect()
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
