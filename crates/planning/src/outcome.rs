//! What planning found and what it cost: the plan, or which product became
//! empty, with the sizes and times of every phase.

use std::time::Duration;

use mitl::time::Time;
use mitl::word::TimedWord;
use mitl::wts::TimedRun;

use crate::scale::TickScale;

/// Sizes of one automaton.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AutomatonStats {
    /// Locations.
    pub locations: usize,
    /// Edges.
    pub edges: usize,
    /// Clocks.
    pub clocks: usize,
    /// Acceptance sets.
    pub sets: usize,
}

/// Sizes of one product.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ProductStats {
    /// Reachable states.
    pub states: usize,
    /// Transitions between them.
    pub transitions: usize,
    /// States that can reach an accepting cycle (local products only).
    pub live: usize,
    /// States of the bisimulation quotient of the live part (local products only).
    pub reduced: usize,
}

/// What the planning cost.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    /// Ticks per time unit.
    pub scale: TickScale,
    /// Each agent's TBA.
    pub agent_automata: Vec<AutomatonStats>,
    /// Each agent's local Büchi WTS.
    pub local_products: Vec<ProductStats>,
    /// The team's TBA, if any.
    pub team_automaton: Option<AutomatonStats>,
    /// The global Büchi WTS (not built when an agent's local one is empty).
    pub global_product: Option<ProductStats>,
    /// Search states expanded.
    pub search_expanded: usize,
    /// Time spent translating, building the local and global products, searching and re-checking.
    pub timings: Timings,
}

/// Wall-clock time per phase.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Translating the formulas.
    pub translate: Duration,
    /// Building the local Büchi WTSs.
    pub local: Duration,
    /// Building the global Büchi WTS.
    pub global: Duration,
    /// Searching the optimal lasso.
    pub search: Duration,
    /// Projecting and re-checking the plan.
    pub recheck: Duration,
}

/// Which product became empty.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Emptiness {
    /// No run of the agent's WTS satisfies its formula.
    Agent {
        /// The agent's index.
        index: usize,
        /// Its name.
        name: String,
    },
    /// Individually satisfying runs exist, but no combination satisfies the team formula.
    Team,
}

/// A plan: the individual timed runs and what they generate.
#[derive(Clone, Debug)]
pub struct Plan {
    /// Each agent's timed run, a lasso.
    pub runs: Vec<TimedRun>,
    /// Each agent's timed word (Def. 2.13).
    pub words: Vec<TimedWord>,
    /// The collective timed word (Defs. 5.2-5.3).
    pub team_word: TimedWord,
    /// The duration of the prefix.
    pub prefix: Time,
    /// The duration of one pass of the cycle.
    pub cycle: Time,
}

/// The answer to Problem 5.1.
#[derive(Clone, Debug)]
pub enum Outcome {
    /// Runs satisfying every task, optimal for the cost.
    Satisfiable(Plan, Stats),
    /// No runs exist; the product that became empty says why.
    Unsatisfiable(Emptiness, Stats),
}
