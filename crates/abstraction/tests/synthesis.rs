//! Synthesis on the abstraction (Sections 6.5.3-6.5.4) on a small coupled
//! pair whose coupling is strong enough to matter: the runs found by
//! selection (Step 3) and by the centralised product (Step 4) are checked
//! for consistency by recomputing every successor set, their words by the
//! monitor, and their laws by simulating the coupled closed loop.

mod common;

use std::collections::{BTreeMap, BTreeSet};

use abstraction::synthesis::{
    self, consistency, explore_layers, CellRun, Horizon, Options, Problem, ProductWts,
};
use abstraction::{
    Abstraction, Boundedness, CellId, Cells, Consensus, Constants, Cuboid, Decomposition,
    Discretization, Graph, Region, MAX_GRID_CELLS,
};
use common::consistency::assert_consistent;
use mitl::{parse, Monitor, Semantics, Verdict};

/// Two agents of (6.2) (path graph) with v_max = 10, λ = 0.1, d_max = 0.2,
/// δt = 0.09 ∈ [τ-, τ+] = [0.029, 0.099] over [0, 1.5]²: the ball has radius
/// 0.09 and the coupling drifts an agent by 8.6 % of its distance to the
/// other per step, so the pair cannot separate by much more than 1.
fn pair() -> Abstraction<Consensus> {
    pair_with([[1.0, 0.0], [1.5, 0.5]], [[0.0, 1.0], [0.5, 1.5]])
}

/// [`pair`] with the goal boxes `[lo, hi]` of agents 1 and 2.
fn pair_with(goal1: [[f64; 2]; 2], goal2: [[f64; 2]; 2]) -> Abstraction<Consensus> {
    let graph = Graph::path(2).expect("path");
    let bounds = Boundedness::with_margin(&graph, 10.0, 0.01).expect("bounds");
    let constants = Constants::consensus(&graph, &bounds);
    let disc = Discretization::check(constants, 0.1, 10.0, 0.2, 0.09).expect("(6.9) holds");
    let serve = |agent: usize, s: &str| BTreeMap::from([(agent, BTreeSet::from([s.to_string()]))]);
    let regions = vec![
        Region::new(
            "goal1",
            goal1[0].to_vec(),
            goal1[1].to_vec(),
            serve(0, "goal1"),
        )
        .expect("box"),
        Region::new(
            "goal2",
            goal2[0].to_vec(),
            goal2[1].to_vec(),
            serve(1, "goal2"),
        )
        .expect("box"),
    ];
    let s = Decomposition::new(2, 2, regions).expect("S");
    let roi = Cuboid::new(vec![0.0, 0.0], vec![1.5, 1.5]).expect("box");
    let cells = Cells::compliant(roi, 0.2, &s, MAX_GRID_CELLS).expect("cells");
    Abstraction::new(Consensus::new(graph, 2), cells, disc).expect("abstraction")
}

const START: [[f64; 2]; 2] = [[0.3, 0.75], [1.2, 0.75]];

fn problem<'a>(abs: &'a Abstraction<Consensus>, formulas: [&str; 2]) -> Problem<'a, Consensus> {
    Problem {
        abstraction: abs,
        initial: START
            .iter()
            .map(|p| abs.cell_of(p).expect("inside"))
            .collect(),
        formulas: formulas
            .iter()
            .map(|f| parse(f).expect("formula"))
            .collect(),
        semantics: Semantics::Weak,
    }
}

/// The word of agent `i`'s run satisfies its formula, checked by the monitor.
fn assert_words(problem: &Problem<'_, Consensus>, words: &[mitl::TimedWord]) {
    for (w, f) in words.iter().zip(&problem.formulas) {
        assert_eq!(
            Monitor::new(f, problem.semantics).check(w),
            Ok(Verdict::Satisfied)
        );
    }
}

