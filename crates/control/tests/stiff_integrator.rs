//! The linearly implicit integrator (ROS34PW2 with the tree-structured
//! Jacobian) against the explicit Dormand–Prince 5(4) on the closed loop:
//! both at rtol = 1e-6, atol = 1e-8, each compared at every output sample
//! with a tight-tolerance Dormand–Prince reference (rtol = 1e-10,
//! atol = 1e-12) computed independently of the implicit method. Theorem
//! 3.1's envelopes are checked at every sample by the independent verifier.

mod common;

use control::formation::{Formation, Integrator, Problem, Trace};
use dynamics::{Dopri5, RigidBody};

/// The stated accuracy: the largest absolute state error at an output sample
/// (metres, radians, m/s, rad/s) of either integrator against the reference.
const TOLERANCE: f64 = 1e-3;

fn reference() -> Dopri5 {
    Dopri5 {
        rtol: 1e-10,
        atol: 1e-12,
        ..Dopri5::default()
    }
}

/// The largest absolute difference between two traces' states.
fn max_error(a: &Trace, b: &Trace) -> f64 {
    assert_eq!(a.times, b.times);
    a.states
        .iter()
        .zip(&b.states)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max)
}

/// Runs both integrators and the reference; checks the envelopes on the
/// implicit run and returns `(explicit error, implicit error, explicit
/// trace, implicit trace)`.
fn compare(problem: &Problem, bodies: &[RigidBody], outputs: &[f64]) -> (f64, f64, Trace, Trace) {
    let formation: Formation = problem.validate().unwrap_or_else(|e| panic!("{e:?}"));
    let run = |solver: Integrator| {
        common::run(problem, &formation, bodies, solver, outputs).unwrap_or_else(|e| panic!("{e}"))
    };
    let exact = run(reference().into());
    let explicit = run(common::solver().into());
    let implicit = run(common::stiff_solver(2));
    let v = common::check(problem, &formation, &implicit);
    assert_eq!(v.samples, outputs.len());
    assert_eq!(v.envelope_violations(), 0, "{:?}", v.first_violation);
    assert_eq!(v.velocity_violations, 0);
    assert!(v.min_envelope_margin() > 0.0);
    (
        max_error(&explicit, &exact),
        max_error(&implicit, &exact),
        explicit,
        implicit,
    )
}

#[test]
fn section_3_6_team() {
    let problem = common::thesis_problem();
    let bodies = common::bodies(4, 2019);
    let outputs = common::outputs(10.0, 20.0);
    let (explicit, implicit, slow, trace) = compare(&problem, &bodies, &outputs);
    println!(
        "Section 3.6: max error explicit {explicit:.2e}, implicit {implicit:.2e}, {:?}",
        trace.stats
    );
    assert!(
        explicit < TOLERANCE && implicit < TOLERANCE,
        "{explicit} {implicit}"
    );
    // The point of the method: several times fewer steps than the explicit one.
    assert!(
        trace.stats.accepted * 5 < slow.stats.accepted,
        "{:?} {:?}",
        trace.stats,
        slow.stats
    );
    assert!(trace.stats.jacobians > 0 && trace.stats.factorizations > 0);
}

#[test]
fn random_teams() {
    for (n, seed) in [(6, 1), (9, 2), (12, 3)] {
        let problem = common::random_problem(n, seed, 0.2);
        let bodies = common::bodies(n, 100 + seed);
        let outputs = common::outputs(4.0, 10.0);
        let (explicit, implicit, _, trace) = compare(&problem, &bodies, &outputs);
        println!(
            "N = {n}: max error explicit {explicit:.2e}, implicit {implicit:.2e}, {:?}",
            trace.stats
        );
        assert!(
            explicit < TOLERANCE && implicit < TOLERANCE,
            "N = {n}: {explicit} {implicit}"
        );
    }
}

/// One thread and two give the same trajectory (the Jacobian's agents are
/// independent of how they are split; 401 agents make two chunks).
#[test]
fn threads_do_not_change_the_result() {
    let problem = common::random_problem(401, 5, 0.0);
    let formation = problem.validate().unwrap_or_else(|e| panic!("{e:?}"));
    let bodies = common::bodies(401, 55);
    let outputs = common::outputs(0.02, 100.0);
    let run = |threads| {
        common::run(
            &problem,
            &formation,
            &bodies,
            common::stiff_solver(threads),
            &outputs,
        )
        .unwrap_or_else(|e| panic!("{e}"))
    };
    assert_eq!(run(1), run(2));
}
