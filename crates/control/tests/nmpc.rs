//! The DFHOCP solver against independent references: finite differences for
//! the adjoint gradient, a backward Riccati recursion for the LQ case,
//! projected KKT conditions by finite differences of the re-simulated cost,
//! distances recomputed from the returned trajectory, warm against cold
//! iteration counts, and an unreachable terminal set.

#![allow(clippy::needless_range_loop)]

#[path = "nmpc/fixtures.rs"]
mod fixtures;

use control::nmpc::terminal::{terminal_ingredients, TerminalDesign};
use control::nmpc::*;
use fixtures::*;
use nalgebra::{DMatrix, DVector};

/// `J` of `u` by the independent re-simulation of [`violation::check`].
fn reference_cost<M: dynamics::Model>(problem: &Problem<'_, M>, u: &[f64]) -> f64 {
    let ocp = problem.ocp;
    let mut states = vec![0.0; (ocp.data().horizon.steps + 1) * ocp.state_dim()];
    violation::check(problem, u, &mut states);
    violation::cost(problem, u, &states)
}

/// Both inner solvers must meet every property below.
const INNER: [InnerSolver; 2] = [InnerSolver::ProjectedGaussNewton, InnerSolver::Panoc];

fn settings(inner: InnerSolver) -> SolverSettings {
    SolverSettings {
        inner_solver: inner,
        ..SolverSettings::default()
    }
}

fn central_difference(f: &mut impl FnMut(&[f64]) -> f64, u: &[f64], i: usize, e: f64) -> f64 {
    let (mut up, mut um) = (u.to_vec(), u.to_vec());
    up[i] += e;
    um[i] -= e;
    (f(&up) - f(&um)) / (2.0 * e)
}

#[test]
fn adjoint_gradient_matches_finite_differences_with_active_penalties() {
    let steps = 8;
    let ocp = vehicle_ocp(steps);
    let mut preds: [Vec<f64>; 3] = Default::default();
    vehicle_predictions(3.0, steps, &mut preds);
    let neighbours = vehicle_neighbours(&preds);
    let x0 = [-0.5, -0.2, 1.4, 0.3];
    let problem = Problem {
        model: &VEHICLE,
        ocp: &ocp,
        t0: 3.0,
        x0: &x0,
        neighbours: &neighbours,
    };
    let mut cache = Cache::new(&ocp, 3, SolverSettings::default());
    let u: Vec<f64> = (0..steps * 2)
        .map(|i| 1.5 * ((i as f64) * 0.7).sin())
        .collect();
    let mut grad = vec![0.0; u.len()];
    let rho = 7.0;
    let value = cache.objective(&problem, &u, rho, &mut grad);
    assert!(
        value > reference_cost(&problem, &u) + 1e-3,
        "penalties must be active for the test to mean something"
    );
    let mut scratch = vec![0.0; u.len()];
    let mut f = |v: &[f64]| cache.objective(&problem, v, rho, &mut scratch);
    for i in 0..u.len() {
        let fd = central_difference(&mut f, &u, i, 1e-6);
        assert!(
            (fd - grad[i]).abs() <= 1e-6 * (1.0 + fd.abs()),
            "component {i}: adjoint {} vs fd {fd}",
            grad[i]
        );
    }
}

#[test]
fn adjoint_gradient_of_the_section_4_4_cost_matches_finite_differences_of_the_reference_cost() {
    let ocp = agent_ocp(10);
    let problem = Problem {
        model: &Agent44,
        ocp: &ocp,
        t0: 0.0,
        x0: &X0[0],
        neighbours: &[],
    };
    let mut cache = Cache::new(&ocp, 0, SolverSettings::default());
    let u: Vec<f64> = (0..20).map(|i| 0.8 * ((i as f64) * 1.3).cos()).collect();
    let mut grad = vec![0.0; 20];
    let value = cache.objective(&problem, &u, 0.0, &mut grad);
    assert!((value - reference_cost(&problem, &u)).abs() < 1e-12);
    let mut f = |v: &[f64]| reference_cost(&problem, v);
    for i in 0..u.len() {
        let fd = central_difference(&mut f, &u, i, 1e-6);
        assert!(
            (fd - grad[i]).abs() <= 1e-6 * (1.0 + fd.abs()),
            "component {i}: adjoint {} vs fd {fd}",
            grad[i]
        );
    }
}

