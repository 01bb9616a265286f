//! Exact Jacobians of a [`Model`] by forward-mode automatic differentiation
//! (`num-dual` vector duals), never by finite differences.
//!
//! Continuous time: `A = ∂f/∂x`, `B = ∂f/∂u` at `(t, x, u)`, the Jacobian
//! linearisation of Assumption 4.2 / D.1 and the matrices used for the
//! terminal ingredients of (4.17). Discrete time: the same for one
//! [`rk4_step`] with piecewise-constant input, `x⁺ = φ(x, u)`, which is what
//! a multiple-shooting NMPC linearises.
//!
//! The `n + m` seed directions are processed in chunks of [`CHUNK`] with
//! `DualSVec64<CHUNK>` numbers (which are `Copy`, hence [`Scalar`](crate::Scalar)s), so a
//! model with `n + m ≤ 8` is differentiated in one evaluation of its right-hand
//! side. Matrices are nalgebra `DMatrix<f64>` (column-major storage; index
//! them as `a[(row, col)]`).
//!
//! # Example
//! ```
//! use dynamics::{jacobian::jacobians, Model, Scalar};
//!
//! /// `ẋ = x² + 3u`.
//! struct Quad;
//! impl Model for Quad {
//!     fn state_dim(&self) -> usize { 1 }
//!     fn input_dim(&self) -> usize { 1 }
//!     fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
//!         dx[0] = x[0] * x[0] + u[0] * 3.0;
//!     }
//! }
//! let (a, b) = jacobians(&Quad, 0.0, &[2.0], &[1.0]);
//! assert_eq!((a[(0, 0)], b[(0, 0)]), (4.0, 3.0));
//! ```

use nalgebra::DMatrix;
use num_dual::{DualSVec64, DualStruct};

use crate::model::{rk4_step, Model};

/// How many seed directions one evaluation carries.
pub const CHUNK: usize = 8;

type D = DualSVec64<CHUNK>;

/// Reusable buffers and results: after [`Jacobians::evaluate`] (or
/// [`Jacobians::evaluate_rk4`]) `value`, `a` and `b` hold the value and the
/// Jacobians. Allocated once per model by [`Jacobians::new`]; evaluating
/// allocates nothing (unless the model's `rhs` does, or `rk4_step` runs on
/// more than 16 states).
#[derive(Clone, Debug)]
pub struct Jacobians {
    /// `f(t, x, u)` (or `φ(x, u)` after `evaluate_rk4`), length `n`.
    pub value: Vec<f64>,
    /// `∂f/∂x`, `n × n`.
    pub a: DMatrix<f64>,
    /// `∂f/∂u`, `n × m`.
    pub b: DMatrix<f64>,
    x: Vec<D>,
    u: Vec<D>,
    out: Vec<D>,
}

impl Jacobians {
    /// Buffers for `model`'s dimensions, all zero.
    pub fn new<M: Model>(model: &M) -> Jacobians {
        let (n, m) = (model.state_dim(), model.input_dim());
        let zero = D::from(0.0);
        Jacobians {
            value: vec![0.0; n],
            a: DMatrix::zeros(n, n),
            b: DMatrix::zeros(n, m),
            x: vec![zero; n],
            u: vec![zero; m],
            out: vec![zero; n],
        }
    }

    /// The continuous-time Jacobians `∂f/∂x`, `∂f/∂u` of `ẋ = f(t, x, u)`.
    ///
    /// # Panics
    /// When `x`, `u` or these buffers do not match the model's dimensions.
    pub fn evaluate<M: Model>(&mut self, model: &M, t: f64, x: &[f64], u: &[f64]) {
        self.sweep(model, x, u, |x, u, out| model.rhs(t, x, u, out));
    }

    /// The Jacobians of one RK4 step `x⁺ = φ(x, u)` over `[t, t + h]` with
    /// `u` held constant ([`rk4_step`]): `∂φ/∂x`, `∂φ/∂u`.
    ///
    /// # Panics
    /// As [`Jacobians::evaluate`].
    pub fn evaluate_rk4<M: Model>(&mut self, model: &M, t: f64, h: f64, x: &[f64], u: &[f64]) {
        self.sweep(model, x, u, |x, u, out| {
            out.copy_from_slice(x);
            rk4_step(model, t, h, out, u);
        });
    }

