//! Controller synthesis on the decentralized abstraction (thesis Sections
//! 6.5.3-6.5.4): consistent runs of the coupled agents' WTSs that satisfy
//! each agent's MITL formula, realised by sequences of feedback laws.
//!
//! * [`product`]: the product WTS `T_p` (Def. 6.3) on the fly, layer by
//!   layer (the exploration of Table 6.1);
//! * [`run`], [`consistency`]: lasso runs of cells and consistent runs (Def. 6.4);
//! * `buchi`: Steps 1-2, the TBA of a formula (`mitl::translate`) and the
//!   local Büchi WTS of a system with it (Def. 5.4, `planning::optimal_run`);
//! * [`selection`]: Step 3, individually accepting runs picked to be
//!   mutually consistent in at most `R_selec` selections;
//! * [`centralized`]: Step 4, the product of `T_p` with the TBA of the
//!   conjunction of the formulas;
//! * [`closed_loop`]: Step 5, the laws simulated in the coupled continuous
//!   system (6.2) and the service words checked by the monitor.
//!
//! [`synthesize`] runs Steps 1-4; `docs/coupled-synthesis.md` explains the
//! choices.

mod buchi;
pub mod centralized;
pub mod closed_loop;
pub mod consistency;
pub mod product;
pub mod run;
pub mod selection;

use std::collections::BTreeSet;
use std::time::{Duration, Instant};

use mitl::{Formula, Letter, Monitor, Semantics, Time, TimedWord, Verdict};
use planning::Budget;
use thiserror::Error;

use crate::cells::CellId;
use crate::coupling::Coupling;
use crate::error::AbstractionError;
use crate::wts::Abstraction;
pub use centralized::Centralized;
pub use closed_loop::{simulate, verify, ClosedLoop};
pub use consistency::Inconsistency;
pub use product::{explore_layers, Layer, Layers, ProductWts};
pub use run::{CellRun, Horizon};
pub use selection::{Selected, Selection};

/// Why synthesis failed (as opposed to finding no runs).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SynthesisError {
    /// A formula names a service its agent does not have.
    #[error("agent {agent}: the formula uses `{atom}`, which no region offers to it (its services: {known})")]
    UnknownService {
        /// The agent (1-based).
        agent: usize,
        /// The atom.
        atom: String,
        /// Its services, comma-separated.
        known: String,
    },
    /// A formula could not be translated into a TBA (Step 1).
    #[error("the formula `{formula}` cannot be translated: {reason}")]
    Translate {
        /// The formula.
        formula: String,
        /// Why.
        reason: String,
    },
    /// The abstraction rejected a request.
    #[error(transparent)]
    Abstraction(#[from] AbstractionError),
    /// An explicit model outgrew its limit.
    #[error("the {what} exceeds {limit} states")]
    TooManyStates {
        /// Which model.
        what: String,
        /// The limit.
        limit: usize,
    },
    /// A selection search enumerated more transitions than its limit
    /// ([`Options::max_transitions`]).
    #[error("the {what} enumerated more than {limit} transitions (the limit of transitions a search may enumerate) after {states} states")]
    TooManyTransitions {
        /// Which search.
        what: String,
        /// The limit.
        limit: usize,
        /// The states it had met.
        states: usize,
    },
    /// A product or search would outgrow the memory budget
    /// ([`Options::max_bytes`]).
    #[error("the {what} would exceed the memory budget of {limit} bytes ({} MiB) after {states} states", .limit >> 20)]
    TooManyBytes {
        /// Which model.
        what: String,
        /// The budget, in bytes.
        limit: usize,
        /// The states stored when the exploration stopped.
        states: usize,
    },
    /// `δt` has no exact decimal form.
    #[error("δt = {0} cannot be written as an exact transition weight")]
    Weight(f64),
    /// Times overflow exact arithmetic.
    #[error("times overflow exact arithmetic")]
    Overflow,
    /// The integrator failed.
    #[error("the closed-loop simulation failed: {0}")]
    Integration(String),
    /// A synthesised plan failed a check: a bug in Marmot, never a user error.
    #[error("internal error: {0}; please report this")]
    Bug(String),
}

