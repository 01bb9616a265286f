//! Algorithm 3, offline collision detection and formula bounds
//! relaxation, as Marmot runs it:
//!
//! 1. execute every robot's plan together (lines 4-7; the executor is a
//!    closure, the online closed loop of Section 7.3.1 in a simulation),
//!    and judge each robot's executed timed run (Def. 7.1) against `φ_i`
//!    with the monitor; if all are satisfied, done;
//! 2. otherwise measure (`collisionClusterMonitoring`, lines 8-14): the
//!    clusters (robots linked by the `yielded_to` sets of their legs: whose
//!    collision constraints were active), each leg's measured duration
//!    against the planned one, the difference being its manoeuvre time, and
//!    each robot's `T_maneuver^i`: its largest lateness, actual arrival
//!    minus planned arrival over its legs (with legs driven back to back,
//!    the largest running sum of its legs' manoeuvre times);
//! 3. **first keep the tasks**: re-plan each failing robot on its WTS with
//!    the measured durations as its own overrides (and waiting, if the
//!    synthesis settings give a dwell), re-execute everything, up to
//!    `max_rounds` rounds; a robot whose re-plan is unsatisfiable keeps
//!    its previous route;
//! 4. only then **relax** (lines 15-17): for each robot still failing,
//!    `φ̄_i = relaxBounds(φ_i, max_i)` ([`crate::relax`]) and the executed
//!    run of the last round judged against it.
//!
//! `max_i`: the pseudo-code keeps one variable, set to the largest
//! manoeuvre time over the whole cluster loop and then used for every
//! robot ([`RelaxScope::Cluster`], here per cluster). Marmot's default is
//! [`RelaxScope::Robot`], `max_i = max(0, T_maneuver^i)`: a robot's own
//! deadlines move by at most its own lateness, so relaxing by it is enough
//! for its `◇` deadlines and relaxes nobody more than it was delayed.

use std::collections::BTreeSet;

use dynamics::Model;
use mitl::{Formula, Monitor, Time, Verdict};

use crate::error::NavError;
use crate::ids::{RobotId, RoiId};
use crate::relax::relax_bounds;
use crate::robot::Team;
use crate::route::Route;
use crate::synthesis::{plan_robots, Lack, PlanRequest, PlanStatus, RobotPlan, SynthesisSettings};
use crate::table::TransitionTable;
use crate::timed_run::{observed_runs, ObservedRun};
use crate::trace::Execution;
use crate::wts::{transition_periods, MeasuredTimes};

/// Whose manoeuvre times make `max_i`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RelaxScope {
    /// `max_i` is robot `i`'s own `T_maneuver^i` (Marmot's default).
    #[default]
    Robot,
    /// `max_i` is the largest `T_maneuver^j` over `i`'s cluster (the
    /// pseudo-code's single maximum, taken per cluster).
    Cluster,
}

/// How to run Algorithm 3.
#[derive(Clone, Copy, Debug)]
pub struct Algorithm3Settings {
    /// Re-planning rounds before relaxing (0: relax at once, as the thesis).
    pub max_rounds: usize,
    /// Whose manoeuvre times make `max_i`.
    pub scope: RelaxScope,
}

impl Default for Algorithm3Settings {
    fn default() -> Algorithm3Settings {
        Algorithm3Settings {
            max_rounds: 3,
            scope: RelaxScope::Robot,
        }
    }
}

/// One leg whose measured duration differs from its planned one.
#[derive(Clone, Debug, PartialEq)]
pub struct Maneuver {
    /// The robot.
    pub robot: RobotId,
    /// The round of the execution it was measured in.
    pub round: usize,
    /// The leg's index in the robot's trace.
    pub leg: usize,
    /// Source RoI.
    pub from: RoiId,
    /// Target RoI.
    pub to: RoiId,
    /// The planned duration, periods (the table's or the measured one the
    /// plan used).
    pub planned: u64,
    /// The measured duration, periods.
    pub measured: u64,
    /// The robots it yielded to in that leg.
    pub yielded_to: BTreeSet<RobotId>,
}

