//! Lemma 4.1, Lemma D.1 and Lemma E.1 checked by simulation, independently of
//! the design code: the real and the nominal systems are integrated side by
//! side (Dopri5, rtol 1e-10) under `u = ū + κ` with `κ` written in the test
//! from the designed gain, random nominal inputs that keep the nominal state
//! in the tightened sets, and disturbances of norm `δ̃` of five kinds (see
//! `tube_models::Push`): the worst case `w = δ̃ e/‖e‖` of the Lyapunov
//! argument, its sign switched at the peak of `‖e‖`, bang-bang along a random
//! axis at random dwell times, random switching vectors and random smooth
//! ones. The deviation must stay within the designed radius at every output
//! (every 0.01 s) and, by a Lipschitz bound, between them; the applied input
//! within `U`. Run `s` uses the kind `s mod 5` and draws everything else from
//! its seed `s`; the batches run on every core (`tests/monte_carlo_runs.rs`).
//!
//! The long run recorded in docs/guarantees.md:
//! `TUBE_RUNS=1000 nice -n 19 cargo test -p control --test tube_invariance -- --ignored --nocapture`.

#[path = "tube_models.rs"]
mod tube_models;

#[path = "monte_carlo_runs.rs"]
mod monte_carlo_runs;

use control::tube::{
    vehicle, BoxSet, ConstantId, Disturbance, FirstOrderProblem, Gain, Region, SecondOrderGain,
    SecondOrderProblem, TubeDesign, TubeFeedback,
};
use dynamics::SplitMix64;
use monte_carlo_runs::{assert_no_failure, count_from_env, parallel, seeds, Worst};
use tube_models::{InputBound, Loop, Plan, Push, Robot2, Section44, Vehicle, PUSHES};

/// Integration tolerance on the radius.
const TOL: f64 = 1e-6;

fn ok<T, E: std::fmt::Display>(r: Result<T, E>) -> T {
    r.unwrap_or_else(|e| panic!("{e}"))
}

fn bounds(b: &BoxSet) -> (Vec<f64>, Vec<f64>) {
    (b.lo.clone(), b.hi.clone())
}

/// A box input bound as a `'static` slice (the test leaks a few floats).
fn box_bound(r: &Region) -> InputBound {
    match r {
        Region::Box(b) => InputBound::Box(Box::leak(b.hi.clone().into_boxed_slice())),
        Region::Ball { radius, .. } => InputBound::Ball(*radius),
    }
}

/// The disturbance kind of run `seed`.
fn push_of(seed: u64) -> Push {
    PUSHES[(seed % PUSHES.len() as u64) as usize]
}

/// What one closed loop saw.
struct Outcome {
    push: Push,
    /// `max ‖e‖/r` over the outputs (App. D: `‖ζ‖/r`).
    ratio: f64,
    /// The between-samples bound over `r`.
    between: f64,
    /// The nominal stayed in its set for at least half the horizon.
    long: bool,
    /// The guarantee this run broke, if any.
    failure: Option<String>,
}

/// How many runs a batch made and what it saw.
#[derive(Debug)]
struct Tally {
    runs: usize,
    /// Runs whose nominal stayed in its set for at least half the horizon.
    long: usize,
    /// Runs that broke the guarantee (the batch then fails, listing them).
    violations: usize,
    /// Runs per disturbance kind, in the order of `PUSHES`.
    per_kind: [usize; 5],
    /// The largest `‖e‖/r` (App. D: `‖ζ‖/r`) seen, its seed and kind.
    worst: Worst,
    /// The largest between-samples bound over `r`.
    worst_between: Worst,
}

