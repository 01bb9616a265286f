//! Problem 5.1 as data: the agents, the team task, the search settings, and
//! why a problem could not be planned.
//!
//! Errors follow the crate's policy: ill-formed problems, formulas beyond
//! the translation's limits and products beyond the [`Budget`] return a
//! [`PlanError`]; an unsatisfiable problem is an outcome, not an error
//! ([`crate::Outcome::Unsatisfiable`]).

use std::collections::BTreeSet;

use mitl::formula::Formula;
use mitl::semantics::Semantics;
use mitl::tba::{Limits, TranslateError};
use mitl::time::Time;
use mitl::wts::Wts;

use crate::budget::Budget;

/// One agent: its WTS (Def. 5.1), its formula over its own propositions.
#[derive(Clone, Debug)]
pub struct Agent {
    /// The agent's name, for reports.
    pub name: String,
    /// Its weighted transition system.
    pub wts: Wts,
    /// Its individual task φ_i.
    pub formula: Formula,
    /// Its propositions Σ_i: the labels of its WTS and any declared besides.
    pub propositions: BTreeSet<String>,
}

/// Problem 5.1.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The agents, in order.
    pub agents: Vec<Agent>,
    /// The team task φ_G over the union of the agents' propositions, if any.
    pub team: Option<Formula>,
    /// The semantics of every formula.
    pub semantics: Semantics,
}

/// Search settings.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// The weight β of the cycle duration in the cost (positive).
    pub beta: Time,
    /// The most states of any product or of the search.
    pub max_states: usize,
    /// The most bytes any product or the search may store (estimated from
    /// the containers' sizes, see [`crate::budget`]; default 4 GiB).
    pub max_bytes: usize,
    /// Bounds on the formulas' automata.
    pub limits: Limits,
}

impl Options {
    /// The state and byte limits of every exploration.
    pub fn budget(&self) -> Budget {
        Budget {
            max_states: self.max_states,
            max_bytes: self.max_bytes,
        }
    }
}

impl Default for Options {
    fn default() -> Options {
        Options {
            beta: Time::from_integer(1),
            max_states: Budget::DEFAULT_STATES,
            max_bytes: Budget::DEFAULT_BYTES,
            limits: Limits::default(),
        }
    }
}

/// Observes a long search.
pub trait Progress {
    /// `states` states of `product` have been expanded so far.
    fn explored(&mut self, product: &str, states: usize);
}

impl Progress for () {
    fn explored(&mut self, _: &str, _: usize) {}
}

/// Why a problem could not be planned (as opposed to being unsatisfiable).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlanError {
    /// No agent.
    #[error("a plan needs at least one agent")]
    NoAgents,
    /// β is zero.
    #[error("the cycle weight beta must be positive")]
    ZeroBeta,
    /// A formula uses a proposition its agent (or the team) does not know.
    #[error("{who}: the formula uses `{atom}`, which is not among its propositions ({known})")]
    UnknownProposition {
        /// "agent NAME" or "team".
        who: String,
        /// The unknown atom.
        atom: String,
        /// The known ones, comma-separated.
        known: String,
    },
    /// Two agents share a proposition (Def. 5.1 asks for disjoint Σ_i).
    #[error("proposition `{atom}` belongs to agents `{first}` and `{second}`; each agent's propositions must be its own (Def. 5.1)")]
    SharedProposition {
        /// The atom.
        atom: String,
        /// One agent.
        first: String,
        /// Another.
        second: String,
    },
    /// A formula could not be translated.
    #[error("{who}: {source}")]
    Translate {
        /// "agent NAME" or "team".
        who: String,
        /// Why.
        source: TranslateError,
    },
    /// More than 64 acceptance sets in all.
    #[error("the automata have {0} acceptance sets in all; at most 64 are supported")]
    TooManySets(usize),
    /// Times do not share an integer tick.
    #[error("the weights and the formulas' constants do not fit one exact integer tick")]
    Overflow,
    /// A product or the search outgrew the state limit ([`Options::max_states`]).
    #[error("the {product} exceeds {limit} states")]
    TooManyStates {
        /// Which product.
        product: String,
        /// The limit.
        limit: usize,
    },
    /// A product or the search would outgrow the memory budget
    /// ([`Options::max_bytes`]).
    #[error("the {product} would exceed the memory budget of {limit} bytes ({} MiB) after {states} states", .limit >> 20)]
    TooManyBytes {
        /// Which product.
        product: String,
        /// The budget, in bytes.
        limit: usize,
        /// The states stored when the exploration stopped.
        states: usize,
    },
    /// A plan failed its re-check: a bug in Marmot, never a user error.
    #[error("internal error: the plan failed its re-check ({0}); please report this")]
    Recheck(String),
}
