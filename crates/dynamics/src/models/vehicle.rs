//! The nonholonomic underwater vehicle of App. E.
//!
//! Configuration kinematics `η̇ = J(η) u` (thesis line ~3325): with
//! `η = [x, y, z, ψ]` and body inputs surge `u1`, heave `u2`, yaw rate `u3`,
//!
//! ```text
//! ẋ = u1 cos ψ,  ẏ = u1 sin ψ,  ż = u2,  ψ̇ = u3.
//! ```
//!
//! Error coordinates (E.1): `e_x = x - x_d`, `e_y = y - y_d`,
//! `e_d = √(e_x² + e_y²)`, `e_z = z - z_d`,
//! `e_o = sin ψ_e = (e_y cos ψ - e_x sin ψ) / e_d` (E.1e), and
//! `cos ψ_e = (e_x cos ψ + e_y sin ψ) / e_d`. Differentiating gives (E.2),
//! `ė = 𝐉(e) u` (E.4) with
//!
//! ```text
//!        ⎡ cos ψ_e                 0   0        ⎤
//! 𝐉(e) = ⎢ 0                       1   0        ⎥
//!        ⎣ -sin ψ_e cos ψ_e / e_d  0   -cos ψ_e ⎦
//! ```
//!
//! On the set (E.3), `|ψ_e| < π/2`, so `cos ψ_e = √(1 - e_o²)` and (E.4) is a
//! closed system in `e = [e_d, e_z, e_o]`: that is the model here. The
//! extracted text garbles the derivation of `ė_o`; the reconstruction, and
//! why Remark E.1's `λ_min((𝐉 + 𝐉ᵀ)/2) > 0` fails with the sign of (E.1e)
//! (the entry `-cos ψ_e`) but holds with the opposite sign when
//! `e_d > |e_o| / 2`, are in `docs/models.md`.

use crate::model::{Model, Scalar};

/// The sign convention of the orientation error `e_o`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum HeadingSign {
    /// (E.1e) as printed: `e_o = (e_y cos ψ - e_x sin ψ) / e_d`, giving
    /// `𝐉₃₃ = -cos ψ_e`.
    #[default]
    Thesis,
    /// `e_o = (e_x sin ψ - e_y cos ψ) / e_d` (the angle from the error vector
    /// to the heading, counter-clockwise positive), giving `𝐉₃₃ = +cos ψ_e`,
    /// for which `(𝐉 + 𝐉ᵀ)/2` is positive definite when `e_d > |e_o|/2`.
    Flipped,
}

impl HeadingSign {
    fn factor(self) -> f64 {
        match self {
            HeadingSign::Thesis => 1.0,
            HeadingSign::Flipped => -1.0,
        }
    }
}

/// `η̇ = J(η) u`: state `[x, y, z, ψ]`, input `[u1, u2, u3]`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AuvKinematics;

impl Model for AuvKinematics {
    fn state_dim(&self) -> usize {
        4
    }

    fn input_dim(&self) -> usize {
        3
    }

    fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        let (s, c) = x[3].sin_cos();
        dx[0] = u[0] * c;
        dx[1] = u[0] * s;
        dx[2] = u[1];
        dx[3] = u[2];
    }
}

/// (E.4) without disturbance (the nominal (E.5)): `ė = 𝐉(e) u`, state
/// `[e_d, e_z, e_o]`, input `[u1, u2, u3]`. Defined for `e_d > 0`,
/// `|e_o| < 1` (NaN or infinite outside).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AuvErrorKinematics {
    /// The sign convention of `e_o`.
    pub sign: HeadingSign,
}

impl Model for AuvErrorKinematics {
    fn state_dim(&self) -> usize {
        3
    }

    fn input_dim(&self) -> usize {
        3
    }

    fn rhs<S: Scalar>(&self, _t: f64, e: &[S], u: &[S], dx: &mut [S]) {
        let c = (-e[2] * e[2] + 1.0).sqrt();
        dx[0] = c * u[0];
        dx[1] = u[1];
        dx[2] = -(e[2] * c * u[0]) / e[0] - c * u[2] * self.sign.factor();
    }
}

/// The error coordinates (E.1) `[e_d, e_z, e_o]` of the configuration
/// `η = [x, y, z, ψ]` relative to the target `p_d = [x_d, y_d, z_d]`, generic
/// over the scalar (so the chain rule through the map is exact). `None`
/// outside the domain of (E.4): at `e_d = 0` or when `cos ψ_e ≤ 0`.
pub fn auv_error<S: Scalar>(eta: &[S], target: [f64; 3], sign: HeadingSign) -> Option<[S; 3]> {
    let ex = eta[0] - target[0];
    let ey = eta[1] - target[1];
    let (s, c) = eta[3].sin_cos();
    let ed = (ex * ex + ey * ey).sqrt();
    let cos_e = (ex * c + ey * s) / ed;
    if ed.re() <= 0.0 || cos_e.re().is_nan() || cos_e.re() <= 0.0 {
        return None;
    }
    let eo = (ey * c - ex * s) / ed * sign.factor();
    Some([ed, eta[2] - target[2], eo])
}
