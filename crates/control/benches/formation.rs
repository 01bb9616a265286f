//! Simulation speed and accuracy of the closed loop against the number of
//! agents, explicit Dormand–Prince 5(4) against the linearly implicit
//! ROS34PW2 with the tree-structured Jacobian (1 and 2 threads).
//!
//! For each N, a random feasible team on a random tree and random plants (the
//! fixtures of the tests), simulated for `SIMULATED` seconds with
//! rtol = 1e-6, atol = 1e-8, dense output at 10 Hz, and timed once per
//! integrator; Theorem 3.1's envelopes are verified on every trace. Prints a
//! Markdown table. With `--accuracy`, a second table: the largest state error
//! at the output samples of each integrator against Dormand–Prince at
//! rtol = 1e-10, atol = 1e-12 (Section 3.6's team and random teams).
//!
//! `cargo bench -p control --bench formation` (add sizes, e.g. `-- 4 100`,
//! `--no-explicit` to skip the slow explicit runs, `--accuracy`,
//! `--jacobian-reuse=K` for a new Jacobian every K accepted steps, default 4;
//! `--quiet` for no progress lines on standard error).

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use control::formation::{Integrator, Problem, Trace};
use dynamics::{Dopri5, RigidBody};

const SIMULATED: f64 = 10.0;

fn main() {
    let bench = progress::BenchArgs::from_env();
    let args = &bench.rest;
    let sizes: Vec<usize> = args.iter().filter_map(|a| a.parse().ok()).collect();
    let sizes = if sizes.is_empty() {
        vec![4, 10, 30, 100, 300, 1000]
    } else {
        sizes
    };
    let explicit = !args.iter().any(|a| a == "--no-explicit");
    let reuse = args
        .iter()
        .find_map(|a| a.strip_prefix("--jacobian-reuse="))
        .map(|k| {
            k.parse()
                .ok()
                .filter(|&k| k > 0)
                .unwrap_or_else(|| panic!("--jacobian-reuse={k}: a positive integer"))
        });
    let _progress = bench.printer("bench formation");
    println!("| N | integrator | wall s | simulated s / wall s | vs explicit | steps (rejected) | step min / max s | rhs evaluations | Jacobians | factorisations | envelope violations | min margin |");
    println!("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for &n in &sizes {
        speed(n, explicit, reuse);
    }
    if args.iter().any(|a| a == "--accuracy") {
        accuracy();
    }
}

/// A random team of `n` agents and its plants.
fn team(n: usize) -> (Problem, Vec<RigidBody>) {
    (
        common::random_problem(n, n as u64, 0.0),
        common::bodies(n, 1000 + n as u64),
    )
}

/// The linearly implicit integrator of the tests on `threads` threads, with
/// a new Jacobian every `reuse` accepted steps when given.
fn stiff(threads: usize, reuse: Option<u32>) -> Integrator {
    match common::stiff_solver(threads) {
        Integrator::LinearlyImplicit {
            mut solver,
            threads,
        } => {
            solver.jacobian_reuse = reuse.unwrap_or(solver.jacobian_reuse);
            Integrator::LinearlyImplicit { solver, threads }
        }
        explicit => explicit,
    }
}

fn speed(n: usize, explicit: bool, reuse: Option<u32>) {
    let (problem, bodies) = team(n);
    let formation = problem
        .validate()
        .unwrap_or_else(|e| panic!("N = {n}: {e:?}"));
    let outputs = common::outputs(SIMULATED, 10.0);
    let mut runs: Vec<(&str, Integrator)> = Vec::new();
    if explicit {
        runs.push(("Dormand–Prince 5(4)", common::solver().into()));
    }
    runs.push(("ROS34PW2, 1 thread", stiff(1, reuse)));
    runs.push(("ROS34PW2, 2 threads", stiff(2, reuse)));
    let mut baseline = None;
    for (name, solver) in runs {
        progress::stage(&format!("N = {n}, {name}"));
        let started = Instant::now();
        let trace = common::run(&problem, &formation, &bodies, solver, &outputs)
            .unwrap_or_else(|e| panic!("N = {n}, {name}: {e}"));
        let wall = started.elapsed().as_secs_f64();
        let v = common::check(&problem, &formation, &trace);
        let base = *baseline.get_or_insert(wall);
        let s = trace.stats;
        println!(
            "| {n} | {name} | {wall:.3} | {:.3} | {:.1}× | {} ({}) | {:.1e} / {:.1e} | {} | {} | {} | {} | {:.3} |",
            SIMULATED / wall,
            base / wall,
            s.accepted,
            s.rejected,
            s.smallest_step,
            s.largest_step,
            s.rhs_evaluations,
            s.jacobians,
            s.factorizations,
            v.envelope_violations(),
            v.min_envelope_margin()
        );
    }
}

/// The largest absolute difference between two traces' states.
fn max_error(a: &Trace, b: &Trace) -> f64 {
    a.states
        .iter()
        .zip(&b.states)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max)
}

fn accuracy() {
    println!();
    println!("| team | max error Dormand–Prince 5(4) | max error ROS34PW2 |");
    println!("|---|---:|---:|");
    let reference = Dopri5 {
        rtol: 1e-10,
        atol: 1e-12,
        ..Dopri5::default()
    };
    let mut teams = vec![(
        "Section 3.6".to_string(),
        common::thesis_problem(),
        common::bodies(4, 2019),
    )];
    for n in [10, 30, 100] {
        let (problem, bodies) = team(n);
        teams.push((format!("random, N = {n}"), problem, bodies));
    }
    let outputs = common::outputs(SIMULATED, 10.0);
    for (name, problem, bodies) in teams {
        let formation = problem
            .validate()
            .unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let run = |solver: Integrator| {
            common::run(&problem, &formation, &bodies, solver, &outputs)
                .unwrap_or_else(|e| panic!("{name}: {e}"))
        };
        let exact = run(reference.into());
        let explicit = max_error(&run(common::solver().into()), &exact);
        let implicit = max_error(&run(common::stiff_solver(2)), &exact);
        println!("| {name} | {explicit:.1e} | {implicit:.1e} |");
    }
}
