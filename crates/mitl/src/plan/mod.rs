//! Cooperative timed planning with individual and team tasks (Chapter 5,
//! Problem 5.1): find one timed run per agent such that each satisfies its
//! agent's MITL formula and the collective run satisfies the team formula,
//! minimising prefix duration plus β times cycle duration, or show that no
//! such runs exist.
//!
//! The steps of Section 5.3, each exact:
//! 1. translate every formula into a TBA ([`crate::tba::translate()`]);
//! 2. build each agent's local Büchi WTS ([`local`], Def. 5.4) and keep the
//!    states that can still reach an accepting cycle; an agent without one
//!    makes the problem unsatisfiable, decided without the others;
//!    and reduce the live part by bisimulation ([`bisimulation`]);
//! 3. explore the product of the local ones with the team TBA on the fly
//!    ([`global`], Defs. 5.6 and 5.8);
//! 4. search its optimal accepting lasso ([`crate::graph::lasso`]);
//! 5. project it onto the agents' timed runs (Section 5.3.5).
//!
//! Every plan is re-checked before it is returned: each run against its
//! WTS, each agent's word against its formula and the collective word (Defs.
//! 5.2-5.3, composed independently by [`crate::collective`]) against the
//! team formula, with the monitor. A plan that fails is an internal error,
//! never a result.
//!
//! All durations and clock constants are integers of one tick, `1/scale`
//! with `scale` the least common multiple of every denominator.
//!
//! The local Büchi WTS is built for any [`LabelledSystem`] explored on the
//! fly; [`optimal_run`] plans one such system against one TBA (steps 2, 4
//! and 5 without a team), for clients whose systems are too large to list.

mod bisimulation;
pub mod global;
pub mod local;
mod projection;
pub mod system;
pub mod tck;

use std::collections::BTreeSet;
use std::time::{Duration, Instant};

use crate::collective::{compose, CollectiveError};
use crate::formula::Formula;
use crate::graph::lasso::{optimal_lasso, Cost, Search};
use crate::monitor::Monitor;
use crate::semantics::{Semantics, Verdict};
use crate::tba::ticked::full_mask;
use crate::tba::{translate_within, Limits, Tba, TranslateError};
use crate::time::{common_denominator, Time};
use crate::word::{TimedWord, WordError};
use crate::wts::{TimedRun, Wts, WtsError};
use global::{GlobalProduct, TeamAutomaton};
use local::{Exhausted, LocalProduct};
pub use system::{optimal_run, LabelledSystem, SystemPlan, SystemRun, SystemRunError};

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
    /// Bounds on the formulas' automata.
    pub limits: Limits,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            beta: Time::from_integer(1),
            max_states: 5_000_000,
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
    /// A product or the search outgrew the state limit.
    #[error("the {product} exceeds {limit} states (raise --max-states, or simplify the problem)")]
    TooManyStates {
        /// Which product.
        product: String,
        /// The limit.
        limit: usize,
    },
    /// A plan failed its re-check: a bug in Marmot, never a user error.
    #[error("internal error: the plan failed its re-check ({0}); please report this")]
    Recheck(String),
}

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
    pub scale: i128,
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

