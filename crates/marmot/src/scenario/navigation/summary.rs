//! What a navigation run reports: `summary.json` (tables beside the
//! thesis's values, plans, what Algorithm 3 found and did, executed timed
//! runs, verdicts, distances, inputs, solver statistics, timings) and a
//! few lines of text saying what happened.

use std::fmt::Write as _;
use std::time::Duration;

use dynamics::models::Plant;
use dynamics::Model;
use navigation::algorithm3::Treatment;
use navigation::pipeline::Outcome;
use navigation::synthesis::PlanStatus;
use navigation::verify::Failure as CheckFailure;
use navigation::{Applied, Entry, RobotId, RoiId, Route, Team, TransitionTable, Tube};
use serde_json::{json, Value};

use super::build::Built;
use super::raw::RawScenario;
use super::Timings;
use crate::report::junit::Case;
use crate::report::{Answer, Report};

/// The report of a run.
pub(super) fn report(
    raw: &RawScenario,
    built: &Built,
    outcome: &Outcome,
    timings: &Timings,
    semantics: mitl::Semantics,
    tubes: &[Option<Tube>],
) -> Report {
    let team = &built.team;
    let tube = tube_json(team, outcome, tubes);
    let solves = SolveStats::of(outcome, built.h.to_f64());
    let thesis = thesis_json(raw, built, outcome);
    let clearances = unsafe_clearance(team, outcome);
    let summary = json!({
        "kind": "navigation",
        "name": raw.name,
        "description": raw.description,
        "status": if outcome.passed() { "passed" } else { "failed" },
        "workspace": workspace_json(team),
        "transition_tables": outcome.tables.iter().map(|t| table_json(team, t)).collect::<Vec<_>>(),
        "thesis_transition_times": thesis,
        "plans": plans_json(team, outcome),
        "algorithm3": algorithm3_json(team, outcome),
        "executed_runs": runs_json(team, outcome),
        "verification": verification_json(team, outcome, &clearances),
        "solver": solves.json(),
        "tube": tube,
        "timing": json!({
            "tables_s": timings.tables.as_secs_f64(),
            "planning_s": outcome.plans.iter().map(|p| p.time.as_secs_f64()).sum::<f64>(),
            "executions_s": timings.executions.iter().map(Duration::as_secs_f64).collect::<Vec<_>>(),
            "total_s": timings.total.as_secs_f64(),
        }),
    });
    let text = text(
        raw,
        built,
        outcome,
        &Seen {
            solves: &solves,
            timings,
            thesis: &summary["thesis_transition_times"],
            clearances: &clearances,
            tube: &summary["tube"],
        },
    );
    let mut report = Report::new(answer(outcome), summary, text);
    report.facts.use_semantics(semantics);
    if let Some(random) = &raw.random {
        report
            .facts
            .seeds
            .insert("random.seed".into(), random.get_ref().seed);
    }
    let disturbance = raw
        .execution
        .as_ref()
        .and_then(|e| e.get_ref().disturbance.as_ref());
    if let Some(d) = disturbance {
        report
            .facts
            .seeds
            .insert("execution.disturbance.seed".into(), d.seed);
    }
    report.cases = cases(team, outcome);
    report
}

/// Whether a failure belongs to a test case.
type Pick<'a> = dyn Fn(&CheckFailure) -> bool + 'a;

