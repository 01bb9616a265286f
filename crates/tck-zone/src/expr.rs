//! TChecker's expressions and statements, restricted to the subset Marmot
//! emits: guards and invariants are `&&`-conjunctions of clock constraints
//! `x ⋈ c` (`⋈` one of `< <= == >= >`, `c` a constant) and integer formulas
//! (comparisons `== != < <= >= >` of integer terms built from integer
//! literals, integer variables, unary `-`, `+`, `-`, `*`, and `!`, and
//! integer terms standing for "non-zero"); statements are `;`-sequences of
//! `nop`, `clock = constant` and `intvar = term`. TChecker has no `||` (its
//! lexer has no such token): a disjunction is refused, as are diagonal
//! constraints `x - y ⋈ c` (the extrapolation used here would be unsound for
//! them), clocks compared with non-constant terms, `/`, `%`, arrays and
//! `if`/`while`/`local`.

use crate::dbm::Bound;
use crate::system::Syntax;

/// A variable known to the expression parser.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Var {
    /// Clock number `i` (DBM index `i + 1`).
    Clock(usize),
    /// Bounded integer variable number `i`.
    Int(usize),
}

/// An integer term.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Term {
    /// A literal.
    Const(i64),
    /// An integer variable.
    Var(usize),
    /// `-t`.
    Neg(Box<Term>),
    /// `a + b`, `a - b`, `a * b`.
    Arith(Arith, Box<Term>, Box<Term>),
}

/// An arithmetic operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arith {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// `*`.
    Mul,
}

/// A comparison operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cmp {
    /// `==`.
    Eq,
    /// `!=`.
    Ne,
    /// `<`.
    Lt,
    /// `<=`.
    Le,
    /// `>=`.
    Ge,
    /// `>`.
    Gt,
}

/// A formula over the integer variables.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum IntFormula {
    /// The term is non-zero.
    NonZero(Term),
    /// `a ⋈ b`.
    Compare(Cmp, Term, Term),
    /// `!f`.
    Not(Box<IntFormula>),
    /// `f && g && …`.
    And(Vec<IntFormula>),
}

/// A guard or invariant: clock constraints, as DBM constraints
/// `x_i - x_j ≺ c`, and integer formulas, all conjoined.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Guard {
    /// `(i, j, bound)`: `x_i - x_j ≺ c` with DBM indices.
    pub clocks: Vec<(usize, usize, Bound)>,
    /// The integer part.
    pub ints: Vec<IntFormula>,
}

/// One statement of a `do` attribute.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Statement {
    /// `x = c` for clock number `x`.
    Reset(usize, i64),
    /// `v = t` for integer variable number `v`.
    Assign(usize, Term),
}

impl Term {
    /// The value on `ints`; `None` on overflow.
    pub fn eval(&self, ints: &[i64]) -> Option<i64> {
        match self {
            Term::Const(c) => Some(*c),
            Term::Var(v) => Some(ints[*v]),
            Term::Neg(t) => t.eval(ints)?.checked_neg(),
            Term::Arith(op, a, b) => {
                let (a, b) = (a.eval(ints)?, b.eval(ints)?);
                match op {
                    Arith::Add => a.checked_add(b),
                    Arith::Sub => a.checked_sub(b),
                    Arith::Mul => a.checked_mul(b),
                }
            }
        }
    }
}

impl IntFormula {
    /// The truth value on `ints`; an overflowing term makes it false.
    pub fn holds(&self, ints: &[i64]) -> bool {
        match self {
            IntFormula::NonZero(t) => t.eval(ints).is_some_and(|v| v != 0),
            IntFormula::Compare(op, a, b) => match (a.eval(ints), b.eval(ints)) {
                (Some(a), Some(b)) => match op {
                    Cmp::Eq => a == b,
                    Cmp::Ne => a != b,
                    Cmp::Lt => a < b,
                    Cmp::Le => a <= b,
                    Cmp::Ge => a >= b,
                    Cmp::Gt => a > b,
                },
                _ => false,
            },
            IntFormula::Not(f) => !f.holds(ints),
            IntFormula::And(fs) => fs.iter().all(|f| f.holds(ints)),
        }
    }
}

