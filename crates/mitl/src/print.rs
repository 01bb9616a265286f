//! The canonical ASCII text of a formula (the syntax of [`crate::parse()`]).
//!
//! Operators are printed as `true false ! && || -> <-> F G U R`. An interval
//! follows its operator with no space and is printed by [`Interval`]'s
//! `Display` (`F[2,5] green`, `p U[0,3] q`); the unbounded interval `[0,inf)`
//! is omitted (`F p`, `p U q`). `!` touches its operand (`!p`), `F`/`G` are
//! followed by a space (`F p`, since `Fp` would be an atom), binary operators
//! are surrounded by spaces.
//!
//! Parentheses are printed only where the precedences and associativities
//! of [`crate::parse()`] require them, so `parse(&f.to_string()) == Ok(f)` for
//! every formula whose atoms are identifiers other than the keywords and
//! whose depth is at most [`crate::parse::MAX_DEPTH`].

use std::fmt;

use crate::formula::Formula;
use crate::interval::Interval;

impl fmt::Display for Formula {
    /// The canonical text; see the [module docs](crate::print).
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Formula::True => out.write_str("true"),
            Formula::False => out.write_str("false"),
            Formula::Atom(name) => out.write_str(name),
            Formula::Not(a) => {
                out.write_str("!")?;
                operand(out, a, PREFIX)
            }
            Formula::Eventually(i, a) => temporal_prefix(out, "F", i, a),
            Formula::Always(i, a) => temporal_prefix(out, "G", i, a),
            Formula::And(a, b) => binary(out, a, "&&", None, b, AND),
            Formula::Or(a, b) => binary(out, a, "||", None, b, OR),
            Formula::Implies(a, b) => binary(out, a, "->", None, b, IMPLIES),
            Formula::Iff(a, b) => binary(out, a, "<->", None, b, IFF),
            Formula::Until(i, a, b) => binary(out, a, "U", Some(i), b, TEMPORAL),
            Formula::Release(i, a, b) => binary(out, a, "R", Some(i), b, TEMPORAL),
        }
    }
}

// Binding strength of the root operator, loosest first (the table of
// `crate::parse`); leaves bind tightest of all.
const IFF: u8 = 1;
const IMPLIES: u8 = 2;
const OR: u8 = 3;
const AND: u8 = 4;
const TEMPORAL: u8 = 5;
const PREFIX: u8 = 6;
const LEAF: u8 = 7;

fn level(f: &Formula) -> u8 {
    match f {
        Formula::True | Formula::False | Formula::Atom(_) => LEAF,
        Formula::Not(_) | Formula::Eventually(..) | Formula::Always(..) => PREFIX,
        Formula::Until(..) | Formula::Release(..) => TEMPORAL,
        Formula::And(..) => AND,
        Formula::Or(..) => OR,
        Formula::Implies(..) => IMPLIES,
        Formula::Iff(..) => IFF,
    }
}

/// `F I φ` or `G I φ`: the interval against the operator, then a space.
fn temporal_prefix(
    out: &mut fmt::Formatter<'_>,
    op: &str,
    i: &Interval,
    a: &Formula,
) -> fmt::Result {
    out.write_str(op)?;
    interval(out, i)?;
    out.write_str(" ")?;
    operand(out, a, PREFIX)
}

/// `a op I b`. `&&` and `||` group to the left, so a right operand of the
/// same level needs parentheses; all other binary operators group to the
/// right, so a left operand of the same level does.
fn binary(
    out: &mut fmt::Formatter<'_>,
    a: &Formula,
    op: &str,
    i: Option<&Interval>,
    b: &Formula,
    at: u8,
) -> fmt::Result {
    let left_assoc = matches!(at, AND | OR);
    let (a_min, b_min) = if left_assoc {
        (at, at + 1)
    } else {
        (at + 1, at)
    };
    operand(out, a, a_min)?;
    write!(out, " {op}")?;
    if let Some(i) = i {
        interval(out, i)?;
    }
    out.write_str(" ")?;
    operand(out, b, b_min)
}

/// `f`, parenthesised when it binds more loosely than `min`.
fn operand(out: &mut fmt::Formatter<'_>, f: &Formula, min: u8) -> fmt::Result {
    if level(f) < min {
        write!(out, "({f})")
    } else {
        write!(out, "{f}")
    }
}

/// The interval, unless it is the default `[0,inf)`.
fn interval(out: &mut fmt::Formatter<'_>, i: &Interval) -> fmt::Result {
    if i.is_unbounded() {
        Ok(())
    } else {
        write!(out, "{i}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interval::Upper;
    use crate::time::Time;

    fn p(name: &str) -> Formula {
        Formula::atom(name)
    }

    #[test]
    fn prints_minimal_parentheses() {
        let i = Interval::new(
            Time::from_integer(2),
            true,
            Upper::Finite {
                bound: Time::from_integer(5),
                closed: true,
            },
        )
        .expect("legal");
        let u = Interval::UNBOUNDED;
        let cases = [
            (Formula::not(Formula::and(p("a"), p("b"))), "!(a && b)"),
            (Formula::and(Formula::not(p("a")), p("b")), "!a && b"),
            (Formula::eventually(i, p("green")), "F[2,5] green"),
            (Formula::until(i, p("p"), p("q")), "p U[2,5] q"),
            (
                Formula::until(u, Formula::eventually(u, p("p")), p("q")),
                "F p U q",
            ),
            (
                Formula::eventually(u, Formula::until(u, p("p"), p("q"))),
                "F (p U q)",
            ),
            (
                Formula::implies(p("a"), Formula::implies(p("b"), p("c"))),
                "a -> b -> c",
            ),
            (
                Formula::implies(Formula::implies(p("a"), p("b")), p("c")),
                "(a -> b) -> c",
            ),
            (
                Formula::and(p("a"), Formula::and(p("b"), p("c"))),
                "a && (b && c)",
            ),
            (
                Formula::and(Formula::and(p("a"), p("b")), p("c")),
                "a && b && c",
            ),
            (
                Formula::until(u, Formula::release(u, p("a"), p("b")), p("c")),
                "(a R b) U c",
            ),
            (
                Formula::not(Formula::not(Formula::always(u, p("a")))),
                "!!G a",
            ),
        ];
        for (f, text) in cases {
            assert_eq!(f.to_string(), text);
        }
    }
}
