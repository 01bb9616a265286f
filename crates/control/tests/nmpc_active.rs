//! Cold solves with active distance constraints (issue 15): the returned
//! inputs are KKT points of the DFHOCP (4.17), checked independently of the
//! solver — constraint values from the reference re-simulation
//! (`dynamics::rk4_step`), gradients of the cost and of every active
//! constraint by central differences, multipliers by least squares,
//! complementarity and the signs at the input bounds — and the solver
//! reaches the costs of the solver before issue 15 (squared distance forms,
//! `initial_penalty` 100) on the benchmark instances where both find the
//! same local minimum.

#![allow(clippy::needless_range_loop)]

#[path = "nmpc/fixtures.rs"]
mod fixtures;

use control::nmpc::*;
use fixtures::*;
use nalgebra::{DMatrix, DVector};

/// Every constraint of (4.17) at the inputs `u` in natural units, written
/// `c ≤ 0` (state box, distances `d_min − ‖p − q‖` and `‖p − q‖ − d_max`,
/// terminal set), from an independent simulation with `dynamics::rk4_step`,
/// each with whether it is a distance constraint.
fn constraints<M: dynamics::Model>(problem: &Problem<'_, M>, u: &[f64]) -> Vec<(f64, bool)> {
    let ocp = problem.ocp;
    let d = ocp.data();
    let (n, m, steps) = (ocp.state_dim(), ocp.input_dim(), d.horizon.steps);
    let mut x = problem.x0.to_vec();
    let mut out = Vec::new();
    let sub = d.horizon.step / d.horizon.substeps as f64;
    for k in 1..=steps {
        for s in 0..d.horizon.substeps {
            let t = problem.t0 + (k - 1) as f64 * d.horizon.step + s as f64 * sub;
            dynamics::rk4_step(problem.model, t, sub, &mut x, &u[(k - 1) * m..k * m]);
        }
        if let Some(b) = &d.state_bounds {
            for j in 0..n {
                out.push((b.lower[j] - x[j], false));
                out.push((x[j] - b.upper[j], false));
            }
        }
        for nb in problem.neighbours {
            let dim = d.position.len();
            let Some(q) = nb.positions.get(k * dim..(k + 1) * dim) else {
                continue;
            };
            let dist = d
                .position
                .iter()
                .zip(q)
                .map(|(&i, &qi)| (x[i] - qi).powi(2))
                .sum::<f64>()
                .sqrt();
            if let Some(dmin) = nb.min_distance {
                out.push((dmin - dist, true));
            }
            if let Some(dmax) = nb.max_distance {
                out.push((dist - dmax, true));
            }
        }
        if k == steps {
            if let Some(level) = d.terminal_level {
                let e = DVector::from_iterator(n, x.iter().zip(&d.target).map(|(a, b)| a - b));
                out.push(((e.transpose() * &d.p * &e)[(0, 0)] - level, false));
            }
        }
    }
    out
}

/// `J(u)` of (4.17a) by the independent re-simulation.
fn cost<M: dynamics::Model>(problem: &Problem<'_, M>, u: &[f64]) -> f64 {
    let ocp = problem.ocp;
    let mut states = vec![0.0; (ocp.data().horizon.steps + 1) * ocp.state_dim()];
    violation::check(problem, u, &mut states);
    violation::cost(problem, u, &states)
}

/// What the KKT check found.
#[derive(Debug)]
struct Kkt {
    /// Active constraints (`c ≥ −ACTIVE`), besides the input bounds.
    active: usize,
    /// Active distance constraints among them.
    active_distances: usize,
    /// `‖∇_F (J + μᵀc)‖_∞` on the inputs off their bounds.
    stationarity: f64,
    /// The most negative multiplier.
    min_multiplier: f64,
    /// `max |μ_j c_j|`.
    complementarity: f64,
    /// The worst sign violation of `∂L/∂u_i` at the input bounds.
    bound_sign: f64,
    /// The largest constraint value (primal feasibility).
    violation: f64,
}

/// Slack below which a constraint counts as active.
const ACTIVE: f64 = 1e-4;

