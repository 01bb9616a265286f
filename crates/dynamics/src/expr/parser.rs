//! Recursive-descent parser from tokens to a parse tree with unresolved
//! names. Grammar (lowest precedence first):
//!
//! ```text
//! expr    := term (('+' | '-') term)*          left-associative
//! term    := unary (('*' | '/') unary)*        left-associative
//! unary   := ('-' | '+') unary | power
//! power   := primary ('^' unary)?              right-associative: 2^3^2 = 2^9
//! primary := number | name | name '(' args ')' | '(' expr ')'
//! args    := (expr (',' expr)*)?
//! ```
//!
//! So `-x^2 = -(x^2)` and `2^-1 = 0.5`, as in mathematics. A predicate
//! joins comparisons of such expressions, `&&` binding tighter than `||`:
//!
//! ```text
//! pred    := conj ('||' conj)*
//! conj    := cmp ('&&' cmp)*
//! cmp     := expr ('<' | '<=' | '>' | '>=' | '==' | '!=') expr
//! ```
//!
//!  The tree depth
//! is limited to [`MAX_DEPTH`] and the nesting of parentheses, calls and
//! signs to [`MAX_NESTING`], so that neither parsing nor compiling nor
//! dropping a hostile input can exhaust the stack (of a 2 MiB test thread
//! in a debug build).

use super::error::ErrorKind;
use super::lexer::{Comparison, Tok, Token};

/// The deepest parse tree accepted (a leaf has depth 1).
pub const MAX_DEPTH: usize = 256;

/// The deepest nesting of parentheses, function calls and unary signs.
pub const MAX_NESTING: usize = 64;

/// A binary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

/// The parse tree: names are resolved later, against a context.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Ast {
    Num(f64),
    Name {
        name: String,
        column: usize,
    },
    Neg(Box<Ast>),
    Binary {
        op: BinOp,
        column: usize,
        lhs: Box<Ast>,
        rhs: Box<Ast>,
    },
    Call {
        name: String,
        column: usize,
        args: Vec<Ast>,
    },
}

/// A parsed predicate: a disjunction of conjunctions of comparisons.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Disjunction(pub(crate) Vec<Vec<(Comparison, Ast, Ast)>>);

type Parsed = Result<(Ast, usize), (usize, ErrorKind)>;

/// Parses a whole token list (ending with [`Tok::End`]).
pub(crate) fn parse(tokens: Vec<Token>) -> Result<Ast, (usize, ErrorKind)> {
    let mut p = Parser {
        tokens,
        pos: 0,
        level: 0,
    };
    let (ast, _) = p.expr()?;
    match p.peek() {
        Tok::End => Ok(ast),
        _ => Err(p.unexpected("an operator (+ - * / ^) or the end of the expression")),
    }
}

/// Parses a whole token list as a predicate; at most [`MAX_DEPTH`]
/// comparisons.
pub(crate) fn parse_predicate(tokens: Vec<Token>) -> Result<Disjunction, (usize, ErrorKind)> {
    let mut p = Parser {
        tokens,
        pos: 0,
        level: 0,
    };
    let mut terms = vec![Vec::new()];
    let mut comparisons = 0;
    loop {
        let (lhs, _) = p.expr()?;
        let Tok::Cmp(op) = *p.peek() else {
            return Err(p.unexpected("a comparison (< <= > >= == !=)"));
        };
        p.bump();
        let (rhs, _) = p.expr()?;
        comparisons += 1;
        if comparisons > MAX_DEPTH {
            return Err((p.column(), ErrorKind::TooDeep(MAX_DEPTH)));
        }
        if let Some(term) = terms.last_mut() {
            term.push((op, lhs, rhs));
        }
        match p.peek() {
            Tok::And => {}
            Tok::Or => terms.push(Vec::new()),
            Tok::End => return Ok(Disjunction(terms)),
            _ => return Err(p.unexpected("an operator, `&&`, `||` or the end of the predicate")),
        }
        p.bump();
    }
}

struct Parser {
    tokens: Vec<Token>,
    pos: usize,
    level: usize,
}

impl Parser {
    fn peek(&self) -> &Tok {
        &self.tokens[self.pos].tok
    }

    fn column(&self) -> usize {
        self.tokens[self.pos].column
    }

    fn bump(&mut self) -> Token {
        let t = self.tokens[self.pos].clone();
        if self.pos + 1 < self.tokens.len() {
            self.pos += 1;
        }
        t
    }

    fn unexpected(&self, expected: &'static str) -> (usize, ErrorKind) {
        (
            self.column(),
            ErrorKind::Unexpected {
                found: self.peek().describe(),
                expected,
            },
        )
    }

    /// Checks the depth of a node whose deepest child has depth `d`.
    fn deeper(d: usize, column: usize) -> Result<usize, (usize, ErrorKind)> {
        if d >= MAX_DEPTH {
            Err((column, ErrorKind::TooDeep(MAX_DEPTH)))
        } else {
            Ok(d + 1)
        }
    }

    /// Runs `f` one nesting level down, refusing to go past [`MAX_NESTING`]
    /// (the error points at the token just consumed, which opened the level).
    fn nested(&mut self, f: impl FnOnce(&mut Parser) -> Parsed) -> Parsed {
        if self.level >= MAX_NESTING {
            let opener = self.tokens[self.pos.saturating_sub(1)].column;
            return Err((opener, ErrorKind::TooNested(MAX_NESTING)));
        }
        self.level += 1;
        let r = f(self);
        self.level -= 1;
        r
    }

