//! Monte Carlo over disturbance signals within the bound `‖δ‖ ≤ δ̃`: the
//! Section 4.4 team under Algorithm 1 never leaves its tube beyond the
//! integration tolerance (checked at every output, 10 per sampling period),
//! and the real trajectories satisfy every constraint of Problem 4.1.
//! Disturbances: the worst case pushing `x` straight away from `x̄` at full
//! strength; outward with a magnitude that switches at random; outward with
//! its sign reversed whenever `‖x − x̄‖` reaches a random fraction of the
//! largest deviation the outward push attains (switching at the bound);
//! bang-bang `±δ̃` along a random axis at random dwell times; random
//! piecewise-constant vectors in the ball; smooth rotating vectors of
//! varying length. Run `s` uses the kind `s mod 6`, everything else drawn
//! from its seed; the runs use every core (`tests/monte_carlo_runs.rs`). Two designs: the thesis's
//! constants (radius 0.3; `L = 2.5` is not the Lipschitz constant, so this
//! is outside Lemma 4.1's guarantee, see `docs/tube.md`) and estimated
//! constants with the gain chosen for a 0.3 tube (agent 2's target moved to
//! `(1, 0)`, which the smaller `Ū` can hold).
//!
//! CI runs a few short runs per kind; the long run recorded in
//! docs/guarantees.md is
//! `TUBE_MC_RUNS=1000 nice -n 19 cargo test -p control --test tube_monte_carlo -- --ignored --nocapture`.

mod closed_loop_tube_common;

#[path = "monte_carlo_runs.rs"]
mod monte_carlo_runs;

use closed_loop_tube_common::{max_deviation, real_violations, team, Constants, S};
use control::decentralized::{run, DisturbanceFn, InProcess, LoopSettings};
use dynamics::SplitMix64;
use monte_carlo_runs::{assert_no_failure, count_from_env, parallel, seeds, Worst};

const TOLERANCE: f64 = 1e-6;

#[derive(Clone, Copy, Debug)]
enum Kind {
    Outward,
    OutwardSwitching,
    ReversingAtBound,
    BangBang,
    Switching,
    Smooth,
}

const KINDS: [Kind; 6] = [
    Kind::Outward,
    Kind::OutwardSwitching,
    Kind::ReversingAtBound,
    Kind::BangBang,
    Kind::Switching,
    Kind::Smooth,
];

/// The largest `‖x − x̄‖/r` the outward push attains with the thesis's
/// constants (the long run of docs/guarantees.md: 0.285); the reversing
/// kind switches at a random fraction of it.
const OUTWARD_REACH: f64 = 0.29;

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

