//! The independent checks of an [`Execution`] against Problem 7.1, from
//! the sampled states and inputs alone (the controller's own solve
//! reports are not consulted; the legs are read only to know which RoI a
//! robot may touch, and the timed runs are rebuilt by [`crate::timed_run`]):
//!
//! * **collisions**: `‖x_i − x_j‖ > 𝔯_i + 𝔯_j` at every output sample, with
//!   the least distance per pair and overall, and when;
//! * **RoI avoidance** (7.8c): at every output sample a robot's ball meets
//!   no RoI but the source and target of the leg it drives (at rest, only
//!   the RoI it rests in), and never an unsafe one;
//! * **inputs** within `U_i` (the class's box), componentwise extremes;
//! * **positions**: the ball inside `W`;
//! * **tasks**: the monitor's verdict on each robot's executed timed run
//!   (Def. 7.1), against `φ_i` and, when Algorithm 3 relaxed it, `φ̄_i`.
//!
//! "Meets" is closed: a ball touching a RoI's rim meets it. Every check
//! allows the same `tolerance` (default 0).

use std::fmt;

use dynamics::Model;
use mitl::{Formula, Monitor, Semantics, Verdict};

use crate::error::NavError;
use crate::ids::{RobotId, RoiId};
use crate::robot::Team;
use crate::timed_run::{observed_run, ObservedRun};
use crate::trace::Execution;
use crate::workspace::distance;

/// How to check.
#[derive(Clone, Copy, Debug, Default)]
pub struct VerifySettings {
    /// The semantics of the formulas.
    pub semantics: Semantics,
    /// Slack allowed on every inequality (a violation must exceed it).
    pub tolerance: f64,
}

/// One failure, with robot, time and cause.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// Two balls met: `‖x_i − x_j‖ ≤ 𝔯_i + 𝔯_j`.
    Collision {
        /// The robot of higher priority.
        robot: RobotId,
        /// The other.
        other: RobotId,
        /// Time (s).
        time: f64,
        /// The distance between the centres.
        distance: f64,
        /// `𝔯_i + 𝔯_j`.
        radii: f64,
    },
    /// A robot's ball met a RoI it may not touch.
    RoiIntrusion {
        /// The robot.
        robot: RobotId,
        /// Time (s) of the first sample of the intrusion.
        time: f64,
        /// The RoI.
        roi: RoiId,
        /// The RoI is unsafe.
        unsafe_region: bool,
        /// How deep: `−(‖x − y_z‖ − 𝔯 − p_z)`.
        depth: f64,
    },
    /// An input component beyond its bound.
    Input {
        /// The robot.
        robot: RobotId,
        /// Time (s) the input started to be applied.
        time: f64,
        /// The component (0-based).
        component: usize,
        /// Its value.
        value: f64,
    },
    /// The ball left `W`.
    OutsideWorkspace {
        /// The robot.
        robot: RobotId,
        /// Time (s).
        time: f64,
    },
    /// The executed run does not satisfy a formula (violated, or not
    /// decided on the executed prefix).
    Formula {
        /// The robot.
        robot: RobotId,
        /// The formula (original or relaxed).
        formula: Formula,
        /// The monitor's verdict.
        verdict: Verdict,
    },
}

impl Failure {
    /// When it happened (s); `None` for a formula (a property of the
    /// whole run).
    pub fn time(&self) -> Option<f64> {
        match self {
            Failure::Collision { time, .. }
            | Failure::RoiIntrusion { time, .. }
            | Failure::Input { time, .. }
            | Failure::OutsideWorkspace { time, .. } => Some(*time),
            Failure::Formula { .. } => None,
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Collision {
                robot,
                other,
                time,
                distance,
                radii,
            } => write!(
                f,
                "{robot} and {other} collide at t = {time:.3} s (distance {distance:.4} ≤ {radii:.4})"
            ),
            Failure::RoiIntrusion {
                robot,
                time,
                roi,
                unsafe_region,
                depth,
            } => write!(
                f,
                "{robot} meets {}{roi} at t = {time:.3} s (depth {depth:.4})",
                if *unsafe_region { "the unsafe " } else { "" }
            ),
            Failure::Input {
                robot,
                time,
                component,
                value,
            } => write!(
                f,
                "{robot}: input component {} is {value:.4} at t = {time:.3} s, beyond its bound",
                component + 1
            ),
            Failure::OutsideWorkspace { robot, time } => {
                write!(f, "{robot} leaves the workspace at t = {time:.3} s")
            }
            Failure::Formula {
                robot,
                formula,
                verdict,
            } => write!(f, "{robot}: `{formula}` is {} on its executed run", verdict.name()),
        }
    }
}

