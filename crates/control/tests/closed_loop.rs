//! The closed loop on Section 3.6 and on small random trees: Theorem 3.1's
//! envelopes hold at every sample.

mod common;

use control::formation::{simulate, verify, Problem};
use dynamics::Dopri5;

fn run(problem: &Problem, seed: u64, duration: f64, rate: f64) -> control::formation::Verification {
    let formation = problem.validate().unwrap_or_else(|e| panic!("{e:?}"));
    let bodies = common::bodies(problem.initial.len(), seed);
    let outputs: Vec<f64> = (0..=(duration * rate).round() as usize)
        .map(|k| k as f64 / rate)
        .collect();
    let solver = Dopri5 {
        rtol: 1e-6,
        atol: 1e-8,
        ..Dopri5::default()
    };
    let started = std::time::Instant::now();
    let trace = simulate(
        &formation,
        &bodies,
        &problem.initial_state(),
        &solver,
        &outputs,
        0.01,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let rho_v: Vec<_> = formation.agents().iter().map(|a| a.rho_v).collect();
    let v = verify(problem.graph.edges(), &problem.edges, &rho_v, &trace, 1e6);
    eprintln!("{:?} in {:?}: {v:?}", trace.stats, started.elapsed());
    v
}

#[test]
fn thesis_section_3_6() {
    let v = run(&common::thesis_problem(), 2019, 10.0, 20.0);
    assert_eq!(v.envelope_violations(), 0, "{:?}", v.first_violation);
    assert!(v.min_envelope_margin() > 0.0);
    for e in &v.edges {
        assert!(e.final_distance_error.abs() < 0.1, "{e:?}");
        assert!(
            e.final_orientation_error.iter().all(|x| x.abs() < 0.1),
            "{e:?}"
        );
    }
}

#[test]
fn small_random_trees() {
    for seed in 0..3 {
        let problem = common::random_problem(5, seed);
        let v = run(&problem, 100 + seed, 3.0, 10.0);
        assert_eq!(
            v.envelope_violations(),
            0,
            "seed {seed}: {:?}",
            v.first_violation
        );
    }
}
