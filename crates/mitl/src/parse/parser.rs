//! Tokens to a [`Formula`]: operator precedence parsing with explicit stacks.
//!
//! The parser never recurses: pending operators and open parentheses live on
//! a heap stack, operands on another, so no input can overflow the call
//! stack. The depth of the result is capped at [`MAX_DEPTH`] because every
//! consumer of a [`Formula`] (printing, NNF, comparison, drop) recurses on it.

use std::ops::Range;

use super::cursor::Cursor;
use super::error::ParseError;
use super::interval;
use super::lexer::{tokenize, Kind, Token};
use super::MAX_DEPTH;
use crate::formula::Formula;
use crate::interval::Interval;

/// Parses `src` as one complete formula.
pub(crate) fn parse(src: &str) -> Result<Formula, ParseError> {
    let mut parser = Parser {
        cursor: Cursor::new(src, tokenize(src)),
        operands: Vec::new(),
        pending: Vec::new(),
        operators: 0,
        open_parens: 0,
    };
    loop {
        parser.operand()?;
        if !parser.operator()? {
            return parser.finish();
        }
    }
}

/// A prefix operator: binds tighter than every binary one.
#[derive(Clone, Copy)]
enum Unary {
    Not,
    Eventually(Interval),
    Always(Interval),
}

/// A binary operator, with its interval for `U` and `R`.
#[derive(Clone, Copy)]
enum Binary {
    Iff,
    Implies,
    Or,
    And,
    Until(Interval),
    Release(Interval),
}

impl Binary {
    /// Binding strength, loosest first (the table of the module docs).
    fn precedence(self) -> u8 {
        match self {
            Binary::Iff => 1,
            Binary::Implies => 2,
            Binary::Or => 3,
            Binary::And => 4,
            Binary::Until(_) | Binary::Release(_) => 5,
        }
    }

    /// `&&` and `||` group to the left, all others to the right.
    fn right_associative(self) -> bool {
        !matches!(self, Binary::Or | Binary::And)
    }

    /// Whether a pending `self` must be reduced before `next` is pushed.
    fn binds_before(self, next: Binary) -> bool {
        let (mine, theirs) = (self.precedence(), next.precedence());
        mine > theirs || (mine == theirs && !next.right_associative())
    }

    fn build(self, a: Formula, b: Formula) -> Formula {
        match self {
            Binary::Iff => Formula::iff(a, b),
            Binary::Implies => Formula::implies(a, b),
            Binary::Or => Formula::or(a, b),
            Binary::And => Formula::and(a, b),
            Binary::Until(i) => Formula::until(i, a, b),
            Binary::Release(i) => Formula::release(i, a, b),
        }
    }
}

impl Unary {
    fn build(self, a: Formula) -> Formula {
        match self {
            Unary::Not => Formula::not(a),
            Unary::Eventually(i) => Formula::eventually(i, a),
            Unary::Always(i) => Formula::always(i, a),
        }
    }
}

/// An entry of the operator stack, with the span of its token.
enum Pending {
    Open(Range<usize>),
    Unary(Unary, Range<usize>),
    Binary(Binary, Range<usize>),
}

/// A parsed subformula and its depth, tracked to enforce [`MAX_DEPTH`]
/// without walking the tree.
struct Node {
    formula: Formula,
    depth: usize,
}

struct Parser<'s> {
    cursor: Cursor<'s>,
    operands: Vec<Node>,
    pending: Vec<Pending>,
    /// Pending operators (not parentheses): each will be an ancestor of all
    /// that follows it, so the result is at least this deep plus one.
    operators: usize,
    open_parens: usize,
}

