//! Well-posed space-time discretizations `(S̄, δt)`: the cell diameter
//! `d_max` of (6.8) and the time step `δt` of (6.9), read (GUIDE.md) as
//! `δt ∈ [τ-, τ+]`, `τ± = ((1-λ)v_max ± sqrt((1-λ)²v_max² - 4 M L d_max)) / (2 M L)`,
//! that is `M L δt² - (1-λ) v_max δt + d_max <= 0`, equivalently
//! `λ v_max + d_max/δt + M L δt <= v_max`.
//!
//! `docs/abstraction.md` shows that this condition bounds the input of the
//! feedback law of [`crate::transition`] by `v_max`.

use crate::boundedness::{positive, Constants};
use crate::error::AbstractionError;

/// Which `δt` of `[τ-, τ+]` [`Discretization::choose`] takes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TimeStep {
    /// `τ+`: the largest reachable ball `λ v_max τ+` and the longest coupling
    /// drift per step, so the most successors; the effort of (6.9) equals
    /// `v_max` (the law's own bound keeps slack, docs/abstraction.md).
    #[default]
    Largest,
    /// `sqrt(d_max / (M L))`, the geometric mean of `τ-` and `τ+`, where the
    /// effort `λ v_max + d_max/δt + M L δt` is least: the most input margin,
    /// but a ball that may not leave the cell (docs/abstraction.md).
    LeastEffort,
}

/// A space-time discretization that satisfies (6.8)-(6.9) for its constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Discretization {
    /// The constants of (C1)-(C3).
    pub constants: Constants,
    /// The design parameter `λ ∈ (0, 1)`.
    pub lambda: f64,
    /// The free-input bound `v_max < M`.
    pub v_max: f64,
    /// The cell diameter `d_max` (6.8).
    pub d_max: f64,
    /// The time step `δt ∈ [τ-, τ+]` (6.9).
    pub dt: f64,
}

/// The parameters shared by every check: validated `λ`, `v_max` against (C1).
fn design(constants: &Constants, lambda: f64, v_max: f64) -> Result<(), AbstractionError> {
    if !(lambda > 0.0 && lambda < 1.0) {
        return Err(AbstractionError::LambdaOutOfRange(lambda));
    }
    positive("v_max", v_max)?;
    finite("M", constants.m, v_max)?;
    finite("M·L", constants.ml(), v_max)?;
    if v_max >= constants.m {
        return Err(AbstractionError::VelocityNotBelowBound {
            m: constants.m,
            v_max,
        });
    }
    Ok(())
}

/// The largest diameter (6.8) admits: `(1-λ)² v_max² / (4 M L)`.
///
/// # Errors
/// `λ ∉ (0, 1)`, `v_max` not positive, or `v_max >= M` (C1).
pub fn largest_diameter(
    constants: &Constants,
    lambda: f64,
    v_max: f64,
) -> Result<f64, AbstractionError> {
    design(constants, lambda, v_max)?;
    let a = (1.0 - lambda) * v_max;
    Ok(a * a / (4.0 * constants.ml()))
}

/// The interval `[τ-, τ+]` of (6.9) for a diameter `d_max`.
///
/// # Errors
/// Those of [`largest_diameter`], `d_max` not positive, or (6.8) violated
/// (negative discriminant), with the largest admissible diameter.
pub fn time_step_interval(
    constants: &Constants,
    lambda: f64,
    v_max: f64,
    d_max: f64,
) -> Result<(f64, f64), AbstractionError> {
    let largest = largest_diameter(constants, lambda, v_max)?;
    positive("d_max", d_max)?;
    let ml = constants.ml();
    let a = (1.0 - lambda) * v_max;
    let discriminant = a * a - 4.0 * ml * d_max;
    if discriminant < 0.0 {
        return Err(AbstractionError::DiameterTooLarge {
            d_max,
            largest,
            v_max,
            lambda,
            ml,
            discriminant,
        });
    }
    finite("(1-λ)²v_max²", a * a, v_max)?;
    finite("4·M·L·d_max", 4.0 * ml * d_max, v_max)?;
    let root = discriminant.sqrt();
    // τ- in the cancellation-free form 2 d / (a + root), equal to (a - root) / (2 M L).
    let (lower, upper) = (2.0 * d_max / (a + root), (a + root) / (2.0 * ml));
    finite("τ+", upper, v_max)?;
    if !(lower.is_finite() && lower > 0.0) {
        return Err(AbstractionError::NotFinite {
            name: "τ-",
            value: lower,
            v_max,
        });
    }
    Ok((lower, upper))
}

/// `Ok` when the derived constant `value` is finite.
fn finite(name: &'static str, value: f64, v_max: f64) -> Result<(), AbstractionError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(AbstractionError::NotFinite { name, value, v_max })
    }
}

