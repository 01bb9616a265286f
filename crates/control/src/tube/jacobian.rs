//! Exact Jacobians of a [`Model`] by forward-mode automatic differentiation
//! (one `Dual64` pass per column, never finite differences), and the two
//! matrix measures the tube constants are made of: the spectral norm (the
//! local Lipschitz constant of (4.11)) and the smallest eigenvalue of the
//! symmetric part (the quantity bounded below in (4.5) and (D.3)).

use dynamics::Model;
use nalgebra::DMatrix;
use num_dual::Dual64;

/// `∂f/∂x` and `∂f/∂u` of `ẋ = f(t, x, u)` at one point.
#[derive(Clone, Debug)]
pub struct Jacobians {
    /// `∂f/∂x`, `n × n`.
    pub state: DMatrix<f64>,
    /// `∂f/∂u`, `n × m` (the matrix `J_i` of (4.4)).
    pub input: DMatrix<f64>,
}

/// The Jacobians of `model` at `(t, x, u)`: `n + m` forward passes of
/// `Model::rhs` on `Dual64`, seeding one input component at a time.
///
/// # Panics
/// When `x` or `u` do not match the model's dimensions.
pub fn jacobians<M: Model>(model: &M, t: f64, x: &[f64], u: &[f64]) -> Jacobians {
    let (n, m) = (model.state_dim(), model.input_dim());
    assert_eq!(x.len(), n, "jacobians: state of the wrong length");
    assert_eq!(u.len(), m, "jacobians: input of the wrong length");
    let mut state = DMatrix::zeros(n, n);
    let mut input = DMatrix::zeros(n, m);
    let mut xd: Vec<Dual64> = x.iter().map(|&v| Dual64::from(v)).collect();
    let mut ud: Vec<Dual64> = u.iter().map(|&v| Dual64::from(v)).collect();
    let mut dx = vec![Dual64::from(0.0); n];
    for col in 0..n + m {
        let seed = |v: &mut Dual64| *v = Dual64::from(v.re).derivative();
        if col < n {
            seed(&mut xd[col]);
        } else {
            seed(&mut ud[col - n]);
        }
        model.rhs(t, &xd, &ud, &mut dx);
        for (row, d) in dx.iter().enumerate() {
            if col < n {
                state[(row, col)] = d.eps;
            } else {
                input[(row, col - n)] = d.eps;
            }
        }
        let unseed = |v: &mut Dual64| *v = Dual64::from(v.re);
        if col < n {
            unseed(&mut xd[col]);
        } else {
            unseed(&mut ud[col - n]);
        }
    }
    Jacobians { state, input }
}

/// The spectral norm `‖A‖₂ = σ_max(A)`; `NaN` when `A` has a non-finite entry.
pub fn spectral_norm(a: &DMatrix<f64>) -> f64 {
    if a.iter().any(|v| !v.is_finite()) {
        return f64::NAN;
    }
    a.singular_values().iter().fold(0.0f64, |m, &s| m.max(s))
}

/// `λ_min((A + Aᵀ)/2)` of a square matrix; `NaN` when `A` has a non-finite entry.
///
/// # Panics
/// When `A` is not square.
pub fn symmetric_part_min_eigenvalue(a: &DMatrix<f64>) -> f64 {
    assert!(a.is_square(), "symmetric part of a non-square matrix");
    if a.iter().any(|v| !v.is_finite()) {
        return f64::NAN;
    }
    let sym = (a + a.transpose()) * 0.5;
    sym.symmetric_eigenvalues()
        .iter()
        .fold(f64::INFINITY, |m, &l| m.min(l))
}

#[cfg(test)]
mod tests {
    use super::*;
    use dynamics::Scalar;

    /// `ẋ₁ = x₁ x₂ + 3 u₁`, `ẋ₂ = sin(x₁) + u₁ u₂`.
    struct Toy;
    impl Model for Toy {
        fn state_dim(&self) -> usize {
            2
        }
        fn input_dim(&self) -> usize {
            2
        }
        fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
            dx[0] = x[0] * x[1] + u[0] * 3.0;
            dx[1] = x[0].sin() + u[0] * u[1];
        }
    }

    #[test]
    fn jacobians_match_the_closed_form() {
        let (x, u) = ([0.7, -1.2], [0.4, 2.0]);
        let j = jacobians(&Toy, 0.0, &x, &u);
        let state = DMatrix::from_row_slice(2, 2, &[x[1], x[0], x[0].cos(), 0.0]);
        let input = DMatrix::from_row_slice(2, 2, &[3.0, 0.0, u[1], u[0]]);
        assert!((j.state - state).norm() < 1e-14);
        assert!((j.input - input).norm() < 1e-14);
    }

    #[test]
    fn matrix_measures() {
        let a = DMatrix::from_row_slice(2, 2, &[3.0, 4.0, 0.0, 0.0]);
        assert!((spectral_norm(&a) - 5.0).abs() < 1e-12);
        // Skew parts do not count: sym = [[1, 0], [0, -1]].
        let b = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, -2.0, -1.0]);
        assert!((symmetric_part_min_eigenvalue(&b) + 1.0).abs() < 1e-12);
        let c = DMatrix::from_row_slice(1, 1, &[f64::NAN]);
        assert!(spectral_norm(&c).is_nan() && symmetric_part_min_eigenvalue(&c).is_nan());
    }
}
