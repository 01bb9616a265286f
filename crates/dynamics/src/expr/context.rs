//! The symbols an expression may use and what each resolves to: vector
//! components (`x1..xn`, `u1..um`, `v1..vn`), the time `t` where allowed,
//! the constant `pi`, and named constant parameters (folded at compile time).

use super::error::{ErrorKind, ExprError, ParameterProblem};
use super::function;

/// The letters that name vector components in some context; reserved
/// everywhere so that one parameter table fits every context.
const PREFIXES: [&str; 3] = ["x", "u", "v"];

/// A vector whose components are symbols `prefix1..prefix{dim}`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Vector {
    /// The letter: `x`, `u` or `v`.
    pub(crate) prefix: &'static str,
    /// How messages name it: "the state", "the input", ...
    pub(crate) name: &'static str,
    /// Its dimension.
    pub(crate) dim: usize,
}

/// What a name stands for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Symbol {
    /// Input slot `i` (the vectors' components concatenated, then `t`).
    Input(usize),
    /// A constant.
    Const(f64),
}

/// A compilation context: the vectors (laid out one after another in the
/// input slots), whether `t` follows them, and the parameters.
#[derive(Clone, Debug)]
pub(crate) struct Context {
    vectors: Vec<Vector>,
    time: bool,
    params: Vec<(String, f64)>,
    /// Named inputs (a predicate's columns), laid out before the vectors.
    names: Vec<String>,
}

impl Context {
    /// Checks the parameters: names of the form `[A-Za-z_][A-Za-z0-9_]*`,
    /// not reserved, not repeated, with finite values.
    pub(crate) fn new<N: AsRef<str>>(
        vectors: Vec<Vector>,
        time: bool,
        params: &[(N, f64)],
    ) -> Result<Context, ExprError> {
        let mut checked: Vec<(String, f64)> = Vec::with_capacity(params.len());
        for (name, value) in params {
            let name = name.as_ref();
            let problem = if !is_name(name) {
                Some(ParameterProblem::NotAName)
            } else if is_reserved(name) {
                Some(ParameterProblem::Reserved)
            } else if checked.iter().any(|(n, _)| n == name) {
                Some(ParameterProblem::Duplicate)
            } else if !value.is_finite() {
                Some(ParameterProblem::NotFinite(*value))
            } else {
                None
            };
            if let Some(problem) = problem {
                return Err(ExprError::Parameter {
                    name: name.to_string(),
                    problem,
                });
            }
            checked.push((name.to_string(), *value));
        }
        Ok(Context {
            vectors,
            time,
            params: checked,
            names: Vec::new(),
        })
    }

    /// A context whose inputs are `names`, in order, with `pi` and no time,
    /// vectors or parameters: a name that is no identifier can never be
    /// referred to, and of repeated names the first is used.
    pub(crate) fn named<N: AsRef<str>>(names: &[N]) -> Context {
        Context {
            vectors: Vec::new(),
            time: false,
            params: Vec::new(),
            names: names.iter().map(|n| n.as_ref().to_string()).collect(),
        }
    }

    /// The number of input slots: every vector component, then `t` if allowed.
    pub(crate) fn inputs(&self) -> usize {
        self.names.len()
            + self.vectors.iter().map(|v| v.dim).sum::<usize>()
            + usize::from(self.time)
    }

    /// The slot of `t`, if the context has it.
    pub(crate) fn time_slot(&self) -> Option<usize> {
        self.time.then(|| self.inputs() - 1)
    }

    /// What `name` stands for here.
    pub(crate) fn resolve(&self, name: &str) -> Result<Symbol, ErrorKind> {
        if let Some((_, v)) = self.params.iter().find(|(n, _)| n == name) {
            return Ok(Symbol::Const(*v));
        }
        if name == "pi" {
            return Ok(Symbol::Const(std::f64::consts::PI));
        }
        if let Some(slot) = self.names.iter().position(|n| n == name) {
            return Ok(Symbol::Input(slot));
        }
        if let (Some(slot), "t") = (self.time_slot(), name) {
            return Ok(Symbol::Input(slot));
        }
        let mut base = self.names.len();
        for v in &self.vectors {
            if let Some(k) = component(name, v.prefix) {
                return if (1..=v.dim).contains(&k) {
                    Ok(Symbol::Input(base + k - 1))
                } else {
                    Err(ErrorKind::OutOfRange {
                        name: name.to_string(),
                        vector: v.name,
                        prefix: v.prefix,
                        dim: v.dim,
                    })
                };
            }
            base += v.dim;
        }
        Err(ErrorKind::UnknownSymbol {
            name: name.to_string(),
            allowed: self.allowed(),
        })
    }

