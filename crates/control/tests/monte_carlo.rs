//! Monte Carlo of Theorem 3.1: random plants (masses, inertias), random
//! feasible initial conditions (positions, orientations, velocities), random
//! gains on random trees, and disturbances of five kinds; the envelopes
//! (3.11) and the velocity envelopes must hold at every output sample (10 Hz),
//! checked by the verifier (`control::formation::verify`, which reads the
//! sampled states only).
//!
//! Disturbances `δ` (entering (3.1) as `M v̇ = u − C v − g − δ`), all but the
//! first bounded per component by a random `D ∈ [0.5, 2]`:
//! * `Section36`: the plant's own `A sin(ω_c t)(a₁ x − a₂ ẋ)` of Section 3.6;
//! * `Outward`: every edge's distance and orientation errors pushed away from
//!   zero at full strength (the force on both ends of each edge, clamped to
//!   `D` per component);
//! * `Peak`: the same push, its sign switched at the worst time: along the
//!   error's rate, so it reverses exactly when an error peaks (both signs
//!   smoothed over `0.01`, see `Push::sign`);
//! * `BangBang`: `±D` along a random axis per agent, the sign switching
//!   after random dwell times in `[0.05, 1]` s;
//! * `Switching`: random vectors in the box `[−D, D]⁶`, redrawn after random
//!   dwell times.
//!
//! The closed loop is integrated here (the library's `simulate` knows only
//! the plant's own disturbance): `formation.input` for the controller, each
//! body's `derivative` for (3.1), the test's `δ` added. Run `s` uses the kind
//! `s mod 5`, everything else drawn from `s`; the runs use every core.
//! CI runs a handful of short trials; the long run recorded in
//! docs/guarantees.md is
//! `FORMATION_RUNS=1000 nice -n 19 cargo test -p control --test monte_carlo -- --ignored --nocapture`.

mod common;

#[path = "monte_carlo_runs.rs"]
mod monte_carlo_runs;

use control::formation::{Formation, Problem, Trace};
use dynamics::rigid_body::{check_pitch, Disturbance, PitchSingular, STANDARD_GRAVITY, STATE_LEN};
use dynamics::{RigidBody, SplitMix64, System};
use monte_carlo_runs::{assert_no_failure, count_from_env, parallel, seeds, Worst};

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Section36,
    Outward,
    Peak,
    BangBang,
    Switching,
}

const KINDS: [Kind; 5] = [
    Kind::Section36,
    Kind::Outward,
    Kind::Peak,
    Kind::BangBang,
    Kind::Switching,
];

/// Values switching after random dwell times in `[0.05, 1]` s on `[0, duration]`.
fn schedule(
    rng: &mut SplitMix64,
    duration: f64,
    mut draw: impl FnMut(&mut SplitMix64) -> [f64; 6],
) -> Vec<(f64, [f64; 6])> {
    let mut t = 0.0;
    let mut out = Vec::new();
    while t <= duration + 1.0 {
        out.push((t, draw(rng)));
        t += rng.uniform(0.05, 1.0);
    }
    out
}

fn at(schedule: &[(f64, [f64; 6])], t: f64) -> [f64; 6] {
    let k = schedule.partition_point(|(s, _)| *s <= t).max(1) - 1;
    schedule[k].1
}

/// The test's disturbance of one run.
struct Push {
    kind: Kind,
    bound: f64,
    /// Per agent, the schedule of `BangBang` or `Switching`.
    schedules: Vec<Vec<(f64, [f64; 6])>>,
}

impl Push {
    fn random(kind: Kind, agents: usize, duration: f64, rng: &mut SplitMix64) -> Push {
        let bound = rng.uniform(0.5, 2.0);
        let schedules = (0..agents)
            .map(|_| match kind {
                Kind::BangBang => {
                    let axis: [f64; 6] = std::array::from_fn(|_| rng.uniform(-1.0, 1.0));
                    let big = axis.iter().fold(1e-12, |a: f64, v| a.max(v.abs()));
                    let mut sign = 1.0;
                    schedule(rng, duration, |_| {
                        sign = -sign;
                        axis.map(|a| sign * bound * a / big)
                    })
                }
                Kind::Switching => schedule(rng, duration, |r| {
                    std::array::from_fn(|_| r.uniform(-bound, bound))
                }),
                _ => Vec::new(),
            })
            .collect();
        Push {
            kind,
            bound,
            schedules,
        }
    }