/// One test case per robot and check family (planned, task, RoI, inputs,
/// workspace) and per pair of robots (collisions), failed by the failures
/// the checks found there (Sec. 7.3's requirements).
fn cases(team: &Team<Plant>, outcome: &Outcome) -> Vec<Case> {
    let failures = &outcome.verification.failures;
    let about = |pick: &Pick<'_>| -> Option<String> {
        let found: Vec<String> = failures
            .iter()
            .filter(|f| pick(f))
            .map(ToString::to_string)
            .collect();
        (!found.is_empty()).then(|| found.join("\n"))
    };
    let mut cases = Vec::new();
    for r in &outcome.algorithm3.robots {
        let name = robot_name(team, r.robot);
        let unplanned = matches!(r.treatment, Treatment::Unplanned(_))
            .then(|| format!("{name}: its task has no accepting run on its WTS"));
        cases.push(Case::new("planning", name, unplanned));
    }
    for (i, robot) in team.robots().iter().enumerate() {
        let id = RobotId(i);
        let name = &robot.name;
        let task = format!("{name}: {}", robot.formula);
        let families: [(&str, String, &Pick<'_>); 4] = [
            (
                "tasks",
                task,
                &|f| matches!(f, CheckFailure::Formula { robot, .. } if *robot == id),
            ),
            (
                "regions",
                name.clone(),
                &|f| matches!(f, CheckFailure::RoiIntrusion { robot, .. } if *robot == id),
            ),
            (
                "inputs",
                name.clone(),
                &|f| matches!(f, CheckFailure::Input { robot, .. } if *robot == id),
            ),
            (
                "workspace",
                name.clone(),
                &|f| matches!(f, CheckFailure::OutsideWorkspace { robot, .. } if *robot == id),
            ),
        ];
        for (family, case, pick) in families {
            cases.push(Case::new(family, case, about(pick)));
        }
    }
    for p in &outcome.verification.pairs {
        let (a, b) = (p.robot, p.other);
        let name = format!("{} and {}", robot_name(team, a), robot_name(team, b));
        let pick = |f: &CheckFailure| {
            matches!(f, CheckFailure::Collision { robot, other, .. }
                if (*robot, *other) == (a, b) || (*robot, *other) == (b, a))
        };
        cases.push(Case::new("collisions", name, about(&pick)));
    }
    cases
}

/// Exit 0 when every check passed; 3 when the only failures are formulas
/// the executed runs leave undecided; 1 otherwise.
fn answer(outcome: &Outcome) -> Answer {
    if outcome.passed() {
        return Answer::Positive;
    }
    let undecided = |f: &CheckFailure| matches!(f, CheckFailure::Formula { verdict, .. } if *verdict == mitl::Verdict::Inconclusive);
    let planned = outcome
        .algorithm3
        .robots
        .iter()
        .all(|r| !matches!(r.treatment, Treatment::Unplanned(_)));
    if planned && outcome.verification.failures.iter().all(undecided) {
        Answer::Inconclusive
    } else {
        Answer::Negative
    }
}

fn roi_name(team: &Team<Plant>, z: RoiId) -> &str {
    &team.workspace().roi(z).name
}

fn robot_name(team: &Team<Plant>, id: RobotId) -> &str {
    &team.robot(id).name
}

fn workspace_json(team: &Team<Plant>) -> Value {
    let ws = team.workspace();
    json!({
        "lower": ws.lower(),
        "upper": ws.upper(),
        "rois": ws.rois().iter().map(|r| json!({
            "name": r.name, "centre": r.centre, "radius": r.radius, "unsafe": r.unsafe_region,
        })).collect::<Vec<_>>(),
    })
}

fn table_json(team: &Team<Plant>, table: &TransitionTable) -> Value {
    let ws = team.workspace();
    let mut pairs = Vec::new();
    for s in ws.roi_ids() {
        for d in ws.roi_ids() {
            let Some(entry) = table.entry(s, d) else {
                continue;
            };
            let (from, to) = (roi_name(team, s), roi_name(team, d));
            pairs.push(match entry {
                Entry::Reached { periods } => json!({
                    "from": from, "to": to, "periods": periods,
                    "time": table.time(s, d).map(|t| t.to_string()),
                }),
                Entry::Unreachable(why) => json!({
                    "from": from, "to": to, "refused": failure_text(team, why),
                }),
            });
        }
    }
    json!({
        "class": team.classes()[table.class.0].name,
        "h": table.h.to_string(),
        "pairs": pairs,
    })
}

/// Why a pair is not a transition, in words.
pub(super) fn failure_text(team: &Team<Plant>, why: &navigation::Failure) -> String {
    use navigation::Failure as F;
    match why {
        F::UnsafeTarget => "the target is unsafe".into(),
        F::Infeasible { period, status } => {
            format!("the DFHOCP was infeasible at period {period} ({status})")
        }
        F::Blocked { roi, period } => {
            format!("blocked: met {} at period {period}", roi_name(team, *roi))
        }
        F::Stuck { period, shortfall } => {
            format!(
                "stuck in a local minimum at period {period}, {shortfall:.3} short of the target"
            )
        }
        F::TimeLimit { periods, shortfall } => {
            format!("not there within {periods} periods ({shortfall:.3} short)")
        }
    }
}

