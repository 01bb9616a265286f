//! Control-affine or general nonlinear plant models `ẋ = f(t, x, u)`, written
//! once over a generic scalar so that the same code runs on `f64` for
//! simulation and on `num-dual` numbers for exact Jacobians (no finite
//! differences anywhere in Marmot).

use num_dual::DualNum;

/// The scalars a [`Model`] is evaluated on: `f64` and every `num-dual`
/// number over `f64` (`Dual64`, `DualVec64<N>`, `HyperDual64`, ...).
pub trait Scalar: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Scalar for T {}

/// A plant `ẋ = f(t, x, u)` with `x ∈ R^n`, `u ∈ R^m` (thesis (4.1), (D.1),
/// (E.1)-(E.4)).
///
/// Misuse (slices of the wrong length) panics; a model evaluated outside its
/// domain may return non-finite values, which integrators reject.
pub trait Model {
    /// The state dimension `n`.
    fn state_dim(&self) -> usize;

    /// The input dimension `m`.
    fn input_dim(&self) -> usize;

    /// Writes `f(t, x, u)` into `dx` (length `n`).
    fn rhs<S: Scalar>(&self, t: f64, x: &[S], u: &[S], dx: &mut [S]);
}

/// One classical Runge–Kutta 4 step of `ẋ = f(t, x, u)` with `u` held
/// constant over `[t, t + h]` (the piecewise-constant inputs of (4.17)),
/// generic over the scalar so that sensitivities of the step come from the
/// same code. `x` is overwritten with the state at `t + h`. The stages live
/// on the stack for up to 16 states (on the heap beyond).
pub fn rk4_step<M: Model, S: Scalar>(model: &M, t: f64, h: f64, x: &mut [S], u: &[S]) {
    const STACK: usize = 16;
    let n = model.state_dim();
    assert_eq!(
        x.len(),
        n,
        "rk4_step: state of length {} for a model of dimension {n}",
        x.len()
    );
    if n <= STACK {
        let mut buf = [S::from(0.0); 5 * STACK];
        rk4_step_in(model, t, h, x, u, &mut buf[..5 * n]);
    } else {
        rk4_step_in(model, t, h, x, u, &mut vec![S::from(0.0); 5 * n]);
    }
}

/// [`rk4_step`] with the four stages and the stage state in the caller's
/// `buf` (length `5 n`), for loops that must not allocate.
pub fn rk4_step_in<M: Model, S: Scalar>(
    model: &M,
    t: f64,
    h: f64,
    x: &mut [S],
    u: &[S],
    buf: &mut [S],
) {
    let n = x.len();
    let (k1, rest) = buf.split_at_mut(n);
    let (k2, rest) = rest.split_at_mut(n);
    let (k3, rest) = rest.split_at_mut(n);
    let (k4, stage) = rest.split_at_mut(n);
    model.rhs(t, x, u, k1);
    for (s, (xi, ki)) in stage.iter_mut().zip(x.iter().zip(k1.iter())) {
        *s = *xi + *ki * (0.5 * h);
    }
    model.rhs(t + 0.5 * h, stage, u, k2);
    for (s, (xi, ki)) in stage.iter_mut().zip(x.iter().zip(k2.iter())) {
        *s = *xi + *ki * (0.5 * h);
    }
    model.rhs(t + 0.5 * h, stage, u, k3);
    for (s, (xi, ki)) in stage.iter_mut().zip(x.iter().zip(k3.iter())) {
        *s = *xi + *ki * h;
    }
    model.rhs(t + h, stage, u, k4);
    for i in 0..n {
        x[i] += (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * (h / 6.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    /// `ẋ = -x + u`, whose exact flow is `x e^{-h} + u (1 - e^{-h})`.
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

    /// `ẋ_i = -x_i + u` on 20 states takes the heap path; it must give
    /// the stack path's numbers.
    struct Lags(usize);
    impl Model for Lags {
        fn state_dim(&self) -> usize {
            self.0
        }
        fn input_dim(&self) -> usize {
            1
        }
        fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
            for (d, xi) in dx.iter_mut().zip(x) {
                *d = u[0] - *xi;
            }
        }
    }

    #[test]
    fn large_states_step_like_small_ones() {
        let mut big: Vec<f64> = (0..20).map(|i| 0.1 * i as f64).collect();
        rk4_step(&Lags(20), 0.0, 0.1, &mut big, &[2.0]);
        for (i, b) in big.iter().enumerate() {
            let mut one = [0.1 * i as f64];
            rk4_step(&Lag, 0.0, 0.1, &mut one, &[2.0]);
            assert_eq!(*b, one[0]);
        }
    }

    #[test]
    fn rk4_matches_the_exact_flow_and_its_derivative() {
        let h: f64 = 0.1;
        let mut x = [1.0];
        rk4_step(&Lag, 0.0, h, &mut x, &[2.0]);
        let exact = (-h).exp() + 2.0 * (1.0 - (-h).exp());
        assert!((x[0] - exact).abs() < 1e-7, "{} vs {exact}", x[0]);
        let mut xd = [Dual64::from(1.0).derivative()];
        rk4_step(&Lag, 0.0, h, &mut xd, &[Dual64::from(2.0)]);
        assert!((xd[0].eps - (-h).exp()).abs() < 1e-7);
    }
}