/// The least distance of a pair of robots over the execution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairDistance {
    /// One robot.
    pub robot: RobotId,
    /// The other (higher index).
    pub other: RobotId,
    /// The least centre distance.
    pub distance: f64,
    /// `𝔯_i + 𝔯_j`.
    pub radii: f64,
    /// When (s).
    pub time: f64,
}

/// Extremes of one input component against its bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputRange {
    /// The robot.
    pub robot: RobotId,
    /// The component.
    pub component: usize,
    /// The least value applied.
    pub min: f64,
    /// The largest.
    pub max: f64,
    /// The bound's lower end.
    pub lower: f64,
    /// Its upper end.
    pub upper: f64,
}

/// A robot's verdicts.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskVerdict {
    /// The robot.
    pub robot: RobotId,
    /// Its executed run.
    pub run: ObservedRun,
    /// Against `φ_i`.
    pub original: Verdict,
    /// Against `φ̄_i`, when relaxed.
    pub relaxed: Option<(Formula, Verdict)>,
}

/// Everything the checks found.
#[derive(Clone, Debug, PartialEq)]
pub struct Verification {
    /// Least distance per pair.
    pub pairs: Vec<PairDistance>,
    /// The least of them (`None` for one robot).
    pub closest: Option<PairDistance>,
    /// Input extremes per robot and component.
    pub inputs: Vec<InputRange>,
    /// Task verdicts per robot.
    pub tasks: Vec<TaskVerdict>,
    /// Every failure (one per intrusion episode, collision episode and
    /// input component), in time order, then the formulas.
    pub failures: Vec<Failure>,
}

impl Verification {
    /// No failure.
    pub fn passed(&self) -> bool {
        self.failures.is_empty()
    }
}

/// Runs every check on `execution`. A robot's task counts as met when its
/// relaxed formula (if `relaxed[i]` is some) or else its original one is
/// satisfied; the other verdict is reported too.
///
/// `O(samples · (N² + N Z))`.
///
/// # Errors
/// [`NavError::Execution`] when the execution does not fit the team.
pub fn verify<M: Model>(
    team: &Team<M>,
    execution: &Execution,
    relaxed: &[Option<Formula>],
    settings: &VerifySettings,
) -> Result<Verification, NavError> {
    let n = team.robots().len();
    if execution.robots.len() != n {
        return Err(NavError::Execution {
            what: format!("{} traces for {n} robots", execution.robots.len()),
        });
    }
    let samples = execution.times.len();
    for (i, trace) in execution.robots.iter().enumerate() {
        if trace.states.len() < samples {
            return Err(NavError::Execution {
                what: format!(
                    "{} has {} states for {samples} output times",
                    RobotId(i),
                    trace.states.len()
                ),
            });
        }
    }
    let tol = settings.tolerance;
    let ws = team.workspace();
    let pos = |i: usize, s: usize| {
        team.class_of(RobotId(i))
            .position_of(&execution.robots[i].states[s])
    };
    let radius = |i: usize| team.class_of(RobotId(i)).radius;
    let mut failures = Vec::new();

    // Collisions: one failure per episode (consecutive samples in contact).
    let mut pairs = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let radii = radius(i) + radius(j);
            let mut least = PairDistance {
                robot: RobotId(i),
                other: RobotId(j),
                distance: f64::INFINITY,
                radii,
                time: 0.0,
            };
            let mut touching = false;
            for s in 0..samples {
                let d = distance(&pos(i, s), &pos(j, s));
                if d < least.distance {
                    least.distance = d;
                    least.time = execution.times[s];
                }
                let now = d - radii + tol <= 0.0;
                if now && !touching {
                    failures.push(Failure::Collision {
                        robot: RobotId(i),
                        other: RobotId(j),
                        time: execution.times[s],
                        distance: d,
                        radii,
                    });
                }
                touching = now;
            }
            pairs.push(least);
        }
    }
    let closest = pairs
        .iter()
        .copied()
        .min_by(|a, b| (a.distance - a.radii).total_cmp(&(b.distance - b.radii)));

    // RoI avoidance and the workspace.
    for i in 0..n {
        let id = RobotId(i);
        let allowed = Allowed::new(execution, id, team.start(id));
        let mut inside_roi = vec![false; ws.rois().len()];
        let mut outside = false;
        for s in 0..samples {
            let x = pos(i, s);
            let (a, b) = allowed.at(s);
            for z in ws.roi_ids() {
                let clearance = ws.clearance(z, &x, radius(i));
                let unsafe_region = ws.roi(z).unsafe_region;
                let forbidden = unsafe_region || (z != a && Some(z) != b);
                let now = forbidden && clearance + tol <= 0.0;
                if now && !inside_roi[z.0] {
                    failures.push(Failure::RoiIntrusion {
                        robot: id,
                        time: execution.times[s],
                        roi: z,
                        unsafe_region,
                        depth: -clearance,
                    });
                }
                inside_roi[z.0] = now;
            }
            let out = !ws.contains_ball(&x, (radius(i) - tol).max(0.0));
            if out && !outside {
                failures.push(Failure::OutsideWorkspace {
                    robot: id,
                    time: execution.times[s],
                });
            }
            outside = out;
        }
    }

    // Inputs: extremes per component, the first excess of each.
    let mut inputs = Vec::new();
    for i in 0..n {
        let id = RobotId(i);
        let bounds = &team.class_of(id).input_bounds;
        let trace = &execution.robots[i];
        for c in 0..bounds.lower.len() {
            let (lower, upper) = (bounds.lower[c], bounds.upper[c]);
            let mut range = InputRange {
                robot: id,
                component: c,
                min: f64::INFINITY,
                max: f64::NEG_INFINITY,
                lower,
                upper,
            };
            let mut reported = false;
            for (k, u) in trace.inputs.iter().enumerate() {
                let Some(&v) = u.get(c) else { continue };
                range.min = range.min.min(v);
                range.max = range.max.max(v);
                if !reported && (v > upper + tol || v < lower - tol) {
                    reported = true;
                    failures.push(Failure::Input {
                        robot: id,
                        time: execution.times[(k * execution.samples_per_period).min(samples - 1)],
                        component: c,
                        value: v,
                    });
                }
            }
            inputs.push(range);
        }
    }

    // Tasks.
    let mut tasks = Vec::new();
    for id in team.robot_ids() {
        let run = observed_run(team, execution, id)?;
        let judge = |f: &Formula| {
            run.verdict(&Monitor::new(f, settings.semantics))
                .map_err(|e| NavError::Execution {
                    what: format!("{id}: the monitor cannot judge its run: {e}"),
                })
        };
        let original = judge(&team.robot(id).formula)?;
        let relaxed = match relaxed.get(id.0).and_then(Option::as_ref) {
            Some(f) => Some((f.clone(), judge(f)?)),
            None => None,
        };
        let (formula, verdict) = match &relaxed {
            Some((f, v)) => (f.clone(), *v),
            None => (team.robot(id).formula.clone(), original),
        };
        if verdict != Verdict::Satisfied {
            failures.push(Failure::Formula {
                robot: id,
                formula,
                verdict,
            });
        }
        tasks.push(TaskVerdict {
            robot: id,
            run,
            original,
            relaxed,
        });
    }
    failures.sort_by(|a, b| match (a.time(), b.time()) {
        (Some(x), Some(y)) => x.total_cmp(&y),
        (Some(_), None) => std::cmp::Ordering::Less,
        (None, Some(_)) => std::cmp::Ordering::Greater,
        (None, None) => std::cmp::Ordering::Equal,
    });
    Ok(Verification {
        pairs,
        closest,
        inputs,
        tasks,
        failures,
    })
}