/// Checks the first-order conditions at `u`: multipliers `μ ≥ 0` of the
/// active constraints by least squares on the free inputs' gradient of the
/// Lagrangian (all gradients by central differences).
fn kkt<M: dynamics::Model>(problem: &Problem<'_, M>, u: &[f64]) -> Kkt {
    let bounds = &problem.ocp.data().input_bounds;
    let m = problem.ocp.input_dim();
    let values = |u: &[f64]| {
        constraints(problem, u)
            .into_iter()
            .map(|(c, _)| c)
            .collect::<Vec<_>>()
    };
    let c0 = values(u);
    let distance: Vec<bool> = constraints(problem, u)
        .into_iter()
        .map(|(_, d)| d)
        .collect();
    let active: Vec<usize> = (0..c0.len()).filter(|&j| c0[j] >= -ACTIVE).collect();
    let e = 1e-6;
    let dim = u.len();
    let mut grad_j = DVector::zeros(dim);
    let mut grad_c = DMatrix::zeros(dim, active.len());
    for i in 0..dim {
        let (mut up, mut um) = (u.to_vec(), u.to_vec());
        up[i] += e;
        um[i] -= e;
        grad_j[i] = (cost(problem, &up) - cost(problem, &um)) / (2.0 * e);
        let (cp, cm) = (values(&up), values(&um));
        for (a, &j) in active.iter().enumerate() {
            grad_c[(i, a)] = (cp[j] - cm[j]) / (2.0 * e);
        }
    }
    let at_bound = |i: usize| {
        let (lo, hi) = (bounds.lower[i % m], bounds.upper[i % m]);
        (u[i] <= lo + 1e-9, u[i] >= hi - 1e-9)
    };
    let free: Vec<usize> = (0..dim)
        .filter(|&i| at_bound(i) == (false, false))
        .collect();
    let gf = DMatrix::from_fn(free.len(), active.len(), |r, c| grad_c[(free[r], c)]);
    let rhs = DVector::from_fn(free.len(), |r, _| -grad_j[free[r]]);
    let mu = if active.is_empty() {
        DVector::zeros(0)
    } else {
        gf.clone()
            .svd(true, true)
            .solve(&rhs, 1e-10)
            .expect("SVD with both factors")
    };
    let lagrangian = &grad_j + &grad_c * &mu;
    let stationarity = free
        .iter()
        .map(|&i| lagrangian[i].abs())
        .fold(0.0, f64::max);
    let bound_sign = (0..dim)
        .map(|i| match at_bound(i) {
            // At the lower bound ∂L/∂u ≥ 0, at the upper one ≤ 0.
            (true, _) => (-lagrangian[i]).max(0.0),
            (_, true) => lagrangian[i].max(0.0),
            _ => 0.0,
        })
        .fold(0.0, f64::max);
    Kkt {
        active: active.len(),
        active_distances: active.iter().filter(|&&j| distance[j]).count(),
        stationarity,
        min_multiplier: mu.iter().copied().fold(0.0, f64::min),
        complementarity: active
            .iter()
            .zip(mu.iter())
            .map(|(&j, &mj)| (mj * c0[j]).abs())
            .fold(0.0, f64::max),
        bound_sign,
        violation: c0.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    }
}

/// Solves `problem` cold with the default settings and checks the KKT
/// conditions of the returned inputs.
fn solve_and_check<M: dynamics::Model>(problem: &Problem<'_, M>, neighbours: usize) -> Kkt {
    let mut cache = Cache::new(problem.ocp, neighbours, SolverSettings::default());
    let report = solve(&mut cache, problem, WarmStart::Cold);
    assert_eq!(report.status, SolveStatus::Converged, "{report:?}");
    let k = kkt(problem, cache.inputs());
    assert!(
        k.active_distances >= 3,
        "only {} distance constraints active: the test would not exercise them ({k:?})",
        k.active_distances
    );
    assert!(k.violation <= 1e-6, "primal feasibility: {k:?}");
    assert!(k.stationarity <= 1e-4, "stationarity: {k:?}");
    assert!(k.min_multiplier >= -1e-4, "dual feasibility: {k:?}");
    assert!(k.complementarity <= 1e-5, "complementarity: {k:?}");
    assert!(k.bound_sign <= 1e-4, "signs at the input bounds: {k:?}");
    k
}

#[test]
fn a_cold_solve_with_an_active_connectivity_bound_is_a_kkt_point() {
    let ocp = vehicle_ocp(VEHICLE_STEPS);
    let t0 = 2.0;
    let mut pred = Vec::new();
    leader_prediction(t0, VEHICLE_STEPS, &mut pred);
    let neighbours = [leader_neighbour(&pred)];
    let x0 = [-3.0, 0.3, 1.0, 0.0];
    let problem = Problem {
        model: &VEHICLE,
        ocp: &ocp,
        t0,
        x0: &x0,
        neighbours: &neighbours,
    };
    let k = solve_and_check(&problem, 1);
    assert!(k.active >= k.active_distances);
}