/// The RK4 map of `ẋ = A x + B u` is `x⁺ = Φ x + Γ u` with the Taylor
/// polynomials of degree 4 and 3 (exact for RK4 on a linear system).
fn rk4_linear_map(a: &DMatrix<f64>, b: &DMatrix<f64>, h: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = a.nrows();
    let i = DMatrix::identity(n, n);
    let ha = a * h;
    let ha2 = &ha * &ha;
    let ha3 = &ha2 * &ha;
    let phi = &i + &ha + &ha2 / 2.0 + &ha3 / 6.0 + &ha3 * &ha / 24.0;
    let gamma = (&i + &ha / 2.0 + &ha2 / 6.0 + &ha3 / 24.0) * b * h;
    (phi, gamma)
}

#[test]
fn unconstrained_linear_quadratic_solution_equals_the_riccati_recursion() {
    for inner in INNER {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, -0.3]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let model = Linear {
            a: a.clone(),
            b: b.clone(),
        };
        let (steps, h) = (15, 0.2);
        let q = DMatrix::from_row_slice(2, 2, &[2.0, 0.3, 0.3, 0.5]);
        let r = DMatrix::from_element(1, 1, 0.4);
        let p = DMatrix::from_row_slice(2, 2, &[5.0, 1.0, 1.0, 3.0]);
        let ocp = Dfhocp::new(
            2,
            1,
            DfhocpData {
                horizon: Horizon {
                    steps,
                    step: h,
                    substeps: 1,
                },
                target: vec![0.0, 0.0],
                input_reference: vec![0.0],
                q: q.clone(),
                r: r.clone(),
                p: p.clone(),
                input_bounds: Bounds::symmetric(1, 100.0),
                state_bounds: None,
                terminal_level: None,
                position: vec![0],
            },
        )
        .expect("valid");
        let x0 = [1.5, -0.5];
        let settings = SolverSettings {
            tolerance: 1e-9,
            ..settings(inner)
        };
        let mut cache = Cache::new(&ocp, 0, settings);
        let problem = Problem {
            model: &model,
            ocp: &ocp,
            t0: 0.0,
            x0: &x0,
            neighbours: &[],
        };
        let report = solve(&mut cache, &problem, WarmStart::Cold);
        assert_eq!(report.status, SolveStatus::Converged, "{report:?}");
        if inner == InnerSolver::ProjectedGaussNewton {
            // Gauss–Newton is exact on an LQ problem: the Riccati step solves it at once.
            assert_eq!(report.inner_iterations, 1, "{report:?}");
        }

        let (phi, gamma) = rk4_linear_map(&a, &b, h);
        let mut gains = vec![DMatrix::zeros(1, 2); steps];
        let mut pk = p.clone();
        for k in (0..steps).rev() {
            let s = &r + gamma.transpose() * &pk * &gamma;
            let gain =
                -s.clone().try_inverse().expect("R + ΓᵀPΓ ≻ 0") * gamma.transpose() * &pk * &phi;
            pk = &q + phi.transpose() * &pk * &phi + phi.transpose() * &pk * &gamma * &gain;
            gains[k] = gain;
        }
        let mut x = DVector::from_column_slice(&x0);
        let optimal_cost = (x.transpose() * &pk * &x)[(0, 0)];
        for (k, gain) in gains.iter().enumerate() {
            let u = (gain * &x)[0];
            assert!(
                (u - cache.inputs()[k]).abs() < 1e-6,
                "step {k}: Riccati {u} vs solver {}",
                cache.inputs()[k]
            );
            x = &phi * &x + &gamma * u;
        }
        assert!(
            (report.cost - optimal_cost).abs() < 1e-9 * optimal_cost,
            "{} vs {optimal_cost}",
            report.cost
        );
    }
}

