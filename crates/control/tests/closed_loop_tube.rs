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

mod protocol {
    //! The protocol and the fallback on small teams of integrators.

    use std::cell::RefCell;

    use control::decentralized::{
        run, Agent, InProcess, Link, LoopError, LoopSettings, Message, Team, Transport,
    };
    use control::nmpc::{
        solve, Bounds, Cache, Dfhocp, DfhocpData, Horizon, Problem, SolveStatus, SolverSettings,
        WarmStart,
    };
    use control::tube::TubeFeedback;
    use dynamics::{Model, Scalar};
    use nalgebra::DMatrix;

    /// `ẋ = u + d(t)` with a drift `d = 5` from `t = 1` on (in the nominal
    /// model too, so the DFHOCP sees it coming and cannot avoid it).
    struct Drifting;
    impl Model for Drifting {
        fn state_dim(&self) -> usize {
            1
        }
        fn input_dim(&self) -> usize {
            1
        }
        fn rhs<S: Scalar>(&self, t: f64, _x: &[S], u: &[S], dx: &mut [S]) {
            dx[0] = u[0] + S::from(if t >= 1.0 { 5.0 } else { 0.0 });
        }
    }

    fn agent(label: &str, initial: f64, target: f64, links: Vec<Link>) -> Agent<Drifting> {
        let ocp = Dfhocp::new(
            1,
            1,
            DfhocpData {
                horizon: Horizon {
                    steps: 5,
                    step: 0.1,
                    substeps: 1,
                },
                target: vec![target],
                input_reference: vec![0.0],
                q: DMatrix::identity(1, 1),
                r: DMatrix::identity(1, 1) * 0.1,
                p: DMatrix::identity(1, 1),
                input_bounds: Bounds::symmetric(1, 1.0),
                state_bounds: Some(Bounds::new(vec![-10.0], vec![1.0])),
                terminal_level: None,
                position: vec![0],
            },
        )
        .unwrap_or_else(|e| panic!("{e}"));
        Agent {
            label: label.into(),
            model: Drifting,
            disturbance: Box::new(|_, _, _, out| out[0] = 0.0),
            ocp,
            feedback: TubeFeedback::Proportional {
                gain: 2.0,
                directions: vec![1.0],
            },
            initial: vec![initial],
            links,
        }
    }

    #[test]
    fn an_infeasible_solve_falls_back_to_the_shifted_previous_solution() {
        let team =
            Team::new(vec![agent("a", 0.0, 0.9, Vec::new())]).unwrap_or_else(|e| panic!("{e}"));
        let trace = run(&team, &mut InProcess::new(1), &LoopSettings::new(FALLEN))
            .unwrap_or_else(|e| panic!("{e}"));
        let a = &trace.agents[0];
        // The drift of 5 against |u| <= 1 pushes x over 1 within the horizon from t = 0.5 on.
        assert!(a.fallbacks() > 0);
        assert_eq!(a.solves.len(), FALLEN);
        let first = a
            .solves
            .iter()
            .position(|s| s.fallback)
            .expect("a fallback");
        assert!(
            first > 0
                && a.solves[..first]
                    .iter()
                    .all(|s| s.status == SolveStatus::Converged)
        );
        for s in a.solves.iter().filter(|s| s.fallback) {
            assert_ne!(s.status, SolveStatus::Converged);
        }
        // The fallback applies the last converged plan shifted by one period:
        // re-solve that (convex) DFHOCP here and compare its second input.
        let per = 10;
        let k = first - 1;
        let x0 = &a.nominal[k * per];
        let ocp = &team.agents()[0].ocp;
        let mut cache = Cache::new(ocp, 0, SolverSettings::default());
        let problem = Problem {
            model: &Drifting,
            ocp,
            t0: k as f64 * 0.1,
            x0,
            neighbours: &[],
        };
        let report = solve(&mut cache, &problem, WarmStart::Cold);
        assert_eq!(report.status, SolveStatus::Converged);
        let applied = a.nominal_inputs[first * per + 1][0];
        assert!(
            (applied - cache.inputs()[1]).abs() < 1e-4,
            "{applied} vs {}",
            cache.inputs()[1]
        );
    }

    /// The periods the drifting agent of the fallback tests runs before its
    /// shifted plan would leave the tightened set `x <= 1`.
    const FALLEN: usize = 11;

    #[test]
    fn a_fallback_leaving_the_tightened_state_set_stops_the_run() {
        let team =
            Team::new(vec![agent("a", 0.0, 0.9, Vec::new())]).unwrap_or_else(|e| panic!("{e}"));
        let err = run(&team, &mut InProcess::new(1), &LoopSettings::new(15)).expect_err("stops");
        let LoopError::FallbackLeavesTube {
            agent,
            period,
            in_a_row,
            constraint,
            amount,
        } = &err
        else {
            panic!("{err}")
        };
        assert_eq!((agent.as_str(), *period), ("a", FALLEN), "{err}");
        assert!(
            constraint.starts_with("upper bound of the tightened state x_1"),
            "{constraint}"
        );
        // The run up to there, and the last period by hand: after as many
        // fallbacks as the horizon has steps, the plan is the last input
        // repeated, and `x' = u + 5` moves the nominal state by `h (u + 5)`.
        let trace = run(&team, &mut InProcess::new(1), &LoopSettings::new(FALLEN))
            .unwrap_or_else(|e| panic!("{e}"));
        let a = &trace.agents[0];
        let fallen = a.solves.iter().rev().take_while(|s| s.fallback).count();
        assert_eq!(*in_a_row, fallen + 1);
        let (x, u) = (
            a.nominal.last().expect("samples")[0],
            a.nominal_inputs.last().expect("samples")[0],
        );
        assert!(x <= 1.0 + 1e-6, "the run so far kept x̄ = {x} <= 1");
        let reached = x + 0.1 * (u + 5.0);
        assert!(
            (reached - 1.0 - amount).abs() < 1e-6,
            "x̄ would reach {reached}, the error says 1 + {amount}"
        );
    }

