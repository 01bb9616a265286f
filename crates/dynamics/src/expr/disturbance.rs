//! [`ExprDisturbance`]: the additive disturbance `δ(t, x)` of (4.1), (D.1b)
//! and (E.4) written as expressions, evaluated on `f64` (disturbances are
//! simulated, never differentiated).

use super::context::{Context, Vector};
use super::error::ExprError;
use super::tape::Tape;

/// `w(t, state)` from expressions in `t`, the state's symbols and `pi` and
/// the named parameters.
///
/// # Example
/// ```
/// use dynamics::expr::ExprDisturbance;
///
/// let w = ExprDisturbance::new(2, &["0.3*cos(t)", "0.05*x1/(1 + x1^2)"], &[] as &[(&str, f64)]).unwrap();
/// let mut out = [0.0; 2];
/// w.eval(0.0, &[1.0, 0.0], &mut out);
/// assert_eq!(out, [0.3, 0.025]);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ExprDisturbance {
    state_dim: usize,
    tape: Tape,
}

impl ExprDisturbance {
    /// For a first-order model `ẋ = f(x, u) + w(t, x)`: one expression per
    /// state component, symbols `t`, `x1..xn`.
    ///
    /// # Errors
    /// As [`super::ExprModel::new`] (`u1` is an unknown symbol here).
    pub fn new<E: AsRef<str>, N: AsRef<str>>(
        state_dim: usize,
        w: &[E],
        params: &[(N, f64)],
    ) -> Result<ExprDisturbance, ExprError> {
        let x = Vector {
            prefix: "x",
            name: "the state",
            dim: state_dim,
        };
        ExprDisturbance::compile(vec![x], state_dim, w, params)
    }

    /// For a second-order model (D.1b) `v̇ = f(x, v) + G u + w(t, x, v)`:
    /// one expression per velocity component, symbols `t`, `x1..xn`,
    /// `v1..vn`; [`ExprDisturbance::eval`] takes the state `[x, v]`.
    ///
    /// # Errors
    /// As [`ExprDisturbance::new`].
    pub fn second_order<E: AsRef<str>, N: AsRef<str>>(
        n: usize,
        w: &[E],
        params: &[(N, f64)],
    ) -> Result<ExprDisturbance, ExprError> {
        let vectors = vec![
            Vector {
                prefix: "x",
                name: "the position",
                dim: n,
            },
            Vector {
                prefix: "v",
                name: "the velocity",
                dim: n,
            },
        ];
        ExprDisturbance::compile(vectors, n, w, params)
    }

    fn compile<E: AsRef<str>, N: AsRef<str>>(
        vectors: Vec<Vector>,
        dim: usize,
        w: &[E],
        params: &[(N, f64)],
    ) -> Result<ExprDisturbance, ExprError> {
        if w.len() != dim {
            return Err(ExprError::Count {
                what: "the disturbance",
                expected: dim,
                found: w.len(),
            });
        }
        let state_dim = vectors.iter().map(|v| v.dim).sum();
        let ctx = Context::new(vectors, true, params)?;
        Ok(ExprDisturbance {
            state_dim,
            tape: Tape::compile(&ctx, w)?,
        })
    }

    /// The length of the state it reads.
    pub fn state_dim(&self) -> usize {
        self.state_dim
    }

    /// The number of components it writes.
    pub fn dim(&self) -> usize {
        self.tape.outputs()
    }

    /// Writes `w(t, state)` into `out`.
    ///
    /// # Panics
    /// When `state` or `out` have the wrong length.
    pub fn eval(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.tape.eval_on_stack(&[state], t, out);
    }
}