    /// `δ` of every agent at `(t, x)`, the force and torque it opposes.
    fn value(&self, problem: &Problem, t: f64, x: &[f64]) -> Vec<[f64; 6]> {
        let n = problem.graph.agents();
        match self.kind {
            Kind::Section36 => vec![[0.0; 6]; n],
            Kind::BangBang | Kind::Switching => self.schedules.iter().map(|s| at(s, t)).collect(),
            Kind::Outward | Kind::Peak => {
                let mut force = vec![[0.0; 6]; n];
                for (&[l, m], spec) in problem.graph.edges().iter().zip(&problem.edges) {
                    let (a, b) = (&x[STATE_LEN * l..], &x[STATE_LEN * m..]);
                    let diff: [f64; 3] = std::array::from_fn(|k| a[k] - b[k]);
                    let rate: [f64; 3] = std::array::from_fn(|k| a[6 + k] - b[6 + k]);
                    let d = diff.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-12);
                    let e = d - spec.d_des;
                    let e_dot = diff.iter().zip(&rate).map(|(p, v)| p * v).sum::<f64>() / d;
                    let s = self.sign(e, e_dot);
                    for k in 0..3 {
                        force[l][k] += s * diff[k] / d;
                        force[m][k] -= s * diff[k] / d;
                        // Orientation error q_m − q_l − q_des of (3.11b) as
                        // the verifier reads it; its rate from ω (≈ q̇).
                        let eq = b[3 + k] - a[3 + k] - spec.q_des[k];
                        let sq = self.sign(eq, b[9 + k] - a[9 + k]);
                        force[m][3 + k] += sq;
                        force[l][3 + k] -= sq;
                    }
                }
                // δ opposes the force it stands for: M v̇ = u − … − δ.
                force
                    .iter()
                    .map(|f| f.map(|v| -(v * self.bound).clamp(-self.bound, self.bound)))
                    .collect()
            }
        }
    }

    /// `+1` pushes the error `e` away from zero; `Peak` pushes along `ė`.
    /// Smoothed over `|e| < 0.01` (`|ė| < 0.01`): the errors converge to
    /// zero, where a pure sign chatters the integrator.
    fn sign(&self, e: f64, e_dot: f64) -> f64 {
        let along = if self.kind == Kind::Peak { e_dot } else { e };
        (along / 0.01).clamp(-1.0, 1.0)
    }
}

/// The closed loop with the test's disturbance added to (3.1).
struct Disturbed<'a> {
    problem: &'a Problem,
    formation: &'a Formation,
    bodies: &'a [RigidBody],
    push: &'a Push,
}

impl System for Disturbed<'_> {
    type Error = PitchSingular;

    fn dim(&self) -> usize {
        STATE_LEN * self.bodies.len()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let delta = self.push.value(self.problem, t, x);
        for (i, body) in self.bodies.iter().enumerate() {
            let u = self.formation.input(i, t, x).input;
            let range = STATE_LEN * i..STATE_LEN * (i + 1);
            let d = &mut dx[range.clone()];
            body.derivative(t, &x[range], &u, d);
            let inertia = body.inertia();
            for k in 0..3 {
                d[6 + k] -= delta[i][k] / body.mass();
                d[9 + k] -= delta[i][3 + k] / inertia[k];
            }
        }
    }

    fn admissible(&self, t: f64, x: &[f64]) -> Result<(), PitchSingular> {
        (0..self.bodies.len()).try_for_each(|i| {
            check_pitch(i + 1, t, x[STATE_LEN * i + 4], self.problem.pitch_margin)
        })
    }
}

/// The trace of one disturbed run, sampled at `outputs`.
fn simulate(
    problem: &Problem,
    formation: &Formation,
    bodies: &[RigidBody],
    push: &Push,
    outputs: &[f64],
) -> Result<Trace, String> {
    let mut system = Disturbed {
        problem,
        formation,
        bodies,
        push,
    };
    let mut trace = Trace::default();
    let x0 = problem.initial_state();
    let stats = common::solver()
        .integrate(&mut system, 0.0, &x0, outputs, |t, x| {
            let out: Vec<_> = (0..bodies.len())
                .map(|i| formation.input(i, t, x))
                .collect();
            trace.times.push(t);
            trace.states.push(x.to_vec());
            trace.inputs.push(out.iter().map(|o| o.input).collect());
            trace
                .velocity_errors
                .push(out.iter().map(|o| o.velocity_error).collect());
        })
        .map_err(|e| e.to_string())?;
    trace.stats = stats;
    Ok(trace)
}

