//! Section 4.4 (with the collision distance of its scenario, bodies of
//! radius 1 and tubes of 0.3: 2.6 between nominal positions) over an
//! [`Unreliable`] transport: with up to 30 % of the predictions lost and
//! delays of up to 1.5 periods (readers waiting 0.5 of one), no two robots
//! come closer than their radii, no constraint of Problem 4.1 is broken; every overdue read is the one the
//! losses imply and got the margin `2 v̄ Δt`; without faults the run is the
//! fault-free one, bit for bit.

mod closed_loop_tube_common;

use closed_loop_tube_common::{real_violations, team, thesis_disturbance, Constants, S};
use control::decentralized::{
    run, speed_bound, Fate, FaultPlan, InProcess, Link, LoopSettings, Team, Trace, Unreliable,
};
use dynamics::models::Section44Agent;

const PERIODS: usize = 40;

fn section_4_4_with_collisions() -> Team<Section44Agent> {
    let (team, design) = team(Constants::Thesis, S.desired, 10, |_| thesis_disturbance());
    let mut agents = team.into_agents();
    for a in &mut agents {
        for l in &mut a.links {
            *l = Link {
                min_distance: Some(2.0 * S.body_radius + 2.0 * design.radius),
                ..*l
            };
        }
    }
    Team::new(agents).unwrap_or_else(|e| panic!("{e}"))
}

/// The run over an [`Unreliable`] transport whose readers wait 50 ms.
fn run_with(team: &Team<Section44Agent>, plan: FaultPlan) -> (Trace, Unreliable<InProcess>) {
    let mut transport = Unreliable::new(InProcess::new(3), plan, S.sampling, 0.05);
    let trace =
        run(team, &mut transport, &LoopSettings::new(PERIODS)).unwrap_or_else(|e| panic!("{e}"));
    (trace, transport)
}

/// The smallest distance between two robots' real positions over the run.
fn closest(trace: &Trace) -> f64 {
    let mut best = f64::INFINITY;
    for s in 0..trace.times.len() {
        for i in 0..3 {
            for j in i + 1..3 {
                let (x, y) = (&trace.agents[i].states[s], &trace.agents[j].states[s]);
                best = best.min(((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2)).sqrt());
            }
        }
    }
    best
}

#[test]
fn lossy_runs_keep_the_robots_apart_and_count_every_fault() {
    let team = section_4_4_with_collisions();
    let h = S.sampling;
    for seed in [1, 2, 3] {
        let plan = FaultPlan::new(0.3, (0.0, 0.0), seed).unwrap_or_else(|e| panic!("{e}"));
        let (trace, transport) = run_with(&team, plan);
        let d = closest(&trace);
        assert!(d >= 2.0 * S.body_radius, "seed {seed}: robots {d} apart");
        assert_eq!(real_violations(&trace), 0, "seed {seed}");
        // Lost: every publication whose fate is loss (never the start's).
        let lost: u64 = (0..3)
            .map(|i| {
                (1..PERIODS)
                    .filter(|&k| plan.fate(i, k) == Fate::Lost)
                    .count() as u64
            })
            .sum();
        assert_eq!(transport.counts().lost, lost, "seed {seed}");
        assert!(lost > 20, "seed {seed}: only {lost} lost");
        // The overdue reads are exactly those the losses imply.
        let kept = |j: usize, upto: i64| -> i64 {
            (0..=upto)
                .rev()
                .find(|&p| plan.fate(j, p as usize) != Fate::Lost)
                .unwrap_or(-1)
        };
        for (i, (agent, a)) in team.agents().iter().zip(&trace.agents).enumerate() {
            let mut expected = Vec::new();
            for k in 0..PERIODS {
                for l in &agent.links {
                    let j = l.neighbour;
                    let e = if j < i { k as i64 } else { k as i64 - 1 };
                    if e >= 0 && kept(j, e) < e {
                        expected.push((k, j, (e - kept(j, e)) as usize));
                    }
                }
            }
            let got: Vec<(usize, usize, usize)> = a
                .stale
                .iter()
                .map(|s| (s.period, s.neighbour, s.overdue))
                .collect();
            assert_eq!(got, expected, "seed {seed}, agent {}", i + 1);
            for s in &a.stale {
                let j = &team.agents()[s.neighbour];
                let v = speed_bound(&j.model, &j.ocp).expect("bounded box");
                assert_eq!(s.growth, 2.0 * v * s.overdue as f64 * h);
            }
        }
    }
}

#[test]
fn delayed_and_reordered_runs_keep_the_robots_apart() {
    let team = section_4_4_with_collisions();
    for seed in [4, 5] {
        let plan = FaultPlan::new(0.1, (0.0, 0.15), seed).unwrap_or_else(|e| panic!("{e}"));
        let (trace, transport) = run_with(&team, plan);
        let d = closest(&trace);
        assert!(d >= 2.0 * S.body_radius, "seed {seed}: robots {d} apart");
        assert_eq!(real_violations(&trace), 0, "seed {seed}");
        let c = transport.counts();
        assert!(c.overdue > 20 && c.reordered > 0, "seed {seed}: {c:?}");
        let stale: usize = trace.agents.iter().map(|a| a.stale.len()).sum();
        assert!(stale > 0, "seed {seed}: delays make reads overdue");
    }
}

#[test]
fn without_faults_the_run_is_the_fault_free_run() {
    let team = section_4_4_with_collisions();
    let plan = FaultPlan::new(0.0, (0.0, 0.0), 9).unwrap_or_else(|e| panic!("{e}"));
    let (mut faulty, transport) = run_with(&team, plan);
    let mut plain = run(&team, &mut InProcess::new(3), &LoopSettings::new(PERIODS))
        .unwrap_or_else(|e| panic!("{e}"));
    for t in [&mut faulty, &mut plain] {
        for a in &mut t.agents {
            for s in &mut a.solves {
                s.solve_time = std::time::Duration::ZERO;
            }
        }
    }
    assert_eq!(faulty, plain);
    assert!(plain.agents.iter().all(|a| a.stale.is_empty()));
    assert_eq!(transport.counts().lost, 0);
}
