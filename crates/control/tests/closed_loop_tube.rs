//! The Section 4.4 closed loop (Algorithm 1 with the sequential priority
//! procedure), checked from its trace: the real trajectory stays in the
//! tube around the nominal one, every constraint of Problem 4.1 holds, and
//! the errors converge.

mod closed_loop_tube_common;

use closed_loop_tube_common::{
    max_deviation, real_violations, team, thesis_disturbance, Constants, S,
};
use control::decentralized::{run, InProcess, LoopSettings};

/// Integration tolerance of the tube check (Dopri5 at rtol 1e-9).
const TOLERANCE: f64 = 1e-6;

#[test]
fn section_4_4_stays_in_the_tube_satisfies_the_constraints_and_converges() {
    let (team, design) = team(Constants::Thesis, S.desired, 10, |_| thesis_disturbance());
    assert!((design.radius - 0.3).abs() < 1e-12);
    let mut transport = InProcess::new(3);
    let periods = (S.duration / S.sampling).round() as usize;
    let trace =
        run(&team, &mut transport, &LoopSettings::new(periods)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(trace.times.len(), periods * 10 + 1);
    assert!((trace.times.last().copied().unwrap_or(0.0) - S.duration).abs() < 1e-9);
    for (i, d) in max_deviation(&trace).iter().enumerate() {
        assert!(
            *d <= design.radius + TOLERANCE,
            "agent {}: ‖x − x̄‖ reached {d}",
            i + 1
        );
        assert!(*d > 0.0, "the disturbance must move the real state");
    }
    assert_eq!(real_violations(&trace), 0);
    for (i, a) in trace.agents.iter().enumerate() {
        let x = a.states.last().expect("samples");
        let e = ((x[0] - S.desired[i][0]).powi(2) + (x[1] - S.desired[i][1]).powi(2)).sqrt();
        let e0 = ((S.initial[i][0] - S.desired[i][0]).powi(2)
            + (S.initial[i][1] - S.desired[i][1]).powi(2))
        .sqrt();
        // ISS (Theorem 4.1): the error ends within the tube of the target,
        // up to what the nominal error has left.
        let xb = a.nominal.last().expect("samples");
        let eb = ((xb[0] - S.desired[i][0]).powi(2) + (xb[1] - S.desired[i][1]).powi(2)).sqrt();
        assert!(
            e < 0.1 * e0 && e <= eb + design.radius + TOLERANCE,
            "agent {}: ‖e(10)‖ = {e}, ‖ē(10)‖ = {eb}",
            i + 1
        );
        assert_eq!(a.fallbacks(), 0, "agent {}", i + 1);
        assert_eq!(a.solves.len(), periods);
    }
    assert_eq!(transport.messages(), (3 + 3 * periods) as u64);
    assert_eq!(trace.messages, transport.messages());
}