/// The synthesis problem on an abstraction (Problem 6.1 discretised).
pub struct Problem<'a, C: Coupling> {
    /// The agents' WTSs (Def. 6.2).
    pub abstraction: &'a Abstraction<C>,
    /// The agents' initial cells `S_i^init`.
    pub initial: Vec<CellId>,
    /// Each agent's formula `φ_i` over its services `Σ_i`.
    pub formulas: Vec<Formula>,
    /// The semantics of the formulas.
    pub semantics: Semantics,
}

/// Search settings.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// `R_selec`: the most selections of Step 3 before Step 4 (0 goes
    /// straight to Step 4).
    pub selections: usize,
    /// The seed of the selection order.
    pub seed: u64,
    /// The most states of any explicit model or search.
    pub max_states: usize,
    /// The most bytes the product of a system with an automaton, or its
    /// search, may store (see `planning::budget`; default 4 GiB).
    pub max_bytes: usize,
    /// The most transitions one selection search (Steps 2-3) may enumerate,
    /// building its product and searching it: its time, when every state
    /// has many successors (large `v_max`).
    pub max_transitions: usize,
}

impl Options {
    /// The default of [`Options::max_transitions`]: 100,000,000, seconds of work.
    pub const DEFAULT_TRANSITIONS: usize = 100_000_000;

    /// The state and byte limits of the products with automata.
    fn budget(&self) -> Budget {
        Budget {
            max_states: self.max_states,
            max_bytes: self.max_bytes,
        }
    }
}

impl Default for Options {
    fn default() -> Options {
        Options {
            selections: 10,
            seed: 2019,
            max_states: 2_000_000,
            max_bytes: Budget::DEFAULT_BYTES,
            max_transitions: Options::DEFAULT_TRANSITIONS,
        }
    }
}

/// Which step produced the runs.
#[derive(Clone, Debug)]
pub enum Method {
    /// Step 3, at the given selection.
    Selection(usize),
    /// Step 4.
    Centralized(Centralized),
}

/// What [`synthesize`] found.
#[derive(Clone, Debug)]
pub struct Synthesis {
    /// The consistent runs and their words, or `None` when Step 4 proves
    /// that no run of `T_p` satisfies every formula.
    pub runs: Option<(Vec<CellRun>, Vec<TimedWord>)>,
    /// The selections of Step 3.
    pub selections: Vec<Selection>,
    /// Step 4, if it ran.
    pub centralized: Option<Centralized>,
    /// Time spent in Steps 1-3 and in Step 4.
    pub timings: (Duration, Duration),
}

/// Steps 1-4 of Section 6.5.4; the runs returned are consistent (checked
/// again) and each agent's word satisfies its formula (checked by the monitor).
///
/// # Errors
/// [`SynthesisError`] for ill-formed formulas, models beyond
/// `options.max_states` or `options.max_bytes`, or (a bug) a result that fails its re-check.
///
/// # Panics
/// When the numbers of initial cells, formulas and agents differ.
pub fn synthesize<C: Coupling>(
    problem: &Problem<'_, C>,
    options: &Options,
) -> Result<Synthesis, SynthesisError> {
    let agents = problem.abstraction.coupling().graph().agents();
    assert!(
        problem.initial.len() == agents && problem.formulas.len() == agents,
        "one initial cell and one formula per agent"
    );
    for (i, f) in problem.formulas.iter().enumerate() {
        let sigma = services_of(problem.abstraction, i);
        if let Some(atom) = f.atoms().into_iter().find(|a| !sigma.contains(*a)) {
            return Err(SynthesisError::UnknownService {
                agent: i + 1,
                atom: atom.to_string(),
                known: sigma.into_iter().collect::<Vec<_>>().join(", "),
            });
        }
    }
    let clock = Instant::now();
    let dt = exact(problem.abstraction.discretization().dt)?;
    let automata = match options.selections {
        0 => Vec::new(),
        _ => problem
            .formulas
            .iter()
            .map(|f| buchi::Automaton::new(f, problem.semantics, dt))
            .collect::<Result<Vec<_>, _>>()?,
    };
    let selection = selection::Agents {
        abstraction: problem.abstraction,
        initial: &problem.initial,
        automata: &automata,
        budget: options.budget(),
        max_transitions: options.max_transitions,
    };
    let (selected, selections) = selection.select(options.selections, options.seed)?;
    let step3 = clock.elapsed();
    let clock = Instant::now();
    let (runs, centralized) = match selected {
        Some(s) => (Some((s.runs, s.words)), None),
        None => {
            let mut product = ProductWts::new(problem.abstraction);
            let c = centralized::centralized(
                &mut product,
                &problem.initial,
                &problem.formulas,
                problem.semantics,
                options.budget(),
            )?;
            (c.runs.clone(), Some(c))
        }
    };
    if let Some((runs, words)) = &runs {
        recheck(problem, runs, words)?;
    }
    Ok(Synthesis {
        runs,
        selections,
        centralized,
        timings: (step3, clock.elapsed()),
    })
}