/// Runs `seeds` through `run` on every core and tallies them; fails listing
/// every run that broke the guarantee.
fn batch(name: &str, seeds: &[u64], run: impl Fn(u64) -> Outcome + Sync) -> Tally {
    let outcomes = parallel(seeds, run);
    let kinds: Vec<String> = outcomes.iter().map(|o| format!("{:?}", o.push)).collect();
    let failures: Vec<Option<String>> = outcomes.iter().map(|o| o.failure.clone()).collect();
    let tally = Tally {
        runs: outcomes.len(),
        long: outcomes.iter().filter(|o| o.long).count(),
        violations: failures.iter().flatten().count(),
        per_kind: PUSHES.map(|p| outcomes.iter().filter(|o| o.push == p).count()),
        worst: worst(seeds, &kinds, outcomes.iter().map(|o| o.ratio)),
        worst_between: worst(seeds, &kinds, outcomes.iter().map(|o| o.between)),
    };
    eprintln!(
        "{name}: {} runs ({} long; per kind {:?} = {:?}), {} violations, worst ‖e‖/r {}, between samples {}",
        tally.runs, tally.long, PUSHES, tally.per_kind, tally.violations, tally.worst, tally.worst_between
    );
    assert_no_failure(name, seeds, &failures);
    tally
}

fn worst(seeds: &[u64], kinds: &[String], values: impl Iterator<Item = f64>) -> Worst {
    let items = values
        .zip(seeds)
        .zip(kinds)
        .map(|((v, &s), k)| (v, s, k.as_str()));
    Worst::largest(items).unwrap_or_else(|| panic!("an empty batch"))
}

/// One random first-order closed loop of `model` under `design`, from seed `seed`.
#[allow(clippy::too_many_arguments)]
fn first_order_run<M: dynamics::Model>(
    model: &M,
    design: &TubeDesign,
    directions: &[f64],
    input_sets: (InputBound, InputBound),
    start: (&[f64], &[f64]),
    horizon: f64,
    seed: u64,
) -> Outcome {
    let n = model.state_dim();
    let delta = ok(design.value(ConstantId::DisturbanceBound).ok_or("no δ̃"));
    let k = ok(design.value(ConstantId::Gain).ok_or("no k"));
    let mut rng = SplitMix64::new(seed);
    let push = push_of(seed);
    let (centre, spread) = start;
    let x0: Vec<f64> = (0..n)
        .map(|j| centre[j] + rng.uniform(-1.0, 1.0) * spread[j])
        .collect();
    let lp = Loop {
        model,
        gain: k,
        directions: Some(directions.to_vec()),
        nominal_box: bounds(&design.tightened_state),
        nominal_ball: None,
        nominal_input: input_sets.0,
        plan: Plan::random(n, centre, spread, &mut rng),
        disturbance: (delta, push),
        disturbed: 0..n,
    };
    let run = lp.run(&x0, horizon, input_sets.1);
    let r = design.radius;
    let failure = if run.max_deviation > r + TOL {
        Some(format!(
            "{push:?} from {x0:?}: ‖e‖ = {} > r = {r}",
            run.max_deviation
        ))
    } else if run.between_samples > r + TOL {
        Some(format!(
            "{push:?} from {x0:?}: between samples ‖e‖ ≤ {} > r = {r}",
            run.between_samples
        ))
    } else if run.max_input_excess > 1e-9 {
        Some(format!(
            "{push:?} from {x0:?}: u left U by {}",
            run.max_input_excess
        ))
    } else {
        None
    };
    Outcome {
        push,
        ratio: run.max_deviation / r,
        between: run.between_samples / r,
        long: run.duration >= 0.5 * horizon,
        failure,
    }
}

/// Section 4.4 agent, every constant computed, `k` for radius 0.3.
fn section_4_4(seeds: &[u64]) -> Tally {
    let problem = FirstOrderProblem::new(
        &Section44,
        BoxSet::symmetric(2, 5.0),
        Region::Box(BoxSet::symmetric(2, 2.125)),
        Disturbance::Norm(0.3),
        Gain::ForRadius(0.3),
    );
    let design = ok(problem.design());
    assert!((design.radius - 0.3).abs() < 1e-12);
    let sets = (
        box_bound(&design.tightened_input),
        box_bound(&design.input_set),
    );
    let start = (&[0.0, 0.0][..], &[1.2, 1.5][..]);
    batch("Section 4.4", seeds, |seed| {
        first_order_run(&Section44, &design, &[1.0; 2], sets, start, 4.0, seed)
    })
}