impl Maneuver {
    /// `measured − planned`, periods (negative: faster than planned).
    pub fn difference(&self) -> i128 {
        i128::from(self.measured) - i128::from(self.planned)
    }
}

/// One execution and what it decided.
#[derive(Clone, Debug, PartialEq)]
pub struct Round {
    /// 0 for the first execution.
    pub index: usize,
    /// Each robot's verdict against `φ_i`.
    pub verdicts: Vec<Verdict>,
    /// The clusters found (two robots or more).
    pub clusters: Vec<Vec<RobotId>>,
    /// The robots re-planned after it (with new routes).
    pub replanned: Vec<RobotId>,
    /// The robots whose re-plan was unsatisfiable (their routes kept).
    pub replan_unsatisfiable: Vec<RobotId>,
}

/// What was done for one robot.
#[derive(Clone, Debug, PartialEq)]
pub enum Treatment {
    /// Its first plan, executed with the others, satisfied `φ_i`.
    Kept,
    /// Re-planned with measured durations, then satisfied `φ_i`.
    Replanned {
        /// Rounds in which it got a new route.
        rounds: usize,
    },
    /// Still failing after re-planning; the executed run satisfies the
    /// relaxed formula.
    Relaxed {
        /// `φ_i`.
        original: Formula,
        /// `φ̄_i = relaxBounds(φ_i, max_i)`.
        relaxed: Formula,
        /// `max_i`.
        max: Time,
    },
    /// Not even the relaxed formula holds on the executed run.
    Failed {
        /// The verdict against `φ_i`.
        original: Verdict,
        /// `φ̄_i` and its verdict.
        relaxed: Formula,
        /// Its verdict.
        relaxed_verdict: Verdict,
        /// `max_i`.
        max: Time,
    },
    /// `φ_i` has no accepting run on its WTS: never planned; it stays in
    /// its start RoI.
    Unplanned(Lack),
}

/// Algorithm 3's result for one robot.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotReport {
    /// The robot.
    pub robot: RobotId,
    /// What was done.
    pub treatment: Treatment,
    /// `T_maneuver^i` in the last execution: largest lateness (can be
    /// negative: early throughout).
    pub maneuver_time: Option<Time>,
    /// The robot was early somewhere (relaxing upper bounds cannot repair a
    /// lower bound).
    pub early: bool,
    /// The measured durations its final plan used (empty: the table's).
    pub measured: MeasuredTimes,
    /// Its executed run in the last execution.
    pub run: ObservedRun,
}

/// Everything Algorithm 3 did.
#[derive(Clone, Debug, PartialEq)]
pub struct Algorithm3Report {
    /// The executions, in order.
    pub rounds: Vec<Round>,
    /// Per robot.
    pub robots: Vec<RobotReport>,
    /// The clusters of the last execution.
    pub clusters: Vec<Vec<RobotId>>,
    /// Every leg that took another time than planned, all rounds.
    pub maneuvers: Vec<Maneuver>,
    /// The final plans.
    pub plans: Vec<RobotPlan>,
    /// The routes executed last (a robot without a plan stays in its start
    /// RoI: [`stay`]).
    pub routes: Vec<Route>,
    /// The last execution.
    pub execution: Execution,
}

impl Algorithm3Report {
    /// `φ̄_i` per robot where relaxed (for [`crate::verify::verify`]).
    pub fn relaxed(&self) -> Vec<Option<Formula>> {
        self.robots
            .iter()
            .map(|r| match &r.treatment {
                Treatment::Relaxed { relaxed, .. } | Treatment::Failed { relaxed, .. } => {
                    Some(relaxed.clone())
                }
                _ => None,
            })
            .collect()
    }
}

/// The route of a robot that does not move: its start RoI, waiting one
/// period `h` after another (two equal visits: wait).
pub fn stay(start: RoiId, h: Time) -> Route {
    Route {
        visits: vec![start],
        times: vec![Time::ZERO],
        cycle_start: 0,
        period: h,
    }
}

