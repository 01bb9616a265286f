//! Characters to tokens: the words, numbers and symbols of MITL text.
//!
//! Aliases are resolved here, so the parser sees one token kind per operator
//! whichever spelling the user chose (`&&`, `&`, `∧` are all [`Kind::And`]).

use std::ops::Range;

use super::error::ParseError;

/// What a token is; its text is the source under its span.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// `[A-Za-z_][A-Za-z0-9_]*` that is no keyword (also `inf`, read as a
    /// bound inside intervals only).
    Ident,
    /// A run of digits, `.`, `/` and letters starting with a digit, `.5` or
    /// `-`: checked by `Time::from_str` only where a number may stand.
    Number,
    /// `true`.
    True,
    /// `false`.
    False,
    /// `!`, `¬`.
    Not,
    /// `&&`, `&`, `∧`.
    And,
    /// `||`, `|`, `∨`.
    Or,
    /// `->`, `→`.
    Implies,
    /// `<->`, `↔`.
    Iff,
    /// `F`, `<>`, `◇`, `eventually`.
    Eventually,
    /// `G`, `[]`, `□`, `always`.
    Always,
    /// `U`, `until`.
    Until,
    /// `R`, `release`.
    Release,
    /// `(`.
    LParen,
    /// `)`.
    RParen,
    /// `[` not immediately followed by `]`.
    LBracket,
    /// `]`.
    RBracket,
    /// `,`.
    Comma,
    /// The end of the text.
    Eof,
    /// Where lexing failed; [`Tokens::error`] says why.
    Invalid,
}

/// A token and where it lies in the source.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Token {
    /// What the token is.
    pub kind: Kind,
    /// Its bytes in the source.
    pub span: Range<usize>,
}

/// The tokens of a text, up to its end or to the first unreadable character.
#[derive(Debug)]
pub(crate) struct Tokens {
    /// The tokens read.
    pub tokens: Vec<Token>,
    /// [`Kind::Eof`] after the last token, or [`Kind::Invalid`] where lexing failed.
    pub end: Token,
    /// Why lexing failed, when `end` is [`Kind::Invalid`].
    ///
    /// The error is kept until the parser reaches it, so that an earlier
    /// syntax error is reported first, as a user reading left to right expects.
    pub error: Option<ParseError>,
}

/// Splits `src` into tokens, stopping at the first character that starts none.
pub(crate) fn tokenize(src: &str) -> Tokens {
    let mut lexer = Lexer { src, pos: 0 };
    let mut tokens = Vec::new();
    loop {
        match lexer.next_token() {
            Ok(Some(token)) => tokens.push(token),
            Ok(None) => {
                // The end is placed right after the last token, so that
                // "found the end of input" points at the line the user was writing.
                let at = tokens.last().map_or(0, |t: &Token| t.span.end);
                let end = Token {
                    kind: Kind::Eof,
                    span: at..at,
                };
                return Tokens {
                    tokens,
                    end,
                    error: None,
                };
            }
            Err(error) => {
                let end = Token {
                    kind: Kind::Invalid,
                    span: error.span.clone(),
                };
                return Tokens {
                    tokens,
                    end,
                    error: Some(error),
                };
            }
        }
    }
}

/// A position in the source.
struct Lexer<'s> {
    src: &'s str,
    pos: usize,
}