impl Discretization {
    /// Checks a user's `(d_max, δt)` against (6.8)-(6.9).
    ///
    /// # Errors
    /// Those of [`time_step_interval`]; `δt` not positive, or outside
    /// `[τ-, τ+]` (the error gives the interval). The test is the polynomial
    /// form `M L δt² - (1-λ) v_max δt + d_max <= 0`, with a relative slack
    /// of `1e-12` for rounding at the interval's ends.
    pub fn check(
        constants: Constants,
        lambda: f64,
        v_max: f64,
        d_max: f64,
        dt: f64,
    ) -> Result<Discretization, AbstractionError> {
        let (lower, upper) = time_step_interval(&constants, lambda, v_max, d_max)?;
        positive("δt", dt)?;
        let ml = constants.ml();
        let effort = ml * dt * dt + d_max;
        let budget = (1.0 - lambda) * v_max * dt;
        if effort - budget > 1e-12 * budget {
            return Err(AbstractionError::TimeStepOutside {
                dt,
                lower,
                upper,
                d_max,
                v_max,
                lambda,
                ml,
            });
        }
        Ok(Discretization {
            constants,
            lambda,
            v_max,
            d_max,
            dt,
        })
    }

    /// Chooses `δt ∈ [τ-, τ+]` for a given diameter by `policy`.
    ///
    /// # Errors
    /// Those of [`time_step_interval`].
    pub fn choose(
        constants: Constants,
        lambda: f64,
        v_max: f64,
        d_max: f64,
        policy: TimeStep,
    ) -> Result<Discretization, AbstractionError> {
        let (lower, upper) = time_step_interval(&constants, lambda, v_max, d_max)?;
        let dt = match policy {
            TimeStep::Largest => upper,
            TimeStep::LeastEffort => (d_max / constants.ml()).sqrt().clamp(lower, upper),
        };
        Discretization::check(constants, lambda, v_max, d_max, dt)
    }

    /// The radius `λ v_max δt` of the ball reachable around the reference
    /// endpoint.
    pub fn radius(&self) -> f64 {
        self.lambda * self.v_max * self.dt
    }

    /// The left side of (6.9) as an effort: `λ v_max + d_max/δt + M L δt`
    /// (at most `v_max`).
    pub fn effort(&self) -> f64 {
        self.lambda * self.v_max + self.d_max / self.dt + self.constants.ml() * self.dt
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::Graph;

    fn unit() -> Constants {
        let g = Graph::path(2).expect("path");
        Constants::given(10.0, 1.0, 1.0, &g).expect("constants")
    }

    #[test]
    fn interval_ends_make_the_effort_exactly_v_max() {
        let c = unit(); // L = 3 + 4 = 7, M L = 70.
        let (lo, hi) = time_step_interval(&c, 0.2, 5.0, 0.01).expect("feasible");
        for dt in [lo, hi] {
            let effort = 0.2 * 5.0 + 0.01 / dt + 70.0 * dt;
            assert!((effort - 5.0).abs() < 1e-12, "{effort}");
        }
        let d = Discretization::choose(c, 0.2, 5.0, 0.01, TimeStep::LeastEffort).expect("chosen");
        assert!(d.dt > lo && d.dt < hi && d.effort() < 5.0);
        let d = Discretization::choose(c, 0.2, 5.0, 0.01, TimeStep::Largest).expect("chosen");
        assert!(d.dt == hi && (d.effort() - 5.0).abs() < 1e-12);
        assert!(Discretization::check(c, 0.2, 5.0, 0.01, lo).is_ok());
        assert!(Discretization::check(c, 0.2, 5.0, 0.01, hi).is_ok());
    }

    #[test]
    fn infeasible_choices_explain_themselves() {
        let c = unit();
        let largest = largest_diameter(&c, 0.2, 5.0).expect("ok");
        assert!((largest - 16.0 / 280.0).abs() < 1e-15);
        let e = time_step_interval(&c, 0.2, 5.0, 2.0 * largest).expect_err("too large");
        let AbstractionError::DiameterTooLarge { largest: l, .. } = e else {
            panic!("{e}")
        };
        assert_eq!(l, largest);
        let e = Discretization::check(c, 0.2, 5.0, 0.01, 0.1).expect_err("δt too large");
        let AbstractionError::TimeStepOutside { lower, upper, .. } = e.clone() else {
            panic!("{e}")
        };
        assert!(upper < 0.1 && lower > 0.0);
        assert!(e.to_string().contains("[τ-, τ+]"));
        assert!(matches!(
            Discretization::check(c, 0.2, 10.0, 0.01, 0.01),
            Err(AbstractionError::VelocityNotBelowBound { .. })
        ));
        assert!(matches!(
            largest_diameter(&c, 1.0, 5.0),
            Err(AbstractionError::LambdaOutOfRange(_))
        ));
    }
}
