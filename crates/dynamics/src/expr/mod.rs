//! Models and disturbances written as expressions in scenario files, and
//! predicates over named numbers ([`Predicate`], the propositions of
//! `marmot check --log`), e.g.
//! the Section 4.4 agent as
//! `f = ["(0.1 - 0.1*exp(-x2))/(1 + exp(-x2)) + 0.25*x1^2 + 2*u1", "0.25*x1^2 + u2 + 0.1*u2^3"]`.
//!
//! Pipeline: [`lexer`](self) → parser (precedence `+ -` < `* /` < unary
//! minus < `^`, see the grammar in `docs/models.md`) → name resolution and
//! constant folding → a flat [`Tape`] evaluated generically over
//! [`Scalar`](crate::Scalar), so the same compiled expressions give values
//! on `f64` and exact Jacobians on dual numbers.
//!
//! Errors ([`ExprError`]) name the expression (0-based index in the list)
//! and the 1-based character column of the offending token. Non-smooth
//! functions carry the midpoint derivative at their kinks (`abs'(0) = 0`;
//! `min`/`max` at a tie average both arguments).

mod context;
mod disturbance;
mod error;
mod field;
mod function;
mod lexer;
mod model;
mod parser;
mod predicate;
mod tape;

pub use disturbance::ExprDisturbance;
pub use error::{ErrorKind, ExprError, ParameterProblem};
pub use field::ExprField;
pub use lexer::Comparison;
pub use model::ExprModel;
pub use parser::{MAX_DEPTH, MAX_NESTING};
pub use predicate::Predicate;
pub use tape::Tape;