    #[test]
    fn infeasibility_at_time_zero_is_an_error_naming_agent_and_constraint() {
        let team =
            Team::new(vec![agent("a", 1.5, 0.9, Vec::new())]).unwrap_or_else(|e| panic!("{e}"));
        let err =
            run(&team, &mut InProcess::new(1), &LoopSettings::new(3)).expect_err("infeasible");
        let LoopError::InitialInfeasible {
            agent,
            constraint,
            violation,
            ..
        } = &err
        else {
            panic!("{err}")
        };
        assert_eq!(agent, "a");
        assert!(
            constraint.starts_with("upper bound of the tightened state x_1"),
            "{constraint}"
        );
        assert!(*violation > 0.0);
    }

    /// An [`InProcess`] transport that logs what each read returned.
    struct Logged {
        inner: InProcess,
        reads: RefCell<Vec<(usize, usize)>>,
        publishes: Vec<(usize, usize)>,
    }

    impl Transport for Logged {
        fn publish(&mut self, agent: usize, period: usize, positions: &[f64]) {
            self.publishes.push((agent, period));
            self.inner.publish(agent, period, positions);
        }
        fn latest(&self, agent: usize) -> Option<Message<'_>> {
            let m = self.inner.latest(agent);
            if let Some(m) = &m {
                self.reads.borrow_mut().push((agent, m.period));
            }
            m
        }
    }

    /// Section 4.3.2: in period `k`, agent `i` sees the period-`k`
    /// trajectories of higher-priority neighbours and the period-`k − 1`
    /// ones of the others; publications come in label order.
    #[test]
    fn the_priority_procedure_reads_the_latest_trajectories() {
        let link = |j| Link {
            neighbour: j,
            min_distance: Some(0.2),
            max_distance: Some(5.0),
        };
        let team = Team::new(vec![
            agent("1", -1.0, -0.5, vec![link(1)]),
            agent("2", 0.0, 0.0, vec![link(0), link(2)]),
            agent("3", 0.5, 0.6, vec![link(1)]),
        ])
        .unwrap_or_else(|e| panic!("{e}"));
        let mut t = Logged {
            inner: InProcess::new(3),
            reads: RefCell::new(Vec::new()),
            publishes: Vec::new(),
        };
        run(&team, &mut t, &LoopSettings::new(4)).unwrap_or_else(|e| panic!("{e}"));
        let expected_publishes: Vec<(usize, usize)> = (0..3)
            .map(|i| (i, 0))
            .chain((0..4).flat_map(|k| (0..3).map(move |i| (i, k))))
            .collect();
        assert_eq!(t.publishes, expected_publishes);
        // Reads per period: agent 1 reads 2; agent 2 reads 1 and 3; agent 3 reads 2.
        let reads = t.reads.borrow();
        assert_eq!(reads.len(), 4 * 4);
        for k in 1..4 {
            let r = &reads[4 * k..4 * k + 4];
            assert_eq!(r, [(1, k - 1), (0, k), (2, k - 1), (1, k)], "period {k}");
        }
    }
}

/// `FeedbackUpdate::Sampled` holds `u = ū + κ(x(t_k), x̄(t_k))` over each
/// period (Algorithm 1 read literally); `Continuous` varies within it.
#[test]
fn sampled_feedback_is_held_over_each_period() {
    use control::decentralized::FeedbackUpdate;
    for (feedback, held) in [
        (FeedbackUpdate::Sampled, true),
        (FeedbackUpdate::Continuous, false),
    ] {
        let (team, design) = team(Constants::Thesis, S.desired, 10, |_| thesis_disturbance());
        let settings = LoopSettings {
            feedback,
            ..LoopSettings::new(20)
        };
        let trace = run(&team, &mut InProcess::new(3), &settings).unwrap_or_else(|e| panic!("{e}"));
        let a = &trace.agents[0];
        // Samples 1..=10 lie in period 0, then 10 per period.
        let mut varies = false;
        for k in 0..20 {
            let first = &a.inputs[k * 10 + 1];
            for j in 2..=10 {
                let u = &a.inputs[k * 10 + j];
                varies |= (u[0] - first[0]).abs() + (u[1] - first[1]).abs() > 1e-12;
            }
        }
        assert_eq!(varies, !held, "{feedback:?}");
        assert!(max_deviation(&trace).iter().all(|d| *d <= design.radius));
    }
}
