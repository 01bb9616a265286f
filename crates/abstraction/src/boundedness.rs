//! Boundedness of the relative positions (Theorem 6.1, Appendix C.1) and the
//! constants `M`, `L1`, `L2` of the sufficient conditions (C1)-(C3)
//! (Appendix C.3 for (6.2)), with the combined `L` of (6.8)-(6.9).
//!
//! Two readings differ from the printed text; both are in
//! `docs/abstraction.md`:
//! * `K2`: the theorem prints `2 sqrt(N(N-1)) ‖D(G)ᵀ‖ / λ2²`, its proof
//!   (C.5) and C.3 give `2 sqrt(N) (N-1) ‖D(G)ᵀ‖ / λ2²`; the proof's value is
//!   the one the proof establishes, and the larger, so it is used.
//! * `M`: C.3 bounds `‖f_i‖` by `Σ_{edges} ‖x_i - x_j‖` and that sum by
//!   `‖x̃‖ <= R̄`, but a sum of norms is not bounded by the 2-norm of their
//!   stack. Cauchy–Schwarz gives `‖f_i‖ <= sqrt(N_i) ‖x̃‖`, hence
//!   `M = sqrt(max N_i) R̄`, which is attained (see the tests).

use crate::error::AbstractionError;
use crate::graph::Graph;

/// The quantities of Theorem 6.1 for a graph and an input bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boundedness {
    /// `λ2(G)`.
    pub lambda2: f64,
    /// `‖D(G)ᵀ‖`.
    pub incidence_norm: f64,
    /// `K1 = λ2² / (2(N-1))` of (C.5).
    pub k1: f64,
    /// `K2 = 2 sqrt(N) (N-1) ‖D(G)ᵀ‖ / λ2²` of (C.5).
    pub k2: f64,
    /// The input bound `v_max`.
    pub v_max: f64,
    /// `R̄ > K2 v_max`: `X = {x : ‖x̃‖ <= R̄}` is forward invariant and
    /// reached in finite time.
    pub r_bar: f64,
}

impl Boundedness {
    /// Theorem 6.1 with a given `R̄`.
    ///
    /// # Errors
    /// `v_max` or `r_bar` not positive and finite, or `r_bar <= K2 v_max`.
    pub fn new(graph: &Graph, v_max: f64, r_bar: f64) -> Result<Boundedness, AbstractionError> {
        positive("v_max", v_max)?;
        positive("R̄", r_bar)?;
        let n = graph.agents() as f64;
        let lambda2 = graph.lambda2();
        let incidence_norm = graph.incidence_norm();
        let k2 = 2.0 * n.sqrt() * (n - 1.0) * incidence_norm / (lambda2 * lambda2);
        if !(k2 * v_max).is_finite() {
            return Err(AbstractionError::NotFinite {
                name: "K2·v_max",
                value: k2 * v_max,
                v_max,
            });
        }
        if r_bar <= k2 * v_max {
            return Err(AbstractionError::RadiusTooSmall { r_bar, k2, v_max });
        }
        Ok(Boundedness {
            lambda2,
            incidence_norm,
            k1: lambda2 * lambda2 / (2.0 * (n - 1.0)),
            k2,
            v_max,
            r_bar,
        })
    }

    /// Theorem 6.1 with `R̄ = (1 + margin) K2 v_max`.
    ///
    /// # Errors
    /// `v_max` or `margin` not positive and finite.
    pub fn with_margin(
        graph: &Graph,
        v_max: f64,
        margin: f64,
    ) -> Result<Boundedness, AbstractionError> {
        positive("v_max", v_max)?;
        positive("the margin on R̄", margin)?;
        let probe = Boundedness::new(graph, v_max, f64::MAX)?;
        let r_bar = (1.0 + margin) * probe.k2 * v_max;
        if !r_bar.is_finite() {
            return Err(AbstractionError::NotFinite {
                name: "R̄ = (1 + margin)·K2·v_max",
                value: r_bar,
                v_max,
            });
        }
        Boundedness::new(graph, v_max, r_bar)
    }
}

/// The constants of (C1)-(C3) and the combined `L` of (6.8)-(6.9).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Constants {
    /// (C1): `‖f_i(x_i, x_j)‖ <= M` whenever `x̃ ∈ X`.
    pub m: f64,
    /// (C2): Lipschitz constant of `f_i` in the neighbours' positions.
    pub l1: f64,
    /// (C3): Lipschitz constant of `f_i` in the agent's own position.
    pub l2: f64,
    /// `max_i |N_i|`, which enters `L`.
    pub max_degree: usize,
}

