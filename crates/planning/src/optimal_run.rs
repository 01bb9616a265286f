//! Planning for one labelled system against one TBA: the local Büchi WTS of
//! Def. 5.4 built for any [`LabelledSystem`] explored on the fly from its
//! initial states, and its optimal accepting lasso (Section 5.3, steps 2,
//! 4 and 5 for a single agent without a team task).
//!
//! [`optimal_run`] explores `system ⊗ tba` exactly as [`crate::solve()`]
//! explores a WTS (exact ticks, clocks capped above the largest constant,
//! inactive clocks zeroed, acceptance marks on the TBA's edges), searches
//! the lasso that minimises prefix plus one cycle ([`Cost::MAKESPAN`]), and
//! projects it onto the system's states and the timed word they generate
//! (Def. 2.13). Unlike `solve`, it does not reduce the product by
//! bisimulation (on large products the quotient costs as much as the
//! exploration).

use thiserror::Error;

use mitl::tba::ticked::full_mask;
use mitl::tba::Tba;
use mitl::time::Time;
use mitl::word::{Letter, TimedWord, WordError};

use crate::budget::{Budget, Exceeded};
use crate::lasso::{normalise_lasso, optimal_lasso, Cost, Lasso, Search};
use crate::local::{explore, Explored};
use crate::outcome::ProductStats;
use crate::scale::TickScale;
use crate::system::LabelledSystem;

/// Why [`optimal_run`] could not decide.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SystemRunError {
    /// The scale does not give a constant of the TBA as integer ticks.
    #[error(
        "the time scale 1/{scale} does not give the automaton's constant {constant} as whole ticks"
    )]
    Scale {
        /// Ticks per time unit.
        scale: TickScale,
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
    /// The product or the lasso search outgrew the state limit
    /// ([`Budget::max_states`]).
    #[error("the {what} exceeds {limit} states")]
    TooManyStates {
        /// "local Büchi WTS" or "lasso search".
        what: &'static str,
        /// The limit.
        limit: usize,
    },
    /// The product or the lasso search would outgrow the memory budget
    /// ([`Budget::max_bytes`]).
    #[error("the {what} would exceed the memory budget of {limit} bytes ({} MiB) after {states} states", .limit >> 20)]
    TooManyBytes {
        /// "local Büchi WTS" or "lasso search".
        what: &'static str,
        /// The budget, in bytes.
        limit: usize,
        /// The states stored when the exploration stopped.
        states: usize,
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
/// [`mitl::translate()`]): the reachable part of `system ⊗ tba` (Def. 5.4)
/// with times in ticks of `1/scale`, within `budget` (states and bytes) in
/// it and in the lasso search, and its accepting lasso with the least prefix plus
/// cycle duration (Def. 5.5 acceptance, [`Cost::MAKESPAN`]), projected
/// and normalised to its shortest lasso form (a rotation of the cycle
/// over the prefix's last steps and its shortest period: the same run).
///
/// # Errors
/// [`SystemRunError`] for a scale that misses the TBA's constants, an
/// automaton beyond 64 atoms or sets, or a product or search beyond the
/// budget.
///
/// # Panics
/// When the system reports a transition of zero ticks.
pub fn optimal_run<Y: LabelledSystem>(
    system: &mut Y,
    tba: &Tba,
    scale: TickScale,
    budget: Budget,
) -> Result<SystemPlan<Y::State>, SystemRunError> {
    check(tba, scale)?;
    let explored = explore(system, tba, scale, budget, &mut |_| {})
        .map_err(|e| exceeded("local Büchi WTS", e))?;
    let full = full_mask(tba.acceptance().len());
    let graph = &explored.graph;
    let product = ProductStats {
        states: graph.num_vertices(),
        transitions: graph.num_arcs(),
        live: 0,
        reduced: 0,
    };
    let (run, search_expanded) = match optimal_lasso(graph, full, Cost::MAKESPAN, budget) {
        Search::Found(lasso, expanded) => (Some(project(&explored, &lasso, scale)?), expanded),
        Search::Empty => (None, 0),
        Search::Exhausted(e) => return Err(exceeded("lasso search", e)),
    };
    Ok(SystemPlan {
        run,
        product,
        search_expanded,
    })
}

/// The error of `what` reaching a limit of its budget.
fn exceeded(what: &'static str, e: Exceeded) -> SystemRunError {
    match e {
        Exceeded::States(limit) => SystemRunError::TooManyStates { what, limit },
        Exceeded::Bytes { limit, states } => SystemRunError::TooManyBytes {
            what,
            limit,
            states,
        },
    }
}

/// Every constant of `tba` is whole ticks of `1/scale`, and its atoms and
/// sets fit the 64-bit masks of the exploration.
fn check(tba: &Tba, scale: TickScale) -> Result<(), SystemRunError> {
    let (atoms, sets) = (tba.atoms().len(), tba.acceptance().len());
    if atoms > 64 || sets > 64 {
        return Err(SystemRunError::TooLarge { atoms, sets });
    }
    let whole = |t: &Time| scale.whole_ticks(t).is_some();
    match tba.constants().find(|t| !whole(t)) {
        Some(constant) => Err(SystemRunError::Scale { scale, constant }),
        None => Ok(()),
    }
}

/// The lasso's system states, durations and timed word (Section 5.3.5),
/// normalised as [`crate::solve()`] normalises its plans: the cycle is
/// rotated back over prefix steps it repeats and cut to its shortest
/// period, so that the run is reported in its shortest lasso form.
fn project<S: Clone>(
    explored: &Explored<S>,
    lasso: &Lasso,
    scale: TickScale,
) -> Result<SystemRun<S>, SystemRunError> {
    let step = |&(v, arc): &(u32, usize)| -> (usize, u64) {
        let delay = explored.graph.succ[v as usize][arc].delay;
        (explored.system_state(v), delay)
    };
    let mut prefix: Vec<(usize, u64)> = lasso.prefix.iter().map(step).collect();
    let mut cycle: Vec<(usize, u64)> = lasso.cycle.iter().map(step).collect();
    normalise_lasso(&mut prefix, &mut cycle);
    let mut states = Vec::with_capacity(prefix.len() + cycle.len());
    let mut letters = Vec::with_capacity(states.capacity());
    let mut now = 0u64;
    for &(s, delay) in prefix.iter().chain(&cycle) {
        states.push(explored.states[s].clone());
        letters.push(Letter {
            props: explored.labels[s].clone(),
            time: scale.time(now),
        });
        now = now.checked_add(delay).ok_or(WordError::Overflow)?;
    }
    let prefix_ticks: u64 = prefix.iter().map(|s| s.1).sum();
    let cycle_ticks = now - prefix_ticks;
    let cycle_letters = letters.split_off(prefix.len());
    Ok(SystemRun {
        states,
        cycle_start: prefix.len(),
        word: TimedWord::lasso(letters, cycle_letters, scale.time(cycle_ticks))?,
        prefix_ticks,
        cycle_ticks,
    })
}
