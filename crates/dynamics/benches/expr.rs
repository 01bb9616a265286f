//! Expression tapes against the same models written in Rust: one
//! right-hand side on `f64`, one on `Dual64` (one Jacobian column, as the
//! NMPC's column-by-column sensitivities use it), and the whole Jacobian
//! `[A B]` by `DualSVec64<8>` ([`dynamics::Jacobians`]), for the Section 4.4
//! agent (2 states, 2 inputs) and the App. E vehicle in error coordinates
//! (3 states, 3 inputs).
//!
//! `cargo bench -p dynamics --bench expr`; the results are in
//! `docs/benchmarks.md` ("Expression models").

#![allow(missing_docs)]

use std::time::Duration;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dynamics::expr::ExprModel;
use dynamics::models::{AuvErrorKinematics, Section44Agent};
use dynamics::{Jacobians, Model};
use num_dual::Dual64;

const NO_PARAMS: &[(&str, f64)] = &[];

fn section44() -> ExprModel {
    ExprModel::new(
        2,
        2,
        &[
            "(0.1 - 0.1*exp(-x2))/(1 + exp(-x2)) + 0.25*x1^2 + 2*u1",
            "0.25*x1^2 + u2 + 0.1*u2^3",
        ],
        NO_PARAMS,
    )
    .expect("the Section 4.4 agent compiles")
}

fn vehicle() -> ExprModel {
    ExprModel::new(
        3,
        3,
        &[
            "sqrt(1 - x3^2)*u1",
            "u2",
            "-x3*sqrt(1 - x3^2)*u1/x1 - sqrt(1 - x3^2)*u3",
        ],
        NO_PARAMS,
    )
    .expect("the App. E vehicle compiles")
}

/// One pair "hand-written / expression" of benchmarks of `rhs` and of the
/// Jacobians at `(x, u)`.
fn pair<A: Model, B: Model>(
    c: &mut Criterion,
    name: &str,
    rust: &A,
    expr: &B,
    x: &[f64],
    u: &[f64],
) {
    let mut g = c.benchmark_group(format!("{name}/rhs f64"));
    let mut dx = vec![0.0; rust.state_dim()];
    g.bench_function("rust", |b| {
        b.iter(|| rust.rhs(0.0, black_box(x), black_box(u), &mut dx))
    });
    g.bench_function("tape", |b| {
        b.iter(|| expr.rhs(0.0, black_box(x), black_box(u), &mut dx))
    });
    g.finish();
    let mut g = c.benchmark_group(format!("{name}/rhs Dual64"));
    let xd: Vec<Dual64> = x
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            if i == 0 {
                Dual64::from(v).derivative()
            } else {
                Dual64::from(v)
            }
        })
        .collect();
    let ud: Vec<Dual64> = u.iter().map(|&v| Dual64::from(v)).collect();
    let mut dxd = vec![Dual64::from(0.0); rust.state_dim()];
    g.bench_function("rust", |b| {
        b.iter(|| rust.rhs(0.0, black_box(&xd), black_box(&ud), &mut dxd))
    });
    g.bench_function("tape", |b| {
        b.iter(|| expr.rhs(0.0, black_box(&xd), black_box(&ud), &mut dxd))
    });
    g.finish();
    let mut g = c.benchmark_group(format!("{name}/jacobian DualSVec64<8>"));
    let mut jr = Jacobians::new(rust);
    g.bench_function("rust", |b| {
        b.iter(|| jr.evaluate(rust, 0.0, black_box(x), black_box(u)))
    });
    let mut je = Jacobians::new(expr);
    g.bench_function("tape", |b| {
        b.iter(|| je.evaluate(expr, 0.0, black_box(x), black_box(u)))
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    pair(
        c,
        "section44",
        &Section44Agent,
        &section44(),
        &[-3.0, 2.9],
        &[0.5, -0.7],
    );
    pair(
        c,
        "vehicle",
        &AuvErrorKinematics::default(),
        &vehicle(),
        &[2.0, 1.0, 0.6],
        &[0.5, -0.2, 0.3],
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);
