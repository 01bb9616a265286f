//! Monte Carlo: random plants (masses, inertias, disturbances), random
//! feasible initial conditions (positions, orientations, velocities), random
//! gains on random trees; Theorem 3.1's envelopes must hold at every sample.
//! CI runs a handful of short trials; `--ignored` runs the large batch
//! recorded in docs/formation.md.

mod common;

use dynamics::SplitMix64;

struct Totals {
    trials: usize,
    samples: usize,
    violations: usize,
    velocity_violations: usize,
    min_margin: f64,
    agents: usize,
}

/// One trial: `3..=max_agents` agents, `duration` seconds sampled at 10 Hz.
fn trial(seed: u64, max_agents: usize, duration: f64, totals: &mut Totals) {
    let mut rng = SplitMix64::new(seed ^ 0x5eed);
    let n = 3 + rng.below(max_agents - 2);
    let mut problem = common::random_problem(n, seed, 0.1);
    for a in &mut problem.initial {
        a.velocity = [0; 6].map(|_| rng.uniform(-0.5, 0.5));
    }
    problem.gains = (0..n).map(|_| rng.uniform(1.0, 10.0)).collect();
    let formation = problem
        .validate()
        .unwrap_or_else(|e| panic!("seed {seed}: {e:?}"));
    let bodies = common::bodies(n, seed.wrapping_mul(7919));
    let outputs = common::outputs(duration, 10.0);
    let trace = common::run(&problem, &formation, &bodies, &common::solver(), &outputs)
        .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    let v = common::check(&problem, &formation, &trace);
    assert_eq!(
        v.envelope_violations(),
        0,
        "seed {seed}: {:?}",
        v.first_violation
    );
    totals.trials += 1;
    totals.agents += n;
    totals.samples += v.samples;
    totals.violations += v.envelope_violations();
    totals.velocity_violations += v.velocity_violations;
    totals.min_margin = totals.min_margin.min(v.min_envelope_margin());
}

fn batch(trials: u64, max_agents: usize, duration: f64) -> Totals {
    let mut totals = Totals {
        trials: 0,
        samples: 0,
        violations: 0,
        velocity_violations: 0,
        min_margin: f64::INFINITY,
        agents: 0,
    };
    for seed in 0..trials {
        trial(seed, max_agents, duration, &mut totals);
    }
    println!(
        "{} trials, {} agents in all, {} samples: {} envelope violations, {} velocity-envelope violations, min envelope margin {:.4}",
        totals.trials, totals.agents, totals.samples, totals.violations, totals.velocity_violations, totals.min_margin
    );
    totals
}

#[test]
fn a_handful_of_random_teams() {
    let t = batch(8, 6, 3.0);
    assert_eq!(t.violations, 0);
    assert!(t.min_margin > 0.0);
}

#[test]
#[ignore = "about 2 minutes in release: cargo test --release -p control --test monte_carlo -- --ignored --nocapture"]
fn three_hundred_random_teams() {
    let t = batch(300, 8, 8.0);
    assert_eq!(t.violations, 0);
    assert_eq!(t.velocity_violations, 0);
}
