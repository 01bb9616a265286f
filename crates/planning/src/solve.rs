//! [`solve`]: Problem 5.1 by the steps of Section 5.3 (see the crate
//! docs), each plan re-checked by the monitor before it is returned.

use std::collections::BTreeSet;
use std::time::Instant;

use mitl::collective::{compose, CollectiveError};
use mitl::formula::Formula;
use mitl::monitor::Monitor;
use mitl::semantics::{Semantics, Verdict};
use mitl::tba::ticked::full_mask;
use mitl::tba::{translate_within, Tba};
use mitl::time::Time;
use mitl::word::{TimedWord, WordError};
use mitl::wts::{Wts, WtsError};

use crate::budget::Exceeded;
use crate::global::{GlobalProduct, TeamAutomaton};
use crate::lasso::{optimal_lasso, Cost, Search};
use crate::local::LocalProduct;
use crate::outcome::{AutomatonStats, Emptiness, Outcome, Plan, ProductStats, Stats};
use crate::problem::{Options, PlanError, Problem, Progress};
use crate::projection::{self, Projection};
use crate::scale::TickScale;

/// Solves Problem 5.1 (see the crate docs).
///
/// # Errors
/// [`PlanError`] for ill-formed problems, formulas beyond the translation's
/// limits, products or the search beyond `options.max_states` or
/// `options.max_bytes`, or (a bug) a failed re-check.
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
    let scale = tick_scale(problem, automata.iter().chain(&team))?;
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
    let lasso = match optimal_lasso(&global.graph, full, cost(options.beta)?, options.budget()) {
        Search::Found(lasso, expanded) => {
            stats.search_expanded = expanded;
            lasso
        }
        Search::Empty => {
            stats.timings.search = clock.elapsed();
            return Ok(Outcome::Unsatisfiable(Emptiness::Team, stats));
        }
        Search::Exhausted(e) => return Err(exceeded("lasso search".to_string(), e)),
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
    scale: TickScale,
    options: &Options,
    progress: &mut dyn Progress,
    stats: &mut Stats,
) -> Result<Result<Vec<LocalProduct>, Emptiness>, PlanError> {
    let mut locals = Vec::with_capacity(problem.agents.len());
    for (index, (agent, tba)) in problem.agents.iter().zip(automata).enumerate() {
        let product = format!("local Büchi WTS of agent `{}`", agent.name);
        let mut tick = |n| progress.explored(&product, n);
        let local = LocalProduct::build(&agent.wts, tba, scale, options.budget(), &mut tick)
            .map_err(|e| exceeded(product.clone(), e))?;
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
    (locals, systems, team, scale): (&[&LocalProduct], &[&Wts], Option<&Tba>, TickScale),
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
        options.budget(),
        &mut tick,
    )
    .map_err(|e| exceeded(product.clone(), e))?;
    let reduced = global.reduced(locals, full);
    stats.global_product = Some(ProductStats {
        states: global.graph.num_vertices(),
        transitions: global.graph.num_arcs(),
        live: 0,
        reduced: reduced.graph.num_vertices(),
    });
    Ok(reduced)
}

/// The error of `product` reaching a limit of its budget.
fn exceeded(product: String, e: Exceeded) -> PlanError {
    match e {
        Exceeded::States(limit) => PlanError::TooManyStates { product, limit },
        Exceeded::Bytes { limit, states } => PlanError::TooManyBytes {
            product,
            limit,
            states,
        },
    }
}

/// The TBA of every agent's formula and of the team's.
pub(crate) fn automata(
    problem: &Problem,
    options: &Options,
) -> Result<(Vec<Tba>, Option<Tba>), PlanError> {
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
fn recheck(problem: &Problem, projected: Projection, scale: TickScale) -> Result<Plan, PlanError> {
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
    Ok(Plan {
        runs: projected.runs,
        words,
        team_word,
        prefix: scale.time(projected.prefix_ticks),
        cycle: scale.time(projected.cycle_ticks),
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
pub(crate) fn tick_scale<'a>(
    problem: &Problem,
    automata: impl Iterator<Item = &'a Tba>,
) -> Result<TickScale, PlanError> {
    let mut times: Vec<Time> = problem
        .agents
        .iter()
        .flat_map(|a| a.wts.transitions().iter().map(|t| t.weight))
        .collect();
    for tba in automata {
        times.extend(tba.constants());
    }
    let scale = TickScale::of(&times).ok_or(PlanError::Overflow)?;
    let fits = |t: &Time| scale.ticks(t).is_some_and(|v| v < i128::from(u32::MAX));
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
pub(crate) fn check_propositions(problem: &Problem) -> Result<(), PlanError> {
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
