//! The closed loop on Section 3.6: Theorem 3.1's envelopes hold at every
//! sample, the errors settle inside their `ρ_∞` bands, and the verifier does
//! catch a trace that leaves them.

mod common;

use control::formation::{Trace, Verification};
use dynamics::Dopri5;

fn thesis_run() -> (Trace, Verification) {
    let problem = common::thesis_problem();
    let formation = problem.validate().unwrap_or_else(|e| panic!("{e:?}"));
    let bodies = common::bodies(4, 2019);
    let outputs = common::outputs(10.0, 20.0);
    let trace = common::run(&problem, &formation, &bodies, common::solver(), &outputs)
        .unwrap_or_else(|e| panic!("{e}"));
    let v = common::check(&problem, &formation, &trace);
    (trace, v)
}

#[test]
fn thesis_section_3_6() {
    let (trace, v) = thesis_run();
    assert_eq!(v.samples, 201);
    assert_eq!(v.envelope_violations(), 0, "{:?}", v.first_violation);
    assert_eq!(v.velocity_violations, 0);
    assert!(v.min_envelope_margin() > 0.0);
    for e in &v.edges {
        assert!(e.final_distance_error.abs() < 0.1, "{e:?}");
        assert!(
            e.final_orientation_error.iter().all(|x| x.abs() < 0.1),
            "{e:?}"
        );
    }
    assert!(
        trace.stats.accepted > 1000 && trace.stats.rejected > 0,
        "{:?}",
        trace.stats
    );

    // The verifier is not vacuous: put agent 4 onto agent 2 at one sample.
    let problem = common::thesis_problem();
    let mut broken = trace.clone();
    let (two, four) = (12, 36);
    for c in 0..3 {
        broken.states[100][four + c] = broken.states[100][two + c] + if c == 0 { 0.5 } else { 0.0 };
    }
    broken.states[150][four + 5] += 3.0;
    let formation = problem.validate().unwrap_or_else(|e| panic!("{e:?}"));
    let b = common::check(&problem, &formation, &broken);
    assert_eq!(b.distance_violations, 1);
    assert_eq!(b.bound_violations, 1);
    assert_eq!(b.orientation_violations, 1);
    assert!(
        b.first_violation
            .as_deref()
            .is_some_and(|f| f.contains("edge {2, 4} at t = 5.0000")),
        "{b:?}"
    );
    assert!(b.min_envelope_margin() < 0.0);
}

/// Dense output and exact stepping to the output times agree on the same run.
#[test]
fn dense_and_exact_stepping_agree() {
    let problem = common::thesis_problem();
    let formation = problem.validate().unwrap_or_else(|e| panic!("{e:?}"));
    let bodies = common::bodies(4, 2019);
    let outputs = common::outputs(2.0, 10.0);
    let run = |stepping| {
        let solver = Dopri5 {
            rtol: 1e-8,
            atol: 1e-10,
            stepping,
            ..Dopri5::default()
        };
        common::run(&problem, &formation, &bodies, solver, &outputs)
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let dense = run(dynamics::Stepping::Dense);
    let exact = run(dynamics::Stepping::Exact);
    for (a, b) in dense.states.iter().zip(&exact.states) {
        let gap = a
            .iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(gap < 1e-5, "{gap}");
    }
    assert!(exact.stats.accepted >= dense.stats.accepted);
}