#[test]
fn active_input_bounds_satisfy_projected_first_order_optimality() {
    for inner in INNER {
        let ocp = agent_ocp(12);
        let mut data = ocp.data().clone();
        data.input_bounds = Bounds::symmetric(2, 0.4);
        data.state_bounds = None;
        data.terminal_level = None;
        let ocp = Dfhocp::new(2, 2, data).expect("valid");
        let mut cache = Cache::new(&ocp, 0, settings(inner));
        let problem = Problem {
            model: &Agent44,
            ocp: &ocp,
            t0: 0.0,
            x0: &X0[0],
            neighbours: &[],
        };
        let report = solve(&mut cache, &problem, WarmStart::Cold);
        assert_eq!(report.status, SolveStatus::Converged, "{report:?}");
        let u = cache.inputs().to_vec();
        let mut f = |v: &[f64]| reference_cost(&problem, v);
        let mut active = 0;
        for i in 0..u.len() {
            let g = central_difference(&mut f, &u, i, 1e-6);
            let (at_lower, at_upper) = (u[i] <= -0.4 + 1e-9, u[i] >= 0.4 - 1e-9);
            assert!(u[i].abs() <= 0.4 + 1e-12);
            if at_lower {
                assert!(
                    g >= -1e-5,
                    "component {i} at its lower bound with gradient {g}"
                );
            } else if at_upper {
                assert!(
                    g <= 1e-5,
                    "component {i} at its upper bound with gradient {g}"
                );
            } else {
                assert!(g.abs() <= 1e-5, "interior component {i} with gradient {g}");
            }
            active += usize::from(at_lower || at_upper);
        }
        assert!(
            active >= 4,
            "only {active} bounds active: the test would not exercise the projection"
        );
    }
}

#[test]
fn collision_constraints_against_moving_neighbours_hold() {
    for inner in INNER {
        let ocp = vehicle_ocp(VEHICLE_STEPS);
        let mut preds: [Vec<f64>; 3] = Default::default();
        let t0 = 1.5;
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
        let mut cache = Cache::new(&ocp, 3, settings(inner));
        let report = solve(&mut cache, &problem, WarmStart::Cold);
        assert_eq!(report.status, SolveStatus::Converged, "{report:?}");
        let mut closest = f64::INFINITY;
        for k in 1..=VEHICLE_STEPS {
            let x = &cache.states()[k * 4..k * 4 + 2];
            for i in 0..3 {
                let q = vehicle_neighbour_position(i, t0 + k as f64 * H);
                let d = ((x[0] - q[0]).powi(2) + (x[1] - q[1]).powi(2)).sqrt();
                assert!(
                    d >= COLLISION - 1e-6,
                    "step {k}, neighbour {i}: distance {d}"
                );
                closest = closest.min(d);
            }
        }
        let mut positions = vec![0.0; (VEHICLE_STEPS + 1) * 2];
        cache.predicted_positions(&ocp, &mut positions);
        for k in 0..=VEHICLE_STEPS {
            assert_eq!(
                positions[2 * k..2 * k + 2],
                cache.states()[4 * k..4 * k + 2]
            );
        }
        assert!(
            closest < COLLISION + 1e-3,
            "no collision constraint active (closest {closest})"
        );
    }
}

