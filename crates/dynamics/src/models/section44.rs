//! The agent of the Chapter 4 simulation (Section 4.4, thesis lines
//! ~1288-1300):
//!
//! ```text
//! ẋ1 = (0.1 - 0.1 e^{-x2}) / (1 + e^{-x2}) + 0.25 x1² + 2 u1    (+ 0.3 cos t)
//! ẋ2 = 0.25 x1² + u2 + 0.1 u2³                                   (+ 0.2 cos 2t)
//! ```
//!
//! The nominal dynamics (4.3) are the model; the disturbance δ(t) of the
//! text is [`Section44Agent::disturbance`].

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