#[test]
fn a_cold_solve_with_active_collisions_with_moving_neighbours_is_a_kkt_point() {
    let ocp = vehicle_ocp(VEHICLE_STEPS);
    let t0 = 1.5;
    let mut preds: [Vec<f64>; 3] = Default::default();
    vehicle_predictions(t0, VEHICLE_STEPS, &mut preds);
    let neighbours = vehicle_neighbours(&preds);
    let x0 = [-2.2, 0.0, 1.4, 0.0];
    let problem = Problem {
        model: &VEHICLE,
        ocp: &ocp,
        t0,
        x0: &x0,
        neighbours: &neighbours,
    };
    let k = solve_and_check(&problem, 3);
    assert!(k.active >= k.active_distances);
}

/// Relative cost difference below which two solves count as the same local
/// minimum: the nearest distinct local minima of these instances differ
/// by 7e-5 (instant 1 of (ii)), the same minimum reached by both solvers
/// by at most 1e-7. The inputs are no criterion: along the connectivity
/// bound the cost is flat to 1e-8 over input changes of 1e-3.
const SAME_MINIMUM: f64 = 1e-5;

/// The closed loops of bench problems (ii) and (iii), driven by the old
/// solver's warm solves; every instant is solved cold with both. Where
/// both land in the same local minimum, the costs agree to 1e-6 relative;
/// most instants must be such instants.
#[test]
fn the_solver_reaches_the_previous_solvers_costs_on_the_bench_instances() {
    let ocp = vehicle_ocp(VEHICLE_STEPS);
    let old = SolverSettings {
        distance_form: DistanceForm::Squared,
        initial_penalty: 100.0,
        ..SolverSettings::default()
    };
    let new = SolverSettings::default();
    type Predict = fn(f64, &mut [Vec<f64>; 3]);
    let collisions: Predict = |t0, p| vehicle_predictions(t0, VEHICLE_STEPS, p);
    let leader: Predict = |t0, p| leader_prediction(t0, VEHICLE_STEPS, &mut p[0]);
    for (name, predict, count) in [("(ii)", collisions, 3), ("(iii)", leader, 1)] {
        let mut warm = Cache::new(&ocp, 3, old);
        let mut x = VEHICLE_X0.to_vec();
        let mut preds: [Vec<f64>; 3] = Default::default();
        let (mut same, mut instants) = (0, 0);
        for s in 0..40 {
            let t0 = s as f64 * H;
            predict(t0, &mut preds);
            let neighbours: Vec<Neighbour<'_>> = if count == 3 {
                vehicle_neighbours(&preds).to_vec()
            } else {
                vec![leader_neighbour(&preds[0])]
            };
            let problem = Problem {
                model: &VEHICLE,
                ocp: &ocp,
                t0,
                x0: &x,
                neighbours: &neighbours,
            };
            let cold = |settings| {
                solve(
                    &mut Cache::new(&ocp, 3, settings),
                    &problem,
                    WarmStart::Cold,
                )
            };
            let (r_old, r_new) = (cold(old), cold(new));
            assert_eq!(
                r_new.status,
                SolveStatus::Converged,
                "{name} {s}: {r_new:?}"
            );
            instants += 1;
            let rel = (r_old.cost - r_new.cost).abs() / r_old.cost.abs().max(1.0);
            if r_old.status == SolveStatus::Converged && rel < SAME_MINIMUM {
                same += 1;
                assert!(
                    rel <= 1e-6,
                    "{name} instant {s}: {} against {} ({rel:e})",
                    r_new.cost,
                    r_old.cost
                );
            }
            let start = if s == 0 {
                WarmStart::Cold
            } else {
                WarmStart::Previous
            };
            let report = solve(&mut warm, &problem, start);
            assert_eq!(report.status, SolveStatus::Converged, "{name} {s} warm");
            let u0 = warm.inputs()[..2].to_vec();
            advance(&VEHICLE, t0, &mut x, &u0);
            warm.shift();
        }
        assert!(
            same * 10 >= instants * 8,
            "{name}: only {same} of {instants} instants in the same local minimum"
        );
    }
}