#[test]
fn warm_start_from_the_shifted_solution_needs_fewer_iterations() {
    for inner in INNER {
        let ocp = agent_ocp(AGENT_STEPS);
        let (mut warm, mut x) = (Cache::new(&ocp, 1, settings(inner)), vec![-1.0, 1.8]);
        let mut pred = Vec::new();
        let (mut cold_total, mut warm_total) = (0, 0);
        for s in 0..5 {
            let t0 = s as f64 * H;
            agent2_prediction(t0, AGENT_STEPS, &mut pred);
            let neighbours = [agent_neighbour(&pred)];
            let problem = Problem {
                model: &Agent44,
                ocp: &ocp,
                t0,
                x0: &x,
                neighbours: &neighbours,
            };
            let cold = solve(
                &mut Cache::new(&ocp, 1, settings(inner)),
                &problem,
                WarmStart::Cold,
            );
            let start = if s == 0 {
                WarmStart::Cold
            } else {
                WarmStart::Previous
            };
            let report = solve(&mut warm, &problem, start);
            assert_eq!(report.status, SolveStatus::Converged);
            // The problem is nonconvex: a cold start may stop at a worse local
            // minimum, never the warm start at a worse one here.
            assert_eq!(cold.status, SolveStatus::Converged);
            assert!(
                report.cost <= cold.cost + 1e-6 * cold.cost.max(1.0),
                "warm {report:?} cold {cold:?}"
            );
            if s > 0 {
                cold_total += cold.inner_iterations;
                warm_total += report.inner_iterations;
            }
            let u0 = warm.inputs()[..2].to_vec();
            advance(&Agent44, t0, &mut x, &u0);
            warm.shift();
        }
        assert!(
            warm_total < cold_total,
            "warm {warm_total} vs cold {cold_total} iterations"
        );
    }
}

#[test]
fn unreachable_terminal_set_is_reported_infeasible() {
    for inner in INNER {
        let ocp = agent_ocp(5);
        let mut cache = Cache::new(&ocp, 0, settings(inner));
        let problem = Problem {
            model: &Agent44,
            ocp: &ocp,
            t0: 0.0,
            x0: &X0[0],
            neighbours: &[],
        };
        let report = solve(&mut cache, &problem, WarmStart::Cold);
        match report.status {
            SolveStatus::Infeasible { worst, violation } => {
                assert_eq!(worst, ConstraintId::Terminal);
                assert!(violation > 0.1);
                assert_eq!(report.violation.worst, Some(ConstraintId::Terminal));
            }
            other => panic!("expected infeasible, got {other:?}"),
        }
    }
}

#[test]
fn terminal_ingredients_satisfy_lyapunov_and_decrease_on_fresh_samples() {
    let ocp = vehicle_ocp(VEHICLE_STEPS);
    let d = ocp.data();
    let design = TerminalDesign {
        horizon: d.horizon,
        q: &d.q,
        r: &d.r,
        scaling: 1.5,
        input_bounds: &d.input_bounds,
        state_bounds: d.state_bounds.as_ref(),
    };
    let t = terminal_ingredients(&VEHICLE, &design, &d.target, &[0.0, 0.0]).expect("ingredients");
    let closed = &t.a + &t.b * &t.gain;
    let residual = closed.transpose() * &t.p * &closed - &t.p
        + (&d.q + t.gain.transpose() * &d.r * &t.gain) * 1.5;
    assert!(
        residual.amax() < 1e-9,
        "Lyapunov residual {}",
        residual.amax()
    );
    // Fresh points of the terminal set (a different generator from the construction's).
    let chol = t.p.clone().cholesky().expect("P ≻ 0");
    let l_inv_t = chol.l().transpose().try_inverse().expect("invertible");
    for s in 0..200 {
        let z = DVector::from_fn(4, |i, _| ((s * 4 + i) as f64 * 2.399).sin());
        let delta = &l_inv_t * z.normalize() * (t.level * ((s % 10) as f64 + 1.0) / 10.0).sqrt();
        let u = &t.gain * &delta;
        assert!(u.amax() <= 2.0 + 1e-9, "local law leaves the input box");
        let mut x: Vec<f64> = (0..4).map(|i| d.target[i] + delta[i]).collect();
        advance(&VEHICLE, 0.0, &mut x, u.as_slice());
        let after = DVector::from_fn(4, |i, _| x[i] - d.target[i]);
        let decrease = (after.transpose() * &t.p * &after)[(0, 0)]
            - (delta.transpose() * &t.p * &delta)[(0, 0)];
        let stage =
            (delta.transpose() * &d.q * &delta)[(0, 0)] + (u.transpose() * &d.r * &u)[(0, 0)];
        assert!(
            decrease <= -stage + 1e-12,
            "sample {s}: V decreases by {decrease}, stage {stage}"
        );
    }
}

