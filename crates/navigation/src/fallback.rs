//! What a robot applies when its online solve fails (beyond the thesis,
//! which assumes every DFHOCP (7.8) is solved; `docs/navigation.md`,
//! "Fallback").
//!
//! Chapter 4 falls back on the previous solution shifted (Section 4.3.2).
//! That keeps the constraints only while the neighbours' trajectories are
//! the ones it was computed against; when two robots first sense each
//! other (7.3) with predictions that already cross, the shifted solutions
//! of both cross, and a real-time solve that fails period after period
//! drives them into each other. So every candidate is judged by the
//! solver's independent check ([`control::nmpc::violation::check`]: the
//! inputs re-simulated, every constraint of (7.8) measured in its units,
//! the collision constraints against the neighbours' latest predictions)
//! and the least violating one is applied:
//!
//! 1. the solver's own last iterate ([`Applied::Unconverged`]);
//! 2. the previous solution shifted ([`Applied::Shifted`], `k > 0`);
//! 3. holding still, every input zero ([`Applied::Hold`]), when the input
//!    box contains zero. For the velocity-controlled robots of (7.1) with
//!    `ẋ = J(x) u` the robot stops where it is; for other models the
//!    check says what zero input does.
//!
//! Ties go to the earlier candidate. A robot that holds is a static
//! obstacle the lower-priority robots see at once (its prediction is
//! published before they solve), and at `k = 0` holding agrees with what
//! every higher-priority robot assumed (the initial position held), so
//! the first period no longer stops an execution.

use control::nmpc::violation::check;
use control::nmpc::{Problem, Violation};
use dynamics::Model;

/// What a robot applied in a period.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Applied {
    /// The solve converged, or ran out of iterations within
    /// [`crate::ExecutionSettings::accept_violation`].
    Solution,
    /// The solver's last iterate, the least violating candidate.
    Unconverged,
    /// The previous solution shifted by one period (Section 4.3.2).
    Shifted,
    /// Every input zero.
    Hold,
}

/// The candidate applied, its check, and the states it predicts.
pub(crate) struct Choice {
    /// Which candidate.
    pub applied: Applied,
    /// Its inputs `u_0, …, u_{N−1}`.
    pub inputs: Vec<f64>,
    /// Its independent check.
    pub violation: Violation,
    /// Its states `x_0, …, x_N` as the check simulated them.
    pub states: Vec<f64>,
}

/// The least violating of the solver's iterate `iterate`, the shifted
/// previous solution `shifted` (if any) and the hold (if zero is an
/// admissible input), in that order of preference on ties.
pub(crate) fn choose<M: Model>(
    problem: &Problem<'_, M>,
    iterate: &[f64],
    shifted: Option<&[f64]>,
) -> Choice {
    let data = problem.ocp.data();
    let states_len = (data.horizon.steps + 1) * problem.ocp.state_dim();
    let hold = data
        .input_bounds
        .lower
        .iter()
        .zip(&data.input_bounds.upper)
        .all(|(&l, &u)| l <= 0.0 && 0.0 <= u)
        .then(|| vec![0.0; iterate.len()]);
    let candidates = [
        (Applied::Unconverged, Some(iterate)),
        (Applied::Shifted, shifted),
        (Applied::Hold, hold.as_deref()),
    ];
    let mut best: Option<Choice> = None;
    for (applied, inputs) in candidates {
        let Some(inputs) = inputs else { continue };
        let mut states = vec![0.0; states_len];
        let violation = check(problem, inputs, &mut states);
        if best
            .as_ref()
            .is_none_or(|b| less(violation.max, b.violation.max))
        {
            best = Some(Choice {
                applied,
                inputs: inputs.to_vec(),
                violation,
                states,
            });
        }
    }
    best.expect("the solver's iterate is always a candidate")
}

/// `a < b`, a non-finite violation (`+∞` when the simulation diverged)
/// never preferred.
fn less(a: f64, b: f64) -> bool {
    a < b || (b.is_nan() && !a.is_nan())
}

#[cfg(test)]
mod tests {
    use super::*;
    use control::nmpc::Neighbour;

    use crate::fixtures::row;
    use crate::ids::RoiId;
    use crate::nexus;

    /// A Nexus robot at the origin, a neighbour's prediction sitting 0.1 m
    /// to its right: moving right violates the collision constraint,
    /// holding still does not.
    #[test]
    fn the_least_violating_candidate_is_applied() {
        let class = nexus::class();
        let ocp = class.ocp(&row(Vec::new()), RoiId(1)).expect("ocp");
        let steps = ocp.data().horizon.steps;
        let beside: Vec<f64> = [0.9, 0.0].repeat(steps + 1);
        let neighbours = [Neighbour {
            positions: &beside,
            min_distance: Some(0.8),
            max_distance: None,
        }];
        let problem = Problem {
            model: &class.model,
            ocp: &ocp,
            t0: 0.0,
            x0: &[0.0, 0.0, 0.0],
            neighbours: &neighbours,
        };
        let right: Vec<f64> = [0.15, 0.0, 0.0].repeat(steps);
        let choice = choose(&problem, &right, Some(&right));
        assert_eq!(choice.applied, Applied::Hold);
        assert_eq!(choice.violation.max, 0.0);
        assert!(choice.inputs.iter().all(|&u| u == 0.0));
        assert!(choice.states.iter().all(|&x| x == 0.0));
        // Away from the neighbour the iterate itself is kept, the first
        // of equally good candidates.
        let left: Vec<f64> = [-0.15, 0.0, 0.0].repeat(steps);
        let choice = choose(&problem, &left, Some(&right));
        assert_eq!(choice.applied, Applied::Unconverged);
        assert_eq!(choice.inputs, left);
        // Then the shifted solution before the hold.
        let choice = choose(&problem, &right, Some(&left));
        assert_eq!(choice.applied, Applied::Shifted);
        // A non-finite iterate is never chosen.
        let nan = vec![f64::NAN; right.len()];
        assert_eq!(choose(&problem, &nan, None).applied, Applied::Hold);
    }
}
