//! Control synthesis (Section 7.3.3, Fig. 7.1), one robot at a time: the
//! TBA `A_i` of `φ_i`, the product of the WTS `T_i` (Def. 7.3) with it,
//! and its optimal accepting lasso (Chapter 5's planner,
//! `planning::optimal_run`), turned into the [`Route`] the execution
//! follows. No product across robots is built: the robots' couplings
//! (collisions) are left to the online DFHOCP (7.8), which is the
//! chapter's claim of scalability; robots are planned in parallel.
//!
//! Every plan is re-checked before it is returned: its route is a timed
//! run of `T_i` ([`mitl::Wts::check_run`]) and its word satisfies `φ_i`
//! by the monitor. A failed re-check is [`NavError::Internal`], never a
//! result. A task with no accepting run on `T_i` is a status,
//! [`PlanStatus::Unsatisfiable`], with what the WTS lacked.
//!
//! This is the one module that imports the `planning` crate.

use std::collections::BTreeSet;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use dynamics::Model;
use mitl::tba::{translate_within, Limits};
use mitl::{Formula, Monitor, Semantics, StateId, Time, TimedRun, TimedWord, Verdict, Wts};
use planning::{optimal_run, Budget, SystemRunError, TickScale};

use crate::error::NavError;
use crate::ids::{RobotId, RoiId};
use crate::robot::{Robot, Team};
use crate::route::Route;
use crate::table::TransitionTable;
use crate::workspace::Workspace;
use crate::wts::{robot_wts, MeasuredTimes};

/// How to plan.
#[derive(Clone, Copy, Debug)]
pub struct SynthesisSettings {
    /// The reading of the temporal operators.
    pub semantics: Semantics,
    /// Bounds on each formula's automaton.
    pub limits: Limits,
    /// The most states of a product `T_i ⊗ A_i` and of its lasso search.
    pub max_states: usize,
    /// The most bytes of one robot's product and search (robots planned
    /// at once each have their own).
    pub max_bytes: usize,
    /// The dwell time of the WTS's waiting self-loops (`None`: Def. 7.3
    /// exactly, no waiting). Should be a multiple of `h`, so that a wait
    /// ends on a sampling instant.
    pub dwell: Option<Time>,
    /// Worker threads (at least 1; robots are independent).
    pub threads: usize,
}

impl Default for SynthesisSettings {
    fn default() -> SynthesisSettings {
        SynthesisSettings {
            semantics: Semantics::Weak,
            limits: Limits::default(),
            max_states: 2_000_000,
            max_bytes: 1 << 30,
            dwell: None,
            threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
        }
    }
}

/// What the WTS lacked when `φ_i` has no accepting run on it.
#[derive(Clone, Debug, PartialEq)]
pub struct Lack {
    /// The RoI the robot cannot reach from its start RoI.
    pub unreachable: Vec<RoiId>,
    /// Atoms of `φ_i` that no reachable RoI carries (a task that needs
    /// them cannot be met; one that forbids them is not the cause).
    pub missing_atoms: Vec<String>,
    /// The transitions of the WTS reachable from the start (a plan's
    /// timing can only be made of their durations).
    pub transitions: Vec<(RoiId, RoiId, Time)>,
}

/// The result of planning one robot.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanStatus {
    /// An optimal accepting lasso, as the route the execution follows, and
    /// the timed word it generates (Def. 2.13), re-checked.
    Planned {
        /// The route.
        route: Route,
        /// Its word.
        word: TimedWord,
    },
    /// No run of `T_i` satisfies `φ_i`.
    Unsatisfiable(Lack),
}

/// One robot's plan with what it cost.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotPlan {
    /// The robot.
    pub robot: RobotId,
    /// The formula planned for.
    pub formula: Formula,
    /// The outcome.
    pub status: PlanStatus,
    /// States of `T_i`.
    pub wts_states: usize,
    /// Transitions of `T_i`.
    pub wts_transitions: usize,
    /// Locations of `A_i`.
    pub tba_locations: usize,
    /// Clocks of `A_i`.
    pub tba_clocks: usize,
    /// Reachable states of `T_i ⊗ A_i`.
    pub product_states: usize,
    /// Its transitions.
    pub product_transitions: usize,
    /// States expanded by the lasso search.
    pub search_states: usize,
    /// Wall-clock time of translation, product and search.
    pub time: Duration,
}

impl RobotPlan {
    /// The route, if planned.
    pub fn route(&self) -> Option<&Route> {
        match &self.status {
            PlanStatus::Planned { route, .. } => Some(route),
            PlanStatus::Unsatisfiable(_) => None,
        }
    }
}

