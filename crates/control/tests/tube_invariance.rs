//! Lemma 4.1, Lemma D.1 and Lemma E.1 checked by simulation, independently of
//! the design code: the real and the nominal systems are integrated side by
//! side (Dopri5, rtol 1e-10) under `u = ū + κ` with `κ` written in the test
//! from the designed gain, random nominal inputs that keep the nominal state
//! in the tightened sets, and disturbances within the bound, including the
//! worst case `w = δ̃ e/‖e‖` of the Lyapunov argument. The deviation must stay
//! within the designed radius, and the applied input within `U`.

#[path = "tube_models.rs"]
mod tube_models;

use control::tube::{
    vehicle, BoxSet, ConstantId, Disturbance, FirstOrderProblem, Gain, Region, SecondOrderGain,
    SecondOrderProblem, TubeDesign, TubeFeedback,
};
use dynamics::SplitMix64;
use tube_models::{InputBound, Loop, Plan, Push, Robot2, Section44, Vehicle};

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

/// Runs `runs` random closed loops per disturbance kind.
#[allow(clippy::too_many_arguments)]
fn check_first_order<M: dynamics::Model>(
    model: &M,
    design: &TubeDesign,
    directions: Vec<f64>,
    start: (&[f64], &[f64]),
    runs: usize,
    horizon: f64,
    seed: u64,
) -> Tally {
    let n = model.state_dim();
    let delta = ok(design.value(ConstantId::DisturbanceBound).ok_or("no δ̃"));
    let k = ok(design.value(ConstantId::Gain).ok_or("no k"));
    let mut rng = SplitMix64::new(seed);
    let mut tally = Tally::default();
    for push in [Push::Outward, Push::Random, Push::Switching] {
        for _ in 0..runs {
            let (centre, spread) = start;
            let x0: Vec<f64> = (0..n)
                .map(|j| centre[j] + rng.uniform(-1.0, 1.0) * spread[j])
                .collect();
            let lp = Loop {
                model,
                gain: k,
                directions: Some(directions.clone()),
                nominal_box: bounds(&design.tightened_state),
                nominal_ball: None,
                nominal_input: box_bound(&design.tightened_input),
                plan: Plan::random(n, centre, spread, &mut rng),
                disturbance: (delta, push),
                disturbed: 0..n,
            };
            let run = lp.run(&x0, horizon, box_bound(&design.input_set));
            assert!(
                run.max_deviation <= design.radius + TOL,
                "{push:?} from {x0:?}: ‖e‖ = {} > r = {}",
                run.max_deviation,
                design.radius
            );
            assert!(
                run.max_input_excess <= 1e-9,
                "u left U by {}",
                run.max_input_excess
            );
            tally.worst = tally.worst.max(run.max_deviation / design.radius);
            tally.runs += 1;
            if run.duration >= 0.5 * horizon {
                tally.long += 1;
            }
        }
    }
    tally
}

/// How many runs a check made and what it saw.
#[derive(Debug, Default)]
struct Tally {
    runs: usize,
    /// Runs whose nominal stayed in its set for at least half the horizon.
    long: usize,
    /// The largest `‖e‖/r` (App. D: `‖ζ‖/r`) seen.
    worst: f64,
}

/// Section 4.4 agent, every constant computed, `k` for radius 0.3.
fn section_4_4(runs: usize, seed: u64) -> Tally {
    let problem = FirstOrderProblem::new(
        &Section44,
        BoxSet::symmetric(2, 5.0),
        Region::Box(BoxSet::symmetric(2, 2.125)),
        Disturbance::Norm(0.3),
        Gain::ForRadius(0.3),
    );
    let design = ok(problem.design());
    assert!((design.radius - 0.3).abs() < 1e-12);
    let start = (&[0.0, 0.0][..], &[1.2, 1.5][..]);
    check_first_order(&Section44, &design, vec![1.0; 2], start, runs, 4.0, seed)
}

/// App. E vehicle with the reconstructed feedback `S = diag(1, 1, −1)`.
fn vehicle(runs: usize, seed: u64) -> Tally {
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
    let start = (&[5.0, 0.0, 0.0][..], &[2.0, 1.5, 0.3][..]);
    check_first_order(&Vehicle, &design, s, start, runs, 4.0, seed)
}

#[test]
fn section_4_4_agent_stays_in_its_tube() {
    let t = section_4_4(4, 44);
    assert!(
        3 * t.long >= t.runs,
        "{t:?}: few runs kept the nominal inside"
    );
    // The bound is conservative (L is a norm bound) but not vacuous.
    eprintln!("Section 4.4: {t:?}");
    assert!(t.worst > 0.15, "{t:?}");
}

#[test]
fn vehicle_tube_holds_with_reversed_yaw_feedback() {
    let t = vehicle(3, 5);
    assert!(
        3 * t.long >= t.runs,
        "{t:?}: few runs kept the nominal inside"
    );
    eprintln!("App. E: {t:?}");
    assert!(t.worst > 0.1, "{t:?}");
}

#[test]
fn second_order_tubes_hold() {
    let t = second_order(3, 7);
    eprintln!("App. D: {t:?}");
    assert!(t.worst > 0.1, "{t:?}");
}

/// The larger run outside CI: `TUBE_RUNS` runs per disturbance kind and
/// model (default 100), counted in docs/tube.md.
/// `cargo test -p control --test tube_invariance -- --ignored --nocapture`
#[test]
#[ignore]
fn monte_carlo_large() {
    let runs = std::env::var("TUBE_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100);
    for (name, t) in [
        ("Section 4.4", section_4_4(runs, 1044)),
        ("App. D", second_order(runs, 1007)),
        ("App. E", vehicle(runs, 1005)),
    ] {
        eprintln!(
            "{name}: {} runs ({} long), worst ratio {:.3}",
            t.runs, t.long, t.worst
        );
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
fn second_order(runs: usize, seed: u64) -> Tally {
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
    let mut rng = SplitMix64::new(seed);
    let mut tally = Tally::default();
    for push in [Push::Outward, Push::Random, Push::Switching] {
        for _ in 0..runs {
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
            assert!(run.max_deviation <= r + TOL, "{push:?}: {run:?}");
            assert!(run.max_velocity_deviation <= 2.0 * r + TOL, "{run:?}");
            assert!(run.max_zeta <= r + TOL, "{run:?}");
            assert!(run.max_input_excess <= 1e-9, "{run:?}");
            assert!(run.duration >= 2.0, "{run:?}");
            tally.worst = tally.worst.max(run.max_zeta / r);
            tally.runs += 1;
            tally.long += 1;
        }
    }
    tally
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
