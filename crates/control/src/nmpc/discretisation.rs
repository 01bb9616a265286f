//! The discretisation of (4.17b): the input held over `[t_k, t_k + h]`,
//! `substeps` classical RK4 steps per period, and the exact Jacobians
//! `A_k = ∂x_{k+1}/∂x_k`, `B_k = ∂x_{k+1}/∂u_k` of that map from forward-mode
//! dual numbers (vector duals, 8 columns per pass).
//!
//! The step is [`dynamics::rk4_step_in`] in buffers allocated once, so the
//! solver's iteration loop never allocates.

use dynamics::{rk4_step_in, Model, Scalar};
use nalgebra::{Const, U1};
use num_dual::DualSVec64;

/// Stage buffers of one RK4 step over the scalar `S`.
#[derive(Debug, Clone)]
pub(crate) struct Rk4<S> {
    buf: Vec<S>,
}

impl<S: Scalar> Rk4<S> {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            buf: vec![S::from(0.0); 5 * n],
        }
    }

    /// One sampling period `[t, t + h]` in `substeps` equal RK4 steps.
    pub(crate) fn period<M: Model>(
        &mut self,
        model: &M,
        t: f64,
        h: f64,
        substeps: usize,
        x: &mut [S],
        u: &[S],
    ) {
        let dt = h / substeps as f64;
        for s in 0..substeps {
            rk4_step_in(model, t + s as f64 * dt, dt, x, u, &mut self.buf);
        }
    }
}

/// Directions per forward-mode pass: the Jacobian columns of `BLOCK`
/// variables are carried together by a vector dual number, so the values are
/// computed once per block instead of once per column.
const BLOCK: usize = 8;

/// A dual number carrying `BLOCK` directional derivatives.
type BlockDual = DualSVec64<BLOCK>;

/// The period map and its Jacobians by forward-mode duals.
#[derive(Debug, Clone)]
pub(crate) struct PeriodJacobian {
    rk4: Rk4<BlockDual>,
    x: Vec<BlockDual>,
    u: Vec<BlockDual>,
}

impl PeriodJacobian {
    pub(crate) fn new(n: usize, m: usize) -> Self {
        Self {
            rk4: Rk4::new(n),
            x: vec![BlockDual::from(0.0); n],
            u: vec![BlockDual::from(0.0); m],
        }
    }

