//! Splits one expression into tokens, each with its 1-based character column.

use super::error::ErrorKind;

/// A token of the expression language.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Tok {
    /// A number literal: `2`, `0.5`, `.5`, `1e-3`, `2.5E+4`.
    Num(f64),
    /// A name: `[A-Za-z_][A-Za-z0-9_]*`.
    Ident(String),
    /// One of `+ - * / ^ ( ) ,`.
    Punct(char),
    /// A comparison of a predicate: `< <= > >= == !=`.
    Cmp(Comparison),
    /// `&&`, in a predicate.
    And,
    /// `||`, in a predicate.
    Or,
    /// The end of the expression.
    End,
}

/// A comparison between two expressions of a predicate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Comparison {
    /// `<`
    Less,
    /// `<=`
    LessEq,
    /// `>`
    Greater,
    /// `>=`
    GreaterEq,
    /// `==`
    Equal,
    /// `!=`
    NotEqual,
}

impl Comparison {
    /// How it is written.
    pub fn symbol(self) -> &'static str {
        match self {
            Comparison::Less => "<",
            Comparison::LessEq => "<=",
            Comparison::Greater => ">",
            Comparison::GreaterEq => ">=",
            Comparison::Equal => "==",
            Comparison::NotEqual => "!=",
        }
    }

    /// Whether `a op b` holds (IEEE: false for a NaN operand, except `!=`).
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Comparison::Less => a < b,
            Comparison::LessEq => a <= b,
            Comparison::Greater => a > b,
            Comparison::GreaterEq => a >= b,
            Comparison::Equal => a == b,
            Comparison::NotEqual => a != b,
        }
    }
}

/// The two-character and one-character operators of predicates.
const OPERATORS: [(&str, Tok); 8] = [
    ("<=", Tok::Cmp(Comparison::LessEq)),
    (">=", Tok::Cmp(Comparison::GreaterEq)),
    ("==", Tok::Cmp(Comparison::Equal)),
    ("!=", Tok::Cmp(Comparison::NotEqual)),
    ("&&", Tok::And),
    ("||", Tok::Or),
    ("<", Tok::Cmp(Comparison::Less)),
    (">", Tok::Cmp(Comparison::Greater)),
];

impl Tok {
    /// How an error message names the token.
    pub(crate) fn describe(&self) -> String {
        match self {
            Tok::Num(v) => format!("number `{v}`"),
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Punct(c) => format!("`{c}`"),
            Tok::Cmp(c) => format!("`{}`", c.symbol()),
            Tok::And => "`&&`".to_string(),
            Tok::Or => "`||`".to_string(),
            Tok::End => "end of expression".to_string(),
        }
    }
}

/// A token and the column of its first character.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Token {
    pub(crate) tok: Tok,
    pub(crate) column: usize,
}

/// The tokens of `src`, ending with [`Tok::End`] at one past the last
/// column; or the first lexical error with its column.
pub(crate) fn tokenize(src: &str) -> Result<Vec<Token>, (usize, ErrorKind)> {
    let chars: Vec<char> = src.chars().collect();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let column = i + 1;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let (value, end) = number(&chars, i).map_err(|k| (column, k))?;
            tokens.push(Token {
                tok: Tok::Num(value),
                column,
            });
            i = end;
        } else if c.is_ascii_alphabetic() || c == '_' {
            let end = (i..chars.len())
                .find(|&j| !(chars[j].is_ascii_alphanumeric() || chars[j] == '_'))
                .unwrap_or(chars.len());
            tokens.push(Token {
                tok: Tok::Ident(chars[i..end].iter().collect()),
                column,
            });
            i = end;
        } else if "+-*/^(),".contains(c) {
            tokens.push(Token {
                tok: Tok::Punct(c),
                column,
            });
            i += 1;
        } else if let Some((text, tok)) = OPERATORS.iter().find(|(text, _)| {
            text.chars()
                .enumerate()
                .all(|(k, o)| chars.get(i + k) == Some(&o))
        }) {
            tokens.push(Token {
                tok: tok.clone(),
                column,
            });
            i += text.len();
        } else {
            return Err((column, ErrorKind::UnexpectedChar(c)));
        }
    }
    tokens.push(Token {
        tok: Tok::End,
        column: chars.len() + 1,
    });
    Ok(tokens)
}

