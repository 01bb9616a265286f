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
//! the collision constraints against the neighbours' latest predictions):
//!
//! 1. the previous solution shifted ([`Applied::Shifted`], `k > 0`), if it
//!    violates nothing beyond `accept_violation` (Chapter 4's policy,
//!    kept whenever it is safe);
//! 2. else holding still, every input zero ([`Applied::Hold`]), if zero is
//!    an admissible input and holding violates nothing beyond
//!    `accept_violation`. For the velocity-controlled robots of (7.1) with
//!    `ẋ = J(x) u` the robot stops where it is; for other models the check
//!    says what zero input does;
//! 3. else the first of the shifted solution, the hold and the solver's
//!    last iterate ([`Applied::Unconverged`]) that violates nothing beyond
//!    `accept_violation` over the period it is applied for: the
//!    neighbours' trajectories judged at the first instant only, as the
//!    other robots solve again before the next one (`hold.rs`: with the
//!    holds of the lower-priority robots, the hold of a velocity-controlled
//!    robot always passes here); its violation is the one of that instant;
//! 4. else the execution solves once more, warm-started from the hold, and
//!    applies that solution if it is accepted ([`Applied::Retried`]; its
//!    time is added to the solve's);
//! 5. else the least violating of the three candidates over the horizon.
//!
//! Ties in 5 go to the earlier candidate. A robot that holds is a static
//! obstacle the lower-priority robots see at once (its prediction is
//! published before they solve), and at `k = 0` holding agrees with what
//! every higher-priority robot assumed (the initial position held), so
//! the first period no longer stops an execution.

use control::nmpc::violation::check;
use control::nmpc::{Neighbour, Problem, Violation};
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
    /// Nothing above was safe, and a second solve, warm-started from the
    /// hold, converged (or stopped within `accept_violation`).
    Retried,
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

/// The candidate to apply (see the module documentation) among the
/// solver's iterate `iterate`, the shifted previous solution `shifted` (if
/// any) and the hold (if zero is an admissible input); `first` is
/// `problem` with the neighbours' trajectories cut to their first instant.
pub(crate) fn choose<M: Model>(
    problem: &Problem<'_, M>,
    first: &Problem<'_, M>,
    iterate: &[f64],
    shifted: Option<&[f64]>,
    accept_violation: f64,
) -> Choice {
    let data = problem.ocp.data();
    let hold = data
        .input_bounds
        .lower
        .iter()
        .zip(&data.input_bounds.upper)
        .all(|(&l, &u)| l <= 0.0 && 0.0 <= u)
        .then(|| vec![0.0; iterate.len()]);
    let candidates = [
        (Applied::Shifted, shifted),
        (Applied::Hold, hold.as_deref()),
        (Applied::Unconverged, Some(iterate)),
    ];
    let judged_on = |problem: &Problem<'_, M>| -> Vec<Choice> {
        candidates
            .iter()
            .filter_map(|&(applied, inputs)| inputs.map(|u| judge(problem, applied, u)))
            .collect()
    };
    let judged = judged_on(problem);
    if let Some(safe) = judged
        .iter()
        .position(|c| c.applied != Applied::Unconverged && c.violation.max <= accept_violation)
    {
        return judged.into_iter().nth(safe).expect("found");
    }
    if let Some(safe) = judged_on(first)
        .into_iter()
        .find(|c| c.violation.max <= accept_violation)
    {
        return safe;
    }
    let order = |c: &Choice| match c.applied {
        Applied::Unconverged => 0,
        Applied::Shifted => 1,
        _ => 2,
    };
    judged
        .into_iter()
        .reduce(|best, c| {
            let better = less(c.violation.max, best.violation.max)
                || (c.violation.max == best.violation.max && order(&c) < order(&best));
            if better {
                c
            } else {
                best
            }
        })
        .expect("the solver's iterate is always a candidate")
}

/// `neighbours` with their trajectories cut to the first instant
/// (`dim` numbers per position).
pub(crate) fn first_instant<'a>(neighbours: &[Neighbour<'a>], dim: usize) -> Vec<Neighbour<'a>> {
    neighbours
        .iter()
        .map(|nb| Neighbour {
            positions: &nb.positions[..(2 * dim).min(nb.positions.len())],
            ..*nb
        })
        .collect()
}