    /// Seeds `CHUNK` of the `n + m` directions at a time and reads the
    /// columns of `[A B]` off the dual parts of `eval`'s output.
    fn sweep<M: Model>(
        &mut self,
        model: &M,
        x: &[f64],
        u: &[f64],
        mut eval: impl FnMut(&[D], &[D], &mut [D]),
    ) {
        let (n, m) = (model.state_dim(), model.input_dim());
        assert!(
            x.len() == n && u.len() == m && self.a.nrows() == n && self.b.ncols() == m,
            "jacobians: x of length {}, u of length {}, buffers {}x{}+{}, model {n}x{m}",
            x.len(),
            u.len(),
            self.a.nrows(),
            self.a.ncols(),
            self.b.ncols()
        );
        for start in (0..(n + m).max(1)).step_by(CHUNK) {
            let seed = |k: usize, v: f64| {
                let d = D::from(v);
                if (start..start + CHUNK).contains(&k) {
                    d.derivative(k - start)
                } else {
                    d
                }
            };
            for (i, xi) in x.iter().enumerate() {
                self.x[i] = seed(i, *xi);
            }
            for (j, uj) in u.iter().enumerate() {
                self.u[j] = seed(n + j, *uj);
            }
            eval(&self.x, &self.u, &mut self.out);
            for (r, o) in self.out.iter().enumerate() {
                self.value[r] = o.re();
                let eps = o.eps.0.as_ref();
                for k in start..(start + CHUNK).min(n + m) {
                    let d = eps.map_or(0.0, |e| e[k - start]);
                    if k < n {
                        self.a[(r, k)] = d;
                    } else {
                        self.b[(r, k - n)] = d;
                    }
                }
            }
        }
    }
}

/// `(∂f/∂x, ∂f/∂u)` of `ẋ = f(t, x, u)` at `(t, x, u)`; allocates its
/// buffers, so prefer [`Jacobians`] in a loop.
///
/// # Panics
/// When `x` or `u` do not match the model's dimensions.
pub fn jacobians<M: Model>(
    model: &M,
    t: f64,
    x: &[f64],
    u: &[f64],
) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut j = Jacobians::new(model);
    j.evaluate(model, t, x, u);
    (j.a, j.b)
}

/// `∂f/∂x` at `(t, x, u)` (see [`jacobians`]).
pub fn state_jacobian<M: Model>(model: &M, t: f64, x: &[f64], u: &[f64]) -> DMatrix<f64> {
    jacobians(model, t, x, u).0
}

/// `∂f/∂u` at `(t, x, u)` (see [`jacobians`]).
pub fn input_jacobian<M: Model>(model: &M, t: f64, x: &[f64], u: &[f64]) -> DMatrix<f64> {
    jacobians(model, t, x, u).1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Scalar;

    /// A model with more than `CHUNK` inputs and states, so several chunks
    /// run: `ẋ_i = x_i x_{i+1} + (i+1) u_i + sin(u_{i+1})` (indices mod n).
    struct Chain(usize);
    impl Model for Chain {
        fn state_dim(&self) -> usize {
            self.0
        }
        fn input_dim(&self) -> usize {
            self.0
        }
        fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
            let n = self.0;
            for i in 0..n {
                let j = (i + 1) % n;
                dx[i] = x[i] * x[j] + u[i] * (i as f64 + 1.0) + u[j].sin();
            }
        }
    }

    #[test]
    fn several_chunks_give_the_analytic_jacobian() {
        let n = 7;
        let x: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 1.0).collect();
        let u: Vec<f64> = (0..n).map(|i| 0.2 * i as f64 + 0.1).collect();
        let (a, b) = jacobians(&Chain(n), 0.0, &x, &u);
        for i in 0..n {
            let j = (i + 1) % n;
            for k in 0..n {
                let da = if k == i { x[j] } else { 0.0 } + if k == j { x[i] } else { 0.0 };
                let db = if k == i { i as f64 + 1.0 } else { 0.0 }
                    + if k == j { u[j].cos() } else { 0.0 };
                assert!((a[(i, k)] - da).abs() < 1e-14, "A[{i},{k}]");
                assert!((b[(i, k)] - db).abs() < 1e-14, "B[{i},{k}]");
            }
        }
    }

    /// `ẋ = -x + u`: one RK4 step is `x⁺ = p(h) x + (1 - p(h)) u` with
    /// `p(h) = 1 - h + h²/2 - h³/6 + h⁴/24`.
    struct Lag;
    impl Model for Lag {
        fn state_dim(&self) -> usize {
            1
        }
        fn input_dim(&self) -> usize {
            1
        }
        fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
            dx[0] = u[0] - x[0];
        }
    }

    #[test]
    fn rk4_step_jacobians_are_the_stability_polynomial() {
        let h: f64 = 0.3;
        let p = 1.0 - h + h * h / 2.0 - h.powi(3) / 6.0 + h.powi(4) / 24.0;
        let mut j = Jacobians::new(&Lag);
        j.evaluate_rk4(&Lag, 0.0, h, &[0.7], &[2.0]);
        assert!((j.a[(0, 0)] - p).abs() < 1e-15);
        assert!((j.b[(0, 0)] - (1.0 - p)).abs() < 1e-15);
        assert!((j.value[0] - (p * 0.7 + (1.0 - p) * 2.0)).abs() < 1e-15);
    }
}