/// Reads `digits* ('.' digits*)? ([eE] [+-]? digits+)?` from `start` (at
/// least one mantissa digit); returns the value and the index after it.
fn number(chars: &[char], start: usize) -> Result<(f64, usize), ErrorKind> {
    let digits = |mut j: usize| {
        while j < chars.len() && chars[j].is_ascii_digit() {
            j += 1;
        }
        j
    };
    let mut end = digits(start);
    let mut mantissa = end - start;
    if end < chars.len() && chars[end] == '.' {
        let after = digits(end + 1);
        mantissa += after - end - 1;
        end = after;
    }
    let text = |end: usize| chars[start..end].iter().collect::<String>();
    if mantissa == 0 {
        return Err(ErrorKind::BadNumber(text(end)));
    }
    if end < chars.len() && (chars[end] == 'e' || chars[end] == 'E') {
        let mut j = end + 1;
        if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
            j += 1;
        }
        let after = digits(j);
        if after == j {
            return Err(ErrorKind::BadNumber(text(after)));
        }
        end = after;
    }
    let s = text(end);
    s.parse::<f64>()
        .map(|v| (v, end))
        .map_err(|_| ErrorKind::BadNumber(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toks(s: &str) -> Vec<Tok> {
        tokenize(s)
            .unwrap_or_else(|e| panic!("{e:?}"))
            .into_iter()
            .map(|t| t.tok)
            .collect()
    }

    #[test]
    fn numbers_names_and_punctuation() {
        assert_eq!(
            toks("1e-3*x12 + .5^_a2"),
            vec![
                Tok::Num(1e-3),
                Tok::Punct('*'),
                Tok::Ident("x12".into()),
                Tok::Punct('+'),
                Tok::Num(0.5),
                Tok::Punct('^'),
                Tok::Ident("_a2".into()),
                Tok::End
            ]
        );
        assert_eq!(
            toks("2.5E+4 3."),
            vec![Tok::Num(2.5e4), Tok::Num(3.0), Tok::End]
        );
    }

    #[test]
    fn predicate_operators() {
        assert_eq!(
            toks("a<=1&&b!=2||c>d"),
            vec![
                Tok::Ident("a".into()),
                Tok::Cmp(Comparison::LessEq),
                Tok::Num(1.0),
                Tok::And,
                Tok::Ident("b".into()),
                Tok::Cmp(Comparison::NotEqual),
                Tok::Num(2.0),
                Tok::Or,
                Tok::Ident("c".into()),
                Tok::Cmp(Comparison::Greater),
                Tok::Ident("d".into()),
                Tok::End
            ]
        );
        assert_eq!(
            tokenize("a = 1").err(),
            Some((3, ErrorKind::UnexpectedChar('=')))
        );
        assert_eq!(
            tokenize("a & b").err(),
            Some((3, ErrorKind::UnexpectedChar('&')))
        );
    }

    #[test]
    fn columns_count_characters() {
        let t = tokenize("θ").err();
        assert_eq!(t, Some((1, ErrorKind::UnexpectedChar('θ'))));
        let t = tokenize("  x1 +").unwrap_or_default();
        assert_eq!(
            t.iter().map(|t| t.column).collect::<Vec<_>>(),
            vec![3, 6, 7]
        );
    }

    #[test]
    fn malformed_numbers() {
        assert_eq!(
            tokenize("1e").err(),
            Some((1, ErrorKind::BadNumber("1e".into())))
        );
        assert_eq!(
            tokenize("x+.").err(),
            Some((3, ErrorKind::BadNumber(".".into())))
        );
        assert_eq!(
            tokenize("2*3e+").err(),
            Some((3, ErrorKind::BadNumber("3e+".into())))
        );
    }
}
