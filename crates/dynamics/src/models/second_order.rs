//! The second-order robot of App. D, (D.1a)-(D.1b) without the disturbance
//! (the nominal (D.2a)-(D.2b)):
//!
//! ```text
//! ẋ = v,    v̇ = f(x, v) + G u,      x, v ∈ R^n, u ∈ R^m
//! ```
//!
//! with state `[x, v] ∈ R^{2n}`. The thesis takes `G ∈ R^{n×n}` with
//! `λ_min((G + Gᵀ)/2) ≥ G̲ > 0` (D.3); here `G` may be `n × m`, and checking
//! (D.3) is left to the tube design that needs it.

use super::{finite, ModelError};
use crate::model::{Model, Scalar};

/// A drift `f(x, v) : R^n × R^n → R^n`, generic over the scalar so that its
/// Jacobians come from dual numbers.
pub trait Field {
    /// The dimension `n` of `x`, `v` and `f`.
    fn dim(&self) -> usize;

    /// Writes `f(x, v)` into `out` (all of length `n`).
    fn eval<S: Scalar>(&self, x: &[S], v: &[S], out: &mut [S]);
}

/// `ẋ = v, v̇ = f(x, v) + G u` (D.2).
#[derive(Clone, Debug, PartialEq)]
pub struct SecondOrder<F> {
    field: F,
    /// `G`, row-major, `n × m`.
    g: Vec<f64>,
    inputs: usize,
}

impl<F: Field> SecondOrder<F> {
    /// The model with drift `field` and input matrix `g` given by rows.
    ///
    /// # Errors
    /// When `g` does not have `n` rows of one common length, or has a
    /// non-finite entry.
    pub fn new(field: F, g: &[Vec<f64>]) -> Result<SecondOrder<F>, ModelError> {
        let n = field.dim();
        let m = g.first().map_or(0, Vec::len);
        if g.len() != n || g.iter().any(|r| r.len() != m) {
            return Err(ModelError::Shape {
                what: "G",
                expected: format!("{n} rows of equal length"),
                found: format!(
                    "rows of lengths {:?}",
                    g.iter().map(Vec::len).collect::<Vec<_>>()
                ),
            });
        }
        let flat: Vec<f64> = g.concat();
        finite("G", &flat)?;
        Ok(SecondOrder {
            field,
            g: flat,
            inputs: m,
        })
    }

    /// The drift `f`.
    pub fn field(&self) -> &F {
        &self.field
    }

    /// `G[(i, j)]`.
    pub fn g(&self, i: usize, j: usize) -> f64 {
        self.g[i * self.inputs + j]
    }
}

impl<F: Field> Model for SecondOrder<F> {
    fn state_dim(&self) -> usize {
        2 * self.field.dim()
    }

    fn input_dim(&self) -> usize {
        self.inputs
    }

    fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        let n = self.field.dim();
        let (pos, vel) = x.split_at(n);
        let (dpos, dvel) = dx.split_at_mut(n);
        dpos.copy_from_slice(vel);
        self.field.eval(pos, vel, dvel);
        for (i, d) in dvel.iter_mut().enumerate() {
            let row = &self.g[i * self.inputs..(i + 1) * self.inputs];
            for (gij, uj) in row.iter().zip(u) {
                *d += *uj * *gij;
            }
        }
    }
}

/// A built-in drift: per component a spring, a viscous damper and a
/// quadratic (hydrodynamic) drag,
/// `f_i(x, v) = -k_i x_i - d_i v_i - c_i v_i |v_i|`;
/// `f(0, 0) = 0` and `f` is continuously differentiable, as App. D asks.
#[derive(Clone, Debug, PartialEq)]
pub struct DampedOscillator {
    stiffness: Vec<f64>,
    damping: Vec<f64>,
    drag: Vec<f64>,
}

impl DampedOscillator {
    /// Per-component `k_i`, `d_i`, `c_i` (three vectors of one length `n`).
    ///
    /// # Errors
    /// When the lengths differ or a value is not finite.
    pub fn new(
        stiffness: Vec<f64>,
        damping: Vec<f64>,
        drag: Vec<f64>,
    ) -> Result<DampedOscillator, ModelError> {
        let n = stiffness.len();
        if damping.len() != n || drag.len() != n {
            return Err(ModelError::Shape {
                what: "damped oscillator",
                expected: format!("stiffness, damping and drag of length {n}"),
                found: format!("lengths {n}, {}, {}", damping.len(), drag.len()),
            });
        }
        finite("stiffness", &stiffness)?;
        finite("damping", &damping)?;
        finite("drag", &drag)?;
        Ok(DampedOscillator {
            stiffness,
            damping,
            drag,
        })
    }
}

impl Field for DampedOscillator {
    fn dim(&self) -> usize {
        self.stiffness.len()
    }

    fn eval<S: Scalar>(&self, x: &[S], v: &[S], out: &mut [S]) {
        for i in 0..self.dim() {
            out[i] = -(x[i] * self.stiffness[i] + v[i] * self.damping[i])
                - v[i] * v[i].abs() * self.drag[i];
        }
    }
}
