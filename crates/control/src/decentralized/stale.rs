//! The rule for a missing prediction (Section 4.3.2 over a network that
//! loses or delays messages).
//!
//! At period `k` agent `i` should read neighbour `j`'s prediction of period
//! `e = k` if `j` has higher priority (`j < i`), of `e = k − 1` otherwise
//! (Section 4.3.2). When only an older one, of period `p < e`, is there
//! (the initial position held counts as `p = −1`), `i` reads it shifted to
//! `t_k` ([`super::shifted_into`]) and grows the collision distance of
//! (4.16)/(7.8c) by, and shrinks the connectivity distance by,
//!
//! `g = 2 v̄_j (e − p) h`,
//!
//! where `v̄_j` bounds the speed of `j`'s nominal position ([`speed_bound`]).
//! Why this is enough: `j`'s nominal state follows its period-`p`
//! prediction up to `t_{p+1}` (the first input is applied), then `j`'s
//! actual plan and the stale prediction each move at most `v̄_j`, so over
//! the period `[t_k, t_{k+1}]` that `i` applies they are at most
//! `2 v̄_j (t_{k+1} − t_{p+1}) = g` apart when `e = k` (a higher-priority
//! neighbour, whom `i` must avoid); for `e = k − 1` the fault-free
//! procedure already leaves the avoidance to `j`, and `g` is a margin on
//! top. Keeping `g` more away from the stale prediction keeps the collision
//! distance from `j`'s actual one. If the grown problem is infeasible, the
//! fallback (the shifted previous plan) follows the trajectory `i` last
//! published, which is what its neighbours hold of it.

use dynamics::Model;

use crate::nmpc::Dfhocp;

/// Most grid points over the state-input box [`speed_bound`] evaluates.
pub const SPEED_GRID_LIMIT: usize = 20_000;

/// A prediction read older than the procedure's: who, when, how late, how
/// much the distances were changed by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaleRead {
    /// The period `k` of the read.
    pub period: usize,
    /// The neighbour's index.
    pub neighbour: usize,
    /// `e − p`, periods.
    pub overdue: usize,
    /// `g`, the collision distance's growth (infinite without a speed bound).
    pub growth: f64,
}

/// Periods by which the prediction of period `heard` (`None`: the initial
/// position held) is older than the one agent `me` reads of `j` at `k`;
/// 0 at `k = 0`, where there is no plan to fall back on and the initial
/// positions held are what Step 0 of Algorithm 1 announces.
pub fn overdue(me: usize, j: usize, k: usize, heard: Option<usize>) -> usize {
    if k == 0 {
        return 0;
    }
    let expected = if j < me { k as i64 } else { k as i64 - 1 };
    let have = heard.map_or(-1, |p| p as i64);
    (expected - have).max(0) as usize
}

/// `g = 2 v̄ · overdue · h`; infinite when `speed` is unknown and the read is late.
pub fn growth(overdue: usize, step: f64, speed: Option<f64>) -> f64 {
    if overdue == 0 {
        return 0.0;
    }
    speed.map_or(f64::INFINITY, |v| 2.0 * v * overdue as f64 * step)
}

