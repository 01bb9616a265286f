//! [`Predicate`]: a condition on named numbers, such as the columns of a
//! log's row, e.g. `dist < 0.3` or `abs(x1 - 2) <= 0.1 && v > 0 || done == 1`:
//! comparisons of expressions of the language of this module, joined by
//! `&&` (binding tighter) and `||`. It defines an atomic proposition of a
//! timed word (Def. 2.10) from numeric data: the proposition holds at a
//! sample where the predicate is true.

use super::context::Context;
use super::error::ExprError;
use super::lexer::{tokenize, Comparison};
use super::parser::{parse_predicate, Disjunction};
use super::tape::Tape;

/// A compiled predicate over named inputs.
///
/// # Example
/// ```
/// use dynamics::expr::Predicate;
///
/// let near = Predicate::new("sqrt((x - 1)^2 + y^2) < 0.3 || done == 1", &["x", "y", "done"]).unwrap();
/// assert!(near.holds(&[1.1, 0.2, 0.0]));
/// assert!(!near.holds(&[2.0, 0.0, 0.0]));
/// assert!(near.holds(&[2.0, 0.0, 1.0]));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Predicate {
    /// Both sides of every comparison, in order: output `2k` and `2k + 1`.
    sides: Tape,
    /// Per conjunction, its comparisons (index `k` into the sides).
    terms: Vec<Vec<(Comparison, usize)>>,
}

impl Predicate {
    /// Parses and compiles `text` over the inputs `names` (in the order
    /// [`Predicate::holds`] takes their values), with `pi` and the
    /// functions of the language.
    ///
    /// # Errors
    /// [`ExprError::At`] with index 0 and the column of the offending
    /// token: a syntax error, a name not among `names`, a function called
    /// with the wrong number of arguments, or more than
    /// [`super::MAX_DEPTH`] comparisons.
    pub fn new<N: AsRef<str>>(text: &str, names: &[N]) -> Result<Predicate, ExprError> {
        let at = |(column, kind)| ExprError::At {
            index: 0,
            column,
            kind,
        };
        let Disjunction(parsed) = tokenize(text).and_then(parse_predicate).map_err(at)?;
        let ctx = Context::named(names);
        let trees = parsed.iter().flatten().flat_map(|(_, l, r)| [l, r]);
        let sides = Tape::from_trees(&ctx, trees).map_err(|(_, e)| at(e))?;
        let mut k = 0;
        let terms = parsed
            .iter()
            .map(|term| {
                term.iter()
                    .map(|(op, _, _)| {
                        k += 1;
                        (*op, k - 1)
                    })
                    .collect()
            })
            .collect();
        Ok(Predicate { sides, terms })
    }

    /// Whether the predicate holds at `values` (one per name, in order).
    /// A comparison with a NaN side is false, except `!=`.
    ///
    /// # Panics
    /// When `values` does not have one value per name.
    pub fn holds(&self, values: &[f64]) -> bool {
        let mut sides = vec![0.0; self.sides.outputs()];
        self.sides.eval_on_stack(&[values], 0.0, &mut sides);
        self.terms.iter().any(|term| {
            term.iter()
                .all(|&(op, k)| op.holds(sides[2 * k], sides[2 * k + 1]))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::error::ErrorKind;
    use super::*;

    #[test]
    fn and_binds_tighter_than_or() {
        let p = Predicate::new("a > 0 || a < -1 && b == 2", &["a", "b"]).expect("valid");
        let truth = |a, b| p.holds(&[a, b]);
        assert!(truth(1.0, 0.0));
        assert!(truth(-2.0, 2.0));
        assert!(!truth(-2.0, 3.0));
        assert!(!truth(-0.5, 2.0));
    }

    #[test]
    fn arithmetic_on_both_sides_and_nan_compares_false() {
        let p = Predicate::new("2*x^2 + 1 >= y - 3", &["x", "y"]).expect("valid");
        assert!(p.holds(&[1.0, 6.0]) && !p.holds(&[1.0, 6.5]));
        assert!(!p.holds(&[f64::NAN, 0.0]));
        let ne = Predicate::new("x != 1", &["x"]).expect("valid");
        assert!(ne.holds(&[f64::NAN]) && !ne.holds(&[1.0]));
    }

    #[test]
    fn errors_point_at_the_token() {
        let column = |text: &str| {
            Predicate::new(text, &["dist"])
                .err()
                .and_then(|e| e.column())
        };
        assert_eq!(column("dist"), Some(5), "a comparison is missing");
        assert_eq!(column("dist < 0.3 &&"), Some(14));
        assert_eq!(column("dist < 0.3 0.4"), Some(12));
        let unknown = Predicate::new("dst < 1", &["dist"]).expect_err("unknown");
        assert!(
            matches!(
                &unknown,
                ExprError::At {
                    column: 1,
                    kind: ErrorKind::UnknownSymbol { .. },
                    ..
                }
            ),
            "{unknown}"
        );
        assert!(unknown.to_string().contains("dist"), "{unknown}");
    }
}