    /// A left-associative chain of `next` joined by the operators in `ops`.
    fn chain(&mut self, ops: &[(char, BinOp)], next: fn(&mut Parser) -> Parsed) -> Parsed {
        let (mut lhs, mut depth) = next(self)?;
        while let Some(&(_, op)) = ops.iter().find(|(c, _)| *self.peek() == Tok::Punct(*c)) {
            let column = self.bump().column;
            let (rhs, dr) = next(self)?;
            depth = Parser::deeper(depth.max(dr), column)?;
            lhs = Ast::Binary {
                op,
                column,
                lhs: Box::new(lhs),
                rhs: Box::new(rhs),
            };
        }
        Ok((lhs, depth))
    }

    fn expr(&mut self) -> Parsed {
        self.chain(&[('+', BinOp::Add), ('-', BinOp::Sub)], Parser::term)
    }

    fn term(&mut self) -> Parsed {
        self.chain(&[('*', BinOp::Mul), ('/', BinOp::Div)], Parser::unary)
    }

    fn unary(&mut self) -> Parsed {
        match self.peek() {
            Tok::Punct('-') => {
                let column = self.bump().column;
                let (inner, d) = self.nested(Parser::unary)?;
                Ok((Ast::Neg(Box::new(inner)), Parser::deeper(d, column)?))
            }
            Tok::Punct('+') => {
                self.bump();
                self.nested(Parser::unary)
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Parsed {
        let (base, db) = self.primary()?;
        if *self.peek() != Tok::Punct('^') {
            return Ok((base, db));
        }
        let column = self.bump().column;
        let (exponent, de) = self.nested(Parser::unary)?;
        Ok((
            Ast::Binary {
                op: BinOp::Pow,
                column,
                lhs: Box::new(base),
                rhs: Box::new(exponent),
            },
            Parser::deeper(db.max(de), column)?,
        ))
    }

    fn primary(&mut self) -> Parsed {
        let column = self.column();
        match self.peek().clone() {
            Tok::Num(v) => {
                self.bump();
                Ok((Ast::Num(v), 1))
            }
            Tok::Ident(name) => {
                self.bump();
                if *self.peek() == Tok::Punct('(') {
                    self.bump();
                    self.call(name, column)
                } else {
                    Ok((Ast::Name { name, column }, 1))
                }
            }
            Tok::Punct('(') => {
                self.bump();
                let inner = self.nested(Parser::expr)?;
                self.expect_close()?;
                Ok(inner)
            }
            _ => Err(self.unexpected("a number, a name, `(` or `-`")),
        }
    }

    /// The arguments of `name(` up to and including `)`.
    fn call(&mut self, name: String, column: usize) -> Parsed {
        let mut args = Vec::new();
        let mut depth = 0;
        if *self.peek() == Tok::Punct(')') {
            self.bump();
        } else {
            loop {
                let (arg, d) = self.nested(Parser::expr)?;
                args.push(arg);
                depth = depth.max(d);
                match self.peek() {
                    Tok::Punct(',') => {
                        self.bump();
                    }
                    Tok::Punct(')') => {
                        self.bump();
                        break;
                    }
                    _ => return Err(self.unexpected("`,` or `)`")),
                }
            }
        }
        let depth = Parser::deeper(depth, column)?;
        Ok((Ast::Call { name, column, args }, depth))
    }

    fn expect_close(&mut self) -> Result<(), (usize, ErrorKind)> {
        if *self.peek() == Tok::Punct(')') {
            self.bump();
            Ok(())
        } else {
            Err(self.unexpected("`)`"))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::lexer::tokenize;
    use super::*;

    fn tree(s: &str) -> Ast {
        let toks = tokenize(s).unwrap_or_else(|e| panic!("{e:?}"));
        parse(toks).unwrap_or_else(|e| panic!("{s}: {e:?}"))
    }

    fn num(v: f64) -> Box<Ast> {
        Box::new(Ast::Num(v))
    }

    #[test]
    fn power_binds_tighter_than_unary_minus_and_is_right_associative() {
        let Ast::Neg(inner) = tree("-2^2") else {
            panic!("not a negation")
        };
        assert!(matches!(*inner, Ast::Binary { op: BinOp::Pow, .. }));
        let Ast::Binary { op, lhs, rhs, .. } = tree("2^3^2") else {
            panic!("not binary")
        };
        assert_eq!((op, lhs), (BinOp::Pow, num(2.0)));
        assert!(matches!(*rhs, Ast::Binary { op: BinOp::Pow, .. }));
    }

    #[test]
    fn subtraction_is_left_associative() {
        let Ast::Binary { op, lhs, rhs, .. } = tree("1-2-3") else {
            panic!("not binary")
        };
        assert_eq!((op, rhs), (BinOp::Sub, num(3.0)));
        assert!(matches!(*lhs, Ast::Binary { op: BinOp::Sub, .. }));
    }

    #[test]
    fn deep_inputs_are_refused_not_overflowing() {
        for s in [
            "(".repeat(100_000) + "1",
            "-".repeat(100_000) + "1",
            "1".to_string() + &"+1".repeat(100_000),
            "exp(".repeat(10_000) + "1",
        ] {
            let toks = tokenize(&s).unwrap_or_else(|e| panic!("{e:?}"));
            let err = parse(toks).err().map(|e| e.1);
            assert!(
                matches!(err, Some(ErrorKind::TooDeep(_) | ErrorKind::TooNested(_))),
                "{err:?}"
            );
        }
    }
}
