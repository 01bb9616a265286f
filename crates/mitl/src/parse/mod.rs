//! The text syntax of MITL (thesis Section 2.6), as MightyL, Spot and
//! ltl2ba users write it.
//!
//! # Grammar
//!
//! ```text
//! formula  := atom | true | false | ( formula )
//!           | ! formula | F I? formula | G I? formula
//!           | formula (&& | || | -> | <->) formula
//!           | formula (U | R) I? formula
//! I        := [a,b] | (a,b] | [a,b) | (a,b) | [a,inf) | (a,inf)
//! atom     := [A-Za-z_][A-Za-z0-9_]*, except the keywords
//!             F G U R true false eventually always until release
//! ```
//!
//! Bounds are non-negative rationals read by [`Time`](crate::Time)'s
//! `FromStr`: `10`, `1.2`, `.5`, `3/2`. The upper bound may be `inf` or
//! `infty`, and is then open (`inf]` is an error). An operator without an
//! interval has `[0,inf)` ([`Interval::UNBOUNDED`](crate::Interval::UNBOUNDED)).
//! The thesis requires `a < b` (non-punctual, non-empty intervals); so does
//! the parser. Whitespace, newlines included, may stand between any two
//! tokens; words munch maximally, so `Fp` is the atom `Fp`, not `F p`.
//!
//! # Aliases
//!
//! | canonical | also accepted |
//! |-----------|---------------|
//! | `!`       | `¬` |
//! | `&&`      | `&`, `∧` |
//! | `\|\|`    | `\|`, `∨` |
//! | `->`      | `→` |
//! | `<->`     | `↔` |
//! | `F`       | `<>`, `◇`, `eventually` |
//! | `G`       | `[]`, `□`, `always` (`[]` only with `]` right after `[`) |
//! | `U`       | `until` |
//! | `R`       | `release` |
//!
//! # Precedence
//!
//! Loosest first:
//!
//! | level | operators | grouping |
//! |-------|-----------|----------|
//! | 1 | `<->`         | right: `a <-> b <-> c` is `a <-> (b <-> c)` |
//! | 2 | `->`          | right: `a -> b -> c` is `a -> (b -> c)` |
//! | 3 | `\|\|`        | left |
//! | 4 | `&&`          | left |
//! | 5 | `U_I`, `R_I`  | right, one level: `a U b R c` is `a U (b R c)` |
//! | 6 | `!`, `F_I`, `G_I` | prefix, tightest: `F p U q` is `(F p) U q` |
//!
//! `<->` is right associative like `->`, as in Spot. Since `↔` is
//! associative as a boolean connective, either grouping means the same; the
//! choice only fixes the tree, so that printing and parsing agree.
//!
//! # Intervals or parentheses
//!
//! After `F`, `G`, `U` or `R`, a `[` always starts an interval. A `(` starts
//! one when a number follows it (as in `G (1,2] p`), or `inf`/`infty` and a
//! comma (so that `(inf,2)` is reported as a bad lower bound); otherwise it
//! opens a parenthesised formula, as in `G (p)`. No formula starts with a
//! number or with `inf,`, so this is the rule "`(` number `,` bound `)`/`]`"
//! except that a malformed interval gets an interval's error message.
//!
//! # Errors and limits
//!
//! Every error carries a byte span, a line and a column;
//! [`ParseError::render`] shows it under the source line. Parsing never
//! panics and never recurses; results deeper than [`MAX_DEPTH`] (and more
//! than [`MAX_DEPTH`] parentheses open at once) are refused, because the
//! functions that consume formulas recurse on their depth.
//!
//! ```
//! use mitl::{parse, Formula, Interval};
//!
//! let f = parse("G (request -> F[0,5] grant)").unwrap();
//! assert_eq!(f.to_string(), "G (request -> F[0,5] grant)");
//! assert_eq!(parse("[](p)").unwrap(), Formula::always(Interval::UNBOUNDED, Formula::atom("p")));
//!
//! let err = parse("F[2,2] p").unwrap_err();
//! assert_eq!(err.to_string(), "1:2: the interval [2,2] is punctual: MITL requires a < b");
//! ```

mod cursor;
mod error;
mod interval;
mod lexer;
mod parser;

pub use error::ParseError;

use crate::formula::Formula;

/// The deepest formula [`parse`] returns ([`Formula::depth`]; an atom has depth 1).
pub const MAX_DEPTH: usize = 1000;

/// Parses one MITL formula; see the [module docs](self) for the syntax.
///
/// # Errors
///
/// A [`ParseError`] at the first place, left to right, where `src` stops
/// being a prefix of a formula: an unexpected token or end of input, an
/// unclosed `(` or unmatched `)`, a punctual or empty interval, a malformed
/// number, `inf` as a lower bound or closed upper bound, an unknown
/// character, input after a complete formula, or nesting beyond [`MAX_DEPTH`].
///
/// # Complexity
///
/// Linear time and space in the length of `src`.
pub fn parse(src: &str) -> Result<Formula, ParseError> {
    parser::parse(src)
}