impl Guard {
    /// Whether the integer part holds on `ints`.
    pub fn ints_hold(&self, ints: &[i64]) -> bool {
        self.ints.iter().all(|f| f.holds(ints))
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
enum Tok {
    Int(i64),
    Ident(String),
    Op(&'static str),
}

/// The operators of the subset, longest first where one is a prefix of another.
const OPS: [&str; 15] = [
    "&&", "==", "!=", "<=", ">=", "<", ">", "!", "=", "(", ")", "+", "-", "*", ";",
];

/// The tokens of `text` with their byte offsets.
fn lex(text: &str) -> Result<Vec<(Tok, usize)>, Syntax> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i] as char;
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() {
            let start = i;
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                i += 1;
            }
            let v = text[start..i]
                .parse()
                .map_err(|_| Syntax::at(start, "integer literal out of range"))?;
            out.push((Tok::Int(v), start));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            out.push((Tok::Ident(text[start..i].to_string()), start));
        } else if text[i..].starts_with("||") {
            return Err(Syntax::at(
                i,
                "`||`: TChecker's expressions have no disjunction",
            ));
        } else if let Some(op) = OPS.iter().find(|op| text[i..].starts_with(**op)) {
            out.push((Tok::Op(op), i));
            i += op.len();
        } else {
            let ch = text[i..].chars().next().unwrap_or('?');
            return Err(Syntax::at(i, format!("unexpected character `{ch}`")));
        }
    }
    Ok(out)
}

/// An untyped expression tree, typed afterwards into guards or terms.
#[derive(Debug)]
enum Node {
    Int(i64, usize),
    Name(Var, usize),
    Neg(Box<Node>, usize),
    Not(Box<Node>, usize),
    Bin(&'static str, Box<Node>, Box<Node>, usize),
}

impl Node {
    fn offset(&self) -> usize {
        match self {
            Node::Int(_, o)
            | Node::Name(_, o)
            | Node::Neg(_, o)
            | Node::Not(_, o)
            | Node::Bin(_, _, _, o) => *o,
        }
    }
}

struct Parser<'a> {
    toks: Vec<(Tok, usize)>,
    pos: usize,
    end: usize,
    lookup: &'a dyn Fn(&str) -> Option<Var>,
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|(t, _)| t)
    }

    fn offset(&self) -> usize {
        self.toks.get(self.pos).map_or(self.end, |(_, o)| *o)
    }

    fn eat(&mut self, op: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Op(o)) if *o == op) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    /// `and := cmp ('&&' cmp)*`
    fn and(&mut self) -> Result<Node, Syntax> {
        let mut left = self.cmp()?;
        while let Some(o) = self.at_op(&["&&"]) {
            let right = self.cmp()?;
            left = Node::Bin("&&", Box::new(left), Box::new(right), o);
        }
        Ok(left)
    }

    /// `cmp := sum [op sum]` (comparisons do not chain).
    fn cmp(&mut self) -> Result<Node, Syntax> {
        let left = self.sum()?;
        if let Some((op, o)) = self.at_any(&["==", "!=", "<=", ">=", "<", ">"]) {
            let right = self.sum()?;
            if self.at_any(&["==", "!=", "<=", ">=", "<", ">"]).is_some() {
                return Err(Syntax::at(o, "chained comparisons are outside the subset"));
            }
            return Ok(Node::Bin(op, Box::new(left), Box::new(right), o));
        }
        Ok(left)
    }

    fn sum(&mut self) -> Result<Node, Syntax> {
        let mut left = self.product()?;
        while let Some((op, o)) = self.at_any(&["+", "-"]) {
            let right = self.product()?;
            left = Node::Bin(op, Box::new(left), Box::new(right), o);
        }
        Ok(left)
    }

    fn product(&mut self) -> Result<Node, Syntax> {
        let mut left = self.unary()?;
        while let Some(o) = self.at_op(&["*"]) {
            let right = self.unary()?;
            left = Node::Bin("*", Box::new(left), Box::new(right), o);
        }
        Ok(left)
    }

    fn unary(&mut self) -> Result<Node, Syntax> {
        let o = self.offset();
        if self.eat("-") {
            return Ok(Node::Neg(Box::new(self.unary()?), o));
        }
        if self.eat("!") {
            return Ok(Node::Not(Box::new(self.unary()?), o));
        }
        if self.eat("(") {
            let inner = self.and()?;
            if !self.eat(")") {
                return Err(Syntax::at(self.offset(), "expected `)`"));
            }
            return Ok(inner);
        }
        match self.peek().cloned() {
            Some(Tok::Int(v)) => {
                self.pos += 1;
                Ok(Node::Int(v, o))
            }
            Some(Tok::Ident(name)) => {
                self.pos += 1;
                match (self.lookup)(&name) {
                    Some(v) => Ok(Node::Name(v, o)),
                    None => Err(Syntax::at(
                        o,
                        format!("`{name}` is not a declared clock or integer variable (or is outside the subset)"),
                    )),
                }
            }
            _ => Err(Syntax::at(o, "expected a term")),
        }
    }

    fn at_op(&mut self, ops: &[&'static str]) -> Option<usize> {
        self.at_any(ops).map(|(_, o)| o)
    }

    /// Consumes one of `ops` if it comes next: which, and where.
    fn at_any(&mut self, ops: &[&'static str]) -> Option<(&'static str, usize)> {
        let o = self.offset();
        ops.iter().find(|op| self.eat(op)).map(|&op| (op, o))
    }

    fn finish(&self) -> Result<(), Syntax> {
        if self.pos < self.toks.len() {
            return Err(Syntax::at(self.offset(), "unexpected token"));
        }
        Ok(())
    }
}

fn parser<'a>(text: &str, lookup: &'a dyn Fn(&str) -> Option<Var>) -> Result<Parser<'a>, Syntax> {
    Ok(Parser {
        toks: lex(text)?,
        pos: 0,
        end: text.len(),
        lookup,
    })
}

