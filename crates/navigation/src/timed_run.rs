//! The timed run a trajectory is associated with (Def. 7.1), read off an
//! [`Execution`] at the sampling instants `t_k = k h`, with exact times,
//! and the timed word it generates (Def. 2.13, finite): an event
//! `(R_z, k h)` at `k = 0` (the RoI the whole ball starts in, item 2) and
//! at every `k` where the whole ball is inside `R_z`
//! (`‖x − y_z‖ + 𝔯 < p_z`, [`Workspace::ball_inside`]) but was not at
//! `t_{k−1}` (items 3-4: the robot changes discrete state only with its
//! whole volume in the RoI). Between RoI no event happens, and staying in
//! a RoI makes no new event.
//!
//! Output samples between sampling instants are not read: the run is
//! what the controller sees, at its own instants, which keeps times exact.
//!
//! Also the durations each leg actually took (arrival − start, in
//! periods), which Algorithm 3 compares with the table.

use std::collections::BTreeSet;

use dynamics::Model;
use mitl::{Letter, Monitor, MonitorError, Time, TimedWord, Verdict};

use crate::error::NavError;
use crate::ids::{RobotId, RoiId};
use crate::robot::Team;
use crate::trace::Execution;
use crate::workspace::Workspace;

/// One event of the run: entering `roi` at sampling instant `instant`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Event {
    /// The RoI `r_i(l)` entered.
    pub roi: RoiId,
    /// The sampling instant `k`.
    pub instant: usize,
    /// `τ_i(l) = k h`, exact.
    pub time: Time,
}

/// A robot's executed timed run and its finite word.
#[derive(Clone, Debug, PartialEq)]
pub struct ObservedRun {
    /// The robot.
    pub robot: RobotId,
    /// The events, in time order.
    pub events: Vec<Event>,
    /// `L_i(r_i(l))` at `τ_i(l)`: a finite word, judged by the monitor's
    /// three-valued verdicts (`docs/semantics.md`).
    pub word: TimedWord,
    /// The last sampling instant's time, `periods · h`: nothing happened
    /// after the last event up to it.
    pub end: Time,
}

impl ObservedRun {
    /// The verdict of `monitor` on the run's word observed until
    /// [`ObservedRun::end`] ([`Monitor::check_observed`]): no event happened
    /// after the last one up to the end of the execution, so a robot that
    /// stays out of every RoI until then has decided `G[0, b] ¬obs` for
    /// `b < end`, where the word alone would leave it open.
    ///
    /// # Errors
    /// As [`Monitor::check_observed`].
    pub fn verdict(&self, monitor: &Monitor) -> Result<Verdict, MonitorError> {
        monitor.check_observed(&self.word, &self.end)
    }
}

/// The executed run of `robot` (see the module documentation).
///
/// `O(periods · Z)`.
///
/// # Errors
/// [`NavError::Execution`] when the execution lacks the robot or samples,
/// or when the robot's ball is inside no RoI at `t = 0` (Def. 7.1 item 2).
pub fn observed_run<M: Model>(
    team: &Team<M>,
    execution: &Execution,
    robot: RobotId,
) -> Result<ObservedRun, NavError> {
    let class = team.class_of(robot);
    let trace = execution
        .robots
        .get(robot.0)
        .ok_or_else(|| NavError::Execution {
            what: format!("it has no trace for {robot}"),
        })?;
    let needed = execution.periods * execution.samples_per_period + 1;
    if trace.states.len() < needed {
        return Err(NavError::Execution {
            what: format!(
                "{robot} has {} samples, {} periods of {} need {needed}",
                trace.states.len(),
                execution.periods,
                execution.samples_per_period
            ),
        });
    }
    let positions =
        (0..=execution.periods).map(|k| class.position_of(execution.state_at(robot, k)));
    run_of_positions(
        team.workspace(),
        class.radius,
        &team.robot(robot).labels,
        execution.h,
        positions,
    )
    .map(|(events, word, end)| ObservedRun {
        robot,
        events,
        word,
        end,
    })
    .map_err(|what| NavError::Execution {
        what: format!("{robot}: {what}"),
    })
}

/// Every robot's executed run, in priority order.
///
/// # Errors
/// As [`observed_run`].
pub fn observed_runs<M: Model>(
    team: &Team<M>,
    execution: &Execution,
) -> Result<Vec<ObservedRun>, NavError> {
    team.robot_ids()
        .map(|id| observed_run(team, execution, id))
        .collect()
}