#[test]
fn invalid_data_is_rejected_with_a_reason() {
    let good = agent_ocp(5).data().clone();
    let mut bad = good.clone();
    bad.input_bounds = Bounds::new(vec![1.0, -1.0], vec![0.0, 1.0]);
    assert!(matches!(
        Dfhocp::new(2, 2, bad),
        Err(NmpcError::EmptyBox { component: 0, .. })
    ));
    let mut bad = good.clone();
    bad.r = DMatrix::zeros(2, 2);
    assert!(matches!(
        Dfhocp::new(2, 2, bad),
        Err(NmpcError::NotDefinite { what: "R", .. })
    ));
    let mut bad = good.clone();
    bad.target = vec![0.0; 3];
    assert!(matches!(
        Dfhocp::new(2, 2, bad),
        Err(NmpcError::Dimension { .. })
    ));
    let mut bad = good;
    bad.horizon.steps = 0;
    assert!(matches!(
        Dfhocp::new(2, 2, bad),
        Err(NmpcError::BadValue { .. })
    ));
}

/// A cache reused for another instance (another initial state) starting from
/// the inputs of its last solve gives the same result as a fresh cache: the
/// solver's reuse of the last rollout never carries a trajectory from one
/// instance to the next.
#[test]
fn a_reused_cache_solves_a_new_instance_like_a_fresh_one() {
    let steps = 10;
    let ocp = vehicle_ocp(steps);
    let mut preds: [Vec<f64>; 3] = Default::default();
    vehicle_predictions(1.0, steps, &mut preds);
    let neighbours = vehicle_neighbours(&preds);
    let first = Problem {
        model: &VEHICLE,
        ocp: &ocp,
        t0: 1.0,
        x0: &[-2.0, 0.1, 1.0, 0.0],
        neighbours: &neighbours,
    };
    let second = Problem {
        x0: &[-1.8, -0.2, 0.9, 0.2],
        ..first
    };
    for inner in INNER {
        let mut reused = Cache::new(&ocp, 3, settings(inner));
        solve(&mut reused, &first, WarmStart::Cold);
        let start = reused.inputs().to_vec();
        let again = solve(&mut reused, &second, WarmStart::Inputs(&start));
        let mut fresh = Cache::new(&ocp, 3, settings(inner));
        let once = solve(&mut fresh, &second, WarmStart::Inputs(&start));
        assert_eq!(again.status, SolveStatus::Converged, "{inner:?}");
        assert_eq!(again.cost, once.cost, "{inner:?}");
        assert_eq!(reused.inputs(), fresh.inputs(), "{inner:?}");
        assert_eq!(
            again.cost,
            reference_cost(&second, reused.inputs()),
            "{inner:?}"
        );
    }
}

#[test]
fn a_one_step_horizon_solves_and_shifts() {
    let ocp = agent_ocp(1);
    let mut cache = Cache::new(&ocp, 1, settings(INNER[0]));
    let mut x = vec![-1.0, 1.8];
    let mut pred = Vec::new();
    for s in 0..3 {
        let t0 = s as f64 * H;
        agent2_prediction(t0, 1, &mut pred);
        let neighbours = [agent_neighbour(&pred)];
        let problem = Problem {
            model: &Agent44,
            ocp: &ocp,
            t0,
            x0: &x,
            neighbours: &neighbours,
        };
        let start = if s == 0 {
            WarmStart::Cold
        } else {
            WarmStart::Previous
        };
        let report = solve(&mut cache, &problem, start);
        assert!(report.cost.is_finite(), "{report:?}");
        let u0 = cache.inputs()[..2].to_vec();
        advance(&Agent44, t0, &mut x, &u0);
        cache.shift();
        assert_eq!(cache.inputs(), &u0[..], "N = 1: the input is kept");
    }
}