    /// Writes `x⁺ = F(x, u)` into `next`, `A = ∂F/∂x` into `a` and
    /// `B = ∂F/∂u` into `b` (row-major, `n × n` and `n × m`), in
    /// `⌈(n + m)/BLOCK⌉` passes of [`BlockDual`]s.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn eval<M: Model>(
        &mut self,
        model: &M,
        t: f64,
        h: f64,
        substeps: usize,
        x: &[f64],
        u: &[f64],
        next: &mut [f64],
        a: &mut [f64],
        b: &mut [f64],
    ) {
        let (n, m) = (x.len(), u.len());
        for first in (0..n + m).step_by(BLOCK) {
            let seed = |variable: usize, value: f64| {
                let dual = BlockDual::from_re(value);
                if (first..first + BLOCK).contains(&variable) {
                    dual.derivative(variable - first)
                } else {
                    dual
                }
            };
            for (j, (d, &v)) in self.x.iter_mut().zip(x).enumerate() {
                *d = seed(j, v);
            }
            for (j, (d, &v)) in self.u.iter_mut().zip(u).enumerate() {
                *d = seed(n + j, v);
            }
            self.rk4.period(model, t, h, substeps, &mut self.x, &self.u);
            for (i, d) in self.x.iter().enumerate() {
                let eps = d.eps.unwrap_generic(Const::<BLOCK>, U1);
                for (offset, column) in (first..(first + BLOCK).min(n + m)).enumerate() {
                    if column < n {
                        a[i * n + column] = eps[offset];
                    } else {
                        b[i * m + column - n] = eps[offset];
                    }
                }
            }
        }
        for (v, d) in next.iter_mut().zip(&self.x) {
            *v = d.re;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A nonlinear, time-varying test plant.
    struct Pendulum;
    impl Model for Pendulum {
        fn state_dim(&self) -> usize {
            2
        }
        fn input_dim(&self) -> usize {
            1
        }
        fn rhs<S: Scalar>(&self, t: f64, x: &[S], u: &[S], dx: &mut [S]) {
            dx[0] = x[1];
            dx[1] = -x[0].sin() + u[0] * (1.0 + 0.1 * t.cos()) - x[1] * x[1] * 0.1;
        }
    }

    #[test]
    fn period_agrees_bitwise_with_the_reference_rk4_step() {
        let (x0, u) = ([0.3, -0.2], [0.7]);
        let mut mine = x0;
        Rk4::<f64>::new(2).period(&Pendulum, 0.4, 0.1, 3, &mut mine, &u);
        let mut reference = x0;
        for s in 0..3 {
            dynamics::rk4_step(
                &Pendulum,
                0.4 + s as f64 * (0.1 / 3.0),
                0.1 / 3.0,
                &mut reference,
                &u,
            );
        }
        assert_eq!(mine, reference);
    }

    #[test]
    fn jacobian_columns_match_central_differences() {
        let (x0, u) = ([0.3, -0.2], [0.7]);
        let (mut next, mut a, mut b) = ([0.0; 2], [0.0; 4], [0.0; 2]);
        PeriodJacobian::new(2, 1).eval(&Pendulum, 0.4, 0.1, 2, &x0, &u, &mut next, &mut a, &mut b);
        let flow = |x: [f64; 2], u: [f64; 1]| {
            let mut x = x;
            Rk4::<f64>::new(2).period(&Pendulum, 0.4, 0.1, 2, &mut x, &u);
            x
        };
        assert_eq!(next, flow(x0, u));
        let e = 1e-6;
        for j in 0..3 {
            let (mut xp, mut xm, mut up, mut um) = (x0, x0, u, u);
            if j < 2 {
                xp[j] += e;
                xm[j] -= e;
            } else {
                up[0] += e;
                um[0] -= e;
            }
            let (fp, fm) = (flow(xp, up), flow(xm, um));
            for i in 0..2 {
                let fd = (fp[i] - fm[i]) / (2.0 * e);
                let ad = if j < 2 { a[i * 2 + j] } else { b[i] };
                assert!((fd - ad).abs() < 1e-8, "({i},{j}): {fd} vs {ad}");
            }
        }
    }

    /// 5 states and 4 inputs, coupled: 9 Jacobian columns, two blocks.
    struct Chain;
    impl Model for Chain {
        fn state_dim(&self) -> usize {
            5
        }
        fn input_dim(&self) -> usize {
            4
        }
        fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
            for i in 0..5 {
                let next = x[(i + 1) % 5];
                dx[i] = next.sin() * 0.5 - x[i] * x[i] * 0.2 + u[i % 4] * (x[i] * 0.3).cos();
            }
        }
    }

    #[test]
    fn jacobian_blocks_cover_more_columns_than_one_pass() {
        let x0 = [0.3, -0.2, 0.5, 0.1, -0.4];
        let u = [0.7, -0.3, 0.2, 0.4];
        let (mut next, mut a, mut b) = ([0.0; 5], [0.0; 25], [0.0; 20]);
        PeriodJacobian::new(5, 4).eval(&Chain, 0.0, 0.1, 2, &x0, &u, &mut next, &mut a, &mut b);
        let flow = |x: [f64; 5], u: [f64; 4]| {
            let mut x = x;
            Rk4::<f64>::new(5).period(&Chain, 0.0, 0.1, 2, &mut x, &u);
            x
        };
        assert_eq!(next, flow(x0, u));
        let e = 1e-6;
        for j in 0..9 {
            let (mut xp, mut xm, mut up, mut um) = (x0, x0, u, u);
            if j < 5 {
                xp[j] += e;
                xm[j] -= e;
            } else {
                up[j - 5] += e;
                um[j - 5] -= e;
            }
            let (fp, fm) = (flow(xp, up), flow(xm, um));
            for i in 0..5 {
                let fd = (fp[i] - fm[i]) / (2.0 * e);
                let ad = if j < 5 {
                    a[i * 5 + j]
                } else {
                    b[i * 4 + j - 5]
                };
                assert!((fd - ad).abs() < 1e-8, "({i},{j}): {fd} vs {ad}");
            }
        }
    }
}
