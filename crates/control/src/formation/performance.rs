//! Performance functions of Section 3.4.2.
//!
//! * (3.11a) `−C_col ρ^p(t) < e^p(t) < C_con ρ^p(t)`, with
//!   `ρ^p(t) = (1 − ρ^p_∞/max(C_col, C_con)) e^{−l^p t} + ρ^p_∞/max(C_col, C_con)`,
//!   so that `ρ^p(0) = 1` and `|e^p| < ρ^p_∞` at steady state;
//! * (3.11b) `|e^q_n(t)| < ρ^q(t) = (ρ^q_0 − ρ^q_∞) e^{−l^q t} + ρ^q_∞`;
//! * (3.12) `C_col = d²_des − d²_col`, `C_con = d²_con − d²_des`;
//! * the velocity functions `ρ^v_{i_m}` of Section 3.4.3 have the same form.

/// `ρ(t) = (ρ₀ − ρ_∞) e^{−l t} + ρ_∞`: smooth, positive, decreasing when `ρ₀ > ρ_∞ > 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExpDecay {
    /// `ρ(0)`.
    pub rho0: f64,
    /// `lim ρ(t)`.
    pub rho_inf: f64,
    /// The rate `l`.
    pub rate: f64,
}

impl ExpDecay {
    /// `ρ(t)`.
    pub fn at(&self, t: f64) -> f64 {
        (self.rho0 - self.rho_inf) * (-self.rate * t).exp() + self.rho_inf
    }

    /// The distance function `ρ^p` of (3.11a).
    pub fn distance(c_col: f64, c_con: f64, rho_p_inf: f64, rate: f64) -> ExpDecay {
        ExpDecay {
            rho0: 1.0,
            rho_inf: rho_p_inf / c_col.max(c_con),
            rate,
        }
    }
}

/// `C_col = d²_des − d²_col` (3.12a).
pub fn c_col(d_des: f64, d_col: f64) -> f64 {
    d_des * d_des - d_col * d_col
}

/// `C_con = d²_con − d²_des` (3.12b).
pub fn c_con(d_des: f64, d_con: f64) -> f64 {
    d_con * d_con - d_des * d_des
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_constants() {
        assert_eq!(c_col(2.5, 1.0), 5.25);
        assert_eq!(c_con(2.5, 4.0), 9.75);
    }

    #[test]
    fn distance_function_starts_at_one_and_settles_below_rho_inf() {
        let rho = ExpDecay::distance(5.25, 9.75, 0.1, 1.0);
        assert_eq!(rho.at(0.0), 1.0);
        let end = rho.at(50.0);
        assert!((end - 0.1 / 9.75).abs() < 1e-15);
        assert!(9.75 * end <= 0.1 + 1e-15 && 5.25 * end < 0.1);
    }

    #[test]
    fn decreasing_and_derivative_by_finite_differences() {
        let rho = ExpDecay {
            rho0: 2.0,
            rho_inf: 0.1,
            rate: 1.5,
        };
        let h = 1e-6;
        for t in [0.0, 0.3, 2.0] {
            let fd = (rho.at(t + h) - rho.at(t)) / h;
            let exact = -1.5 * (2.0 - 0.1) * (-1.5 * t).exp();
            assert!((fd - exact).abs() < 1e-5, "{t}");
            assert!(fd < 0.0);
        }
    }
}
