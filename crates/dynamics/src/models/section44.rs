//! The agent of the Chapter 4 simulation (Section 4.4, thesis lines
//! ~1288-1300):
//!
//! ```text
//! ẋ1 = (0.1 - 0.1 e^{-x2}) / (1 + e^{-x2}) + 0.25 x1² + 2 u1    (+ 0.3 cos t)
//! ẋ2 = 0.25 x1² + u2 + 0.1 u2³                                   (+ 0.2 cos 2t)
//! ```
//!
//! The nominal dynamics (4.3) are the model; the disturbance δ(t) of the
//! text is [`Section44Agent::disturbance`]; the rest of the simulation
//! set-up, as printed, is [`Section44Setup::THESIS`].

use crate::model::{Model, Scalar};

/// The Section 4.4 agent `ẋ = f(x, u)`, `x, u ∈ R²`; `f(0, 0) = 0` and the
/// input Jacobian (4.4) is `J = diag(2, 1 + 0.3 u2²)`, so `J̲ = 1` (4.5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Section44Agent;

impl Section44Agent {
    /// The disturbance of Section 4.4, `δ(t) = [0.3 cos t, 0.2 cos 2t]`.
    ///
    /// The text bounds it by `δ̃ = 0.3`, but `‖δ(0)‖ = √(0.09 + 0.04) ≈ 0.3606`:
    /// the stated bound holds for no `t` with `cos t = ±1`. See `docs/models.md`.
    pub fn disturbance(t: f64) -> [f64; 2] {
        [0.3 * t.cos(), 0.2 * (2.0 * t).cos()]
    }
}

impl Model for Section44Agent {
    fn state_dim(&self) -> usize {
        2
    }

    fn input_dim(&self) -> usize {
        2
    }

    fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        let e = (-x[1]).exp();
        let q = x[0] * x[0] * 0.25;
        dx[0] = (-e * 0.1 + 0.1) / (e + 1.0) + q + u[0] * 2.0;
        dx[1] = q + u[1] + u[1].powi(3) * 0.1;
    }
}

/// The simulation set-up of Section 4.4 as printed (thesis lines ~1300-1345),
/// one source for scenario files and tests. Agents are indexed from 0 here
/// (agent `i + 1` of the text). Where the text is inconsistent, the values
/// are still the printed ones: `disturbance_bound` is exceeded by the
/// printed δ at `t = 0`, and `lipschitz` is the largest entry of `∂f/∂x`
/// rather than its norm (`docs/models.md`, `docs/tube.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section44Setup {
    /// `x_i(0)`.
    pub initial: [[f64; 2]; 3],
    /// `x_{i,d}`.
    pub desired: [[f64; 2]; 3],
    /// `W = [-5, 5]²`: the bound on each component.
    pub workspace: f64,
    /// `U_i = [-2.125, 2.125]²`.
    pub input_bound: f64,
    /// `Ū_i = [-1.075, 1.075]²`.
    pub tightened_input_bound: f64,
    /// `δ̃_i` as stated.
    pub disturbance_bound: f64,
    /// `L_i` as stated.
    pub lipschitz: f64,
    /// `J̲_i` of (4.5).
    pub j_lower: f64,
    /// `k_i`.
    pub gain: f64,
    /// The tube radius the text reports.
    pub tube_radius: f64,
    /// `𝔯_i`.
    pub body_radius: f64,
    /// `𝔡_i`.
    pub sensing_radius: f64,
    /// `N_1 = {2}`, `N_2 = {1, 3}`, `N_3 = {2}` (0-based).
    pub neighbours: [&'static [usize]; 3],
    /// `h`.
    pub sampling: f64,
    /// The simulated time.
    pub duration: f64,
    /// `Q_i = R_i = P_i = 0.5 I₂`: the diagonal.
    pub weight: f64,
}

impl Section44Setup {
    /// The values printed in Section 4.4.
    pub const THESIS: Section44Setup = Section44Setup {
        initial: [[-3.0, 2.9], [-2.5, -0.2], [-2.9, -4.0]],
        desired: [[0.1206, 1.1155], [2.0, 0.0], [0.9, -2.8]],
        workspace: 5.0,
        input_bound: 2.125,
        tightened_input_bound: 1.075,
        disturbance_bound: 0.3,
        lipschitz: 2.5,
        j_lower: 1.0,
        gain: 3.5,
        tube_radius: 0.3,
        body_radius: 1.0,
        sensing_radius: 5.0,
        neighbours: [&[1], &[0, 2], &[1]],
        sampling: 0.1,
        duration: 10.0,
        weight: 0.5,
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: Section44Setup = Section44Setup::THESIS;

    fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
        (a[0] - b[0]).hypot(a[1] - b[1])
    }

    /// (4.14) and (4.18b) with the printed constants give the printed
    /// radius and tightened input set.
    #[test]
    fn printed_constants_agree_with_each_other() {
        let radius = S.disturbance_bound / (S.gain * S.j_lower - S.lipschitz);
        assert!((radius - S.tube_radius).abs() < 1e-12);
        let tightened = S.input_bound - S.gain * S.tube_radius;
        assert!((tightened - S.tightened_input_bound).abs() < 1e-12);
    }

    /// Section 4.2.2: neighbours are the agents within the sensing radius at
    /// `t = 0`; Definition 4.1: neighbouring goals are within it too, and
    /// no two bodies overlap at the start or at the goals.
    #[test]
    fn neighbour_sets_and_feasible_goals() {
        for i in 0..3 {
            for j in (0..3).filter(|&j| j != i) {
                let near = dist(S.initial[i], S.initial[j]) < S.sensing_radius;
                assert_eq!(near, S.neighbours[i].contains(&j), "{i}, {j}");
                if near {
                    assert!(dist(S.desired[i], S.desired[j]) < S.sensing_radius);
                }
                assert!(dist(S.initial[i], S.initial[j]) > 2.0 * S.body_radius);
                assert!(dist(S.desired[i], S.desired[j]) > 2.0 * S.body_radius);
            }
            for k in 0..2 {
                assert!(S.initial[i][k].abs() <= S.workspace);
                assert!(S.desired[i][k].abs() <= S.workspace);
            }
        }
    }

    /// The printed δ has norm √0.13 > δ̃ = 0.3 at `t = 0`.
    #[test]
    fn printed_disturbance_exceeds_its_stated_bound() {
        let d = Section44Agent::disturbance(0.0);
        let norm = d[0].hypot(d[1]);
        assert!((norm - 0.13f64.sqrt()).abs() < 1e-15);
        assert!(norm > S.disturbance_bound);
    }
}