fn disturbance(kind: Kind, seed: u64, duration: f64, radius: f64) -> DisturbanceFn {
    let bound = S.disturbance_bound;
    let mut rng = SplitMix64::new(seed);
    match kind {
        Kind::Outward | Kind::OutwardSwitching | Kind::ReversingAtBound => {
            let magnitude = match kind {
                Kind::OutwardSwitching => {
                    schedule(&mut rng, duration, |r| [bound * r.uniform(0.3, 1.0), 0.0])
                }
                _ => vec![(0.0, [bound, 0.0])],
            };
            // Reversing: inward beyond `θ·r`, outward below (`θ` above the
            // reach: never reversed), the sign smoothed over `0.01 r` (a
            // pure sign chatters the integrator at `θ·r`).
            let reverse_at = match kind {
                Kind::ReversingAtBound => rng.uniform(0.2, 1.0) * OUTWARD_REACH * radius,
                _ => f64::INFINITY,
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
                let sign = ((reverse_at - norm) / (0.01 * radius)).clamp(-1.0, 1.0);
                let m = sign * at(&magnitude, t)[0];
                out[0] = m * dir[0];
                out[1] = m * dir[1];
            })
        }
        Kind::BangBang => {
            let axis = in_ball(&mut rng, 1.0);
            let a = (axis[0].powi(2) + axis[1].powi(2)).sqrt().max(1e-12);
            let axis = [bound * axis[0] / a, bound * axis[1] / a];
            let mut sign = 1.0;
            let signs = schedule(&mut rng, duration, |_| {
                sign = -sign;
                [sign, 0.0]
            });
            Box::new(move |t, _x, _xb, out| {
                let s = at(&signs, t)[0];
                out[0] = s * axis[0];
                out[1] = s * axis[1];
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

/// The kind of run `seed`.
fn kind_of(seed: u64) -> Kind {
    KINDS[(seed % KINDS.len() as u64) as usize]
}

/// What one closed loop saw: the largest `‖x − x̄‖/r` of its agents and the
/// guarantee it broke, if any.
struct Outcome {
    ratio: f64,
    failure: Option<String>,
}

/// One closed loop of `periods` sampling periods under `constants`.
fn closed_loop(constants: Constants, targets: [[f64; 2]; 3], periods: usize, seed: u64) -> Outcome {
    let duration = periods as f64 * S.sampling;
    let kind = kind_of(seed);
    let radius = closed_loop_tube_common::design(constants).radius;
    let (team, design) = team(constants, targets, 10, |i| {
        disturbance(kind, seed * 3 + i as u64, duration, radius)
    });
    let trace = match run(&team, &mut InProcess::new(3), &LoopSettings::new(periods)) {
        Ok(trace) => trace,
        Err(e) => {
            return Outcome {
                ratio: f64::NAN,
                failure: Some(format!("{kind:?}: the loop stopped: {e}")),
            }
        }
    };
    let deviations = max_deviation(&trace);
    let mut failure = deviations
        .iter()
        .enumerate()
        .find(|(_, &d)| d > design.radius + TOLERANCE)
        .map(|(i, d)| {
            format!(
                "{kind:?}, agent {}: ‖x − x̄‖ = {d} > {}",
                i + 1,
                design.radius
            )
        });
    let broken = real_violations(&trace);
    if failure.is_none() && broken > 0 {
        failure = Some(format!(
            "{kind:?}: {broken} samples break W, U or connectivity"
        ));
    }
    Outcome {
        ratio: deviations
            .iter()
            .fold(0.0, |a: f64, &d| a.max(d / design.radius)),
        failure,
    }
}

/// The two designs and their targets.
fn designs() -> [(Constants, [[f64; 2]; 3]); 2] {
    [
        (Constants::Thesis, S.desired),
        (
            Constants::Computed,
            [S.desired[0], [1.0, 0.0], S.desired[2]],
        ),
    ]
}

/// Runs every seed of `seeds` under both designs; returns the worst `‖x − x̄‖/r`
/// per design and fails listing the runs that broke a guarantee.
fn monte_carlo(seeds: &[u64], periods: usize) -> Vec<Worst> {
    let duration = periods as f64 * S.sampling;
    designs()
        .into_iter()
        .map(|(constants, targets)| {
            let outcomes = parallel(seeds, |seed| closed_loop(constants, targets, periods, seed));
            let kinds: Vec<String> = seeds.iter().map(|&s| format!("{:?}", kind_of(s))).collect();
            let worst = Worst::largest(
                outcomes
                    .iter()
                    .zip(seeds)
                    .zip(&kinds)
                    .map(|((o, &s), k)| (o.ratio, s, k.as_str())),
            )
            .unwrap_or_else(|| panic!("an empty batch"));
            let failures: Vec<Option<String>> = outcomes.into_iter().map(|o| o.failure).collect();
            eprintln!(
                "{constants:?}: {} closed loops of {duration} s ({} kinds {KINDS:?}), {} violations, largest ‖x − x̄‖/r = {worst}",
                seeds.len(),
                KINDS.len(),
                failures.iter().flatten().count(),
            );
            assert_no_failure(&format!("{constants:?}"), seeds, &failures);
            worst
        })
        .collect()
}

#[test]
fn the_tube_holds_under_random_and_outward_disturbances() {
    let worst = monte_carlo(&seeds(0, 3 * KINDS.len()), 30);
    // Not vacuous: the outward disturbance uses a visible part of the tube.
    assert!(worst.iter().all(|w| w.value > 0.1), "{worst:?}");
}

#[test]
#[ignore = "long: TUBE_MC_RUNS=1000 nice -n 19 cargo test -p control --test tube_monte_carlo -- --ignored --nocapture"]
fn the_tube_holds_in_a_larger_monte_carlo_run() {
    let runs = count_from_env("TUBE_MC_RUNS", 1000);
    monte_carlo(&seeds(1_000_000, runs), 100);
}