/// What one trial saw.
struct Outcome {
    kind: Kind,
    agents: usize,
    samples: usize,
    violations: usize,
    velocity_violations: usize,
    /// The smallest envelope margin (3.11) over the samples.
    margin: f64,
    failure: Option<String>,
}

/// One trial: `3..=max_agents` agents, `duration` seconds sampled at 10 Hz
/// (the long run: 3-6 agents, 5 s, which covers the transients where the
/// margins are smallest).
fn trial(seed: u64, max_agents: usize, duration: f64) -> Outcome {
    let kind = KINDS[(seed % KINDS.len() as u64) as usize];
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
    let mut bodies = common::bodies(n, seed.wrapping_mul(7919));
    if kind != Kind::Section36 {
        for b in &mut bodies {
            *b = RigidBody::new(b.mass(), b.inertia(), STANDARD_GRAVITY, Disturbance::NONE)
                .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        }
    }
    let push = Push::random(kind, n, duration, &mut rng);
    let outputs = common::outputs(duration, 10.0);
    let (v, failure) = match simulate(&problem, &formation, &bodies, &push, &outputs) {
        Ok(trace) => {
            let v = common::check(&problem, &formation, &trace);
            let broken = v.envelope_violations() + v.velocity_violations;
            let failure = (broken > 0).then(|| {
                let first = v.first_violation.clone().unwrap_or_default();
                format!("{broken} violations, the first: {first}")
            });
            (v, failure)
        }
        Err(e) => (Default::default(), Some(format!("{kind:?}: {e}"))),
    };
    Outcome {
        kind,
        agents: n,
        samples: v.samples,
        violations: v.envelope_violations(),
        velocity_violations: v.velocity_violations,
        margin: v.min_envelope_margin(),
        failure: failure.map(|f| format!("{kind:?}: {f}")),
    }
}

/// Runs every seed; prints the totals and fails listing every trial that
/// broke an envelope. Returns the smallest envelope margin.
fn batch(seeds: &[u64], max_agents: usize, duration: f64) -> Worst {
    let outcomes = parallel(seeds, |seed| trial(seed, max_agents, duration));
    let kinds: Vec<String> = outcomes.iter().map(|o| format!("{:?}", o.kind)).collect();
    let worst = Worst::smallest(
        outcomes
            .iter()
            .zip(seeds)
            .zip(&kinds)
            .map(|((o, &s), k)| (o.margin, s, k.as_str())),
    )
    .unwrap_or_else(|| panic!("an empty batch"));
    let sum = |f: fn(&Outcome) -> usize| outcomes.iter().map(f).sum::<usize>();
    for kind in KINDS {
        let of_kind = outcomes
            .iter()
            .zip(seeds)
            .filter(|(o, _)| o.kind == kind)
            .map(|(o, &s)| (o.margin, s, ""));
        if let Some(w) = Worst::smallest(of_kind) {
            eprintln!(
                "  {kind:?}: min envelope margin {:.4} (seed {})",
                w.value, w.seed
            );
        }
    }
    eprintln!(
        "{} trials ({:?} = {:?}), {} agents in all, {} samples: {} envelope violations, {} velocity-envelope violations, min envelope margin {worst}",
        outcomes.len(),
        KINDS,
        KINDS.map(|k| outcomes.iter().filter(|o| o.kind == k).count()),
        sum(|o| o.agents),
        sum(|o| o.samples),
        sum(|o| o.violations),
        sum(|o| o.velocity_violations),
    );
    let failures: Vec<Option<String>> = outcomes.into_iter().map(|o| o.failure).collect();
    assert_no_failure("formation", seeds, &failures);
    worst
}

#[test]
fn a_handful_of_random_teams() {
    let worst = batch(&seeds(0, 2 * KINDS.len()), 6, 3.0);
    assert!(worst.value > 0.0, "{worst}");
}

#[test]
#[ignore = "long: FORMATION_RUNS=1000 nice -n 19 cargo test -p control --test monte_carlo -- --ignored --nocapture"]
fn a_thousand_random_teams() {
    let runs = count_from_env("FORMATION_RUNS", 1000);
    batch(&seeds(1_000_000, runs), 6, 5.0);
}