fn thesis_json(raw: &RawScenario, built: &Built, outcome: &Outcome) -> Value {
    let Some(thesis) = &raw.thesis else {
        return Value::Null;
    };
    let team = &built.team;
    let find_roi = |n: &str| team.workspace().roi_ids().find(|&z| roi_name(team, z) == n);
    let rows: Vec<Value> = thesis
        .get_ref()
        .transition_times
        .iter()
        .map(|t| {
            let robot = team.robot_ids().find(|&r| robot_name(team, r) == t.robot);
            let computed = robot
                .zip(find_roi(&t.from))
                .zip(find_roi(&t.to))
                .and_then(|((r, s), d)| {
                    let class = team.robot(r).class;
                    outcome
                        .tables
                        .iter()
                        .find(|tb| tb.class == class)?
                        .time(s, d)
                })
                .map(|time| time.to_f64());
            json!({
                "robot": t.robot, "from": t.from, "to": t.to,
                "thesis": t.time, "computed": computed,
                "difference": computed.map(|c| c - t.time),
            })
        })
        .collect();
    Value::Array(rows)
}

fn route_json(team: &Team<Plant>, route: &Route) -> Value {
    json!({
        "visits": route.visits.iter().zip(&route.times).map(|(z, t)| json!({
            "roi": roi_name(team, *z), "time": t.to_string(),
        })).collect::<Vec<_>>(),
        "cycle_start": route.cycle_start,
        "period": route.period.to_string(),
    })
}

fn plans_json(team: &Team<Plant>, outcome: &Outcome) -> Value {
    let plans = outcome.plans.iter().zip(&outcome.algorithm3.plans);
    Value::Array(
        plans
            .map(|(first, last)| {
                let status = |p: &navigation::synthesis::RobotPlan| match &p.status {
                    PlanStatus::Planned { route, .. } => route_json(team, route),
                    PlanStatus::Unsatisfiable(lack) => json!({
                        "unsatisfiable": true,
                        "unreachable": lack.unreachable.iter().map(|z| roi_name(team, *z)).collect::<Vec<_>>(),
                        "missing_atoms": lack.missing_atoms,
                    }),
                };
                let robot = team.robot(first.robot);
                // `L_i` as a map from RoI to its propositions (non-empty
                // ones), so that the plan can be re-posed elsewhere (the
                // Chapter 5 comparison of bench/navigation/scale.sh).
                let labels: serde_json::Map<String, Value> = robot
                    .labels
                    .iter()
                    .enumerate()
                    .filter(|(_, l)| !l.is_empty())
                    .map(|(z, l)| (roi_name(team, RoiId(z)).to_string(), json!(l)))
                    .collect();
                json!({
                    "robot": robot_name(team, first.robot),
                    "start": roi_name(team, team.start(first.robot)),
                    "labels": labels,
                    "formula": first.formula.to_string(),
                    "first": status(first),
                    "final": status(last),
                    "wts": { "states": first.wts_states, "transitions": first.wts_transitions },
                    "tba": { "locations": first.tba_locations, "clocks": first.tba_clocks },
                    "product": { "states": first.product_states, "transitions": first.product_transitions },
                    "time_ms": first.time.as_secs_f64() * 1e3,
                })
            })
            .collect(),
    )
}