/// Solves Problem 5.1 (see the module docs).
///
/// # Errors
/// [`PlanError`] for ill-formed problems, formulas beyond the translation's
/// limits, products beyond `options.max_states`, or (a bug) a failed re-check.
pub fn solve(
    problem: &Problem,
    options: &Options,
    progress: &mut dyn Progress,
) -> Result<Outcome, PlanError> {
    check_propositions(problem)?;
    if options.beta.is_zero() {
        return Err(PlanError::ZeroBeta);
    }
    let mut stats = Stats::default();
    let clock = Instant::now();
    let (automata, team) = automata(problem, options)?;
    stats.timings.translate = clock.elapsed();
    stats.agent_automata = automata.iter().map(automaton_stats).collect();
    stats.team_automaton = team.as_ref().map(automaton_stats);
    let total_sets: usize = automata
        .iter()
        .chain(&team)
        .map(|t| t.acceptance().len())
        .sum();
    if total_sets > 64 {
        return Err(PlanError::TooManySets(total_sets));
    }
    let scale = scale(problem, automata.iter().chain(&team))?;
    stats.scale = scale;

    let clock = Instant::now();
    let locals = match local_products(problem, &automata, scale, options, progress, &mut stats)? {
        Ok(locals) => locals,
        Err(empty) => {
            stats.timings.local = clock.elapsed();
            return Ok(Outcome::Unsatisfiable(empty, stats));
        }
    };
    stats.timings.local = clock.elapsed();

    let clock = Instant::now();
    let local_refs: Vec<&LocalProduct> = locals.iter().collect();
    let systems: Vec<&Wts> = problem.agents.iter().map(|a| &a.wts).collect();
    let full = full_mask(total_sets);
    let inputs = (&local_refs[..], &systems[..], team.as_ref(), scale);
    let global = global_product(inputs, full, options, progress, &mut stats)?;
    stats.timings.global = clock.elapsed();

    let clock = Instant::now();
    let lasso = match optimal_lasso(&global.graph, full, cost(options.beta)?, options.max_states) {
        Search::Found(lasso, expanded) => {
            stats.search_expanded = expanded;
            lasso
        }
        Search::Empty => {
            stats.timings.search = clock.elapsed();
            return Ok(Outcome::Unsatisfiable(Emptiness::Team, stats));
        }
        Search::Exhausted(limit) => {
            return Err(PlanError::TooManyStates {
                product: "lasso search".to_string(),
                limit,
            });
        }
    };
    stats.timings.search = clock.elapsed();

    let clock = Instant::now();
    let projected =
        projection::project(&global, &local_refs, &systems, &lasso, scale).map_err(word_bug)?;
    let plan = recheck(problem, projected, scale)?;
    stats.timings.recheck = clock.elapsed();
    Ok(Outcome::Satisfiable(plan, stats))
}

/// Each agent's local Büchi WTS, reduced by bisimulation; the first agent
/// whose local product is empty instead (decided without the others).
fn local_products(
    problem: &Problem,
    automata: &[Tba],
    scale: i128,
    options: &Options,
    progress: &mut dyn Progress,
    stats: &mut Stats,
) -> Result<Result<Vec<LocalProduct>, Emptiness>, PlanError> {
    let mut locals = Vec::with_capacity(problem.agents.len());
    for (index, (agent, tba)) in problem.agents.iter().zip(automata).enumerate() {
        let product = format!("local Büchi WTS of agent `{}`", agent.name);
        let mut tick = |n| progress.explored(&product, n);
        let local = LocalProduct::build(&agent.wts, tba, scale, options.max_states, &mut tick)
            .map_err(|Exhausted(limit)| PlanError::TooManyStates {
                product: product.clone(),
                limit,
            })?;
        let mut sizes = ProductStats {
            states: local.graph.num_vertices(),
            transitions: local.graph.num_arcs(),
            live: local.live_count(),
            reduced: 0,
        };
        if local.is_empty() {
            stats.local_products.push(sizes);
            let name = agent.name.clone();
            return Ok(Err(Emptiness::Agent { index, name }));
        }
        let reduced = local.reduced();
        sizes.reduced = reduced.graph.num_vertices();
        stats.local_products.push(sizes);
        locals.push(reduced);
    }
    Ok(Ok(locals))
}

