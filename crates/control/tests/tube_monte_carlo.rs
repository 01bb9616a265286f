//! Monte Carlo over disturbance signals within the bound `‖δ‖ ≤ δ̃`: the
//! Section 4.4 team under Algorithm 1 never leaves its tube beyond the
//! integration tolerance, and the real trajectories satisfy every
//! constraint of Problem 4.1. Disturbances: the worst case pushing `x`
//! straight away from `x̄` at full strength; outward with a magnitude that
//! switches at random; random piecewise-constant vectors in the ball;
//! smooth rotating vectors of varying length. Two designs: the thesis's
//! constants (radius 0.3; `L = 2.5` is not the Lipschitz constant, so this
//! is outside Lemma 4.1's guarantee, see `docs/tube.md`) and estimated
//! constants with the gain chosen for a 0.3 tube (agent 2's target moved to
//! `(1, 0)`, which the smaller `Ū` can hold).
//!
//! CI runs a few short runs per kind; the larger run is
//! `TUBE_MC_RUNS=50 cargo test -p control --test tube_monte_carlo -- --ignored --nocapture`.

mod closed_loop_tube_common;

use closed_loop_tube_common::{max_deviation, real_violations, team, Constants, S};
use control::decentralized::{run, DisturbanceFn, InProcess, LoopSettings};
use dynamics::SplitMix64;

const TOLERANCE: f64 = 1e-6;

#[derive(Clone, Copy, Debug)]
enum Kind {
    Outward,
    OutwardSwitching,
    Switching,
    Smooth,
}

const KINDS: [Kind; 4] = [
    Kind::Outward,
    Kind::OutwardSwitching,
    Kind::Switching,
    Kind::Smooth,
];

/// Piecewise-constant values on `[0, duration]`, switching after random dwell times.
fn schedule(
    rng: &mut SplitMix64,
    duration: f64,
    mut draw: impl FnMut(&mut SplitMix64) -> [f64; 2],
) -> Vec<(f64, [f64; 2])> {
    let mut t = 0.0;
    let mut out = Vec::new();
    while t <= duration + 1.0 {
        out.push((t, draw(rng)));
        t += rng.uniform(0.05, 0.5);
    }
    out
}

fn at(schedule: &[(f64, [f64; 2])], t: f64) -> [f64; 2] {
    let k = schedule.partition_point(|(s, _)| *s <= t).max(1) - 1;
    schedule[k].1
}

fn in_ball(rng: &mut SplitMix64, radius: f64) -> [f64; 2] {
    let angle = rng.uniform(0.0, std::f64::consts::TAU);
    let r = radius * rng.unit().sqrt();
    [r * angle.cos(), r * angle.sin()]
}

fn disturbance(kind: Kind, seed: u64, duration: f64) -> DisturbanceFn {
    let bound = S.disturbance_bound;
    let mut rng = SplitMix64::new(seed);
    match kind {
        Kind::Outward | Kind::OutwardSwitching => {
            let magnitude = match kind {
                Kind::Outward => vec![(0.0, [bound, 0.0])],
                _ => schedule(&mut rng, duration, |r| [bound * r.uniform(0.3, 1.0), 0.0]),
            };
            let fallback = in_ball(&mut rng, 1.0);
            Box::new(move |t, x, xb, out| {
                let d = [x[0] - xb[0], x[1] - xb[1]];
                let norm = (d[0] * d[0] + d[1] * d[1]).sqrt();
                let dir = if norm > 1e-12 {
                    [d[0] / norm, d[1] / norm]
                } else {
                    let f = (fallback[0].powi(2) + fallback[1].powi(2))
                        .sqrt()
                        .max(1e-12);
                    [fallback[0] / f, fallback[1] / f]
                };
                let m = at(&magnitude, t)[0];
                out[0] = m * dir[0];
                out[1] = m * dir[1];
            })
        }
        Kind::Switching => {
            let values = schedule(&mut rng, duration, |r| in_ball(r, bound));
            Box::new(move |t, _x, _xb, out| out.copy_from_slice(&at(&values, t)))
        }
        Kind::Smooth => {
            let (w, phase, nu) = (
                rng.uniform(-4.0, 4.0),
                rng.uniform(0.0, 6.3),
                rng.uniform(0.1, 3.0),
            );
            Box::new(move |t, _x, _xb, out| {
                let m = bound * (0.5 + 0.5 * (nu * t).sin());
                out[0] = m * (w * t + phase).cos();
                out[1] = m * (w * t + phase).sin();
            })
        }
    }
}

/// Runs `runs` closed loops per kind and design; returns the largest `‖x − x̄‖ / r`.
fn monte_carlo(runs: usize, periods: usize) -> f64 {
    let duration = periods as f64 * S.sampling;
    let mut worst: f64 = 0.0;
    for (constants, targets) in [
        (Constants::Thesis, S.desired),
        (
            Constants::Computed,
            [S.desired[0], [1.0, 0.0], S.desired[2]],
        ),
    ] {
        let mut design_worst: f64 = 0.0;
        for kind in KINDS {
            for run_index in 0..runs {
                let seed = 1000 * run_index as u64 + kind as u64;
                let (team, design) = team(constants, targets, 10, |i| {
                    disturbance(kind, seed * 3 + i as u64, duration)
                });
                let trace = run(&team, &mut InProcess::new(3), &LoopSettings::new(periods))
                    .unwrap_or_else(|e| panic!("{constants:?} {kind:?} seed {seed}: {e}"));
                for (i, d) in max_deviation(&trace).into_iter().enumerate() {
                    assert!(
                        d <= design.radius + TOLERANCE,
                        "{constants:?} {kind:?} seed {seed}, agent {}: ‖x − x̄‖ = {d} > {}",
                        i + 1,
                        design.radius
                    );
                    design_worst = design_worst.max(d / design.radius);
                }
                assert_eq!(
                    real_violations(&trace),
                    0,
                    "{constants:?} {kind:?} seed {seed}"
                );
            }
        }
        let total = runs * KINDS.len();
        eprintln!(
            "{constants:?}: {total} closed loops of {duration} s, largest ‖x − x̄‖/r = {design_worst:.4}"
        );
        worst = worst.max(design_worst);
    }
    worst
}

#[test]
fn the_tube_holds_under_random_and_outward_disturbances() {
    let worst = monte_carlo(3, 30);
    // Not vacuous: the outward disturbance uses a visible part of the tube.
    assert!(worst > 0.1, "{worst}");
}

#[test]
#[ignore = "larger run, outside CI (see docs/tube-nmpc.md)"]
fn the_tube_holds_in_a_larger_monte_carlo_run() {
    let runs = std::env::var("TUBE_MC_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(50);
    monte_carlo(runs, 100);
}
