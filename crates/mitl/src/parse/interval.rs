//! The interval after a temporal operator: `[a,b]`, `(a,b]`, `[a,b)`, `(a,b)`,
//! with `inf` or `infty` as an open upper bound, or nothing for `[0,inf)`.

use std::ops::Range;

use super::cursor::Cursor;
use super::error::ParseError;
use super::lexer::{Kind, Token};
use crate::interval::{Interval, Upper};
use crate::time::Time;

/// The interval at the cursor, or [`Interval::UNBOUNDED`] when none is written.
pub(crate) fn optional(c: &mut Cursor<'_>) -> Result<Interval, ParseError> {
    if starts_interval(c) {
        interval(c)
    } else {
        Ok(Interval::UNBOUNDED)
    }
}

/// Whether the cursor is at an interval rather than at the operand.
///
/// `[` always starts one (`[]` is lexed as □ before this is asked). `(` starts
/// one when a number follows, or `inf`/`infty` and a comma: no formula starts
/// that way, so `G (p)` is □p while `G (1,2] p` has an interval, and a
/// malformed interval such as `G (1,2 p` is reported as one.
fn starts_interval(c: &Cursor<'_>) -> bool {
    match c.peek(0).kind {
        Kind::LBracket => true,
        Kind::LParen => {
            let next = c.peek(1);
            next.kind == Kind::Number || (c.is_infinity(next) && c.peek(2).kind == Kind::Comma)
        }
        _ => false,
    }
}

/// `open lower , upper close`, checked to be non-punctual and non-empty.
fn interval(c: &mut Cursor<'_>) -> Result<Interval, ParseError> {
    let open = c.bump();
    let lower = lower_bound(c)?;
    let comma = c.bump();
    if comma.kind != Kind::Comma {
        return Err(c.expected(&comma, "`,` between the bounds of the interval"));
    }
    let upper = c.bump();
    let bound = upper_bound(c, &upper)?;
    let close = c.bump();
    let closed = match close.kind {
        Kind::RBracket => true,
        Kind::RParen => false,
        _ => return Err(c.expected(&close, "`]` or `)` to close the interval")),
    };
    let upper = match bound {
        Some(bound) => Upper::Finite { bound, closed },
        None if closed => return Err(closed_infinity(c, &upper, &close)),
        None => Upper::Infinite,
    };
    let whole = open.span.start..close.span.end;
    Interval::new(lower, open.kind == Kind::LBracket, upper)
        .map_err(|e| ParseError::new(c.src(), e.to_string(), whole))
}

/// The finite lower bound.
fn lower_bound(c: &mut Cursor<'_>) -> Result<Time, ParseError> {
    let token = c.bump();
    match token.kind {
        Kind::Number => number(c, &token),
        _ if c.is_infinity(&token) => Err(c.fail(
            &token,
            format!(
                "`{}` cannot be the lower bound of an interval: write a number such as `0`",
                c.text(&token)
            ),
        )),
        _ => Err(c.expected(&token, "a number as the lower bound of the interval")),
    }
}

/// The upper bound: `Some` number, or `None` for `inf`/`infty`.
fn upper_bound(c: &Cursor<'_>, token: &Token) -> Result<Option<Time>, ParseError> {
    match token.kind {
        Kind::Number => number(c, token).map(Some),
        _ if c.is_infinity(token) => Ok(None),
        _ => Err(c.expected(
            token,
            "a number, `inf` or `infty` as the upper bound of the interval",
        )),
    }
}

/// The exact value of a number token, or why it is none.
fn number(c: &Cursor<'_>, token: &Token) -> Result<Time, ParseError> {
    c.text(token)
        .parse::<Time>()
        .map_err(|e| ParseError::new(c.src(), e.to_string(), token.span.clone()))
}

/// The error for `inf]`: an infinite bound is never attained.
fn closed_infinity(c: &Cursor<'_>, upper: &Token, close: &Token) -> ParseError {
    let word = c.text(upper);
    let span: Range<usize> = upper.span.start..close.span.end;
    ParseError::new(
        c.src(),
        format!("an infinite upper bound is always open: write `{word})` instead of `{word}]`"),
        span,
    )
}