fn algorithm3_json(team: &Team<Plant>, outcome: &Outcome) -> Value {
    let a3 = &outcome.algorithm3;
    let names = |ids: &[RobotId]| ids.iter().map(|&r| robot_name(team, r)).collect::<Vec<_>>();
    json!({
        "executions": a3.rounds.len(),
        "rounds": a3.rounds.iter().map(|r| json!({
            "verdicts": r.verdicts.iter().map(|v| v.name()).collect::<Vec<_>>(),
            "clusters": r.clusters.iter().map(|c| names(c)).collect::<Vec<_>>(),
            "replanned": names(&r.replanned),
            "replan_unsatisfiable": names(&r.replan_unsatisfiable),
        })).collect::<Vec<_>>(),
        "clusters": a3.clusters.iter().map(|c| names(c)).collect::<Vec<_>>(),
        "maneuvers": a3.maneuvers.iter().map(|m| json!({
            "robot": robot_name(team, m.robot), "round": m.round, "leg": m.leg,
            "from": roi_name(team, m.from), "to": roi_name(team, m.to),
            "planned_periods": m.planned, "measured_periods": m.measured,
            "yielded_to": m.yielded_to.iter().map(|&r| robot_name(team, r)).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "robots": a3.robots.iter().map(|r| {
            let mut v = treatment_json(&r.treatment);
            v["robot"] = json!(robot_name(team, r.robot));
            v["maneuver_time"] = json!(r.maneuver_time.map(|t| t.to_string()));
            v["early"] = json!(r.early);
            v
        }).collect::<Vec<_>>(),
    })
}

fn treatment_json(t: &Treatment) -> Value {
    match t {
        Treatment::Kept => json!({ "treatment": "kept" }),
        Treatment::Replanned { rounds } => json!({ "treatment": "replanned", "rounds": rounds }),
        Treatment::Relaxed {
            original,
            relaxed,
            max,
        } => json!({
            "treatment": "relaxed", "original": original.to_string(),
            "relaxed": relaxed.to_string(), "max": max.to_string(),
        }),
        Treatment::Failed {
            original,
            relaxed,
            relaxed_verdict,
            max,
        } => json!({
            "treatment": "failed", "original_verdict": original.name(),
            "relaxed": relaxed.to_string(), "relaxed_verdict": relaxed_verdict.name(),
            "max": max.to_string(),
        }),
        Treatment::Unplanned(_) => json!({ "treatment": "unplanned" }),
    }
}

fn runs_json(team: &Team<Plant>, outcome: &Outcome) -> Value {
    Value::Array(
        outcome
            .verification
            .tasks
            .iter()
            .map(|t| {
                let labels: serde_json::Map<String, Value> = team
                    .workspace()
                    .roi_ids()
                    .map(|z| {
                        (
                            roi_name(team, z).to_string(),
                            json!(team.robot(t.robot).labels[z.0]),
                        )
                    })
                    .collect();
                json!({
                    "robot": robot_name(team, t.robot),
                    "radius": team.class_of(t.robot).radius,
                    "labels": labels,
                    "events": t.run.events.iter().map(|e| json!({
                        "roi": roi_name(team, e.roi), "time": e.time.to_string(),
                    })).collect::<Vec<_>>(),
                    "end": t.run.end.to_string(),
                    "formula": team.robot(t.robot).formula.to_string(),
                    "verdict": t.original.name(),
                    "relaxed": t.relaxed.as_ref().map(|(f, v)| json!({
                        "formula": f.to_string(), "verdict": v.name(),
                    })),
                })
            })
            .collect(),
    )
}

fn verification_json(team: &Team<Plant>, outcome: &Outcome, clearances: &[Clearance]) -> Value {
    let v = &outcome.verification;
    let pair = |p: &navigation::verify::PairDistance| {
        json!({
            "robots": [robot_name(team, p.robot), robot_name(team, p.other)],
            "distance": p.distance, "radii": p.radii, "clearance": p.distance - p.radii, "time": p.time,
        })
    };
    json!({
        "passed": v.passed(),
        "failures": v.failures.iter().map(ToString::to_string).collect::<Vec<_>>(),
        "closest": v.closest.as_ref().map(pair),
        "pairs": v.pairs.iter().map(pair).collect::<Vec<_>>(),
        "unsafe_clearance": clearances.iter().map(|c| json!({
            "robot": robot_name(team, c.0), "roi": roi_name(team, c.1), "clearance": c.2, "time": c.3,
        })).collect::<Vec<_>>(),
        "inputs": v.inputs.iter().map(|i| json!({
            "robot": robot_name(team, i.robot), "component": i.component + 1,
            "min": i.min, "max": i.max, "lower": i.lower, "upper": i.upper,
        })).collect::<Vec<_>>(),
    })
}

/// `(robot, unsafe RoI, least clearance, when)`.
type Clearance = (RobotId, RoiId, f64, f64);

/// Per robot and unsafe RoI: the least clearance `‖x − y_z‖ − 𝔯 − p_z`
/// over the execution's samples, and when.
pub(super) fn unsafe_clearance(team: &Team<Plant>, outcome: &Outcome) -> Vec<Clearance> {
    let ws = team.workspace();
    let exec = outcome.execution();
    let mut out = Vec::new();
    for id in team.robot_ids() {
        let class = team.class_of(id);
        for z in ws.roi_ids().filter(|&z| ws.roi(z).unsafe_region) {
            let least = exec.robots[id.0]
                .states
                .iter()
                .zip(&exec.times)
                .map(|(x, &t)| (ws.clearance(z, &class.position_of(x), class.radius), t))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((c, t)) = least {
                out.push((id, z, c, t));
            }
        }
    }
    out
}

/// The online solves of the final execution.
struct SolveStats {
    count: usize,
    median: f64,
    p99: f64,
    max: f64,
    fallbacks: usize,
    /// Fallbacks that applied the shifted solution, a hold, a second
    /// solve from the hold, the solver's unconverged iterate
    /// (`navigation::fallback`).
    applied: [usize; 4],
    /// The largest violation of what was applied, over all solves.
    worst_applied: f64,
    max_iterations: usize,
    h: f64,
}

impl SolveStats {
    fn of(outcome: &Outcome, h: f64) -> SolveStats {
        let exec = outcome.execution();
        let mut ms: Vec<f64> = exec
            .robots
            .iter()
            .flat_map(|r| r.solves.iter().map(|s| s.time.as_secs_f64() * 1e3))
            .collect();
        ms.sort_by(f64::total_cmp);
        let at = |q: f64| {
            ms.get(((ms.len() as f64 - 1.0) * q).round() as usize)
                .copied()
                .unwrap_or(0.0)
        };
        let solves = || exec.robots.iter().flat_map(|r| r.solves.iter());
        SolveStats {
            count: ms.len(),
            median: at(0.5),
            p99: at(0.99),
            max: ms.last().copied().unwrap_or(0.0),
            fallbacks: solves().filter(|s| s.fallback()).count(),
            applied: [
                Applied::Shifted,
                Applied::Hold,
                Applied::Retried,
                Applied::Unconverged,
            ]
            .map(|a| solves().filter(|s| s.applied == a).count()),
            worst_applied: solves().map(|s| s.applied_violation).fold(0.0, f64::max),
            max_iterations: solves().map(|s| s.iterations).max().unwrap_or(0),
            h: h * 1e3,
        }
    }

    fn json(&self) -> Value {
        json!({
            "solves": self.count, "median_ms": self.median, "p99_ms": self.p99, "max_ms": self.max,
            "h_ms": self.h, "max_under_h_over_10": self.max < self.h / 10.0,
            "fallbacks": self.fallbacks, "max_iterations": self.max_iterations,
            "applied": {
                "shifted": self.applied[0], "hold": self.applied[1], "retried": self.applied[2],
                "unconverged": self.applied[3],
            },
            "worst_applied_violation": self.worst_applied,
        })
    }
}

fn visits(team: &Team<Plant>, route: &Route) -> String {
    let shown: Vec<String> = route
        .visits
        .iter()
        .zip(&route.times)
        .enumerate()
        .map(|(l, (z, t))| {
            let open = if l == route.cycle_start { "(" } else { "" };
            format!("{open}{}@{t}", roi_name(team, *z))
        })
        .collect();
    format!("{})", shown.join(" "))
}

/// What the text repeats from the summary, computed once.
struct Seen<'a> {
    solves: &'a SolveStats,
    timings: &'a Timings,
    thesis: &'a Value,
    clearances: &'a [Clearance],
    tube: &'a Value,
}

fn text(raw: &RawScenario, built: &Built, outcome: &Outcome, seen: &Seen<'_>) -> String {
    let (solves, timings) = (seen.solves, seen.timings);
    let team = &built.team;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}",
        raw.name
            .as_deref()
            .unwrap_or("Navigation between regions of interest")
    );
    for table in &outcome.tables {
        let reached = table.transitions().count();
        let total = table
            .entries
            .iter()
            .flatten()
            .filter(|e| e.is_some())
            .count();
        let _ = writeln!(
            out,
            "  transitions (Algorithm 2): class {}: {reached} of {total} ordered pairs in {:.1} s",
            team.classes()[table.class.0].name,
            timings.tables.as_secs_f64()
        );
    }
    if let Value::Array(rows) = seen.thesis {
        let shown: Vec<String> = rows
            .iter()
            .map(|r| {
                let computed = r["computed"]
                    .as_f64()
                    .map_or("-".into(), |c| format!("{c}"));
                format!(
                    "{} {}->{} {}/{}",
                    r["robot"].as_str().unwrap_or(""),
                    r["from"].as_str().unwrap_or(""),
                    r["to"].as_str().unwrap_or(""),
                    r["thesis"],
                    computed
                )
            })
            .collect();
        if !shown.is_empty() {
            let _ = writeln!(out, "  thesis/computed times (s): {}", shown.join(", "));
        }
    }
    let a3 = &outcome.algorithm3;
    for (plan, report) in a3.plans.iter().zip(&a3.robots) {
        let name = robot_name(team, plan.robot);
        let route = match &plan.status {
            PlanStatus::Planned { route, .. } => visits(team, route),
            PlanStatus::Unsatisfiable(_) => "unsatisfiable on its WTS".into(),
        };
        let treatment = match &report.treatment {
            Treatment::Kept => "kept".to_string(),
            Treatment::Replanned { rounds } => {
                format!("re-planned with measured times ({rounds} round(s))")
            }
            Treatment::Relaxed { relaxed, max, .. } => format!("relaxed by {max} s to {relaxed}"),
            Treatment::Failed { relaxed, .. } => format!("failed even relaxed ({relaxed})"),
            Treatment::Unplanned(_) => "not planned".into(),
        };
        let verdict = outcome
            .verification
            .tasks
            .iter()
            .find(|t| t.robot == plan.robot)
            .map_or("-", |t| t.original.name());
        let _ = writeln!(
            out,
            "  {name}: plan {route}; {treatment}; executed run: task {verdict}"
        );
    }
    let _ = writeln!(
        out,
        "  Algorithm 3: {} execution(s), {} leg(s) off their planned time",
        a3.rounds.len(),
        a3.maneuvers.len()
    );
    if let Some(c) = &outcome.verification.closest {
        let _ = writeln!(
            out,
            "  closest approach: {} and {} at {:.3} m (radii sum {:.2}) at t = {:.1} s",
            robot_name(team, c.robot),
            robot_name(team, c.other),
            c.distance,
            c.radii,
            c.time
        );
    }
    if let Some(c) = seen.clearances.iter().min_by(|a, b| a.2.total_cmp(&b.2)) {
        let _ = writeln!(
            out,
            "  closest to an unsafe RoI: {} to {} at {:.3} m",
            robot_name(team, c.0),
            roi_name(team, c.1),
            c.2
        );
    }
    for r in seen.tube.as_array().into_iter().flatten() {
        let _ = writeln!(
            out,
            "  tube: {} (class {}, k = {}, r = {:.4} m): max |x - nominal| {:.4} m",
            r["robot"].as_str().unwrap_or(""),
            r["class"].as_str().unwrap_or(""),
            r["gain"],
            r["radius"].as_f64().unwrap_or(f64::NAN),
            r["max_deviation"].as_f64().unwrap_or(f64::NAN)
        );
    }
    let _ = writeln!(
        out,
        "  online DFHOCP solves: {}, median {:.2} ms, p99 {:.2} ms, max {:.2} ms (h = {:.0} ms), {} fallback(s)",
        solves.count, solves.median, solves.p99, solves.max, solves.h, solves.fallbacks
    );
    if solves.fallbacks > 0 {
        let [shifted, hold, retried, unconverged] = solves.applied;
        let _ = writeln!(
            out,
            "  fallbacks applied: {shifted} shifted solution(s), {hold} hold(s), {retried} re-solve(s) from the hold, {unconverged} unconverged iterate(s); worst applied violation {:.1e}",
            solves.worst_applied
        );
    }
    if outcome.passed() {
        let _ = write!(
            out,
            "all checks passed (no collision, RoI avoided, inputs in bounds, every task satisfied)"
        );
    } else {
        for f in &outcome.verification.failures {
            let _ = writeln!(out, "  FAILED: {f}");
        }
        let _ = write!(out, "the run FAILED");
    }
    out
}

/// Per robot of a class with a tube: its class, gain, radius and the
/// largest `‖x − x̄‖` of the final execution; `null` without tubes.
fn tube_json<M: Model>(team: &Team<M>, outcome: &Outcome, tubes: &[Option<Tube>]) -> Value {
    if tubes.is_empty() {
        return Value::Null;
    }
    let rows: Vec<Value> = team
        .robot_ids()
        .filter_map(|id| {
            let class = team.robot(id).class;
            let tube = tubes.get(class.0)?.as_ref()?;
            let worst = outcome
                .execution()
                .robots
                .get(id.0)
                .map_or(0.0, |t| t.deviation.iter().copied().fold(0.0, f64::max));
            Some(json!({
                "robot": team.robot(id).name,
                "class": team.classes()[class.0].name,
                "gain": tube.gain(),
                "radius": tube.radius,
                "max_deviation": worst,
            }))
        })
        .collect();
    Value::Array(rows)
}