/// Which RoI a robot may touch at each output sample: while it drives a
/// leg (`start ≤ k ≤ arrival` in periods), the leg's source and target;
/// otherwise the RoI it rests in (the last arrived target, or its start).
struct Allowed {
    spans: Vec<(usize, usize, RoiId, RoiId)>,
    start: RoiId,
}

impl Allowed {
    fn new(execution: &Execution, robot: RobotId, start: RoiId) -> Allowed {
        let spp = execution.samples_per_period;
        let end = execution.periods * spp;
        let spans = execution.robots[robot.0]
            .legs
            .iter()
            .map(|l| {
                let to = l.arrival.map_or(end, |a| a * spp);
                (l.start * spp, to, l.from, l.to)
            })
            .collect();
        Allowed { spans, start }
    }

    fn at(&self, sample: usize) -> (RoiId, Option<RoiId>) {
        let mut rest = self.start;
        for &(s, e, from, to) in &self.spans {
            if s <= sample && sample <= e {
                return (from, Some(to));
            }
            if e < sample {
                rest = to;
            }
        }
        (rest, None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixture;
    use crate::trace::Leg;

    fn leg(from: usize, to: usize, start: usize, arrival: usize) -> Leg {
        Leg {
            from: RoiId(from),
            to: RoiId(to),
            start,
            arrival: Some(arrival),
            yielded_to: Default::default(),
        }
    }

    fn at(z: usize, n: usize) -> Vec<[f64; 2]> {
        vec![fixture::CENTRES[z]; n]
    }

    #[test]
    fn a_clean_execution_passes_the_geometric_checks() {
        let team = fixture::section_7_4();
        let exec = fixture::execution(
            &[fixture::drive(0, 2, 2, 18, 30), at(1, 31), at(3, 31)],
            vec![vec![leg(0, 2, 2, 19)], vec![], vec![leg(2, 3, 0, 0)]],
        );
        // Robot 3 "arrived" in R4 at t = 0 (a leg of no duration), so R3
        // is free for robot 1 and R4 is where it may rest.
        let v = verify(
            &team,
            &exec,
            &[None, None, None],
            &VerifySettings::default(),
        )
        .expect("verify");
        let geometric: Vec<_> = v
            .failures
            .iter()
            .filter(|f| !matches!(f, Failure::Formula { .. }))
            .collect();
        assert!(geometric.is_empty(), "{geometric:?}");
        let closest = v.closest.expect("pairs");
        assert!((closest.distance - 3.2).abs() < 1e-9, "{closest:?}");
        assert_eq!(v.inputs.len(), 9);
        // Tasks over 30 s are not decided (G[0,120]).
        assert_eq!(v.tasks[0].original, Verdict::Inconclusive);
    }

    #[test]
    fn finds_an_injected_collision() {
        let team = fixture::section_7_4();
        // Robot 2 drives R2 -> R1 along y = 1.6 while robot 1 rests in R1
        // and steps out to meet it: robot 1 at x = -0.8 from t = 5.
        let mut r1 = at(0, 21);
        for p in r1.iter_mut().skip(5).take(3) {
            *p = [-0.8, 1.6];
        }
        let mut r2 = at(1, 21);
        for (k, p) in r2.iter_mut().enumerate().skip(5).take(3) {
            *p = [-0.8 + 0.5 + 0.1 * (k as f64 - 5.0), 1.6];
        }
        let exec = fixture::execution(&[r1, r2, at(2, 21)], vec![vec![], vec![], vec![]]);
        let v = verify(
            &team,
            &exec,
            &[None, None, None],
            &VerifySettings::default(),
        )
        .expect("verify");
        let collisions: Vec<_> = v
            .failures
            .iter()
            .filter_map(|f| match f {
                Failure::Collision {
                    robot, other, time, ..
                } => Some((*robot, *other, *time)),
                _ => None,
            })
            .collect();
        assert_eq!(collisions, vec![(RobotId(0), RobotId(1), 5.0)]);
        let closest = v.closest.expect("pairs");
        assert!((closest.distance - 0.5).abs() < 1e-12);
        assert_eq!(closest.time, 5.0);
    }

    #[test]
    fn finds_an_injected_roi_intrusion() {
        let team = fixture::section_7_4();
        // Robot 1 drives R1 -> R3 (allowed: R1, R3), but at t = 9-10 swerves
        // into R5 (unsafe) and, resting afterwards, at t = 25 touches R4.
        let mut r1 = fixture::drive(0, 2, 0, 18, 30);
        r1[9] = [-0.5, 0.0];
        r1[10] = [-0.5, 0.0];
        r1[25] = [1.0, -1.6];
        let exec = fixture::execution(
            &[r1, at(1, 31), at(3, 31)],
            vec![vec![leg(0, 2, 0, 17)], vec![], vec![leg(2, 3, 0, 0)]],
        );
        let v = verify(
            &team,
            &exec,
            &[None, None, None],
            &VerifySettings::default(),
        )
        .expect("verify");
        let intrusions: Vec<_> = v
            .failures
            .iter()
            .filter_map(|f| match f {
                Failure::RoiIntrusion {
                    robot,
                    time,
                    roi,
                    unsafe_region,
                    ..
                } => Some((*robot, *time, *roi, *unsafe_region)),
                _ => None,
            })
            .collect();
        assert_eq!(
            intrusions,
            vec![
                (RobotId(0), 9.0, RoiId(4), true),
                (RobotId(0), 25.0, RoiId(3), false)
            ]
        );
        let text = v
            .failures
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>();
        assert!(
            text.iter().any(|t| t.contains("unsafe R5 at t = 9.000")),
            "{text:?}"
        );
    }

    #[test]
    fn input_bounds_and_relaxed_formulas() {
        let team = fixture::section_7_4();
        let mut exec = fixture::execution(&[at(0, 4), at(1, 4), at(2, 4)], vec![vec![]; 3]);
        exec.robots[1].inputs[2] = vec![0.0, -0.2, 0.0];
        let relaxed = mitl::parse("F[0,1] mission11").expect("f");
        let v = verify(
            &team,
            &exec,
            &[Some(relaxed.clone()), None, None],
            &VerifySettings::default(),
        )
        .expect("verify");
        assert!(v.failures.contains(&Failure::Input {
            robot: RobotId(1),
            time: 2.0,
            component: 1,
            value: -0.2
        }));
        assert_eq!(v.tasks[0].relaxed, Some((relaxed, Verdict::Satisfied)));
        assert!(!v
            .failures
            .iter()
            .any(|f| matches!(f, Failure::Formula { robot, .. } if *robot == RobotId(0))));
        assert!(!v.passed());
    }
}
