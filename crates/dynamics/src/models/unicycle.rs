//! The unicycle `ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω` (the planar kinematics of
//! App. E's vehicle without heave, and of the robots of Ch. 7's experiment).

use crate::model::{Model, Scalar};

/// State `[x, y, θ]`, input `[v, ω]` (forward speed, turn rate).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Unicycle;

impl Model for Unicycle {
    fn state_dim(&self) -> usize {
        3
    }

    fn input_dim(&self) -> usize {
        2
    }

    fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        let (s, c) = x[2].sin_cos();
        dx[0] = u[0] * c;
        dx[1] = u[0] * s;
        dx[2] = u[1];
    }
}