impl Parser<'_> {
    /// Reads prefix operators and `(` up to an atom, `true` or `false`.
    fn operand(&mut self) -> Result<(), ParseError> {
        loop {
            let token = self.cursor.bump();
            let leaf = match token.kind {
                Kind::Ident => Formula::atom(self.cursor.text(&token)),
                Kind::True => Formula::True,
                Kind::False => Formula::False,
                Kind::LParen => {
                    self.open(token.span)?;
                    continue;
                }
                Kind::Not | Kind::Eventually | Kind::Always => {
                    self.prefix(&token)?;
                    continue;
                }
                Kind::Until | Kind::Release => return Err(self.keyword_operand(&token)),
                _ => return Err(self.cursor.expected(&token, EXPECTED_FORMULA)),
            };
            self.operands.push(Node {
                formula: leaf,
                depth: 1,
            });
            return Ok(());
        }
    }

    /// Reads `)`s up to a binary operator (pushed, `true`) or the end (`false`).
    fn operator(&mut self) -> Result<bool, ParseError> {
        loop {
            let token = self.cursor.bump();
            let op = match token.kind {
                Kind::RParen => {
                    self.close(&token)?;
                    continue;
                }
                Kind::Eof => return Ok(false),
                Kind::Iff => Binary::Iff,
                Kind::Implies => Binary::Implies,
                Kind::Or => Binary::Or,
                Kind::And => Binary::And,
                Kind::Until => Binary::Until(interval::optional(&mut self.cursor)?),
                Kind::Release => Binary::Release(interval::optional(&mut self.cursor)?),
                _ => return Err(self.no_operator(&token)),
            };
            self.reduce_while(|top| top.binds_before(op))?;
            self.push(Pending::Binary(op, token.span))?;
            return Ok(true);
        }
    }

    /// Reduces everything at the end; an open parenthesis left is unclosed.
    fn finish(mut self) -> Result<Formula, ParseError> {
        self.reduce_while(|_| true)?;
        if let Some(Pending::Open(span)) = self.pending.last() {
            let message = "unclosed `(`: expected a matching `)` before the end of input";
            return Err(ParseError::new(self.cursor.src(), message, span.clone()));
        }
        let end = self.cursor.peek(0).span.clone();
        match (self.operands.pop(), self.operands.is_empty()) {
            (Some(node), true) => Ok(node.formula),
            _ => Err(self.internal(end)),
        }
    }

    /// Pushes `!`, `F I` or `G I`.
    fn prefix(&mut self, token: &Token) -> Result<(), ParseError> {
        let op = match token.kind {
            Kind::Eventually => Unary::Eventually(interval::optional(&mut self.cursor)?),
            Kind::Always => Unary::Always(interval::optional(&mut self.cursor)?),
            _ => Unary::Not,
        };
        self.push(Pending::Unary(op, token.span.clone()))
    }

    /// Pushes an operator, refusing one that makes the result too deep.
    fn push(&mut self, entry: Pending) -> Result<(), ParseError> {
        let span = match &entry {
            Pending::Unary(_, span) | Pending::Binary(_, span) | Pending::Open(span) => span,
        };
        if self.operators + 2 > MAX_DEPTH {
            return Err(too_deep(&self.cursor, span.clone()));
        }
        self.operators += 1;
        self.pending.push(entry);
        Ok(())
    }

    /// Pushes `(`, refusing more than [`MAX_DEPTH`] open at once.
    fn open(&mut self, span: Range<usize>) -> Result<(), ParseError> {
        if self.open_parens >= MAX_DEPTH {
            return Err(too_deep(&self.cursor, span));
        }
        self.open_parens += 1;
        self.pending.push(Pending::Open(span));
        Ok(())
    }

    /// Reduces up to the innermost `(` and removes it.
    fn close(&mut self, token: &Token) -> Result<(), ParseError> {
        self.reduce_while(|_| true)?;
        match self.pending.pop() {
            Some(Pending::Open(_)) => {
                self.open_parens = self.open_parens.saturating_sub(1);
                Ok(())
            }
            _ => Err(self.cursor.fail(
                token,
                "unmatched `)`: there is no open `(` before it".to_string(),
            )),
        }
    }

    /// Reduces pending operators, innermost first, while they bind before the
    /// operator being pushed (`binds` says so for binary ones; prefix
    /// operators always do); stops at `(`.
    fn reduce_while(&mut self, binds: impl Fn(Binary) -> bool) -> Result<(), ParseError> {
        loop {
            match self.pending.last() {
                Some(Pending::Unary(..)) => {}
                Some(Pending::Binary(op, _)) if binds(*op) => {}
                _ => return Ok(()),
            }
            self.reduce()?;
        }
    }

    /// Applies the top pending operator to its operands.
    fn reduce(&mut self) -> Result<(), ParseError> {
        let (node, span) = match self.pending.pop() {
            Some(Pending::Unary(op, span)) => {
                let a = self.pop_operand(&span)?;
                (
                    Node {
                        formula: op.build(a.formula),
                        depth: a.depth + 1,
                    },
                    span,
                )
            }
            Some(Pending::Binary(op, span)) => {
                let b = self.pop_operand(&span)?;
                let a = self.pop_operand(&span)?;
                let depth = a.depth.max(b.depth) + 1;
                (
                    Node {
                        formula: op.build(a.formula, b.formula),
                        depth,
                    },
                    span,
                )
            }
            _ => return Err(self.internal(0..0)),
        };
        self.operators = self.operators.saturating_sub(1);
        if node.depth > MAX_DEPTH {
            return Err(too_deep(&self.cursor, span));
        }
        self.operands.push(node);
        Ok(())
    }

    fn pop_operand(&mut self, span: &Range<usize>) -> Result<Node, ParseError> {
        self.operands
            .pop()
            .ok_or_else(|| self.internal(span.clone()))
    }

    /// The error for a token where a binary operator, `)` or the end belongs.
    fn no_operator(&self, token: &Token) -> ParseError {
        let found = self.cursor.describe(token);
        let message = if self.open_parens == 0 {
            format!(
                "unexpected {found} after a complete formula: expected a binary operator \
                 (`&&`, `||`, `->`, `<->`, `U`, `R`) or the end of input"
            )
        } else {
            format!("expected a binary operator or `)`, found {found}")
        };
        self.cursor.fail(token, message)
    }

    /// The error for `U` or `R` where an operand belongs, which usually
    /// means the user meant an atom of that name.
    fn keyword_operand(&self, token: &Token) -> ParseError {
        let found = self.cursor.describe(token);
        let message = format!(
            "expected {EXPECTED_FORMULA}, found {found}: {found} is a binary operator \
             and cannot name an atom"
        );
        self.cursor.fail(token, message)
    }

    /// A broken invariant of the stacks; unreachable, but reported rather
    /// than panicking because parsing must never panic.
    fn internal(&self, span: Range<usize>) -> ParseError {
        ParseError::new(
            self.cursor.src(),
            "internal parser error: please report this input",
            span,
        )
    }
}

/// What may start a formula, for "expected ..., found ..." messages.
const EXPECTED_FORMULA: &str = "a formula (an atom, `true`, `false`, `(`, `!`, `F` or `G`)";

fn too_deep(cursor: &Cursor<'_>, span: Range<usize>) -> ParseError {
    ParseError::new(
        cursor.src(),
        format!("formula nested too deeply: at most {MAX_DEPTH} levels are supported"),
        span,
    )
}