/// Runs Algorithm 3 (see the module documentation) from the first
/// `plans` (one per robot, [`crate::synthesis::synthesize`]), with
/// `execute` the closed loop over all routes together.
///
/// Cost: `max_rounds + 1` executions at most, each followed by re-planning
/// the failing robots.
///
/// # Errors
/// Whatever `execute` or re-planning returns; [`NavError::Execution`]
/// when an execution does not fit the team.
pub fn algorithm3<M, E>(
    team: &Team<M>,
    tables: &[TransitionTable],
    mut plans: Vec<RobotPlan>,
    mut execute: E,
    synthesis: &SynthesisSettings,
    settings: &Algorithm3Settings,
) -> Result<Algorithm3Report, NavError>
where
    M: Model,
    E: FnMut(&[Route]) -> Result<Execution, NavError>,
{
    let n = team.robots().len();
    if plans.len() != n {
        return Err(NavError::Internal {
            what: format!("Algorithm 3 got {} plans for {n} robots", plans.len()),
        });
    }
    let table = |id: RobotId| {
        tables
            .iter()
            .find(|t| t.class == team.robot(id).class)
            .ok_or_else(|| NavError::Robot {
                robot: team.robot(id).name.clone(),
                what: "no transition table for its class".into(),
            })
    };
    let monitors: Vec<Monitor> = team
        .robots()
        .iter()
        .map(|r| Monitor::new(&r.formula, synthesis.semantics))
        .collect();
    // The latest measurements per robot, and those its current plan used.
    let mut measured = vec![MeasuredTimes::new(); n];
    let mut used = vec![MeasuredTimes::new(); n];
    let mut replans = vec![0usize; n];
    let mut rounds = Vec::new();
    let mut maneuvers = Vec::new();
    let mut index = 0;
    let (routes, execution, runs, verdicts, clusters) = loop {
        let routes: Vec<Route> =
            team.robot_ids()
                .map(|id| {
                    Ok(plans[id.0].route().cloned().unwrap_or_else(|| {
                        stay(team.start(id), table(id).map_or(Time::ZERO, |t| t.h))
                    }))
                })
                .collect::<Result<_, NavError>>()?;
        let execution = execute(&routes)?;
        let runs = observed_runs(team, &execution)?;
        let verdicts: Vec<Verdict> = runs
            .iter()
            .zip(&monitors)
            .map(|(run, m)| {
                run.verdict(m).map_err(|e| NavError::Execution {
                    what: format!("{}: the monitor cannot judge its run: {e}", run.robot),
                })
            })
            .collect::<Result<_, _>>()?;
        let clusters = clusters_of(&execution);
        for id in team.robot_ids() {
            let table = table(id)?;
            for (leg, l) in execution.robots[id.0].legs.iter().enumerate() {
                let (Some(arrival), true) = (l.arrival, l.from != l.to) else {
                    continue;
                };
                let Some(planned) = transition_periods(table, &used[id.0], l.from, l.to) else {
                    continue;
                };
                let took = (arrival - l.start) as u64;
                if took != planned {
                    maneuvers.push(Maneuver {
                        robot: id,
                        round: index,
                        leg,
                        from: l.from,
                        to: l.to,
                        planned,
                        measured: took,
                        yielded_to: l.yielded_to.clone(),
                    });
                }
            }
        }
        let failing: Vec<RobotId> = team
            .robot_ids()
            .filter(|id| plans[id.0].route().is_some() && verdicts[id.0] != Verdict::Satisfied)
            .collect();
        let mut round = Round {
            index,
            verdicts: verdicts.clone(),
            clusters: clusters.clone(),
            replanned: Vec::new(),
            replan_unsatisfiable: Vec::new(),
        };
        if failing.is_empty() || index == settings.max_rounds {
            rounds.push(round);
            break (routes, execution, runs, verdicts, clusters);
        }
        // The failing robots' measured durations become their overrides.
        let mut changed = Vec::new();
        for &id in &failing {
            let mut next = measured[id.0].clone();
            for m in maneuvers
                .iter()
                .filter(|m| m.robot == id && m.round == index)
            {
                next.insert((m.from, m.to), m.measured);
            }
            if next != measured[id.0] {
                measured[id.0] = next;
                changed.push(id);
            }
        }
        let requests: Vec<PlanRequest<'_>> = changed
            .iter()
            .map(|&id| PlanRequest {
                robot: id,
                formula: &team.robot(id).formula,
                measured: &measured[id.0],
            })
            .collect();
        progress::stage("replanning with the measured times (Algorithm 3)");
        let new_plans = plan_robots(team, tables, &requests, synthesis)?;
        for (id, plan) in changed.iter().zip(new_plans) {
            match plan.status {
                PlanStatus::Planned { .. } => {
                    if plan.route() != plans[id.0].route() {
                        round.replanned.push(*id);
                        replans[id.0] += 1;
                    }
                    used[id.0] = measured[id.0].clone();
                    plans[id.0] = plan;
                }
                PlanStatus::Unsatisfiable(_) => round.replan_unsatisfiable.push(*id),
            }
        }
        let progress = !round.replanned.is_empty();
        rounds.push(round);
        if !progress {
            // Nothing new to execute: the last execution stands.
            break (routes, execution, runs, verdicts, clusters);
        }
        index += 1;
    };

    // T_maneuver^i in the last execution, and max_i.
    let lateness: Vec<(Option<Time>, bool)> = team
        .robot_ids()
        .map(|id| lateness_of(&routes[id.0], &execution, id))
        .collect();
    let own = |id: RobotId| {
        lateness[id.0]
            .0
            .filter(|t| *t > Time::ZERO)
            .unwrap_or(Time::ZERO)
    };
    let max_of = |id: RobotId| match settings.scope {
        RelaxScope::Robot => own(id),
        RelaxScope::Cluster => clusters.iter().find(|c| c.contains(&id)).map_or_else(
            || own(id),
            |c| c.iter().map(|&j| own(j)).max().unwrap_or(Time::ZERO),
        ),
    };
    let mut robots = Vec::with_capacity(n);
    for (id, run) in team.robot_ids().zip(runs) {
        let phi = &team.robot(id).formula;
        let treatment = match &plans[id.0].status {
            PlanStatus::Unsatisfiable(lack) => Treatment::Unplanned(lack.clone()),
            PlanStatus::Planned { .. } if verdicts[id.0] == Verdict::Satisfied => {
                match replans[id.0] {
                    0 => Treatment::Kept,
                    rounds => Treatment::Replanned { rounds },
                }
            }
            PlanStatus::Planned { .. } => {
                let max = max_of(id);
                let relaxed = relax_bounds(phi, max)?;
                let verdict = run
                    .verdict(&Monitor::new(&relaxed, synthesis.semantics))
                    .map_err(|e| NavError::Execution {
                        what: format!("{id}: the monitor cannot judge its run: {e}"),
                    })?;
                if verdict == Verdict::Satisfied {
                    Treatment::Relaxed {
                        original: phi.clone(),
                        relaxed,
                        max,
                    }
                } else {
                    Treatment::Failed {
                        original: verdicts[id.0],
                        relaxed,
                        relaxed_verdict: verdict,
                        max,
                    }
                }
            }
        };
        robots.push(RobotReport {
            robot: id,
            treatment,
            maneuver_time: lateness[id.0].0,
            early: lateness[id.0].1,
            measured: used[id.0].clone(),
            run,
        });
    }
    Ok(Algorithm3Report {
        rounds,
        robots,
        clusters,
        maneuvers,
        plans,
        routes,
        execution,
    })
}

