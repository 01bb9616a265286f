//! Simulation speed of the closed loop against the number of agents.
//!
//! For each N, a random feasible team on a random tree and random plants (the
//! fixtures of the tests), simulated for `SIMULATED` seconds with
//! rtol = 1e-6, atol = 1e-8, dense output at 10 Hz, and timed. Prints a
//! Markdown table: simulated seconds per wall-clock second, steps, and the
//! cost of one agent's law plus plant per right-hand-side evaluation.
//!
//! `cargo bench -p control --bench formation` (add `-- 4 10` to pick sizes).

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

const SIMULATED: f64 = 10.0;

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![4, 10, 30, 100, 300, 1000]
    } else {
        sizes
    };
    println!("| N | simulated s | wall s | simulated s / wall s | steps (rejected) | rhs evaluations | ns per agent per rhs |");
    println!("|---:|---:|---:|---:|---:|---:|---:|");
    for n in sizes {
        row(n);
    }
}

fn row(n: usize) {
    let problem = common::random_problem(n, n as u64, 0.0);
    let formation = problem
        .validate()
        .unwrap_or_else(|e| panic!("N = {n}: {e:?}"));
    let bodies = common::bodies(n, 1000 + n as u64);
    let outputs = common::outputs(SIMULATED, 10.0);
    let solver = common::solver();
    let started = Instant::now();
    let trace = common::run(&problem, &formation, &bodies, &solver, &outputs)
        .unwrap_or_else(|e| panic!("N = {n}: {e}"));
    let wall = started.elapsed().as_secs_f64();
    let s = trace.stats;
    let per_agent = wall * 1e9 / (s.rhs_evaluations as f64 * n as f64);
    println!(
        "| {n} | {SIMULATED} | {wall:.3} | {:.3} | {} ({}) | {} | {per_agent:.0} |",
        SIMULATED / wall,
        s.accepted,
        s.rejected,
        s.rhs_evaluations
    );
}