/// Parses a guard or invariant (offsets in errors are into `text`).
pub(crate) fn parse_guard(
    text: &str,
    lookup: &dyn Fn(&str) -> Option<Var>,
) -> Result<Guard, Syntax> {
    let mut p = parser(text, lookup)?;
    let node = p.and()?;
    p.finish()?;
    let mut guard = Guard::default();
    let mut conjuncts = Vec::new();
    flatten(node, &mut conjuncts);
    for c in conjuncts {
        if mentions_clock(&c) {
            clock_constraint(c, &mut guard.clocks)?;
        } else {
            guard.ints.push(int_formula(c)?);
        }
    }
    Ok(guard)
}

fn flatten(node: Node, out: &mut Vec<Node>) {
    match node {
        Node::Bin("&&", a, b, _) => {
            flatten(*a, out);
            flatten(*b, out);
        }
        other => out.push(other),
    }
}

fn mentions_clock(n: &Node) -> bool {
    match n {
        Node::Int(..) => false,
        Node::Name(v, _) => matches!(v, Var::Clock(_)),
        Node::Neg(a, _) | Node::Not(a, _) => mentions_clock(a),
        Node::Bin(_, a, b, _) => mentions_clock(a) || mentions_clock(b),
    }
}

/// `x ⋈ c` as DBM constraints (clock `x` is DBM index `x + 1`).
fn clock_constraint(n: Node, out: &mut Vec<(usize, usize, Bound)>) -> Result<(), Syntax> {
    let at = n.offset();
    let Node::Bin(op, left, right, o) = n else {
        return Err(Syntax::at(at, "a clock may only appear in a constraint `clock OP constant` at the top level of a conjunction"));
    };
    let Node::Name(Var::Clock(x), _) = *left else {
        return Err(Syntax::at(o, "only `clock OP constant` is in the subset (no diagonal constraints, clock on the left)"));
    };
    let c = constant(&right).ok_or_else(|| {
        Syntax::at(
            o,
            "a clock must be compared with a constant integer expression",
        )
    })?;
    let x = x + 1;
    match op {
        "<" => out.push((x, 0, Bound::lt(c))),
        "<=" => out.push((x, 0, Bound::le(c))),
        ">" => out.push((0, x, Bound::lt(-c))),
        ">=" => out.push((0, x, Bound::le(-c))),
        "==" => {
            out.push((x, 0, Bound::le(c)));
            out.push((0, x, Bound::le(-c)));
        }
        _ => {
            return Err(Syntax::at(
                o,
                format!("`{op}` on a clock is outside the subset"),
            ))
        }
    }
    Ok(())
}

