//! [`ExprModel`]: a first-order plant `ẋ = f(x, u)` (thesis (4.1)/(4.3))
//! whose right-hand side is written as expressions.

use super::context::{Context, Vector};
use super::error::ExprError;
use super::tape::Tape;
use crate::model::{Model, Scalar};

/// `ẋ = f(x, u)` from one expression per state component, in the symbols
/// `x1..xn`, `u1..um`, `pi` and the named parameters. The time `t` is not a
/// symbol of a model: the thesis's nominal dynamics are time-invariant, and
/// time-varying terms belong to the disturbance ([`super::ExprDisturbance`]).
///
/// # Example
/// ```
/// use dynamics::{expr::ExprModel, Model};
///
/// let m = ExprModel::new(1, 1, &["-a*x1 + u1^2"], &[("a", 0.5)]).unwrap();
/// let mut dx = [0.0];
/// m.rhs(0.0, &[2.0], &[3.0], &mut dx);
/// assert_eq!(dx[0], 8.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ExprModel {
    state_dim: usize,
    input_dim: usize,
    tape: Tape,
}

impl ExprModel {
    /// Parses and compiles `f` (one expression per state component).
    ///
    /// # Errors
    /// [`ExprError::Count`] when `f.len() != state_dim`;
    /// [`ExprError::Parameter`] for a bad parameter; [`ExprError::At`] with
    /// the expression's index and the token's column for a syntax error, an
    /// unknown symbol or function, `x3` in a two-state model, or a wrong
    /// number of arguments.
    pub fn new<E: AsRef<str>, N: AsRef<str>>(
        state_dim: usize,
        input_dim: usize,
        f: &[E],
        params: &[(N, f64)],
    ) -> Result<ExprModel, ExprError> {
        if f.len() != state_dim {
            return Err(ExprError::Count {
                what: "the state derivative",
                expected: state_dim,
                found: f.len(),
            });
        }
        let vectors = vec![
            Vector {
                prefix: "x",
                name: "the state",
                dim: state_dim,
            },
            Vector {
                prefix: "u",
                name: "the input",
                dim: input_dim,
            },
        ];
        let ctx = Context::new(vectors, false, params)?;
        Ok(ExprModel {
            state_dim,
            input_dim,
            tape: Tape::compile(&ctx, f)?,
        })
    }

    /// The compiled tape (inputs `[x, u]`), e.g. to evaluate with a
    /// caller-owned scratch buffer.
    pub fn tape(&self) -> &Tape {
        &self.tape
    }
}

impl Model for ExprModel {
    fn state_dim(&self) -> usize {
        self.state_dim
    }

    fn input_dim(&self) -> usize {
        self.input_dim
    }

    fn rhs<S: Scalar>(&self, t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        self.tape.eval_on_stack(&[x, u], t, dx);
    }
}
