//! The two matrix measures the tube constants are made of, applied to the
//! exact Jacobians of [`dynamics::jacobian`] (`num-dual`, never finite
//! differences): the spectral norm (the local Lipschitz constant of (4.11))
//! and the smallest eigenvalue of the symmetric part (the quantity bounded
//! below in (4.5) and (D.3)).

use nalgebra::DMatrix;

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