    /// The symbols of the context, e.g. `x1..x2, u1, t, pi, a`.
    pub(crate) fn allowed(&self) -> String {
        let mut parts: Vec<String> = self.names.iter().filter(|n| is_name(n)).cloned().collect();
        parts.extend(
            self.vectors
                .iter()
                .filter(|v| v.dim > 0)
                .map(|v| match v.dim {
                    1 => format!("{}1", v.prefix),
                    n => format!("{p}1..{p}{n}", p = v.prefix),
                }),
        );
        if self.time {
            parts.push("t".into());
        }
        parts.push("pi".into());
        parts.extend(self.params.iter().map(|(n, _)| n.clone()));
        parts.join(", ")
    }
}

/// `Some(k)` when `name` is `prefix` followed by the decimal digits of `k`.
fn component(name: &str, prefix: &str) -> Option<usize> {
    let digits = name.strip_prefix(prefix)?;
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some(digits.parse().unwrap_or(usize::MAX))
}

fn is_name(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn is_reserved(name: &str) -> bool {
    name == "t"
        || name == "pi"
        || function::lookup(name).is_some()
        || PREFIXES.iter().any(|p| component(name, p).is_some())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx(params: &[(&str, f64)]) -> Result<Context, ExprError> {
        let x = Vector {
            prefix: "x",
            name: "the state",
            dim: 2,
        };
        let u = Vector {
            prefix: "u",
            name: "the input",
            dim: 1,
        };
        Context::new(vec![x, u], true, params)
    }

    #[test]
    fn slots_follow_the_vectors_then_time() {
        let c = ctx(&[("k", 2.0)]).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c.resolve("x2"), Ok(Symbol::Input(1)));
        assert_eq!(c.resolve("u1"), Ok(Symbol::Input(2)));
        assert_eq!(c.resolve("t"), Ok(Symbol::Input(3)));
        assert_eq!(c.resolve("k"), Ok(Symbol::Const(2.0)));
        assert_eq!(c.allowed(), "x1..x2, u1, t, pi, k");
        assert!(matches!(c.resolve("x0"), Err(ErrorKind::OutOfRange { .. })));
        assert!(matches!(
            c.resolve("v1"),
            Err(ErrorKind::UnknownSymbol { .. })
        ));
        assert!(matches!(
            c.resolve("x99999999999999999999999"),
            Err(ErrorKind::OutOfRange { .. })
        ));
    }

    #[test]
    fn bad_parameters() {
        let problem = |p: &[(&str, f64)]| match ctx(p) {
            Err(ExprError::Parameter { problem, .. }) => Some(problem),
            _ => None,
        };
        assert_eq!(problem(&[("x1", 1.0)]), Some(ParameterProblem::Reserved));
        assert_eq!(problem(&[("v3", 1.0)]), Some(ParameterProblem::Reserved));
        assert_eq!(problem(&[("exp", 1.0)]), Some(ParameterProblem::Reserved));
        assert_eq!(problem(&[("2a", 1.0)]), Some(ParameterProblem::NotAName));
        assert_eq!(problem(&[("", 1.0)]), Some(ParameterProblem::NotAName));
        assert_eq!(
            problem(&[("a", 1.0), ("a", 2.0)]),
            Some(ParameterProblem::Duplicate)
        );
        assert!(matches!(
            problem(&[("a", f64::NAN)]),
            Some(ParameterProblem::NotFinite(_))
        ));
        assert_eq!(problem(&[("x", 1.0), ("u_max", 1.0)]), None);
    }
}