/// The closed loop (6.2) under the synthesised laws lands every agent in its
/// planned cell at every step (checked here from the simulated positions)
/// and its service word satisfies its formula.
fn assert_closed_loop(problem: &Problem<'_, Consensus>, runs: &[CellRun]) {
    let abs = problem.abstraction;
    let x0: Vec<f64> = START.iter().flatten().copied().collect();
    let samples = 4;
    let lp = synthesis::simulate(abs, &x0, runs, samples).expect("closed loop");
    let h = Horizon::of(runs);
    for k in 0..=h.steps() {
        for (i, run) in runs.iter().enumerate() {
            let x = &lp.states[k * samples][2 * i..2 * i + 2];
            let planned = if k == h.steps() {
                run.at(h.prefix)
            } else {
                run.at(k)
            };
            let gap = abs.cells().cell(planned).bounds.distance(x);
            assert!(gap <= 1e-9 * 0.2, "agent {i} at step {k} misses by {gap}");
        }
    }
    assert!(lp.max_input.iter().all(|&u| u <= 10.0));
    synthesis::verify(&lp, &problem.formulas, problem.semantics).expect("service words hold");
    // The check can fail: the negated tasks are violated by the same words.
    let negated: Vec<mitl::Formula> = problem
        .formulas
        .iter()
        .cloned()
        .map(mitl::Formula::not)
        .collect();
    assert!(matches!(
        synthesis::verify(&lp, &negated, problem.semantics),
        Err(synthesis::SynthesisError::Bug(_))
    ));
}

const TASKS: [&str; 2] = ["F[0.9,1.8] goal1", "F[0.9,1.8] goal2"];

/// Two corners the agents can reach side by side: each plans first against
/// the other frozen in its start cell, then (if that is inconsistent)
/// against the other's run; a consistent selection is found.
#[test]
fn selection_finds_consistent_accepting_runs_realised_by_the_laws() {
    let abs = pair_with([[0.2, 0.2], [0.5, 0.5]], [[1.0, 0.2], [1.3, 0.5]]);
    let problem = problem(&abs, TASKS);
    let options = Options {
        selections: 10,
        seed: 7,
        max_states: 1_000_000,
        ..Options::default()
    };
    let result = synthesis::synthesize(&problem, &options).expect("synthesis");
    assert!(result.centralized.is_none(), "{:?}", result.selections);
    let (runs, words) = result.runs.expect("satisfiable");
    let last = result.selections.last().expect("a selection");
    assert!(last.inconsistency.is_none() && last.unsatisfiable.is_empty());
    assert_consistent(&abs, &runs);
    assert_words(&problem, &words);
    assert_closed_loop(&problem, &runs);
}

/// Recurrence, which an unbounded `G` over an until makes (Step 1 is the
/// TBA of the formula, so every MITL task is exact): agent 1 must be in
/// its goal at least every 0.45 (5 steps) and out of it as often, agent 2
/// in and out of its goal infinitely often. Each cycle must leave and
/// re-enter a goal; the runs are consistent, the monitor accepts the words
/// and the laws realise them, both by selection and by Step 4 alone.
#[test]
fn recurrence_tasks_are_synthesised_with_cycles_through_the_goals() {
    let abs = pair_with([[0.2, 0.2], [0.5, 0.5]], [[1.0, 0.2], [1.3, 0.5]]);
    let tasks = [
        "G F[0,0.45] goal1 && G F[0,0.45] !goal1",
        "G F goal2 && G F !goal2",
    ];
    let problem = problem(&abs, tasks);
    for selections in [10, 0] {
        let options = Options {
            selections,
            seed: 7,
            max_states: 1_000_000,
            ..Options::default()
        };
        let result = synthesis::synthesize(&problem, &options).expect("synthesis");
        assert_eq!(result.centralized.is_some(), selections == 0);
        let (runs, words) = result.runs.expect("satisfiable");
        for (i, run) in runs.iter().enumerate() {
            let inside = |l: &CellId| !abs.cells().services(i, *l).is_empty();
            assert!(run.cycle.iter().any(inside) && !run.cycle.iter().all(inside));
        }
        assert_consistent(&abs, &runs);
        assert_words(&problem, &words);
        assert_closed_loop(&problem, &runs);
    }
}

/// Goals that pull the pair apart against the coupling: whichever step
/// finds the runs (selection or the centralised product), they are
/// consistent, satisfy the formulas and are realised by the laws.
#[test]
fn strongly_coupled_goals_are_synthesised_consistently() {
    let abs = pair();
    let problem = problem(&abs, TASKS);
    let options = Options {
        selections: 4,
        seed: 7,
        max_states: 1_000_000,
        ..Options::default()
    };
    let result = synthesis::synthesize(&problem, &options).expect("synthesis");
    let (runs, words) = result.runs.expect("satisfiable");
    if result.centralized.is_none() {
        let last = result.selections.last().expect("a selection");
        assert!(last.inconsistency.is_none());
    }
    assert_consistent(&abs, &runs);
    assert_words(&problem, &words);
    assert_closed_loop(&problem, &runs);
}