/// The global Büchi WTS of the reduced local products and the team
/// automaton, explored on the fly, then reduced by bisimulation.
fn global_product(
    (locals, systems, team, scale): (&[&LocalProduct], &[&Wts], Option<&Tba>, i128),
    full: u64,
    options: &Options,
    progress: &mut dyn Progress,
    stats: &mut Stats,
) -> Result<GlobalProduct, PlanError> {
    let mut offsets = Vec::with_capacity(locals.len());
    let mut next = 0u32;
    for l in locals {
        offsets.push(next);
        next += l.sets() as u32;
    }
    let pairs: Vec<(&Wts, &LocalProduct)> = systems
        .iter()
        .copied()
        .zip(locals.iter().copied())
        .collect();
    let team_automaton = team.map(|t| TeamAutomaton::new(t, scale, &pairs));
    let product = "global Büchi WTS".to_string();
    let mut tick = |n| progress.explored(&product, n);
    let global = GlobalProduct::build(
        locals,
        team_automaton.as_ref(),
        &offsets,
        next,
        options.max_states,
        &mut tick,
    )
    .map_err(|Exhausted(limit)| PlanError::TooManyStates {
        product: product.clone(),
        limit,
    })?;
    let reduced = global.reduced(locals, full);
    stats.global_product = Some(ProductStats {
        states: global.graph.num_vertices(),
        transitions: global.graph.num_arcs(),
        live: 0,
        reduced: reduced.graph.num_vertices(),
    });
    Ok(reduced)
}

/// A TChecker file of the symbolic products (see [`tck`]): its name, its
/// text and the labels of its acceptance condition.
pub struct TckExport {
    /// `local-<agent>.tck` or `global.tck`.
    pub name: String,
    /// The TChecker system.
    pub text: String,
    /// The labels to pass to `tck-liveness -l`.
    pub labels: Vec<String>,
}

/// The TChecker exports of every local Büchi WTS and of the global one.
///
/// # Errors
/// As [`solve`] for ill-formed problems and formulas beyond the limits.
pub fn tck_exports(problem: &Problem, options: &Options) -> Result<Vec<TckExport>, PlanError> {
    check_propositions(problem)?;
    let (automata, team) = automata(problem, options)?;
    let scale = scale(problem, automata.iter().chain(&team))?;
    let mut out: Vec<TckExport> = problem
        .agents
        .iter()
        .zip(&automata)
        .map(|(a, tba)| {
            let (text, labels) = tck::local_tck(a, tba, scale);
            TckExport {
                name: format!("local-{}.tck", a.name),
                text,
                labels,
            }
        })
        .collect();
    let (text, labels) = tck::global_tck(&problem.agents, &automata, team.as_ref(), scale);
    out.push(TckExport {
        name: "global.tck".to_string(),
        text,
        labels,
    });
    Ok(out)
}

/// The TBA of every agent's formula and of the team's.
fn automata(problem: &Problem, options: &Options) -> Result<(Vec<Tba>, Option<Tba>), PlanError> {
    let translate = |f: &Formula, who: String| {
        translate_within(f, problem.semantics, options.limits)
            .map_err(|source| PlanError::Translate { who, source })
    };
    let agents = problem
        .agents
        .iter()
        .map(|a| translate(&a.formula, format!("agent `{}`", a.name)))
        .collect::<Result<Vec<Tba>, _>>()?;
    let team = problem
        .team
        .as_ref()
        .map(|f| translate(f, "team".to_string()))
        .transpose()?;
    Ok((agents, team))
}

/// Re-checks the projection (see the module docs) and makes it a [`Plan`].
fn recheck(
    problem: &Problem,
    projected: projection::Projection,
    scale: i128,
) -> Result<Plan, PlanError> {
    let mut words = Vec::with_capacity(problem.agents.len());
    for (agent, run) in problem.agents.iter().zip(&projected.runs) {
        agent
            .wts
            .check_run(run)
            .map_err(|e: WtsError| PlanError::Recheck(format!("agent `{}`: {e}", agent.name)))?;
        let word = run.word(&agent.wts).map_err(word_bug)?;
        holds(
            &agent.formula,
            &word,
            problem.semantics,
            &format!("agent `{}`", agent.name),
        )?;
        words.push(word);
    }
    let team_word =
        compose(&words).map_err(|e: CollectiveError| PlanError::Recheck(e.to_string()))?;
    if !same_word(&team_word, &projected.team_word) {
        return Err(PlanError::Recheck(
            "the product's collective word differs from the composed one".into(),
        ));
    }
    if let Some(team) = &problem.team {
        holds(team, &team_word, problem.semantics, "team")?;
    }
    let time = |t: u64| Time::from_ticks(t, scale).ok_or(PlanError::Overflow);
    Ok(Plan {
        runs: projected.runs,
        words,
        team_word,
        prefix: time(projected.prefix_ticks)?,
        cycle: time(projected.cycle_ticks)?,
    })
}