/// One robot's planning problem: its task, WTS inputs and overrides.
#[derive(Clone, Copy, Debug)]
pub struct PlanRequest<'a> {
    /// The robot.
    pub robot: RobotId,
    /// Its formula (the team's `φ_i`, or another, e.g. relaxed).
    pub formula: &'a Formula,
    /// Its measured durations (Algorithm 3), empty for the table's.
    pub measured: &'a MeasuredTimes,
}

/// Plans every robot of `team` with its own formula and the table of its
/// class, no measured times: [`plan_robots`] for all.
///
/// # Errors
/// As [`plan_robot`].
pub fn synthesize<M: Model>(
    team: &Team<M>,
    tables: &[TransitionTable],
    settings: &SynthesisSettings,
) -> Result<Vec<RobotPlan>, NavError> {
    let empty = MeasuredTimes::new();
    let requests: Vec<PlanRequest<'_>> = team
        .robot_ids()
        .map(|id| PlanRequest {
            robot: id,
            formula: &team.robot(id).formula,
            measured: &empty,
        })
        .collect();
    plan_robots(team, tables, &requests, settings)
}

/// Plans the requested robots independently, on up to
/// `settings.threads` threads; results in request order.
///
/// # Errors
/// As [`plan_robot`], the first in request order.
pub fn plan_robots<M: Model>(
    team: &Team<M>,
    tables: &[TransitionTable],
    requests: &[PlanRequest<'_>],
    settings: &SynthesisSettings,
) -> Result<Vec<RobotPlan>, NavError> {
    let jobs: Vec<Job<'_>> = requests
        .iter()
        .map(|r| {
            let robot = team.robot(r.robot);
            Ok(Job {
                request: *r,
                robot,
                start: team.start(r.robot),
                table: table_of(tables, robot)?,
            })
        })
        .collect::<Result<_, NavError>>()?;
    let ws = team.workspace();
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<RobotPlan, NavError>>>> =
        Mutex::new(vec![None; jobs.len()]);
    let workers = settings.threads.clamp(1, jobs.len().max(1));
    progress::expect(Some(jobs.len() as u64), "robots planned");
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(job) = jobs.get(k) else { break };
                let plan = plan_job(ws, job, settings);
                results.lock().unwrap_or_else(|e| e.into_inner())[k] = Some(plan);
                progress::advance(1);
            });
        }
    });
    results
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .map(|r| {
            r.unwrap_or_else(|| {
                Err(NavError::Internal {
                    what: "a planning worker ended without a result".into(),
                })
            })
        })
        .collect()
}

/// Plans one robot: `φ` translated within the limits, `T_i` built with
/// `measured` and the dwell, the optimal accepting lasso of `T_i ⊗ A_i`
/// with ticks of the least common denominator of every weight and
/// constant, projected onto a [`Route`] and re-checked.
///
/// Cost: the product is `O(Z · |A_i| · clock valuations)`; see
/// `docs/planning.md`.
///
/// # Errors
/// [`NavError::Plan`] when the formula cannot be translated, a product
/// exceeds `max_states` or times overflow; [`NavError::Internal`] when a
/// plan fails its re-check; [`NavError::Robot`] without a table for the
/// robot's class.
pub fn plan_robot<M: Model>(
    team: &Team<M>,
    tables: &[TransitionTable],
    request: PlanRequest<'_>,
    settings: &SynthesisSettings,
) -> Result<RobotPlan, NavError> {
    let robot = team.robot(request.robot);
    let job = Job {
        request,
        robot,
        start: team.start(request.robot),
        table: table_of(tables, robot)?,
    };
    plan_job(team.workspace(), &job, settings)
}

struct Job<'a> {
    request: PlanRequest<'a>,
    robot: &'a Robot,
    start: RoiId,
    table: &'a TransitionTable,
}

fn table_of<'a>(
    tables: &'a [TransitionTable],
    robot: &Robot,
) -> Result<&'a TransitionTable, NavError> {
    tables
        .iter()
        .find(|t| t.class == robot.class)
        .ok_or_else(|| NavError::Robot {
            robot: robot.name.clone(),
            what: format!(
                "no transition table for its class (index {})",
                robot.class.0
            ),
        })
}