/// Def. 7.1 on the positions at instants `0, 1, …` of a ball of `radius`
/// labelled by `labels` (indexed by RoI), with sampling period `h`: the
/// events, the word, and the last instant's time.
///
/// # Errors
/// Why there is no run (no position, no RoI at `t = 0`, overflow).
pub fn run_of_positions(
    workspace: &Workspace,
    radius: f64,
    labels: &[BTreeSet<String>],
    h: Time,
    positions: impl IntoIterator<Item = Vec<f64>>,
) -> Result<(Vec<Event>, TimedWord, Time), String> {
    let mut events = Vec::new();
    let mut previous: Option<RoiId> = None;
    let mut last = 0;
    for (k, x) in positions.into_iter().enumerate() {
        last = k;
        let now = workspace.region_of(&x, radius);
        if k == 0 && now.is_none() {
            return Err(format!(
                "at t = 0 its ball is inside no RoI (at {x:?}); Def. 7.1 item 2 needs one"
            ));
        }
        if let Some(z) = now {
            if previous != Some(z) {
                let time = instant(h, k)?;
                events.push(Event {
                    roi: z,
                    instant: k,
                    time,
                });
            }
        }
        previous = now;
    }
    if events.is_empty() {
        return Err("no sampling instant".into());
    }
    let letters = events
        .iter()
        .map(|e| Letter {
            props: labels[e.roi.0].clone(),
            time: e.time,
        })
        .collect();
    let word = TimedWord::finite(letters).map_err(|e| e.to_string())?;
    Ok((events, word, instant(h, last)?))
}

fn instant(h: Time, k: usize) -> Result<Time, String> {
    u64::try_from(k)
        .ok()
        .and_then(|k| h.checked_mul_int(k))
        .ok_or_else(|| format!("the time of instant {k} overflows exact arithmetic"))
}

/// The duration a leg actually took.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LegDuration {
    /// Which leg of the robot's trace.
    pub leg: usize,
    /// Its source RoI.
    pub from: RoiId,
    /// Its target RoI.
    pub to: RoiId,
    /// The period it started at.
    pub start: usize,
    /// `arrival − start` in periods (`None`: it never arrived).
    pub periods: Option<usize>,
}

/// The durations of `robot`'s legs, in order (wait legs, `from == to`,
/// included as recorded).
pub fn leg_durations(execution: &Execution, robot: RobotId) -> Vec<LegDuration> {
    execution.robots.get(robot.0).map_or_else(Vec::new, |t| {
        t.legs
            .iter()
            .enumerate()
            .map(|(leg, l)| LegDuration {
                leg,
                from: l.from,
                to: l.to,
                start: l.start,
                periods: l.arrival.map(|a| a.saturating_sub(l.start)),
            })
            .collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixture;
    use crate::trace::Leg;
    use mitl::{Monitor, Semantics, Verdict};

    fn t(n: u64) -> Time {
        Time::from_integer(n)
    }

    #[test]
    fn entering_leaving_and_re_entering() {
        let team = fixture::section_7_4();
        // Robot 1: R1 -> R3 over 18 periods from 0, back over 18 from 20.
        let mut path = fixture::drive(0, 2, 0, 18, 20);
        path.extend(fixture::drive(2, 0, 0, 18, 20).into_iter().skip(1));
        let n = path.len();
        let rest = |z: usize| vec![[fixture::CENTRES[z][0], fixture::CENTRES[z][1]]; n];
        let legs = vec![
            Leg {
                from: RoiId(0),
                to: RoiId(2),
                start: 0,
                arrival: Some(17),
                yielded_to: Default::default(),
            },
            Leg {
                from: RoiId(2),
                to: RoiId(0),
                start: 20,
                arrival: Some(37),
                yielded_to: Default::default(),
            },
        ];
        let exec = fixture::execution(&[path, rest(1), rest(2)], vec![legs, vec![], vec![]]);
        let run = observed_run(&team, &exec, RobotId(0)).expect("run");
        // Inside R3 (radius 0.6, robot 0.4) once within 0.2 of its centre:
        // 3.2 m in 18 periods, so from k = 17 (0.178 m left).
        let seen: Vec<(RoiId, usize)> = run.events.iter().map(|e| (e.roi, e.instant)).collect();
        assert_eq!(seen, vec![(RoiId(0), 0), (RoiId(2), 17), (RoiId(0), 37)]);
        assert_eq!(run.events[1].time, t(17));
        assert_eq!(run.end, t(40));
        let letters = run.word.prefix();
        assert!(letters[1].props.contains("mission13"));
        assert!(letters[2].props.contains("mission11"));
        // F[10,25] mission13 && F[30,45] mission11 holds; G[0,120] !obs is
        // not yet decided on a run of 40 s.
        let phi = mitl::parse("F[10,25] mission13 && F[30,45] mission11").expect("phi");
        assert_eq!(
            Monitor::new(&phi, Semantics::Weak).check(&run.word),
            Ok(Verdict::Satisfied)
        );
        let phi1 = mitl::parse(fixture::TASKS[0]).expect("phi1");
        assert_eq!(
            Monitor::new(&phi1, Semantics::Weak).check(&run.word),
            Ok(Verdict::Inconclusive)
        );
        let durations = leg_durations(&exec, RobotId(0));
        assert_eq!(durations[0].periods, Some(17));
        assert_eq!(durations[1].periods, Some(17));
        // The robots at rest have one event each.
        let still = observed_run(&team, &exec, RobotId(2)).expect("run");
        assert_eq!(still.events.len(), 1);
    }

    #[test]
    fn no_roi_at_the_start_is_refused() {
        let team = fixture::section_7_4();
        let away = vec![[0.0, 1.6]; 3];
        let rest = vec![[1.6, 1.6]; 3];
        let exec = fixture::execution(&[away, rest.clone(), rest], vec![vec![]; 3]);
        assert!(matches!(
            observed_run(&team, &exec, RobotId(0)),
            Err(NavError::Execution { .. })
        ));
    }
}
