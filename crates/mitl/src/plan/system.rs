//! Planning for one labelled system against one TBA: the local Büchi WTS of
//! Def. 5.4 built for any system that can be explored on the fly from its
//! initial states, and its optimal accepting lasso (Section 5.3, steps 2,
//! 4 and 5 for a single agent without a team task).
//!
//! A client with a system too large to list (a product of coupled agents,
//! a system indexed by a phase) implements [`LabelledSystem`]; a [`Wts`]
//! is one. [`optimal_run`] explores `system ⊗ tba` exactly as
//! [`super::solve`] explores a WTS (exact ticks, clocks capped above the
//! largest constant, inactive clocks zeroed, acceptance marks on the TBA's
//! edges), searches the lasso that minimises prefix plus one cycle
//! ([`Cost::MAKESPAN`]), and projects it onto the system's states and the
//! timed word they generate (Def. 2.13). Unlike `solve`, it does not reduce
//! the product by bisimulation (on large products the quotient costs as
//! much as the exploration).

use std::collections::BTreeSet;
use std::hash::Hash;

use thiserror::Error;

use super::local::{explore, ticks, Exhausted, Explored};
use super::projection::normalise_lasso;
use super::ProductStats;
use crate::graph::lasso::{optimal_lasso, Cost, Lasso, Search};
use crate::tba::ticked::full_mask;
use crate::tba::Tba;
use crate::time::Time;
use crate::word::{Letter, TimedWord, WordError};
use crate::wts::{StateId, Wts};

/// A labelled transition system explored on the fly from its initial
/// states: each state has a letter (the set of atoms that hold there,
/// `L(s)` of Def. 2.11) and successors reached after integer durations.
pub trait LabelledSystem {
    /// A state; equal states are merged by the exploration.
    type State: Clone + Eq + Hash;

    /// The initial states.
    fn initial(&mut self) -> Vec<Self::State>;

    /// The atoms that hold at `state`.
    fn label(&mut self, state: &Self::State) -> BTreeSet<String>;

    /// The successors of `state`, each with the duration of its transition
    /// in ticks of `1/scale` (positive; `scale` is the one given to
    /// [`optimal_run`], a common multiple of every denominator).
    fn successors(&mut self, state: &Self::State, scale: i128) -> Vec<(Self::State, u64)>;
}

/// A WTS (Def. 5.1) is a labelled system; its successors are listed in the
/// order of [`Wts::outgoing_indices`].
impl LabelledSystem for &Wts {
    type State = StateId;

    fn initial(&mut self) -> Vec<StateId> {
        Wts::initial(self).to_vec()
    }

    fn label(&mut self, state: &StateId) -> BTreeSet<String> {
        Wts::label(self, *state).clone()
    }

    /// # Panics
    /// When `scale` does not give every weight as an integer of ticks.
    fn successors(&mut self, state: &StateId, scale: i128) -> Vec<(StateId, u64)> {
        self.outgoing(*state)
            .map(|t| (t.to, ticks(&t.weight, scale)))
            .collect()
    }
}

/// Why [`optimal_run`] could not decide.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SystemRunError {
    /// The scale does not give a constant of the TBA as integer ticks.
    #[error(
        "the time scale 1/{scale} does not give the automaton's constant {constant} as whole ticks"
    )]
    Scale {
        /// Ticks per time unit.
        scale: i128,
        /// The first constant that is not a whole number of ticks.
        constant: Time,
    },
    /// The automaton reads more than 64 atoms or has more than 64 acceptance sets.
    #[error("the automaton has {atoms} atoms and {sets} acceptance sets; at most 64 of each are supported")]
    TooLarge {
        /// Its atoms.
        atoms: usize,
        /// Its acceptance sets.
        sets: usize,
    },
    /// The product or the lasso search outgrew the state limit.
    #[error("the {what} exceeds {limit} states")]
    TooManyStates {
        /// "local Büchi WTS" or "lasso search".
        what: &'static str,
        /// The limit.
        limit: usize,
    },
    /// Times of the run overflow exact arithmetic.
    #[error("the run's times overflow: {0}")]
    Word(#[from] WordError),
}

/// An optimal accepting lasso of the system, projected onto its states.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemRun<S> {
    /// The states of the prefix, then of one pass of the cycle.
    pub states: Vec<S>,
    /// Where the cycle starts in `states`.
    pub cycle_start: usize,
    /// The timed word the run generates: `L(states[k])` at the sum of the
    /// durations before step `k` (Def. 2.13).
    pub word: TimedWord,
    /// The duration of the prefix, in ticks (after normalisation, see
    /// [`optimal_run`]).
    pub prefix_ticks: u64,
    /// The duration of one pass of the cycle, in ticks.
    pub cycle_ticks: u64,
}