fn plan_job(
    ws: &Workspace,
    job: &Job<'_>,
    settings: &SynthesisSettings,
) -> Result<RobotPlan, NavError> {
    let began = Instant::now();
    let robot = job.robot;
    let formula = job.request.formula;
    let err = |what: String| NavError::Plan {
        robot: robot.name.clone(),
        what,
    };
    let wts = robot_wts(
        ws,
        robot,
        job.start,
        job.table,
        job.request.measured,
        settings.dwell,
    )?;
    let tba = translate_within(formula, settings.semantics, settings.limits)
        .map_err(|e| err(format!("its task cannot be translated: {e}")))?;
    let times: Vec<Time> = wts
        .transitions()
        .iter()
        .map(|t| t.weight)
        .chain(tba.constants())
        .collect();
    let scale = TickScale::of(&times)
        .ok_or_else(|| err("the durations and the task's bounds share no exact tick".into()))?;
    let mut system = &wts;
    let budget = Budget {
        max_states: settings.max_states,
        max_bytes: settings.max_bytes,
    };
    let plan = optimal_run(&mut system, &tba, scale, budget).map_err(|e| match e {
        SystemRunError::TooManyStates { what, limit } => NavError::Limit {
            what: format!("robot {}: the {what}", robot.name),
            limit: limit as u64,
            setting: "SynthesisSettings::max_states",
        },
        SystemRunError::TooManyBytes { what, limit, .. } => NavError::Limit {
            what: format!("robot {}: the {what} (bytes)", robot.name),
            limit: limit as u64,
            setting: "SynthesisSettings::max_bytes",
        },
        other => err(other.to_string()),
    })?;
    let status = match plan.run {
        None => PlanStatus::Unsatisfiable(lack(ws, &wts, formula)),
        Some(run) => {
            let route = route_of(&run.states, run.cycle_start, &run.word)
                .ok_or_else(|| err("its plan has no cycle".into()))?;
            recheck(&wts, formula, settings.semantics, &route, &run.word, robot)?;
            PlanStatus::Planned {
                route,
                word: run.word,
            }
        }
    };
    Ok(RobotPlan {
        robot: job.request.robot,
        formula: formula.clone(),
        status,
        wts_states: wts.num_states(),
        wts_transitions: wts.transitions().len(),
        tba_locations: tba.locations().len(),
        tba_clocks: tba.clocks().len(),
        product_states: plan.product.states,
        product_transitions: plan.product.transitions,
        search_states: plan.search_expanded,
        time: began.elapsed(),
    })
}

/// The route of a projected lasso: state `z` is RoI `z`, times are the
/// word's (absolute; the cycle's are those of its first pass).
fn route_of(states: &[StateId], cycle_start: usize, word: &TimedWord) -> Option<Route> {
    let cycle = word.cycle()?;
    let times = word
        .prefix()
        .iter()
        .chain(cycle.letters())
        .map(|l| l.time)
        .collect();
    Some(Route {
        visits: states.iter().map(|s| RoiId(s.0)).collect(),
        times,
        cycle_start,
        period: cycle.period(),
    })
}

/// The plan's route is a timed run of `T_i` and its word satisfies `φ_i`.
fn recheck(
    wts: &Wts,
    formula: &Formula,
    semantics: Semantics,
    route: &Route,
    word: &TimedWord,
    robot: &Robot,
) -> Result<(), NavError> {
    let internal = |what: String| NavError::Internal {
        what: format!(
            "the plan of robot {} failed its re-check: {what}",
            robot.name
        ),
    };
    let visits = route
        .visits
        .iter()
        .zip(&route.times)
        .map(|(z, t)| (StateId(z.0), *t))
        .collect();
    let run = TimedRun::from_visits(visits, route.cycle_start, Some(route.period));
    wts.check_run(&run)
        .map_err(|e| internal(format!("not a run of its WTS ({e})")))?;
    let regenerated = run.word(wts).map_err(|e| internal(e.to_string()))?;
    if &regenerated != word {
        return Err(internal("its route does not generate its word".into()));
    }
    match Monitor::new(formula, semantics).check(word) {
        Ok(Verdict::Satisfied) => Ok(()),
        Ok(v) => Err(internal(format!("the monitor says {}", v.name()))),
        Err(e) => Err(internal(e.to_string())),
    }
}

