//! The WTS of one robot (Def. 7.3): `T_i = (S_i, S_i^init, Act_i, →_i,
//! t_i, Σ_i, L_i)` with `S_i` every RoI, `S_i^init` the RoI the robot
//! starts in, `→_i` the pairs `(R_s, R_d)`, `s ≠ d`, its class's
//! transition table reached (Algorithm 2), weighted by the exact
//! `t_i(R_s, R_d)` (7.5), and `L_i` (7.4).
//!
//! Two Marmot additions, both explicit arguments:
//! * **measured times** ([`MeasuredTimes`]): per-robot overrides of the
//!   table's durations, what Algorithm 3 measured when the robots drove
//!   together (a pair the table does not reach stays out: measurement only
//!   refines a transition, it never creates one);
//! * **waiting**: with a dwell time `w`, a self-loop of weight `w` on
//!   every RoI that is not unsafe, so that a plan may stay in a RoI. Def.
//!   7.3 has `R_s ≠ R_d`, so the thesis's WTS is the one without dwell.

use std::collections::BTreeMap;

use mitl::{Time, Wts};

use crate::error::NavError;
use crate::ids::RoiId;
use crate::robot::Robot;
use crate::table::TransitionTable;
use crate::workspace::Workspace;

/// Per-robot durations that replace the table's, in sampling periods of
/// the table: `(R_s, R_d) ↦ periods`.
pub type MeasuredTimes = BTreeMap<(RoiId, RoiId), u64>;

/// The action name of a dwell self-loop in the WTS.
pub const WAIT: &str = "wait";

/// The duration, in sampling periods, of the transition `(from, to)` for a
/// robot with `measured` overrides: the measured one if any, else the
/// table's; `None` when the table does not reach the pair.
pub fn transition_periods(
    table: &TransitionTable,
    measured: &MeasuredTimes,
    from: RoiId,
    to: RoiId,
) -> Option<u64> {
    let periods = table.periods(from, to)?;
    Some(measured.get(&(from, to)).copied().unwrap_or(periods))
}

/// The WTS `T_i` of Def. 7.3 for `robot` starting in `start`: state `z`
/// of the WTS is RoI `z` (`StateId(z) = RoiId(z)`), named as the RoI;
/// transitions are the table's reached pairs (not into unsafe RoI) with
/// weight `periods · h`, measured durations taking precedence; with
/// `dwell = Some(w)` a self-loop `z —wait→ z` of weight `w` on every RoI
/// that is not unsafe.
///
/// `O(Z²)`.
///
/// # Errors
/// [`NavError::Roi`] for two RoI with one name; [`NavError::Plan`] for a
/// zero duration or dwell, or a time beyond exact arithmetic.
pub fn robot_wts(
    workspace: &Workspace,
    robot: &Robot,
    start: RoiId,
    table: &TransitionTable,
    measured: &MeasuredTimes,
    dwell: Option<Time>,
) -> Result<Wts, NavError> {
    let plan_err = |what: String| NavError::Plan {
        robot: robot.name.clone(),
        what,
    };
    let name = |z: RoiId| workspace.roi(z).name.clone();
    let states = workspace
        .roi_ids()
        .map(|z| (name(z), robot.labels[z.0].clone()))
        .collect();
    let mut transitions = Vec::new();
    for from in workspace.roi_ids() {
        for to in workspace.roi_ids() {
            if from == to || workspace.roi(to).unsafe_region {
                continue;
            }
            let Some(periods) = transition_periods(table, measured, from, to) else {
                continue;
            };
            let weight = table.h.checked_mul_int(periods).ok_or_else(|| {
                plan_err(format!(
                    "t({}, {}) = {periods} periods overflows exact time",
                    name(from),
                    name(to)
                ))
            })?;
            transitions.push((name(from), None, name(to), weight));
        }
        if let Some(w) = dwell {
            if !workspace.roi(from).unsafe_region {
                transitions.push((name(from), Some(WAIT.to_string()), name(from), w));
            }
        }
    }
    Wts::new(states, &[name(start)], transitions).map_err(|e| match e {
        mitl::WtsError::DuplicateState(roi) => NavError::Roi {
            roi,
            what: "two RoI share this name; the WTS names its states after the RoI".into(),
        },
        other => plan_err(format!("its WTS (Def. 7.3): {other}")),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixture;
    use mitl::StateId;

    #[test]
    fn states_transitions_and_labels() {
        let team = fixture::section_7_4();
        let table = fixture::thesis_table(&team);
        let r1 = team.robot(crate::RobotId(0));
        let wts = robot_wts(
            team.workspace(),
            r1,
            RoiId(0),
            &table,
            &MeasuredTimes::new(),
            None,
        )
        .expect("wts");
        assert_eq!(wts.num_states(), 5);
        assert_eq!(wts.initial(), &[StateId(0)]);
        assert_eq!(wts.name(StateId(2)), "R3");
        assert!(wts.label(StateId(2)).contains("mission13"));
        assert!(wts.label(StateId(4)).contains("obs"));
        // Only the thesis's three pairs in both directions, none into R5.
        assert_eq!(wts.transitions().len(), 6);
        let w13 = wts
            .outgoing(StateId(0))
            .find(|t| t.to == StateId(2))
            .expect("R1 -> R3");
        assert_eq!(w13.weight, Time::from_integer(18));
    }

    #[test]
    fn measured_times_override_and_dwell_adds_self_loops() {
        let team = fixture::section_7_4();
        let table = fixture::thesis_table(&team);
        let r1 = team.robot(crate::RobotId(0));
        let measured = MeasuredTimes::from([((RoiId(0), RoiId(2)), 21), ((RoiId(0), RoiId(3)), 5)]);
        let wts = robot_wts(
            team.workspace(),
            r1,
            RoiId(0),
            &table,
            &measured,
            Some(Time::from_integer(2)),
        )
        .expect("wts");
        let w13 = wts
            .outgoing(StateId(0))
            .find(|t| t.to == StateId(2))
            .expect("R1 -> R3");
        assert_eq!(w13.weight, Time::from_integer(21));
        assert!(
            !wts.outgoing(StateId(0)).any(|t| t.to == StateId(3)),
            "a measurement never creates a transition"
        );
        let loops: Vec<_> = wts
            .transitions()
            .iter()
            .filter(|t| t.from == t.to)
            .collect();
        assert_eq!(loops.len(), 4, "a self-loop on every RoI but the unsafe R5");
        assert!(loops
            .iter()
            .all(|t| t.action.as_deref() == Some(WAIT) && t.weight == Time::from_integer(2)));
    }
}
