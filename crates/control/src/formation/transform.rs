//! Normalised and transformed errors (Steps I and II of Section 3.4.3).
//!
//! * (3.14)/(3.19) `ξ = e / ρ`;
//! * (3.16a) `ε^p(ξ) = ln((1 + ξ/C_col) / (1 − ξ/C_con))`, defined on
//!   `(−C_col, C_con)`, with `r^p = ∂ε^p/∂ξ = (C_col + C_con)/((C_col + ξ)(C_con − ξ))`;
//! * (3.16b)/(3.21) `ε(ξ) = ln((1 + ξ)/(1 − ξ))` on `(−1, 1)`, with `r = 2/(1 − ξ²)`.
//!
//! Outside their domains the transformations return non-finite values, which
//! makes the integrator reject the trial step.

/// `(ε^p, r^p)` of (3.16a) at `ξ^p`.
pub fn distance(xi: f64, c_col: f64, c_con: f64) -> (f64, f64) {
    let eps = ((1.0 + xi / c_col) / (1.0 - xi / c_con)).ln();
    let r = (c_col + c_con) / ((c_col + xi) * (c_con - xi));
    if eps.is_finite() && r > 0.0 {
        (eps, r)
    } else {
        (f64::NAN, f64::NAN)
    }
}

/// `(ε, r)` of (3.16b) and (3.21a)-(3.21b) at `ξ`.
pub fn unit(xi: f64) -> (f64, f64) {
    let eps = ((1.0 + xi) / (1.0 - xi)).ln();
    let r = 2.0 / (1.0 - xi * xi);
    if eps.is_finite() && r > 0.0 {
        (eps, r)
    } else {
        (f64::NAN, f64::NAN)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn r_is_the_derivative_of_epsilon() {
        let h = 1e-6;
        for xi in [-5.0, -1.0, 0.0, 2.0, 9.0] {
            let fd = (distance(xi + h, 5.25, 9.75).0 - distance(xi - h, 5.25, 9.75).0) / (2.0 * h);
            let r = distance(xi, 5.25, 9.75).1;
            assert!((fd - r).abs() < 1e-6 * r.max(1.0), "{xi}: {fd} vs {r}");
        }
        for xi in [-0.9, -0.2, 0.0, 0.5, 0.99] {
            let fd = (unit(xi + h).0 - unit(xi - h).0) / (2.0 * h);
            let r = unit(xi).1;
            assert!((fd - r).abs() < 1e-5 * r, "{xi}: {fd} vs {r}");
        }
    }

    #[test]
    fn zero_at_zero_odd_and_unbounded_at_the_edges() {
        assert_eq!(distance(0.0, 5.25, 9.75).0, 0.0);
        assert_eq!(unit(0.0), (0.0, 2.0));
        assert!((unit(0.3).0 + unit(-0.3).0).abs() < 1e-15);
        assert!(distance(9.75 - 1e-9, 5.25, 9.75).0 > 15.0);
        assert!(distance(-5.25 + 1e-9, 5.25, 9.75).0 < -15.0);
    }

    #[test]
    fn outside_the_domain_is_not_finite() {
        assert!(unit(1.0).0.is_nan() && unit(-1.5).1.is_nan());
        assert!(distance(9.75, 5.25, 9.75).0.is_nan());
        assert!(distance(-6.0, 5.25, 9.75).1.is_nan());
    }
}