/// Fails the re-check unless the monitor says `formula` holds on `word`.
fn holds(
    formula: &Formula,
    word: &TimedWord,
    semantics: Semantics,
    who: &str,
) -> Result<(), PlanError> {
    match Monitor::new(formula, semantics).check(word) {
        Ok(Verdict::Satisfied) => Ok(()),
        Ok(v) => Err(PlanError::Recheck(format!(
            "{who}: the monitor says {} for the planned word",
            v.name()
        ))),
        Err(e) => Err(PlanError::Recheck(format!("{who}: {e}"))),
    }
}

/// Whether two lasso words are the same infinite word.
fn same_word(a: &TimedWord, b: &TimedWord) -> bool {
    let (Some(ca), Some(cb)) = (a.cycle(), b.cycle()) else {
        return a == b;
    };
    let n = a.prefix().len().max(b.prefix().len()) + 2 * ca.letters().len().max(cb.letters().len());
    a.unroll(n)
        .is_some_and(|x| b.unroll(n).is_some_and(|y| x == y))
}

fn word_bug(e: WordError) -> PlanError {
    PlanError::Recheck(e.to_string())
}

fn automaton_stats(tba: &Tba) -> AutomatonStats {
    AutomatonStats {
        locations: tba.locations().len(),
        edges: tba.edges().len(),
        clocks: tba.clocks().len(),
        sets: tba.acceptance().len(),
    }
}

/// The tick `1/scale` common to every weight and constant, checked to give
/// every one of them (and their sums along a lasso, up to `u64`) as integers.
fn scale<'a>(
    problem: &Problem,
    automata: impl Iterator<Item = &'a Tba>,
) -> Result<i128, PlanError> {
    let mut times: Vec<Time> = problem
        .agents
        .iter()
        .flat_map(|a| a.wts.transitions().iter().map(|t| t.weight))
        .collect();
    for tba in automata {
        times.extend(tba.constants());
    }
    let scale = common_denominator(&times).ok_or(PlanError::Overflow)?;
    let fits = |t: &Time| t.to_ticks(scale).is_some_and(|v| v < i128::from(u32::MAX));
    if !times.iter().all(fits) {
        return Err(PlanError::Overflow);
    }
    Ok(scale)
}

/// β as a ratio of `u64`s.
fn cost(beta: Time) -> Result<Cost, PlanError> {
    let num = u64::try_from(beta.numer()).map_err(|_| PlanError::Overflow)?;
    let den = u64::try_from(beta.denom()).map_err(|_| PlanError::Overflow)?;
    Ok(Cost { num, den })
}

/// Each formula speaks of its own propositions; agents' propositions are disjoint.
fn check_propositions(problem: &Problem) -> Result<(), PlanError> {
    if problem.agents.is_empty() {
        return Err(PlanError::NoAgents);
    }
    let known =
        |who: String, atoms: BTreeSet<&str>, props: &BTreeSet<String>| -> Result<(), PlanError> {
            match atoms.into_iter().find(|a| !props.contains(*a)) {
                Some(atom) => Err(PlanError::UnknownProposition {
                    who,
                    atom: atom.to_string(),
                    known: props.iter().cloned().collect::<Vec<_>>().join(", "),
                }),
                None => Ok(()),
            }
        };
    let mut all = BTreeSet::new();
    for (i, a) in problem.agents.iter().enumerate() {
        known(
            format!("agent `{}`", a.name),
            a.formula.atoms(),
            &a.propositions,
        )?;
        for b in &problem.agents[..i] {
            if let Some(atom) = a.propositions.intersection(&b.propositions).next() {
                return Err(PlanError::SharedProposition {
                    atom: atom.clone(),
                    first: b.name.clone(),
                    second: a.name.clone(),
                });
            }
        }
        all.extend(a.propositions.iter().cloned());
    }
    if let Some(team) = &problem.team {
        known("team".to_string(), team.atoms(), &all)?;
    }
    Ok(())
}