/// What [`optimal_run`] found, with the size of the product it explored.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemPlan<S> {
    /// The optimal accepting run, or `None` when no run of the system is
    /// accepted by the TBA.
    pub run: Option<SystemRun<S>>,
    /// The reachable local Büchi WTS (`live` and `reduced` are not
    /// computed here: 0).
    pub product: ProductStats,
    /// Search states expanded by the lasso search.
    pub search_expanded: usize,
}

/// The optimal accepting run of `system` for `tba` (the TBA of a formula,
/// [`crate::translate()`]): the reachable part of `system ⊗ tba` (Def. 5.4)
/// with times in ticks of `1/scale`, at most `max_states` states in it and
/// in the lasso search, and its accepting lasso with the least prefix plus
/// cycle duration (Def. 5.5 acceptance, [`Cost::MAKESPAN`]), projected
/// and normalised to its shortest lasso form (a rotation of the cycle
/// over the prefix's last steps and its shortest period: the same run).
///
/// # Errors
/// [`SystemRunError`] for a scale that misses the TBA's constants, an
/// automaton beyond 64 atoms or sets, or a product beyond `max_states`.
///
/// # Panics
/// When the system reports a transition of zero ticks.
pub fn optimal_run<Y: LabelledSystem>(
    system: &mut Y,
    tba: &Tba,
    scale: i128,
    max_states: usize,
) -> Result<SystemPlan<Y::State>, SystemRunError> {
    check(tba, scale)?;
    let explored =
        explore(system, tba, scale, max_states, &mut |_| {}).map_err(|Exhausted(limit)| {
            SystemRunError::TooManyStates {
                what: "local Büchi WTS",
                limit,
            }
        })?;
    let full = full_mask(tba.acceptance().len());
    let graph = &explored.graph;
    let product = ProductStats {
        states: graph.num_vertices(),
        transitions: graph.num_arcs(),
        live: 0,
        reduced: 0,
    };
    let (run, search_expanded) = match optimal_lasso(graph, full, Cost::MAKESPAN, max_states) {
        Search::Found(lasso, expanded) => (Some(project(&explored, &lasso, scale)?), expanded),
        Search::Empty => (None, 0),
        Search::Exhausted(limit) => {
            return Err(SystemRunError::TooManyStates {
                what: "lasso search",
                limit,
            })
        }
    };
    Ok(SystemPlan {
        run,
        product,
        search_expanded,
    })
}

/// Every constant of `tba` is whole ticks of `1/scale`, and its atoms and
/// sets fit the 64-bit masks of the exploration.
fn check(tba: &Tba, scale: i128) -> Result<(), SystemRunError> {
    let (atoms, sets) = (tba.atoms().len(), tba.acceptance().len());
    if atoms > 64 || sets > 64 {
        return Err(SystemRunError::TooLarge { atoms, sets });
    }
    let whole = |t: &Time| t.to_ticks(scale).is_some_and(|v| u64::try_from(v).is_ok());
    match tba.constants().find(|t| !whole(t)) {
        Some(constant) => Err(SystemRunError::Scale { scale, constant }),
        None => Ok(()),
    }
}

/// The lasso's system states, durations and timed word (Section 5.3.5),
/// normalised as [`super::solve`] normalises its plans: the cycle is
/// rotated back over prefix steps it repeats and cut to its shortest
/// period, so that the run is reported in its shortest lasso form.
fn project<S: Clone>(
    explored: &Explored<S>,
    lasso: &Lasso,
    scale: i128,
) -> Result<SystemRun<S>, SystemRunError> {
    let step = |&(v, arc): &(u32, usize)| -> (usize, u64) {
        let delay = explored.graph.succ[v as usize][arc].delay;
        (explored.system_state(v), delay)
    };
    let mut prefix: Vec<(usize, u64)> = lasso.prefix.iter().map(step).collect();
    let mut cycle: Vec<(usize, u64)> = lasso.cycle.iter().map(step).collect();
    normalise_lasso(&mut prefix, &mut cycle);
    let time = |t: u64| Time::from_ticks(t, scale).ok_or(WordError::Overflow);
    let mut states = Vec::with_capacity(prefix.len() + cycle.len());
    let mut letters = Vec::with_capacity(states.capacity());
    let mut now = 0u64;
    for &(s, delay) in prefix.iter().chain(&cycle) {
        states.push(explored.states[s].clone());
        letters.push(Letter {
            props: explored.labels[s].clone(),
            time: time(now)?,
        });
        now = now.checked_add(delay).ok_or(WordError::Overflow)?;
    }
    let prefix_ticks: u64 = prefix.iter().map(|s| s.1).sum();
    let cycle_ticks = now - prefix_ticks;
    let cycle_letters = letters.split_off(prefix.len());
    Ok(SystemRun {
        states,
        cycle_start: prefix.len(),
        word: TimedWord::lasso(letters, cycle_letters, time(cycle_ticks)?)?,
        prefix_ticks,
        cycle_ticks,
    })
}