/// The value of a term without variables, if it is one (and does not overflow).
fn constant(n: &Node) -> Option<i64> {
    match n {
        Node::Int(v, _) => Some(*v),
        Node::Neg(a, _) => constant(a)?.checked_neg(),
        Node::Bin(op, a, b, _) => {
            let (a, b) = (constant(a)?, constant(b)?);
            match *op {
                "+" => a.checked_add(b),
                "-" => a.checked_sub(b),
                "*" => a.checked_mul(b),
                _ => None,
            }
        }
        _ => None,
    }
}

fn int_formula(n: Node) -> Result<IntFormula, Syntax> {
    Ok(match n {
        Node::Not(a, _) => IntFormula::Not(Box::new(int_formula(*a)?)),
        Node::Bin("&&", a, b, _) => {
            let mut parts = Vec::new();
            flatten(Node::Bin("&&", a, b, 0), &mut parts);
            IntFormula::And(
                parts
                    .into_iter()
                    .map(int_formula)
                    .collect::<Result<_, _>>()?,
            )
        }
        Node::Bin(op @ ("==" | "!=" | "<" | "<=" | ">=" | ">"), a, b, _) => {
            let cmp = match op {
                "==" => Cmp::Eq,
                "!=" => Cmp::Ne,
                "<" => Cmp::Lt,
                "<=" => Cmp::Le,
                ">=" => Cmp::Ge,
                _ => Cmp::Gt,
            };
            IntFormula::Compare(cmp, term(*a)?, term(*b)?)
        }
        other => IntFormula::NonZero(term(other)?),
    })
}

fn term(n: Node) -> Result<Term, Syntax> {
    Ok(match n {
        Node::Int(v, _) => Term::Const(v),
        Node::Name(Var::Int(v), _) => Term::Var(v),
        Node::Name(Var::Clock(_), o) => {
            return Err(Syntax::at(o, "a clock cannot appear in an integer term"))
        }
        Node::Neg(a, _) => Term::Neg(Box::new(term(*a)?)),
        Node::Bin(op @ ("+" | "-" | "*"), a, b, _) => {
            let op = match op {
                "+" => Arith::Add,
                "-" => Arith::Sub,
                _ => Arith::Mul,
            };
            Term::Arith(op, Box::new(term(*a)?), Box::new(term(*b)?))
        }
        Node::Not(_, o) | Node::Bin(_, _, _, o) => {
            return Err(Syntax::at(o, "a formula cannot be used as an integer term"))
        }
    })
}

/// Parses a `do` attribute.
pub(crate) fn parse_statements(
    text: &str,
    lookup: &dyn Fn(&str) -> Option<Var>,
) -> Result<Vec<Statement>, Syntax> {
    let mut p = parser(text, lookup)?;
    let mut out = Vec::new();
    while p.pos < p.toks.len() {
        let o = p.offset();
        match p.peek().cloned() {
            Some(Tok::Ident(name)) if name == "nop" => p.pos += 1,
            Some(Tok::Ident(name)) => {
                p.pos += 1;
                let var = lookup(&name).ok_or_else(|| {
                    Syntax::at(
                        o,
                        format!("`{name}` is not a declared clock or integer variable"),
                    )
                })?;
                if !p.eat("=") {
                    return Err(Syntax::at(p.offset(), "expected `=`"));
                }
                let value_at = p.offset();
                let value = p.sum()?;
                out.push(match var {
                    Var::Clock(x) => match constant(&value) {
                        Some(c) if c >= 0 => Statement::Reset(x, c),
                        _ => {
                            return Err(Syntax::at(
                                value_at,
                                "a clock may only be set to a non-negative constant",
                            ))
                        }
                    },
                    Var::Int(v) => Statement::Assign(v, term(value)?),
                });
            }
            _ => return Err(Syntax::at(o, "expected an assignment or `nop`")),
        }
        if !p.eat(";") && p.pos < p.toks.len() {
            return Err(Syntax::at(p.offset(), "expected `;`"));
        }
    }
    Ok(out)
}