/// What the WTS offers from the start: reachable RoI and transitions, and
/// the task's atoms no reachable RoI carries.
fn lack(ws: &Workspace, wts: &Wts, formula: &Formula) -> Lack {
    let mut seen = BTreeSet::new();
    let mut stack: Vec<StateId> = wts.initial().to_vec();
    while let Some(s) = stack.pop() {
        if seen.insert(s) {
            stack.extend(wts.outgoing(s).map(|t| t.to));
        }
    }
    let carried: BTreeSet<&String> = seen.iter().flat_map(|&s| wts.label(s)).collect();
    let missing_atoms = formula
        .atoms()
        .into_iter()
        .filter(|a| !carried.iter().any(|c| c.as_str() == *a))
        .map(str::to_string)
        .collect();
    let transitions = wts
        .transitions()
        .iter()
        .filter(|t| seen.contains(&t.from) && t.from != t.to)
        .map(|t| (RoiId(t.from.0), RoiId(t.to.0), t.weight))
        .collect();
    Lack {
        unreachable: ws
            .roi_ids()
            .filter(|z| !seen.contains(&StateId(z.0)))
            .collect(),
        missing_atoms,
        transitions,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixture;

    fn t(n: u64) -> Time {
        Time::from_integer(n)
    }

    fn unrolled(route: &Route, n: usize) -> Vec<(RoiId, Time)> {
        (0..n).map(|l| route.visit(l).expect("visit")).collect()
    }

    fn settings() -> SynthesisSettings {
        SynthesisSettings {
            threads: 2,
            ..SynthesisSettings::default()
        }
    }

    #[test]
    fn thesis_robot_1_plans_r1_r3_r1() {
        let team = fixture::section_7_4();
        let tables = [fixture::thesis_table(&team)];
        let plans = synthesize(&team, &tables, &settings()).expect("plans");
        let route = plans[0].route().expect("robot 1 is planned");
        assert_eq!(
            unrolled(route, 3),
            vec![(RoiId(0), t(0)), (RoiId(2), t(18)), (RoiId(0), t(36))]
        );
        assert!(plans[0].product_states > 0);
        let PlanStatus::Planned { word, .. } = &plans[0].status else {
            unreachable!()
        };
        let phi1 = mitl::parse(fixture::TASKS[0]).expect("phi1");
        assert_eq!(
            Monitor::new(&phi1, Semantics::Weak).check(word),
            Ok(Verdict::Satisfied)
        );
        // Robot 2: the optimum (least prefix plus cycle) goes through R3
        // (R2-R3 is in the class's table): R2, R3 @16, R2 @32 ∈ [25, 45],
        // R4 @52 ∈ [50, 80].
        let route = plans[1].route().expect("robot 2 is planned");
        assert_eq!(
            unrolled(route, 4),
            vec![
                (RoiId(1), t(0)),
                (RoiId(2), t(16)),
                (RoiId(1), t(32)),
                (RoiId(3), t(52))
            ]
        );
    }

    #[test]
    fn thesis_robot_3_needs_more_than_r2_r3() {
        // With only R2 <-> R3 (16), robot 3 is in R2 at 16 + 32 k: never in
        // [60, 75]; the table of Section 7.4 gives it R2-R4 and R1-R3 too,
        // and neither helps from R3 (its visits of R2 stay 16 mod 4).
        let team = fixture::section_7_4();
        let only = [fixture::table(&[(2, 3, 16)])];
        let plan = &synthesize(&team, &only, &settings()).expect("plans")[2];
        let PlanStatus::Unsatisfiable(lack) = &plan.status else {
            panic!(
                "robot 3 is unsatisfiable on R2 <-> R3 alone: {:?}",
                plan.status
            )
        };
        assert_eq!(lack.unreachable, vec![RoiId(0), RoiId(3), RoiId(4)]);
        assert!(lack.missing_atoms.contains(&"obs".to_string()));
        assert_eq!(lack.transitions.len(), 2);
        let thesis = [fixture::thesis_table(&team)];
        let plan = &synthesize(&team, &thesis, &settings()).expect("plans")[2];
        assert!(
            matches!(plan.status, PlanStatus::Unsatisfiable(_)),
            "{:?}",
            plan.status
        );
    }

    #[test]
    fn thesis_robot_3_with_the_full_table_or_a_dwell() {
        let team = fixture::section_7_4();
        let full = [fixture::full_table()];
        let plan = &synthesize(&team, &full, &settings()).expect("plans")[2];
        let route = plan.route().expect("robot 3 is planned on the full table");
        // The optimum: R3, R1 @18, R3 @36 ∈ [30, 45], R1 @54, R2 @68 ∈
        // [60, 75], then on past 120 (the product's clocks must expire before
        // its lasso can close) into the cycle R1 <-> R2.
        assert_eq!(
            unrolled(route, 5),
            vec![
                (RoiId(2), t(0)),
                (RoiId(0), t(18)),
                (RoiId(2), t(36)),
                (RoiId(0), t(54)),
                (RoiId(1), t(68))
            ]
        );
        let only = [fixture::table(&[(2, 3, 16)])];
        let dwell = SynthesisSettings {
            dwell: Some(t(2)),
            ..settings()
        };
        let plan = &synthesize(&team, &only, &dwell).expect("plans")[2];
        let route = plan.route().expect("robot 3 is planned with waiting");
        // R3, R2 @16, R3 @32, waits there until 44, R2 @60.
        assert_eq!(route.visit(2), Some((RoiId(2), t(32))));
        assert_eq!(route.visit(9), Some((RoiId(1), t(60))));
        assert!(route.visits.windows(2).any(|w| w[0] == w[1]), "it waits");
    }
}