/// The connected components, of two robots or more, of the graph linking
/// `i` and `j` when `j` is in the `yielded_to` of a leg of `i`.
pub fn clusters_of(execution: &Execution) -> Vec<Vec<RobotId>> {
    let n = execution.robots.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], mut a: usize) -> usize {
        while parent[a] != a {
            parent[a] = parent[parent[a]];
            a = parent[a];
        }
        a
    }
    for (i, trace) in execution.robots.iter().enumerate() {
        for j in trace.legs.iter().flat_map(|l| &l.yielded_to) {
            if j.0 < n {
                let (a, b) = (find(&mut parent, i), find(&mut parent, j.0));
                parent[a.max(b)] = a.min(b);
            }
        }
    }
    let mut groups: Vec<Vec<RobotId>> = vec![Vec::new(); n];
    for i in 0..n {
        let root = find(&mut parent, i);
        groups[root].push(RobotId(i));
    }
    groups.into_iter().filter(|g| g.len() > 1).collect()
}

/// A robot's largest lateness, actual minus planned arrival over its
/// arrived legs (wait legs skipped), and whether it was ever early;
/// `None` when no leg arrived.
fn lateness_of(route: &Route, execution: &Execution, robot: RobotId) -> (Option<Time>, bool) {
    let mut planned = Vec::new();
    let mut l = 1;
    let legs: Vec<_> = execution.robots[robot.0]
        .legs
        .iter()
        .filter(|leg| leg.from != leg.to)
        .collect();
    while planned.len() < legs.len() {
        let (Some((prev, _)), Some((z, t))) = (route.visit(l - 1), route.visit(l)) else {
            break;
        };
        if z != prev {
            planned.push(t);
        }
        l += 1;
        if l > legs.len() * (route.visits.len() + 1) + route.visits.len() {
            break; // a route of waits only
        }
    }
    let mut worst: Option<(bool, Time)> = None; // (late, amount)
    let mut early = false;
    for (leg, plan) in legs.iter().zip(&planned) {
        let Some(actual) = leg.arrival.and_then(|a| execution.instant(a)) else {
            continue;
        };
        let now = match actual.checked_sub(plan) {
            Some(d) if actual >= *plan => (true, d),
            _ => {
                early = true;
                (false, plan.checked_sub(&actual).unwrap_or(Time::ZERO))
            }
        };
        worst = Some(match worst {
            None => now,
            Some(w) => max_signed(w, now),
        });
    }
    let signed = worst.map(|(late, d)| if late { d } else { negate(d) });
    (signed, early)
}