/// App. E vehicle with the reconstructed feedback `S = diag(1, 1, −1)`.
fn vehicle(seeds: &[u64]) -> Tally {
    let mut problem = FirstOrderProblem::new(
        &Vehicle,
        vehicle::error_state_set(1.0, 10.0, (-3.0, 3.0)),
        Region::Box(BoxSet::symmetric(3, 1.0)),
        Disturbance::Norm(0.05),
        Gain::ForRadius(0.1),
    );
    let s = vehicle::FEEDBACK_DIRECTIONS.to_vec();
    problem.feedback_directions = Some(s.clone());
    let design = ok(problem.design());
    let sets = (
        box_bound(&design.tightened_input),
        box_bound(&design.input_set),
    );
    let start = (&[5.0, 0.0, 0.0][..], &[2.0, 1.5, 0.3][..]);
    batch("App. E", seeds, |seed| {
        first_order_run(&Vehicle, &design, &s, sets, start, 4.0, seed)
    })
}

/// The seeds of a CI batch: `per_kind` runs of every kind from `base`.
fn ci_seeds(base: u64, per_kind: usize) -> Vec<u64> {
    seeds(base, per_kind * PUSHES.len())
}

#[test]
fn section_4_4_agent_stays_in_its_tube() {
    let t = section_4_4(&ci_seeds(44, 4));
    assert!(
        3 * t.long >= t.runs,
        "{t:?}: few runs kept the nominal inside"
    );
    // The bound is conservative (L is a norm bound) but not vacuous.
    assert!(t.worst.value > 0.15, "{t:?}");
}

#[test]
fn vehicle_tube_holds_with_reversed_yaw_feedback() {
    let t = vehicle(&ci_seeds(5, 3));
    assert!(
        3 * t.long >= t.runs,
        "{t:?}: few runs kept the nominal inside"
    );
    assert!(t.worst.value > 0.1, "{t:?}");
}

#[test]
fn second_order_tubes_hold() {
    let t = second_order(&ci_seeds(7, 3));
    assert!(t.worst.value > 0.1, "{t:?}");
}

/// The long run outside CI: `TUBE_RUNS` runs per model (default 1000,
/// every kind equally), counted in docs/guarantees.md.
#[test]
#[ignore = "long: TUBE_RUNS=1000 nice -n 19 cargo test -p control --test tube_invariance -- --ignored --nocapture"]
fn monte_carlo_large() {
    let runs = count_from_env("TUBE_RUNS", 1000);
    let s44 = section_4_4(&seeds(1_044_000, runs));
    let d = second_order(&seeds(1_007_000, runs));
    let e = vehicle(&seeds(1_005_000, runs));
    for t in [s44, d, e] {
        assert_eq!(t.violations, 0);
    }
}

/// `ẋ = u` with the worst-case disturbance reaches the radius `δ̃/k` of
/// (4.14) (here with `L = 0`, `J̲ = 1` given) and never exceeds it; the same
/// check against a radius 5% too small fails, so it can fail.
#[test]
fn integrator_tube_is_tight() {
    let model = tube_models::Integrator(2);
    let mut problem = FirstOrderProblem::new(
        &model,
        BoxSet::symmetric(2, 5.0),
        Region::Box(BoxSet::symmetric(2, 2.0)),
        Disturbance::Norm(0.3),
        Gain::Given(2.0),
    );
    (problem.lipschitz, problem.j_lower) = (Some(0.0), Some(1.0));
    let design = ok(problem.design());
    assert!((design.radius - 0.15).abs() < 1e-15);
    let lp = Loop {
        model: &model,
        gain: 2.0,
        directions: Some(vec![1.0; 2]),
        nominal_box: bounds(&design.tightened_state),
        nominal_ball: None,
        nominal_input: box_bound(&design.tightened_input),
        plan: Plan::random(2, &[0.0, 0.0], &[1.0, 1.0], &mut SplitMix64::new(1)),
        disturbance: (0.3, Push::Outward),
        disturbed: 0..2,
    };
    let run = lp.run(&[0.5, -0.5], 6.0, box_bound(&design.input_set));
    assert!(run.max_deviation <= design.radius + TOL, "{run:?}");
    assert!(run.max_deviation >= 0.999 * design.radius, "{run:?}");
    assert!(run.max_deviation > design.radius / 1.05 + TOL);
}

