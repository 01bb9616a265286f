//! The formation errors of Section 3.4.1.
//!
//! For edge `k = {ℓ_k, m_k}` oriented from tail `ℓ_k` to head `m_k`:
//!
//! * (3.4) `p_{ℓ,m} = p_ℓ − p_m`, `q_{ℓ,m} = q_ℓ − q_m`;
//! * `e^p_k = ‖p_ℓ − p_m‖² − d²_{k,des}`, `e^q_k = q_m − q_ℓ − q_{k,des}`;
//! * (3.5) `ė^p_k = 2 p_{ℓ,m}ᵀ ṗ_{ℓ,m}`, `ė^q_k = q̇_m − q̇_ℓ`.
//!
//! The orientation error follows the thesis's definition and Problem 3.1(2)
//! (`q_m − q_ℓ → q_des`); with the tail/head convention of Section 2.4 it is
//! `(Dᵀ ⊗ I₃) q − q_des` (see `docs/formation.md`).

/// `e^p = ‖p_{ℓ,m}‖² − d²_des`, from the relative position `p_{ℓ,m}` (either sign).
pub fn distance_error(relative_position: [f64; 3], d_des: f64) -> f64 {
    let r = relative_position;
    r[0] * r[0] + r[1] * r[1] + r[2] * r[2] - d_des * d_des
}

/// `e^q = (q_m − q_ℓ) − q_des`, from the head-minus-tail orientation difference.
pub fn orientation_error(head_minus_tail: [f64; 3], q_des: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|n| head_minus_tail[n] - q_des[n])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (3.5a) against a finite difference along a straight motion.
    #[test]
    fn distance_error_rate_is_3_5a() {
        let (p, v) = ([1.0, -2.0, 0.5], [0.3, 0.1, -0.7]);
        let h = 1e-6;
        let at = |s: f64| distance_error(std::array::from_fn(|k| p[k] + s * v[k]), 2.5);
        let fd = (at(h) - at(-h)) / (2.0 * h);
        let exact = 2.0 * (p[0] * v[0] + p[1] * v[1] + p[2] * v[2]);
        assert!((fd - exact).abs() < 1e-7);
        assert_eq!(distance_error([0.0, 3.0, 4.0], 5.0), 0.0);
    }

    #[test]
    fn orientation_error_vanishes_at_the_formation() {
        assert_eq!(
            orientation_error([0.5, 0.0, -1.0], [0.5, 0.0, -1.0]),
            [0.0; 3]
        );
        assert_eq!(
            orientation_error([0.0; 3], [0.25, 0.0, 1.0]),
            [-0.25, 0.0, -1.0]
        );
    }
}