/// `inputs` simulated from the problem's state and checked.
fn judge<M: Model>(problem: &Problem<'_, M>, applied: Applied, inputs: &[f64]) -> Choice {
    let data = problem.ocp.data();
    let mut states = vec![0.0; (data.horizon.steps + 1) * problem.ocp.state_dim()];
    let violation = check(problem, inputs, &mut states);
    Choice {
        applied,
        inputs: inputs.to_vec(),
        violation,
        states,
    }
}

/// `a < b`, a non-finite violation (`+∞` when the simulation diverged)
/// never preferred.
fn less(a: f64, b: f64) -> bool {
    a < b || (b.is_nan() && !a.is_nan())
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::fixtures::row;
    use crate::ids::RoiId;
    use crate::nexus;

    /// A Nexus robot at the origin, a neighbour's prediction sitting 0.9 m
    /// to its right, collision distance 0.8: moving right violates the
    /// collision constraint, holding still and moving left do not.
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
        let accept = 1e-3;
        let choose = |problem: &Problem<'_, _>, iterate: &[f64], shifted| {
            let cut = first_instant(problem.neighbours, 2);
            let first = Problem {
                neighbours: &cut,
                ..*problem
            };
            choose(problem, &first, iterate, shifted, accept)
        };
        let right: Vec<f64> = [0.15, 0.0, 0.0].repeat(steps);
        let left: Vec<f64> = [-0.15, 0.0, 0.0].repeat(steps);
        // A safe shifted solution is kept (Chapter 4), even when the
        // iterate is as safe.
        let choice = choose(&problem, &left, Some(&left));
        assert_eq!(choice.applied, Applied::Shifted);
        assert_eq!(choice.inputs, left);
        // A shifted solution into the neighbour gives way to the hold.
        let choice = choose(&problem, &left, Some(&right));
        assert_eq!(choice.applied, Applied::Hold);
        assert_eq!(choice.violation.max, 0.0);
        assert!(choice.inputs.iter().all(|&u| u == 0.0));
        assert!(choice.states.iter().all(|&x| x == 0.0));
        // Nothing safe: the least violating. Starting 0.75 from the
        // neighbour, holding violates by 0.05 and moving right by more;
        // moving left is not offered, so the hold it is.
        let close = [0.9 - 0.75, 0.0, 0.0];
        let problem = Problem {
            x0: &close,
            ..problem
        };
        let choice = choose(&problem, &right, Some(&right));
        assert_eq!(choice.applied, Applied::Hold);
        assert!((choice.violation.max - 0.05).abs() < 1e-9);
        // The iterate when it is the least violating.
        let choice = choose(&problem, &left, Some(&right));
        assert_eq!(choice.applied, Applied::Unconverged);
        // A non-finite iterate is never chosen.
        let nan = vec![f64::NAN; right.len()];
        assert_eq!(choose(&problem, &nan, None).applied, Applied::Hold);
    }

    /// A neighbour's prediction that runs through the robot's position after
    /// the first instant: holding is unsafe over the horizon but safe over
    /// the period it is applied for, so it is applied, with the violation of
    /// that period (none), rather than the least violating candidate.
    #[test]
    fn a_candidate_safe_over_the_period_is_applied_before_the_least_violating() {
        let class = nexus::class();
        let ocp = class.ocp(&row(Vec::new()), RoiId(1)).expect("ocp");
        let steps = ocp.data().horizon.steps;
        // 0.81 m to the right at k = 0 and 1 (moving right comes within
        // 0.795), then on top of the robot.
        let through: Vec<f64> = (0..=steps)
            .flat_map(|k| [if k <= 1 { 0.81 } else { 0.0 }, 0.0])
            .collect();
        let neighbours = [Neighbour {
            positions: &through,
            min_distance: Some(0.8),
            max_distance: None,
        }];
        let cut = first_instant(&neighbours, 2);
        let problem = Problem {
            model: &class.model,
            ocp: &ocp,
            t0: 0.0,
            x0: &[0.0, 0.0, 0.0],
            neighbours: &neighbours,
        };
        let first = Problem {
            neighbours: &cut,
            ..problem
        };
        let right: Vec<f64> = [0.15, 0.0, 0.0].repeat(steps);
        let choice = choose(&problem, &first, &right, Some(&right), 1e-3);
        assert_eq!(choice.applied, Applied::Hold);
        assert_eq!(choice.violation.max, 0.0);
        // Over the horizon the hold violates by the whole collision distance.
        let whole = judge(&problem, Applied::Hold, &choice.inputs);
        assert!(
            (whole.violation.max - 0.8).abs() < 1e-9,
            "{:?}",
            whole.violation
        );
    }
}