/// App. D robot: `‖e‖ ≤ r`, `‖v‖ ≤ 2r` (D.10) and the Lyapunov state
/// `‖ζ‖ ≤ r` of the proof, with every constant computed.
fn second_order(seeds: &[u64]) -> Tally {
    let problem = SecondOrderProblem::new(
        &Robot2,
        BoxSet::symmetric(2, 3.0),
        Region::Ball {
            dim: 2,
            radius: 2.0,
        },
        Region::Ball {
            dim: 2,
            radius: 4.0,
        },
        Disturbance::Norm(0.1),
        SecondOrderGain::ForRadius(0.2),
    );
    let design = ok(problem.design());
    assert!((design.radius - 0.2).abs() < 1e-12);
    let k = ok(design.value(ConstantId::Gain).ok_or("no k"));
    let v_bar = match design.tightened_velocity {
        Some(Region::Ball { radius, .. }) => radius,
        ref other => panic!("{other:?}"),
    };
    let u_bar = match design.tightened_input {
        Region::Ball { radius, .. } => radius,
        ref other => panic!("{other:?}"),
    };
    batch("App. D", seeds, |seed| {
        let mut rng = SplitMix64::new(seed);
        let push = push_of(seed);
        let x0 = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.0, 0.0];
        let (lo, hi) = bounds(&design.tightened_state);
        let lo = [lo, vec![-v_bar; 2]].concat();
        let hi = [hi, vec![v_bar; 2]].concat();
        let lp = Loop {
            model: &Robot2,
            gain: k,
            directions: None,
            nominal_box: (lo, hi),
            nominal_ball: Some((2..4, v_bar)),
            nominal_input: InputBound::Ball(u_bar),
            plan: Plan::random(4, &[0.0, 0.0], &[1.5, 1.5], &mut rng),
            disturbance: (0.1, push),
            disturbed: 2..4,
        };
        let run = lp.run(&x0, 4.0, InputBound::Ball(4.0));
        let r = design.radius;
        let failure = [
            (run.max_deviation > r + TOL, "‖e‖ > r"),
            (run.between_samples > r + TOL, "between samples ‖e‖ > r"),
            (run.max_velocity_deviation > 2.0 * r + TOL, "‖v‖ > 2r"),
            (run.max_zeta > r + TOL, "‖ζ‖ > r"),
            (run.max_input_excess > 1e-9, "u outside U"),
            (run.duration < 2.0, "the nominal left its set before 2 s"),
        ]
        .iter()
        .find(|(broken, _)| *broken)
        .map(|(_, what)| format!("{push:?} from {x0:?}: {what}: {run:?}"));
        Outcome {
            push,
            ratio: run.max_zeta / r,
            between: run.between_samples / r,
            long: run.duration >= 2.0,
            failure,
        }
    })
}

/// The library's `κ` is the formula the checks above apply.
#[test]
fn library_feedback_is_the_formula() {
    let p = TubeFeedback::Proportional {
        gain: 2.5,
        directions: vec![1.0, 1.0, -1.0],
    };
    let mut rng = SplitMix64::new(3);
    let mut out = [0.0; 3];
    for _ in 0..20 {
        let x: Vec<f64> = (0..3).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let xb: Vec<f64> = (0..3).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let ub: Vec<f64> = (0..3).map(|_| rng.uniform(-1.0, 1.0)).collect();
        p.control(&ub, &x, &xb, &mut out);
        for j in 0..3 {
            let s = if j == 2 { -1.0 } else { 1.0 };
            assert!((out[j] - (ub[j] - 2.5 * s * (x[j] - xb[j]))).abs() < 1e-14);
        }
    }
    let d = TubeFeedback::PositionVelocity { gain: 1.5 };
    let mut out = [0.0; 2];
    d.kappa(&[1.0, 2.0, 3.0, 4.0], &[0.0, 1.0, 1.0, 5.0], &mut out);
    assert_eq!(out, [-1.5 * 3.0, -1.5 * 0.0]);
}