/// `ẋ = 1/x₁ + u`: not finite on `x₁ = 0`.
struct Pole;

impl dynamics::Model for Pole {
    fn state_dim(&self) -> usize {
        1
    }
    fn input_dim(&self) -> usize {
        1
    }
    fn rhs<S: dynamics::Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        dx[0] = x[0].recip() + u[0];
    }
}

#[test]
fn a_model_not_finite_at_the_target_is_an_error_naming_the_point() {
    let err = equilibrium_input(&Pole, &[0.0], &[0.0]).expect_err("a non-finite model is refused");
    assert!(
        matches!(&err, NmpcError::NonFinite { component: 0, state, .. } if state == &vec![0.0]),
        "{err:?}"
    );
    assert!(err.to_string().contains("x = [0.0]"), "{err}");
    let (q, r) = (DMatrix::identity(1, 1), DMatrix::identity(1, 1));
    let b = Bounds::symmetric(1, 1.0);
    let design = TerminalDesign {
        horizon: Horizon {
            steps: 1,
            step: 0.1,
            substeps: 1,
        },
        q: &q,
        r: &r,
        scaling: 1.5,
        input_bounds: &b,
        state_bounds: None,
    };
    let err = terminal_ingredients(&Pole, &design, &[0.0], &[0.0])
        .expect_err("a non-finite model is refused");
    assert!(matches!(err, NmpcError::NonFinite { .. }), "{err:?}");
}

/// A neighbour trajectory of `K + 1 < N + 1` rows constrains the instants
/// `1..=K` only: truncated to its first instant, the neighbours of the
/// moving-neighbours problem keep their distance at `k = 1` and no longer
/// at every later instant, which the whole trajectories' check then finds.
#[test]
fn a_short_neighbour_trajectory_constrains_the_instants_it_covers() {
    let ocp = vehicle_ocp(VEHICLE_STEPS);
    let mut preds: [Vec<f64>; 3] = Default::default();
    let t0 = 1.5;
    vehicle_predictions(t0, VEHICLE_STEPS, &mut preds);
    let whole = vehicle_neighbours(&preds);
    let first: Vec<Neighbour<'_>> = whole
        .iter()
        .map(|nb| Neighbour {
            positions: &nb.positions[..4],
            ..*nb
        })
        .collect();
    let x0 = [-2.2, 0.0, 1.4, 0.0];
    let problem = |neighbours| Problem {
        model: &VEHICLE,
        ocp: &ocp,
        t0,
        x0: &x0,
        neighbours,
    };
    let mut cache = Cache::new(&ocp, 3, settings(InnerSolver::ProjectedGaussNewton));
    let report = solve(&mut cache, &problem(&first), WarmStart::Cold);
    assert_eq!(report.status, SolveStatus::Converged, "{report:?}");
    let x = &cache.states()[4..6];
    for i in 0..3 {
        let q = vehicle_neighbour_position(i, t0 + H);
        let d = ((x[0] - q[0]).powi(2) + (x[1] - q[1]).powi(2)).sqrt();
        assert!(d >= COLLISION - 1e-6, "neighbour {i} at k = 1: {d}");
    }
    let mut states = vec![0.0; cache.states().len()];
    let later = violation::check(&problem(&whole), cache.inputs(), &mut states);
    assert!(
        later.max > 1e-3,
        "the whole trajectories are not violated: {later:?}"
    );
}
