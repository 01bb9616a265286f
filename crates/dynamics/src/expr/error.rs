//! Typed errors of the expression language, each placed at an expression
//! (its 0-based index in the list given) and a 1-based character column, so
//! that a scenario loader can point at `file:line:col`.

use thiserror::Error;

/// Why a list of expressions (or its parameters) was refused.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ExprError {
    /// A problem inside one expression.
    #[error("expression {index}, column {column}: {kind}")]
    At {
        /// 0-based position of the expression in the list.
        index: usize,
        /// 1-based character column of the offending token (one past the
        /// end for an expression that ends too early).
        column: usize,
        /// What is wrong.
        kind: ErrorKind,
    },
    /// The list has the wrong length for the declared dimension.
    #[error("{found} expression(s) given for {what} of dimension {expected}")]
    Count {
        /// What the expressions define ("the state derivative", ...).
        what: &'static str,
        /// The declared dimension.
        expected: usize,
        /// The number of expressions given.
        found: usize,
    },
    /// A named parameter cannot be used.
    #[error("parameter `{name}`: {problem}")]
    Parameter {
        /// The parameter's name.
        name: String,
        /// What is wrong with it.
        problem: ParameterProblem,
    },
}

impl ExprError {
    /// The 0-based index of the failing expression, if the error is inside one.
    pub fn index(&self) -> Option<usize> {
        match self {
            ExprError::At { index, .. } => Some(*index),
            _ => None,
        }
    }

    /// The 1-based column of the offending token, if the error is inside an
    /// expression.
    pub fn column(&self) -> Option<usize> {
        match self {
            ExprError::At { column, .. } => Some(*column),
            _ => None,
        }
    }
}

/// What is wrong inside one expression.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ErrorKind {
    /// A character that starts no token.
    #[error("unexpected character `{0}`")]
    UnexpectedChar(char),
    /// A malformed number such as `1e` or `1e+`.
    #[error("malformed number `{0}`")]
    BadNumber(String),
    /// A token where another was expected.
    #[error("expected {expected}, found {found}")]
    Unexpected {
        /// The token found (or "end of expression").
        found: String,
        /// What the grammar allows here.
        expected: &'static str,
    },
    /// A name that is neither a symbol of this context nor a parameter.
    #[error("unknown symbol `{name}`; allowed here: {allowed}")]
    UnknownSymbol {
        /// The name written.
        name: String,
        /// The symbols of the context, e.g. `x1..x2, u1..u2, pi`.
        allowed: String,
    },
    /// A component beyond the declared dimension, such as `x3` in a
    /// two-state model (or `x0`: components are numbered from 1).
    #[error("`{name}` does not exist: {vector} has {dim} component(s), {prefix}1..{prefix}{dim}")]
    OutOfRange {
        /// The name written.
        name: String,
        /// What the vector is ("the state", "the input", ...).
        vector: &'static str,
        /// Its letter.
        prefix: &'static str,
        /// Its dimension.
        dim: usize,
    },
    /// A function name used without arguments, such as `exp + 1`.
    #[error("`{0}` is a function: call it as `{0}(...)`")]
    NotCalled(String),
    /// A call of a name that is not a function.
    #[error("unknown function `{name}`; functions: {known}")]
    UnknownFunction {
        /// The name called.
        name: String,
        /// The function names of the language.
        known: &'static str,
    },
    /// A function called with the wrong number of arguments.
    #[error("`{name}` takes {expected} argument(s), {found} given")]
    Arity {
        /// The function.
        name: String,
        /// "1", "2" or "at least 2".
        expected: &'static str,
        /// The number given.
        found: usize,
    },
    /// A parse tree deeper than the limit that keeps compiling within a
    /// bounded stack (a sum of 300 terms is 300 deep).
    #[error("expression deeper than {0} levels")]
    TooDeep(usize),
    /// Parentheses, calls and signs nested beyond the limit that keeps
    /// parsing within a bounded stack.
    #[error("parentheses, calls and signs nested deeper than {0} levels")]
    TooNested(usize),
}

/// What is wrong with a named parameter.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ParameterProblem {
    /// Not of the form `[A-Za-z_][A-Za-z0-9_]*`.
    #[error("not a name (letters, digits and `_`, starting with a letter or `_`)")]
    NotAName,
    /// Clashes with `t`, `pi`, a function, or a vector component such as `x1`.
    #[error("reserved (it names a symbol or a function of the language)")]
    Reserved,
    /// Defined twice.
    #[error("defined twice")]
    Duplicate,
    /// NaN or infinite.
    #[error("value {0} is not finite")]
    NotFinite(f64),
}
