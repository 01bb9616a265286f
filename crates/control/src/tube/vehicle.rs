//! The nonholonomic vehicle of App. E in the error coordinates
//! `e = [e_d, e_z, e_o]` of (E.1)-(E.4): `ė = 𝐉(e) u + δ` with
//! `𝐉 = [[c, 0, 0], [0, 1, 0], [−s c/e_d, 0, −c]]`, `s = e_o = sin ψ_e`,
//! `c = cos ψ_e`. Lemma E.1 is Lemma 4.1 for `f(e, u) = 𝐉(e) u`, so the
//! design is [`FirstOrderProblem`](crate::tube::FirstOrderProblem) on such a
//! model with the state set below and [`FEEDBACK_DIRECTIONS`].
//!
//! Remark E.1 claims `λ_min((𝐉 + 𝐉ᵀ)/2) ≥ J̲ > 0` on `E`; it is false: the
//! symmetric part has the eigenvalue `−c < 0` on the `e_o` row (e.g.
//! `diag(1, 1, −1)` at `ψ_e = 0`), and `det 𝐉 ≠ 0` does not imply it. With
//! `κ = −k S (e − ē)`, `S = diag(1, 1, −1)` (the yaw feedback reversed),
//! `(𝐉 S + (𝐉 S)ᵀ)/2` has eigenvalues `1` and `c (1 ± |s|/(2 e_d))`, which are
//! positive when `e_d > |s|/2`, so the set must also keep `e_d` away from
//! `0` by more than the thesis's "arbitrarily small ε" (see `docs/tube.md`).

use crate::tube::sets::BoxSet;

/// `S` of the reconstructed feedback `κ = −k S (e − ē)` for App. E.
pub const FEEDBACK_DIRECTIONS: [f64; 3] = [1.0, 1.0, -1.0];

/// The state set (E.3) in the error coordinates `[e_d, e_z, e_o]`, closed
/// and bounded for the design: `ε ≤ e_d ≤ max_distance`,
/// `depth.0 ≤ e_z ≤ depth.1`, `|e_o| ≤ sin(π/2 − ε) = cos ε`
/// (`|ψ_e| ≤ π/2 − ε`).
pub fn error_state_set(epsilon: f64, max_distance: f64, depth: (f64, f64)) -> BoxSet {
    BoxSet::new(
        vec![epsilon, depth.0, -epsilon.cos()],
        vec![max_distance, depth.1, epsilon.cos()],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heading_bound_is_cos_epsilon() {
        let e = error_state_set(0.1, 10.0, (-2.0, 2.0));
        assert!((e.hi[2] - (std::f64::consts::FRAC_PI_2 - 0.1).sin()).abs() < 1e-15);
        assert_eq!((e.lo[0], e.hi[0], e.lo[1], e.hi[1]), (0.1, 10.0, -2.0, 2.0));
    }
}
