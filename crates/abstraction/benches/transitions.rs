//! Successor computation of Def. 6.2 per (agent, cell tuple): the work the
//! product exploration of Table 6.1 repeats for every agent of every
//! reachable product state.
//!
//! `cargo bench -p abstraction --bench transitions`; the results are in
//! `docs/benchmarks.md` ("Abstraction: successors").

#![allow(missing_docs)]

use std::time::Duration;

use abstraction::{Abstraction, CellId, Coupling};
use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use dynamics::SplitMix64;

#[path = "../tests/common/mod.rs"]
mod common;

/// Random `(agent, own, neighbour cells)` tuples whose cells lie within
/// `spread` grid cells of each other, like the configurations of agents a
/// few cells apart.
fn tuples<C: Coupling>(
    abs: &Abstraction<C>,
    count: usize,
    spread: f64,
) -> Vec<(usize, CellId, Vec<CellId>)> {
    let mut rng = SplitMix64::new(2019);
    let roi = abs.cells().roi().clone();
    let side = abs.discretization().d_max / 2f64.sqrt();
    let point = |rng: &mut SplitMix64, around: &[f64]| -> Vec<f64> {
        (0..roi.dim())
            .map(|a| {
                (around[a] + rng.uniform(-spread, spread) * side).clamp(roi.lo()[a], roi.hi()[a])
            })
            .collect()
    };
    let graph = abs.coupling().graph();
    (0..count)
        .map(|_| {
            let agent = rng.below(graph.agents());
            let centre: Vec<f64> = (0..roi.dim())
                .map(|a| rng.uniform(roi.lo()[a], roi.hi()[a]))
                .collect();
            let own = abs.cells().locate(&centre).expect("inside");
            let nb = graph
                .neighbours(agent)
                .iter()
                .map(|_| {
                    abs.cells()
                        .locate(&point(&mut rng, &centre))
                        .expect("inside")
                })
                .collect();
            (agent, own, nb)
        })
        .collect()
}

fn bench_abstraction<C: Coupling>(c: &mut Criterion, name: &str, abs: &Abstraction<C>) {
    let cases = tuples(abs, 1000, 8.0);
    let successors: usize = cases
        .iter()
        .map(|(i, l, nb)| abs.successors(*i, *l, nb).len())
        .sum();
    eprintln!(
        "{name}: {} cells, δt = {:e}, radius {:.4}, {:.2} successors per tuple",
        abs.cells().len(),
        abs.discretization().dt,
        abs.discretization().radius(),
        successors as f64 / cases.len() as f64
    );
    let mut group = c.benchmark_group("successors");
    group.throughput(Throughput::Elements(cases.len() as u64));
    group.bench_function(BenchmarkId::from_parameter(name), |b| {
        b.iter(|| {
            let mut total = 0;
            for (agent, own, nb) in &cases {
                total += abs.successors(*agent, *own, black_box(nb)).len();
            }
            total
        })
    });
    group.finish();
}

fn successors(c: &mut Criterion) {
    bench_abstraction(c, "section-6.6, λ=0.1", &common::thesis_abstraction());
    bench_abstraction(
        c,
        "section-6.6, λ=0.5, v_max=4e4",
        &common::thesis_abstraction_with(0.5, 4e4),
    );
    let graph = abstraction::Graph::path(5).expect("path");
    let sine = common::Sine { graph, dim: 2 };
    let constants = sine.constants();
    let disc = abstraction::Discretization::choose(
        constants,
        0.1,
        0.9 * constants.m,
        0.02,
        abstraction::TimeStep::Largest,
    )
    .expect("feasible");
    let roi = abstraction::Cuboid::new(vec![0.0, 0.0], vec![2.0, 2.0]).expect("box");
    let s = abstraction::Decomposition::new(5, 2, Vec::new()).expect("S");
    let cells =
        abstraction::Cells::compliant(roi, 0.02, &s, abstraction::MAX_GRID_CELLS).expect("cells");
    let abs = Abstraction::new(sine, cells, disc).expect("abstraction");
    bench_abstraction(c, "sine coupling (6.6), RK4 reference", &abs);
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    targets = successors
}
criterion_main!(benches);
