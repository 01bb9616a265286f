//! A position in the token stream, and the errors that name what it found.

use super::error::ParseError;
use super::lexer::{Kind, Token, Tokens};

/// The tokens of one source text and how far the parser has read them.
pub(crate) struct Cursor<'s> {
    src: &'s str,
    tokens: Tokens,
    pos: usize,
}

impl<'s> Cursor<'s> {
    /// A cursor before the first token of `src`.
    pub fn new(src: &'s str, tokens: Tokens) -> Cursor<'s> {
        Cursor {
            src,
            tokens,
            pos: 0,
        }
    }

    /// The source text.
    pub fn src(&self) -> &'s str {
        self.src
    }

    /// The `n`-th token ahead; past the last token, the end (or the lexing failure).
    pub fn peek(&self, n: usize) -> &Token {
        self.tokens
            .tokens
            .get(self.pos.saturating_add(n))
            .unwrap_or(&self.tokens.end)
    }

    /// The next token, consumed; the end is never consumed.
    pub fn bump(&mut self) -> Token {
        let token = self.peek(0).clone();
        if self.pos < self.tokens.tokens.len() {
            self.pos += 1;
        }
        token
    }

    /// The source text of `token`.
    pub fn text(&self, token: &Token) -> &'s str {
        self.src.get(token.span.clone()).unwrap_or("")
    }

    /// Whether `token` is the word `inf` or `infty`.
    pub fn is_infinity(&self, token: &Token) -> bool {
        token.kind == Kind::Ident && matches!(self.text(token), "inf" | "infty")
    }

    /// `token` as named in a message.
    pub fn describe(&self, token: &Token) -> String {
        match token.kind {
            Kind::Eof => "the end of input".to_string(),
            Kind::Number => format!("the number `{}`", self.text(token)),
            _ => format!("`{}`", self.text(token)),
        }
    }

    /// An error at `token`, unless lexing failed there: then the lexer's
    /// error, which explains the unreadable character better than any parser
    /// expectation.
    pub fn fail(&self, token: &Token, message: String) -> ParseError {
        match (&token.kind, &self.tokens.error) {
            (Kind::Invalid, Some(error)) => error.clone(),
            _ => ParseError::new(self.src, message, token.span.clone()),
        }
    }

    /// "expected `what`, found `token`".
    pub fn expected(&self, token: &Token, what: &str) -> ParseError {
        self.fail(
            token,
            format!("expected {what}, found {}", self.describe(token)),
        )
    }
}