impl Constants {
    /// The constants of (6.2) (Appendix C.3, with the corrected `M`):
    /// `M = sqrt(max N_i) R̄`, `L1 = sqrt(max N_i)`, `L2 = max N_i`.
    pub fn consensus(graph: &Graph, bounds: &Boundedness) -> Constants {
        let degree = graph.max_degree() as f64;
        Constants {
            m: degree.sqrt() * bounds.r_bar,
            l1: degree.sqrt(),
            l2: degree,
            max_degree: graph.max_degree(),
        }
    }

    /// User-given constants for a general coupling (6.6) over `graph`.
    ///
    /// # Errors
    /// A constant that is not positive and finite.
    pub fn given(m: f64, l1: f64, l2: f64, graph: &Graph) -> Result<Constants, AbstractionError> {
        positive("M", m)?;
        positive("L1", l1)?;
        positive("L2", l2)?;
        Ok(Constants {
            m,
            l1,
            l2,
            max_degree: graph.max_degree(),
        })
    }

    /// `L := 3 L2 + 4 L1 max_i sqrt(N_i)` (Section 6.5.2).
    pub fn l(&self) -> f64 {
        3.0 * self.l2 + 4.0 * self.l1 * (self.max_degree as f64).sqrt()
    }

    /// `M·L`, the coefficient of `δt²` in (6.9).
    pub fn ml(&self) -> f64 {
        self.m * self.l()
    }
}

/// `value` as a positive finite number, or the error naming it.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, AbstractionError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(AbstractionError::NotPositive { name, value })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_lipschitz_constants_for_the_path_of_five() {
        // Section 6.6: "L1 = sqrt(2) and L2 = 2".
        let g = Graph::path(5).expect("path");
        let b = Boundedness::with_margin(&g, 1.0, 0.01).expect("bounds");
        let c = Constants::consensus(&g, &b);
        assert!((c.l1 - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(c.l2, 2.0);
        assert!((c.l() - 14.0).abs() < 1e-12);
        // λ2 = 2 - 2cos(π/5), λ_max = 2 - 2cos(4π/5).
        let pi = std::f64::consts::PI;
        let (l2, lmax) = (
            2.0 - 2.0 * (pi / 5.0).cos(),
            2.0 - 2.0 * (4.0 * pi / 5.0).cos(),
        );
        let k2 = 2.0 * 5f64.sqrt() * 4.0 * lmax.sqrt() / (l2 * l2);
        assert!((b.k2 - k2).abs() < 1e-9 * k2);
        assert!(c.m > b.k2 && b.k2 > 1.0);
    }

    #[test]
    fn radius_must_exceed_k2_v_max() {
        let g = Graph::path(3).expect("path");
        let k2 = Boundedness::with_margin(&g, 1.0, 0.5).expect("ok").k2;
        let e = Boundedness::new(&g, 2.0, 2.0 * k2).expect_err("R̄ = K2 v_max");
        assert!(matches!(e, AbstractionError::RadiusTooSmall { .. }));
        assert!(e.to_string().contains("must exceed K2·v_max"));
        assert!(Boundedness::new(&g, 2.0, 2.0 * k2 * 1.0001).is_ok());
        assert!(matches!(
            Constants::given(0.0, 1.0, 1.0, &g),
            Err(AbstractionError::NotPositive { name: "M", .. })
        ));
    }

    /// The bound printed in C.3, `M = R̄`, is exceeded on the set X: agent 1
    /// of the path of three with both neighbours displaced by the same `e`.
    #[test]
    fn printed_m_equal_r_bar_is_exceeded_and_the_corrected_m_is_attained() {
        let g = Graph::path(3).expect("path");
        let b = Boundedness::with_margin(&g, 1.0, 0.2).expect("bounds");
        let e = b.r_bar / 2f64.sqrt();
        // x = (0, e, 0) in R^1: x̃ = (x0 - x1, x1 - x2) = (-e, e), ‖x̃‖ = R̄.
        let x = nalgebra::DVector::from_vec(vec![0.0, e, 0.0]);
        let rel = g.incidence().transpose() * &x;
        assert!((rel.norm() - b.r_bar).abs() < 1e-9 * b.r_bar);
        let f1 = (x[0] - x[1]) + (x[2] - x[1]);
        assert!(
            f1.abs() > 1.4 * b.r_bar,
            "‖f_1‖ = {} > R̄ = {}",
            f1.abs(),
            b.r_bar
        );
        let m = Constants::consensus(&g, &b).m;
        assert!((f1.abs() - m).abs() < 1e-9 * m);
    }
}