impl Lexer<'_> {
    /// The next token, `None` at the end, or why the next character starts none.
    fn next_token(&mut self) -> Result<Option<Token>, ParseError> {
        self.skip_whitespace();
        let start = self.pos;
        let Some(c) = self.peek(0) else {
            return Ok(None);
        };
        let kind = match c {
            c if c.is_ascii_alphabetic() || c == '_' => self.word(),
            c if c.is_ascii_digit() => self.number(),
            '.' | '-' if self.peek(1).is_some_and(|d| d.is_ascii_digit()) => self.number(),
            '-' if self.peek(1) == Some('.') => self.number(),
            _ => self.symbol(c)?,
        };
        Ok(Some(Token {
            kind,
            span: start..self.pos,
        }))
    }

    /// The `n`-th character from the current position.
    fn peek(&self, n: usize) -> Option<char> {
        self.src.get(self.pos..)?.chars().nth(n)
    }

    /// Moves past one character.
    fn bump(&mut self) {
        if let Some(c) = self.peek(0) {
            self.pos += c.len_utf8();
        }
    }

    /// Moves past every character satisfying `keep`.
    fn eat_while(&mut self, keep: impl Fn(char) -> bool) {
        while self.peek(0).is_some_and(&keep) {
            self.bump();
        }
    }

    fn skip_whitespace(&mut self) {
        self.eat_while(char::is_whitespace);
    }

    /// An identifier or keyword, by maximal munch (`Fp` is an atom).
    fn word(&mut self) -> Kind {
        let start = self.pos;
        self.eat_while(|c| c.is_ascii_alphanumeric() || c == '_');
        match self.src.get(start..self.pos).unwrap_or("") {
            "true" => Kind::True,
            "false" => Kind::False,
            "F" | "eventually" => Kind::Eventually,
            "G" | "always" => Kind::Always,
            "U" | "until" => Kind::Until,
            "R" | "release" => Kind::Release,
            _ => Kind::Ident,
        }
    }

    /// A number-like run: letters are included so that `1e3` is reported as
    /// one malformed number rather than as a number followed by an atom.
    fn number(&mut self) -> Kind {
        self.bump();
        self.eat_while(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '/' | '_'));
        Kind::Number
    }

    /// A punctuation token, or an error for a character that starts none.
    fn symbol(&mut self, c: char) -> Result<Kind, ParseError> {
        let two = |this: &Self, s: &str| this.src.get(this.pos..).is_some_and(|r| r.starts_with(s));
        let (kind, len) = match c {
            '(' => (Kind::LParen, 1),
            ')' => (Kind::RParen, 1),
            '[' if self.peek(1) == Some(']') => (Kind::Always, 2),
            '[' => (Kind::LBracket, 1),
            ']' => (Kind::RBracket, 1),
            ',' => (Kind::Comma, 1),
            '!' | '¬' => (Kind::Not, 1),
            '&' if two(self, "&&") => (Kind::And, 2),
            '&' | '∧' => (Kind::And, 1),
            '|' if two(self, "||") => (Kind::Or, 2),
            '|' | '∨' => (Kind::Or, 1),
            '-' if two(self, "->") => (Kind::Implies, 2),
            '<' if two(self, "<->") => (Kind::Iff, 3),
            '<' if two(self, "<>") => (Kind::Eventually, 2),
            '→' => (Kind::Implies, 1),
            '↔' => (Kind::Iff, 1),
            '◇' => (Kind::Eventually, 1),
            '□' => (Kind::Always, 1),
            _ => return Err(self.unknown(c)),
        };
        for _ in 0..len {
            self.bump();
        }
        Ok(kind)
    }

    /// The error for a character that starts no token, with a hint for the
    /// characters that usually begin a misspelt operator.
    fn unknown(&self, c: char) -> ParseError {
        let hint = match c {
            '-' => ": did you mean `->`?",
            '<' => ": did you mean `<->` or `<>`?",
            '=' => ": did you mean `->` or `<->`?",
            '~' => ": write `!` for negation",
            '{' | '}' => ": intervals are written `[a,b]`, `(a,b]`, `[a,b)` or `(a,b)`",
            _ => ": expected an atom, an operator, a parenthesis or an interval",
        };
        let shown = if c.is_control() || c.is_whitespace() {
            c.escape_unicode().to_string()
        } else {
            c.to_string()
        };
        ParseError::new(
            self.src,
            format!("unknown character `{shown}`{hint}"),
            self.pos..self.pos + c.len_utf8(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(src: &str) -> Vec<Kind> {
        let t = tokenize(src);
        t.tokens
            .iter()
            .map(|t| t.kind)
            .chain([t.end.kind])
            .collect()
    }

    #[test]
    fn aliases_become_one_kind() {
        use Kind::*;
        assert_eq!(
            kinds("& && ∧ | || ∨ ! ¬ -> → <-> ↔"),
            [And, And, And, Or, Or, Or, Not, Not, Implies, Implies, Iff, Iff, Eof]
        );
        assert_eq!(
            kinds("F <> ◇ eventually G [] □ always U until R release"),
            [
                Eventually, Eventually, Eventually, Eventually, Always, Always, Always, Always,
                Until, Until, Release, Release, Eof
            ]
        );
    }

    #[test]
    fn brackets_make_always_only_when_adjacent() {
        use Kind::*;
        assert_eq!(kinds("[ ]"), [LBracket, RBracket, Eof]);
        assert_eq!(kinds("[]p"), [Always, Ident, Eof]);
    }

    #[test]
    fn numbers_and_words_munch_maximally() {
        use Kind::*;
        assert_eq!(
            kinds("Fp F p 1e3 .5 3/2 -1"),
            [Ident, Eventually, Ident, Number, Number, Number, Number, Eof]
        );
    }

    #[test]
    fn unknown_characters_stop_lexing() {
        let t = tokenize("p # q");
        assert_eq!(t.end.kind, Kind::Invalid);
        assert_eq!(t.end.span, 2..3);
        assert_eq!(t.tokens.len(), 1);
    }
}