/// `v̄ = max ‖f_pos(x̄, ū)‖₂` over the tightened state box `Ē` and input box
/// `Ū` of the DFHOCP (4.18) (the velocity bound `ṽ_i` of (7.1) for the
/// robots of Chapter 7, whose positions integrate their velocities),
/// evaluated at `t = 0` on a grid that contains every vertex of the box
/// (at most [`SPEED_GRID_LIMIT`] points, at least 2 per component).
/// The maximum is exact for dynamics whose speed is extremal at a vertex
/// (Section 4.4's, the velocity-bounded robots of Chapter 7), a grid
/// estimate otherwise. `None` when the state box is missing or unbounded,
/// or has too many components for a grid of vertices.
pub fn speed_bound<M: Model>(model: &M, ocp: &Dfhocp) -> Option<f64> {
    let data = ocp.data();
    let states = data.state_bounds.as_ref()?;
    let lower: Vec<f64> = states
        .lower
        .iter()
        .chain(&data.input_bounds.lower)
        .copied()
        .collect();
    let upper: Vec<f64> = states
        .upper
        .iter()
        .chain(&data.input_bounds.upper)
        .copied()
        .collect();
    if lower.iter().chain(&upper).any(|v| !v.is_finite()) {
        return None;
    }
    let dims = lower.len() as u32;
    let per = (2..=9usize)
        .rev()
        .find(|g| g.checked_pow(dims).is_some_and(|t| t <= SPEED_GRID_LIMIT))?;
    let (n, total) = (model.state_dim(), per.pow(dims));
    let mut point = vec![0.0; lower.len()];
    let mut dx = vec![0.0; n];
    let mut best: f64 = 0.0;
    for index in 0..total {
        let mut rest = index;
        for (c, z) in point.iter_mut().enumerate() {
            let s = (rest % per) as f64 / (per - 1) as f64;
            rest /= per;
            *z = lower[c] + s * (upper[c] - lower[c]);
        }
        let (x, u) = point.split_at(n);
        model.rhs(0.0, x, u, &mut dx);
        let speed = data.position.iter().map(|&c| dx[c] * dx[c]).sum::<f64>();
        best = best.max(speed.sqrt());
    }
    best.is_finite().then_some(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nmpc::{Bounds, DfhocpData, Horizon};
    use dynamics::Scalar;
    use nalgebra::DMatrix;

    /// `ẋ = u` in the plane, plus a third state that moves fast but is not a position.
    struct Integrator;

    impl Model for Integrator {
        fn state_dim(&self) -> usize {
            3
        }
        fn input_dim(&self) -> usize {
            2
        }
        fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
            dx[0] = u[0];
            dx[1] = u[1];
            dx[2] = x[2] * x[2];
        }
    }

    fn ocp(states: Option<Bounds>) -> Dfhocp {
        let data = DfhocpData {
            horizon: Horizon {
                steps: 2,
                step: 0.1,
                substeps: 1,
            },
            target: vec![0.0; 3],
            input_reference: vec![0.0; 2],
            q: DMatrix::identity(3, 3),
            r: DMatrix::identity(2, 2),
            p: DMatrix::identity(3, 3),
            input_bounds: Bounds::new(vec![-1.0, -3.0], vec![2.0, 4.0]),
            state_bounds: states,
            terminal_level: None,
            position: vec![0, 1],
        };
        Dfhocp::new(3, 2, data).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn the_speed_bound_of_a_velocity_bounded_robot_is_its_largest_velocity() {
        let states = Bounds::symmetric(3, 5.0);
        let v = speed_bound(&Integrator, &ocp(Some(states))).expect("bounded");
        assert!((v - (2.0f64 * 2.0 + 4.0 * 4.0).sqrt()).abs() < 1e-12, "{v}");
        assert_eq!(speed_bound(&Integrator, &ocp(None)), None);
        let open = Bounds::new(vec![-5.0, f64::NEG_INFINITY, -5.0], vec![5.0; 3]);
        assert_eq!(speed_bound(&Integrator, &ocp(Some(open))), None);
    }

    #[test]
    fn overdue_counts_from_the_period_the_procedure_reads() {
        // Higher priority (j = 0 < me = 1): period k is read.
        assert_eq!(overdue(1, 0, 5, Some(5)), 0);
        assert_eq!(overdue(1, 0, 5, Some(3)), 2);
        assert_eq!(overdue(1, 0, 0, None), 0, "the start");
        assert_eq!(overdue(1, 0, 1, None), 2);
        // Lower priority: k − 1; at k = 0 the held position is what is read.
        assert_eq!(overdue(0, 1, 5, Some(4)), 0);
        assert_eq!(overdue(0, 1, 5, Some(2)), 2);
        assert_eq!(overdue(0, 1, 0, None), 0);
        assert_eq!(overdue(0, 1, 0, Some(0)), 0);
        assert_eq!(growth(0, 0.1, None), 0.0);
        assert_eq!(growth(3, 0.1, Some(2.0)), 2.0 * 2.0 * 3.0 * 0.1);
        assert!(growth(1, 0.1, None).is_infinite());
    }
}
