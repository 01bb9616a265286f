//! [`ExprField`]: the drift `f(x, v)` of the second-order model (D.1b)
//! written as expressions.

use super::context::{Context, Vector};
use super::error::ExprError;
use super::tape::Tape;
use crate::model::Scalar;
use crate::models::second_order::Field;

/// `f(x, v)`: one expression per velocity component in the symbols
/// `x1..xn`, `v1..vn`, `pi` and the named parameters.
///
/// # Example
/// ```
/// use dynamics::{expr::ExprField, models::Field};
///
/// let f = ExprField::new(1, &["-k*sin(x1) - 0.1*v1"], &[("k", 2.0)]).unwrap();
/// let mut out = [0.0];
/// f.eval(&[0.0], &[1.0], &mut out);
/// assert_eq!(out[0], -0.1);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ExprField {
    dim: usize,
    tape: Tape,
}

impl ExprField {
    /// Parses and compiles `f` (one expression per component, `n` of them).
    ///
    /// # Errors
    /// As [`super::ExprModel::new`].
    pub fn new<E: AsRef<str>, N: AsRef<str>>(
        n: usize,
        f: &[E],
        params: &[(N, f64)],
    ) -> Result<ExprField, ExprError> {
        if f.len() != n {
            return Err(ExprError::Count {
                what: "the velocity derivative",
                expected: n,
                found: f.len(),
            });
        }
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
        let ctx = Context::new(vectors, false, params)?;
        Ok(ExprField {
            dim: n,
            tape: Tape::compile(&ctx, f)?,
        })
    }
}

impl Field for ExprField {
    fn dim(&self) -> usize {
        self.dim
    }

    fn eval<S: Scalar>(&self, x: &[S], v: &[S], out: &mut [S]) {
        self.tape.eval_on_stack(&[x, v], 0.0, out);
    }
}
