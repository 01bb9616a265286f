//! The layered exploration of the product WTS `T_p` (Def. 6.3) that Table
//! 6.1 of the thesis times: reachable cell tuples step by step, with every
//! agent's successors of Def. 6.2 computed on the fly.
//!
//! `cargo bench -p abstraction --bench product`; a bench binary (each case
//! runs once: one case takes seconds). Results in `docs/benchmarks.md`
//! ("Coupled synthesis: exploration of T_p"). Progress lines (the case, its
//! layers done) on standard error; `-- --quiet` for none.

#![allow(missing_docs)]

use std::time::Instant;

use abstraction::synthesis::{explore_layers, ProductWts};
use abstraction::{
    Abstraction, Boundedness, CellId, Cells, Consensus, Constants, Cuboid, Decomposition,
    Discretization, Graph, MAX_GRID_CELLS,
};

/// The path of `n` agents with consensus (6.2), λ = 0.1, d_max = 0.25 and
/// the ball radius λ v_max δt = 0.1 (one cell per step), over `roi`.
fn path(n: usize, v_max: f64, dt: f64, lo: [f64; 2], hi: [f64; 2]) -> Abstraction<Consensus> {
    let graph = Graph::path(n).expect("path");
    let bounds = Boundedness::with_margin(&graph, v_max, 0.01).expect("bounds");
    let constants = Constants::consensus(&graph, &bounds);
    let disc = Discretization::check(constants, 0.1, v_max, 0.25, dt).expect("(6.9)");
    let roi = Cuboid::new(lo.to_vec(), hi.to_vec()).expect("box");
    let s = Decomposition::new(n, 2, Vec::new()).expect("S");
    let cells = Cells::compliant(roi, 0.25, &s, MAX_GRID_CELLS).expect("cells");
    Abstraction::new(Consensus::new(graph, 2), cells, disc).expect("abstraction")
}

fn run(name: &str, abs: &Abstraction<Consensus>, start: &[[f64; 2]], steps: usize, limit: usize) {
    let initial: Vec<CellId> = start
        .iter()
        .map(|p| abs.cell_of(p).expect("inside"))
        .collect();
    let mut product = ProductWts::new(abs);
    progress::stage(&format!("exploring T_p, {name}"));
    let clock = Instant::now();
    let layers = explore_layers(&mut product, &initial, steps, limit);
    let seconds = clock.elapsed().as_secs_f64();
    let mut stored: usize = layers.layers.iter().map(|l| l.states).sum();
    if layers.stopped_at.is_some() {
        stored += limit + 1;
    }
    println!(
        "{name}: {} agents, {} cells, δt = {:e}",
        start.len(),
        abs.cells().len(),
        abs.discretization().dt
    );
    for l in layers.layers.iter().skip(1) {
        println!(
            "  step {:>2}: {:>9} states, {:>10} transitions, {:>8.3} s, {:>7.2} µs/state",
            l.step,
            l.states,
            l.transitions,
            l.seconds,
            1e6 * l.seconds / l.states as f64
        );
    }
    if let Some(k) = layers.stopped_at {
        println!("  step {k:>2}: stopped at the limit of {limit} states");
    }
    println!(
        "  total: {stored} states stored in {seconds:.3} s: {:.2} µs per state; thesis 1105 s / 74546 states = 14.8 ms per state, ratio {:.0}",
        1e6 * seconds / stored as f64,
        (1105.0 / 74546.0) / (seconds / stored as f64)
    );
}

fn main() {
    let _progress = progress::BenchArgs::from_env().printer("bench product");
    // Section 6.6 as in scenarios/thesis/ch6-five-agents.toml (without the
    // regions, which only add cells near their faces).
    let thesis = path(5, 1e4, 1e-4, [-4.0, -7.0], [8.0, 7.0]);
    let start = [[-2.0, 4.0], [0.0, 5.0], [4.7, 5.0], [6.0, 3.0], [4.0, -5.0]];
    run("Section 6.6", &thesis, &start, 15, 2_000_000);
    // Ten agents on a path, one unit apart: v_max = 1e6 so that d_max = 0.25
    // satisfies (6.8) for the larger K2; δt = 1e-6 keeps the radius 0.1.
    let ten = path(10, 1e6, 1e-6, [-2.0, -3.0], [12.0, 3.0]);
    let start: Vec<[f64; 2]> = (0..10).map(|i| [i as f64 + 0.05, 0.05]).collect();
    run("ten agents", &ten, &start, 15, 2_000_000);
}