/// The runs start in the initial cells, are consistent, generate the words
/// given, and each word satisfies its formula.
fn recheck<C: Coupling>(
    problem: &Problem<'_, C>,
    runs: &[CellRun],
    words: &[TimedWord],
) -> Result<(), SynthesisError> {
    consistency::check(problem.abstraction, runs)
        .map_err(|e| SynthesisError::Bug(format!("synthesised runs are inconsistent: {e:?}")))?;
    for (i, ((run, word), f)) in runs.iter().zip(words).zip(&problem.formulas).enumerate() {
        if run.at(0) != problem.initial[i] {
            return Err(SynthesisError::Bug(format!(
                "agent {}'s run does not start in its initial cell",
                i + 1
            )));
        }
        if word_of(problem.abstraction, i, run)? != *word {
            return Err(SynthesisError::Bug(format!(
                "agent {}'s word is not the word of its run",
                i + 1
            )));
        }
        if Monitor::new(f, problem.semantics).check(word) != Ok(Verdict::Satisfied) {
            return Err(SynthesisError::Bug(format!(
                "agent {}'s word does not satisfy its formula",
                i + 1
            )));
        }
    }
    Ok(())
}

/// `Σ_i`: every service some region offers to `agent`.
pub fn services_of<C: Coupling>(abstraction: &Abstraction<C>, agent: usize) -> BTreeSet<String> {
    abstraction
        .cells()
        .decomposition()
        .regions()
        .iter()
        .filter_map(|r| r.services.get(&agent))
        .flatten()
        .cloned()
        .collect()
}

/// The timed word of a run of agent `i`'s WTS: `(L_i(r(k)), k δt)` (Def. 2.13).
///
/// # Errors
/// `δt` without an exact decimal form, or time overflow.
pub fn word_of<C: Coupling>(
    abstraction: &Abstraction<C>,
    agent: usize,
    run: &CellRun,
) -> Result<TimedWord, SynthesisError> {
    let dt = exact(abstraction.discretization().dt)?;
    let letter = |k: usize, cell: CellId| -> Result<Letter, SynthesisError> {
        Ok(Letter {
            props: abstraction.cells().services(agent, cell).clone(),
            time: dt
                .checked_mul_int(k as u64)
                .ok_or(SynthesisError::Overflow)?,
        })
    };
    let p = run.prefix.len();
    let prefix = (0..p)
        .map(|k| letter(k, run.at(k)))
        .collect::<Result<_, _>>()?;
    let cycle = (p..p + run.cycle.len())
        .map(|k| letter(k, run.at(k)))
        .collect::<Result<_, _>>()?;
    let period = dt
        .checked_mul_int(run.cycle.len() as u64)
        .ok_or(SynthesisError::Overflow)?;
    TimedWord::lasso(prefix, cycle, period).map_err(|e| SynthesisError::Bug(e.to_string()))
}

/// `δt` as an exact time (its shortest decimal form).
pub(crate) fn exact(dt: f64) -> Result<Time, SynthesisError> {
    format!("{dt}")
        .parse()
        .map_err(|_| SynthesisError::Weight(dt))
}
