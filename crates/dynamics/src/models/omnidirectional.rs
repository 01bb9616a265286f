//! The omnidirectional (holonomic) planar robot: pose `p = [x, y, θ]`,
//! velocity commands either in the body frame, `ṗ = R(θ) u` with
//! `R(θ) = [[cos θ, -sin θ, 0], [sin θ, cos θ, 0], [0, 0, 1]]`, or in the
//! world frame, `ṗ = u`.

use crate::model::{Model, Scalar};

/// State `[x, y, θ]`, input `[u_x, u_y, ω]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Omnidirectional {
    /// `true`: inputs are body-frame velocities, `ṗ = R(θ) u`; `false`:
    /// world-frame velocities, `ṗ = u`.
    pub body_frame: bool,
}

impl Default for Omnidirectional {
    /// Body-frame commands, as a robot's wheel controller takes them.
    fn default() -> Omnidirectional {
        Omnidirectional { body_frame: true }
    }
}

impl Model for Omnidirectional {
    fn state_dim(&self) -> usize {
        3
    }

    fn input_dim(&self) -> usize {
        3
    }

    fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        if self.body_frame {
            let (s, c) = x[2].sin_cos();
            dx[0] = u[0] * c - u[1] * s;
            dx[1] = u[0] * s + u[1] * c;
        } else {
            dx[0] = u[0];
            dx[1] = u[1];
        }
        dx[2] = u[2];
    }
}