fn max_signed(a: (bool, Time), b: (bool, Time)) -> (bool, Time) {
    match (a, b) {
        ((true, x), (true, y)) => (true, x.max(y)),
        ((true, _), (false, _)) => a,
        ((false, _), (true, _)) => b,
        ((false, x), (false, y)) => (false, x.min(y)),
    }
}

fn negate(t: Time) -> Time {
    Time::ZERO.checked_sub(&t).unwrap_or(Time::ZERO)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixture;
    use crate::synthesis::synthesize;

    fn t(n: u64) -> Time {
        Time::from_integer(n)
    }

    /// The mock closed loop: straight drives of the table's durations,
    /// except the delays of `delay(robot, from, to, start)`, which also
    /// names whom the robot yielded to.
    fn mock(
        table: TransitionTable,
        delay: fn(RobotId, RoiId, RoiId, usize) -> (usize, Vec<usize>),
    ) -> impl FnMut(&[Route]) -> Result<Execution, NavError> {
        move |routes: &[Route]| Ok(fixture::simulate(&table, routes, 200, delay))
    }

    #[test]
    fn no_interaction_keeps_every_plan() {
        let team = fixture::section_7_4();
        let tables = [fixture::full_table()];
        let settings = SynthesisSettings::default();
        let plans = synthesize(&team, &tables, &settings).expect("plans");
        let report = algorithm3(
            &team,
            &tables,
            plans,
            mock(fixture::full_table(), |_, _, _, _| (0, vec![])),
            &settings,
            &Algorithm3Settings::default(),
        )
        .expect("algorithm 3");
        assert_eq!(report.rounds.len(), 1);
        assert!(report.clusters.is_empty() && report.maneuvers.is_empty());
        for r in &report.robots {
            assert_eq!(r.treatment, Treatment::Kept, "{:?}", r.robot);
            assert_eq!(r.maneuver_time, Some(Time::ZERO));
        }
    }

    #[test]
    fn replans_what_it_can_and_relaxes_the_rest() {
        let team = fixture::section_7_4();
        let tables = [fixture::thesis_table(&team)];
        let settings = SynthesisSettings::default();
        let plans = synthesize(&team, &tables, &settings).expect("plans");
        // Robot 1 yields to robot 3 on its way into R3 (8 periods late);
        // robot 2 yields to robot 3 on R2 -> R3 early on (14 late).
        let delay = |robot: RobotId, from: RoiId, to: RoiId, start: usize| match robot.0 {
            0 if start < 5 && to == RoiId(2) => (8, vec![2]),
            1 if start < 20 && (from, to) == (RoiId(1), RoiId(2)) => (14, vec![2]),
            _ => (0, vec![]),
        };
        let report = algorithm3(
            &team,
            &tables,
            plans,
            mock(fixture::thesis_table(&team), delay),
            &settings,
            &Algorithm3Settings::default(),
        )
        .expect("algorithm 3");
        assert_eq!(
            report.rounds[0].clusters,
            vec![vec![RobotId(0), RobotId(1), RobotId(2)]]
        );
        // After robot 2's re-plan only robot 1 still yields (to robot 3).
        assert_eq!(report.clusters, vec![vec![RobotId(0), RobotId(2)]]);
        assert_eq!(report.rounds[0].replanned, vec![RobotId(1)]);
        assert_eq!(report.rounds[0].replan_unsatisfiable, vec![RobotId(0)]);
        // Robot 2 avoids R2 -> R3: R2, R4 @20, R2 @40, R4 @60.
        assert_eq!(
            report.robots[1].treatment,
            Treatment::Replanned { rounds: 1 }
        );
        assert_eq!(report.routes[1].visit(1), Some((RoiId(3), t(20))));
        assert_eq!(
            report.robots[1].measured,
            MeasuredTimes::from([((RoiId(1), RoiId(2)), 30)])
        );
        assert!(
            report.robots[0].measured.is_empty(),
            "robot 1's re-plan was refused"
        );
        // Robot 1 has only R1 <-> R3: relaxed by its 8 periods.
        let Treatment::Relaxed { relaxed, max, .. } = &report.robots[0].treatment else {
            panic!("{:?}", report.robots[0].treatment)
        };
        assert_eq!(*max, t(8));
        assert_eq!(
            relaxed.to_string(),
            "G[0,128] !obs && F[10,33] mission13 && F[30,53] mission11"
        );
        assert_eq!(report.robots[0].maneuver_time, Some(t(8)));
        // Robot 3 has no plan on the thesis's table (see synthesis).
        assert!(matches!(
            report.robots[2].treatment,
            Treatment::Unplanned(_)
        ));
        let m = &report.maneuvers[0];
        assert_eq!(
            (m.robot, m.planned, m.measured, m.difference()),
            (RobotId(0), 18, 26, 8)
        );
        assert_eq!(report.relaxed()[0].as_ref(), Some(relaxed));
    }

    #[test]
    fn cluster_scope_takes_the_cluster_maximum() {
        let team = fixture::section_7_4();
        let tables = [fixture::thesis_table(&team)];
        let settings = SynthesisSettings::default();
        let plans = synthesize(&team, &tables, &settings).expect("plans");
        // Robot 1 is 8 late, robot 2 yields to it and is 30 late on R2 ->
        // R4 (every one of them): no re-plan helps either.
        let delay = |robot: RobotId, _: RoiId, to: RoiId, start: usize| match robot.0 {
            0 if start < 5 => (8, vec![1]),
            1 if to == RoiId(3) => (30, vec![0]),
            1 if to == RoiId(2) => (30, vec![0]),
            _ => (0, vec![]),
        };
        let report = algorithm3(
            &team,
            &tables,
            plans,
            mock(fixture::thesis_table(&team), delay),
            &settings,
            &Algorithm3Settings {
                max_rounds: 2,
                scope: RelaxScope::Cluster,
            },
        )
        .expect("algorithm 3");
        let max = |r: &RobotReport| match &r.treatment {
            Treatment::Relaxed { max, .. } | Treatment::Failed { max, .. } => Some(*max),
            _ => None,
        };
        let m1 = max(&report.robots[0]).expect("robot 1 relaxed");
        let m2 = max(&report.robots[1]).expect("robot 2 relaxed");
        assert_eq!(m1, m2, "one maximum for the cluster");
        assert!(m1 > t(8));
    }
}