#[test]
fn centralized_product_finds_runs_when_no_selection_is_allowed() {
    let abs = pair();
    let problem = problem(&abs, TASKS);
    let options = Options {
        selections: 0,
        seed: 7,
        max_states: 1_000_000,
        ..Options::default()
    };
    let result = synthesis::synthesize(&problem, &options).expect("synthesis");
    let central = result.centralized.expect("Step 4 ran");
    assert!(central.buchi_states > 100);
    let (runs, words) = result.runs.expect("satisfiable");
    assert_consistent(&abs, &runs);
    assert_words(&problem, &words);
    assert_closed_loop(&problem, &runs);
}

/// Both agents in far corners at the same times: the coupling keeps the
/// pair close (the drift, 8.6 % of their distance per step, exceeds the
/// ball's radius 0.09 beyond about 1.05 apart), and the corners are at
/// least 1.56 apart. Independently of the planner, no reachable tuple of
/// `T_p` has both agents in their goals; so no run satisfies both
/// `G[1,1.8]` tasks, and Step 4 must say so after the selections fail.
#[test]
fn coupling_makes_simultaneous_far_goals_unsatisfiable() {
    let abs = pair_with([[1.3, 0.0], [1.5, 0.2]], [[0.0, 1.3], [0.2, 1.5]]);
    let problem = problem(&abs, ["G[1,1.8] goal1", "G[1,1.8] goal2"]);
    let (tuples, _) =
        synthesis::product::reachable(&mut ProductWts::new(&abs), &problem.initial, 1_000_000)
            .expect("small");
    let both = tuples.iter().any(|t| {
        !abs.cells().services(0, CellId(t[0] as usize)).is_empty()
            && !abs.cells().services(1, CellId(t[1] as usize)).is_empty()
    });
    assert!(!both, "the set-up no longer separates the pair");
    let options = Options {
        selections: 3,
        seed: 1,
        max_states: 1_000_000,
        ..Options::default()
    };
    let result = synthesis::synthesize(&problem, &options).expect("synthesis");
    assert!(result.runs.is_none());
    assert_eq!(result.selections.len(), 3);
    let central = result.centralized.expect("Step 4 ran");
    assert!(central.buchi_states <= tuples.len() * 64);
}

#[test]
fn an_inconsistent_pair_of_runs_is_reported_at_its_first_bad_step() {
    let abs = pair();
    let problem = problem(&abs, TASKS);
    let start = problem.initial.clone();
    let far = abs.cell_of(&[1.45, 1.45]).expect("inside");
    let runs = vec![
        CellRun::stay(start[0]),
        CellRun {
            prefix: vec![start[1]],
            cycle: vec![far],
        },
    ];
    let e = consistency::check(&abs, &runs).expect_err("a jump across the region");
    assert_eq!((e.agent, e.step, e.to), (1, 0, far));
    // Realising such runs is refused: the jump has no feedback law.
    let x0: Vec<f64> = START.iter().flatten().copied().collect();
    assert!(matches!(
        synthesis::simulate(&abs, &x0, &runs, 2),
        Err(synthesis::SynthesisError::Bug(_))
    ));
    // Staying put is consistent only where the coupling allows it: the
    // pair's drift at 0.9 apart moves each ball by 0.077 < 0.09, so yes.
    let stay: Vec<CellRun> = start.iter().map(|&l| CellRun::stay(l)).collect();
    assert_consistent(&abs, &stay);
    assert!(consistency::check(&abs, &stay).is_ok());
}

#[test]
fn layers_of_the_product_grow_from_the_initial_tuple() {
    let abs = pair();
    let problem = problem(&abs, TASKS);
    let mut product = ProductWts::new(&abs);
    let layers = explore_layers(&mut product, &problem.initial, 4, 1_000_000);
    assert_eq!(layers.stopped_at, None);
    assert_eq!(layers.layers[0].states, 1);
    // Layer 1 is the product of the agents' successor sets.
    let nb = |i: usize| vec![problem.initial[1 - i]];
    let expected: usize = (0..2)
        .map(|i| abs.successors(i, problem.initial[i], &nb(i)).len())
        .product();
    assert_eq!(layers.layers[1].states, expected);
    for w in layers.layers.windows(2) {
        assert!(w[1].states >= 1 && w[1].transitions >= w[0].states);
    }
    let stopped = explore_layers(&mut product, &problem.initial, 4, expected - 1);
    assert_eq!(stopped.stopped_at, Some(1));
    // Counted before enumerating: the initial tuple alone has `expected`
    // successors, more than the limit.
    assert_eq!(stopped.successors_over_limit, Some(expected as u128));
    assert_eq!(
        product.successor_count(&[problem.initial[0].0 as u32, problem.initial[1].0 as u32]),
        expected as u128
    );
}
