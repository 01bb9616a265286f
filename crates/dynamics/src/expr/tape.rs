//! A list of expressions compiled once to a flat tape: instructions
//! `slot[dst] = op(slot[a], slot[b])` over one array of slots laid out as
//!
//! ```text
//! [ inputs (vector components, then t) | constants | temporaries ]
//! ```
//!
//! Names are resolved and parameters folded at compile time; sub-trees with
//! only constants are folded (with the same [`Op::apply`] the tape uses, so
//! folding never changes a value); `a^2` becomes `a*a`, a constant integer
//! exponent `powi`, another constant exponent `powf`. Common sub-expressions
//! are computed once, within and across the expressions of a list (`exp(-x2)`
//! twice in the Section 4.4 agent's `f1`, `x1^2` in `f1` and `f2`), and a
//! temporary slot is reused after the last use of its value, so a tape needs
//! far fewer temporaries than nodes.
//!
//! Evaluation is generic over [`Scalar`]: [`Tape::eval`] works in a
//! caller-owned scratch slice (no allocation, for `f64` and duals alike);
//! [`Tape::eval_on_stack`] uses a stack array of 16, 32, 64 or 128 slots and
//! falls back to one heap allocation per call only for tapes of more than
//! 128 slots. For `DualSVec64<N>` a slot is `(N + 2)` words, so the largest
//! stack array is about `128 (N + 2) 8` bytes.

use std::collections::HashMap;

use super::context::{Context, Symbol};
use super::error::{ErrorKind, ExprError};
use super::function::{self, Op, FUNCTION_NAMES};
use super::lexer::tokenize;
use super::parser::{parse, Ast, BinOp};
use crate::model::Scalar;

/// A value during compilation: an input, a constant, or the result of
/// node `i` (before registers are allocated).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
enum Loc {
    Input(usize),
    Const(usize),
    Node(usize),
}

/// A compiled value: a compile-time constant or a location.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Val {
    Const(f64),
    At(Loc),
}

/// What identifies a node for common-subexpression elimination.
type Key = (std::mem::Discriminant<Op>, u64, Loc, Loc);

#[derive(Clone, Copy, Debug, PartialEq)]
struct Instr {
    op: Op,
    a: u32,
    b: u32,
    dst: u32,
}

/// Compiled expressions; see the module documentation.
#[derive(Clone, Debug, PartialEq)]
pub struct Tape {
    inputs: usize,
    time_slot: Option<usize>,
    constants: Vec<f64>,
    instrs: Vec<Instr>,
    outputs: Vec<u32>,
    slots: usize,
}

impl Tape {
    /// Parses and compiles `sources` in `ctx`; errors carry the index of
    /// the failing expression and the column of the offending token.
    pub(crate) fn compile<E: AsRef<str>>(ctx: &Context, sources: &[E]) -> Result<Tape, ExprError> {
        let trees = sources
            .iter()
            .enumerate()
            .map(|(index, src)| {
                tokenize(src.as_ref())
                    .and_then(parse)
                    .map_err(|(column, kind)| ExprError::At {
                        index,
                        column,
                        kind,
                    })
            })
            .collect::<Result<Vec<Ast>, ExprError>>()?;
        Tape::from_trees(ctx, trees.iter()).map_err(|(index, (column, kind))| ExprError::At {
            index,
            column,
            kind,
        })
    }

    /// Compiles parsed expressions; an error names the index of the tree
    /// and the column in it.
    pub(crate) fn from_trees<'a>(
        ctx: &Context,
        trees: impl IntoIterator<Item = &'a Ast>,
    ) -> Result<Tape, (usize, (usize, ErrorKind))> {
        let mut c = Compiler::default();
        let mut outputs = Vec::new();
        for (index, ast) in trees.into_iter().enumerate() {
            let val = c.lower(ctx, ast).map_err(|e| (index, e))?;
            outputs.push(match val {
                Val::Const(v) => c.constant(v),
                Val::At(loc) => loc,
            });
        }
        Ok(c.finish(ctx, &outputs))
    }

    /// The number of slots [`Tape::eval`] needs in its scratch.
    pub fn slots(&self) -> usize {
        self.slots
    }

    /// The number of instructions.
    pub fn len(&self) -> usize {
        self.instrs.len()
    }

    /// Whether the tape has no instruction (every output is an input or a
    /// constant).
    pub fn is_empty(&self) -> bool {
        self.instrs.is_empty()
    }

    /// The number of expressions, i.e. of values written by an evaluation.
    pub fn outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Evaluates every expression at the inputs (the context's vectors, in
    /// order, as slices) and time `t`, writing expression `i` to `out[i]`.
    ///
    /// # Panics
    /// When `scratch` is shorter than [`Tape::slots`], the inputs do not
    /// have the context's total length, or `out` is not of length
    /// [`Tape::outputs`].
    pub fn eval<S: Scalar>(&self, inputs: &[&[S]], t: f64, scratch: &mut [S], out: &mut [S]) {
        assert!(scratch.len() >= self.slots, "tape scratch too short");
        assert_eq!(out.len(), self.outputs.len(), "tape output length");
        let mut k = 0;
        for v in inputs {
            // An explicit loop: `copy_from_slice` would call memmove for the
            // few components of a model.
            for (s, x) in scratch[k..k + v.len()].iter_mut().zip(v.iter()) {
                *s = *x;
            }
            k += v.len();
        }
        assert_eq!(
            k + usize::from(self.time_slot.is_some()),
            self.inputs,
            "tape input length"
        );
        if let Some(s) = self.time_slot {
            scratch[s] = S::from(t);
        }
        for (s, c) in scratch[self.inputs..].iter_mut().zip(&self.constants) {
            *s = S::from(*c);
        }
        for i in &self.instrs {
            let (a, b) = (scratch[i.a as usize], scratch[i.b as usize]);
            scratch[i.dst as usize] = i.op.apply(a, b);
        }
        for (o, &s) in out.iter_mut().zip(&self.outputs) {
            *o = scratch[s as usize];
        }
    }

    /// [`Tape::eval`] with a scratch array on the stack (a heap one past
    /// 128 slots).
    pub fn eval_on_stack<S: Scalar>(&self, inputs: &[&[S]], t: f64, out: &mut [S]) {
        match self.slots {
            0..=16 => self.eval_array::<S, 16>(inputs, t, out),
            17..=32 => self.eval_array::<S, 32>(inputs, t, out),
            33..=64 => self.eval_array::<S, 64>(inputs, t, out),
            65..=128 => self.eval_array::<S, 128>(inputs, t, out),
            _ => self.eval(inputs, t, &mut vec![S::from(0.0); self.slots], out),
        }
    }

    fn eval_array<S: Scalar, const K: usize>(&self, inputs: &[&[S]], t: f64, out: &mut [S]) {
        let mut scratch = [S::from(0.0); K];
        self.eval(inputs, t, &mut scratch, out);
    }
}

/// Moves a constant operand of `+ - * /` into the operation, so that the
/// instruction reads one slot and a dual number meets an `f64` (cheaper
/// than a dual with zero derivative). Every rewrite is exact.
fn immediate(op: Op, a: Val, b: Val) -> (Op, Val, Val) {
    match (op, a, b) {
        (Op::Add, Val::Const(c), x) | (Op::Add, x, Val::Const(c)) => (Op::AddC(c), x, x),
        (Op::Mul, Val::Const(c), x) | (Op::Mul, x, Val::Const(c)) => (Op::MulC(c), x, x),
        (Op::Sub, x, Val::Const(c)) => (Op::AddC(-c), x, x),
        (Op::Sub, Val::Const(c), x) => (Op::SubFrom(c), x, x),
        (Op::Div, x, Val::Const(c)) => (Op::DivC(c), x, x),
        (Op::Div, Val::Const(c), x) => (Op::DivFrom(c), x, x),
        _ => (op, a, b),
    }
}

/// Compilation state: constants and the nodes of a DAG, each distinct
/// `(op, a, b)` once (common sub-expressions are shared).
#[derive(Default)]
struct Compiler {
    constants: Vec<f64>,
    /// Constant slot by the constant's bits.
    constant_index: HashMap<u64, usize>,
    nodes: Vec<(Op, Loc, Loc)>,
    index: HashMap<Key, usize>,
}

type Lowered = Result<Val, (usize, ErrorKind)>;

impl Compiler {
    fn constant(&mut self, v: f64) -> Loc {
        let next = self.constants.len();
        let k = *self.constant_index.entry(v.to_bits()).or_insert(next);
        if k == next {
            self.constants.push(v);
        }
        Loc::Const(k)
    }

    fn loc(&mut self, v: Val) -> Loc {
        match v {
            Val::Const(c) => self.constant(c),
            Val::At(l) => l,
        }
    }

    /// `op(a, b)`: folded when both are constants, else the node for
    /// `(op, a, b)`, shared if it exists (operands of commutative
    /// operations are ordered first, which changes no value: IEEE `+`, `*`
    /// and the `min`/`max` of [`Op::apply`] are exactly commutative).
    fn emit(&mut self, op: Op, a: Val, b: Val) -> Val {
        if let (Val::Const(x), Val::Const(y)) = (a, b) {
            return Val::Const(op.apply(x, y));
        }
        let (op, a, b) = immediate(op, a, b);
        let (mut la, mut lb) = (self.loc(a), self.loc(b));
        if matches!(op, Op::Add | Op::Mul | Op::Min | Op::Max) && lb < la {
            std::mem::swap(&mut la, &mut lb);
        }
        let payload = match op {
            Op::Powi(n) => u64::from(n as u32),
            Op::Powf(c)
            | Op::AddC(c)
            | Op::SubFrom(c)
            | Op::MulC(c)
            | Op::DivC(c)
            | Op::DivFrom(c) => c.to_bits(),
            _ => 0,
        };
        let key = (std::mem::discriminant(&op), payload, la, lb);
        let next = self.nodes.len();
        let id = *self.index.entry(key).or_insert(next);
        if id == next {
            self.nodes.push((op, la, lb));
        }
        Val::At(Loc::Node(id))
    }

    fn lower(&mut self, ctx: &Context, ast: &Ast) -> Lowered {
        match ast {
            Ast::Num(v) => Ok(Val::Const(*v)),
            Ast::Name { name, column } => match ctx.resolve(name) {
                Ok(Symbol::Const(v)) => Ok(Val::Const(v)),
                Ok(Symbol::Input(i)) => Ok(Val::At(Loc::Input(i))),
                Err(_) if function::lookup(name).is_some() => {
                    Err((*column, ErrorKind::NotCalled(name.clone())))
                }
                Err(kind) => Err((*column, kind)),
            },
            Ast::Neg(a) => {
                let a = self.lower(ctx, a)?;
                Ok(self.emit(Op::Neg, a, a))
            }
            Ast::Binary { op, lhs, rhs, .. } => {
                let a = self.lower(ctx, lhs)?;
                let b = self.lower(ctx, rhs)?;
                Ok(self.binary(*op, a, b))
            }
            Ast::Call { name, column, args } => self.call(ctx, name, *column, args),
        }
    }

    fn binary(&mut self, op: BinOp, a: Val, b: Val) -> Val {
        match op {
            BinOp::Add => self.emit(Op::Add, a, b),
            BinOp::Sub => self.emit(Op::Sub, a, b),
            BinOp::Mul => self.emit(Op::Mul, a, b),
            BinOp::Div => self.emit(Op::Div, a, b),
            BinOp::Pow => self.power(a, b),
        }
    }

    /// `a^b`, specialised for constant exponents.
    fn power(&mut self, a: Val, b: Val) -> Val {
        match b {
            Val::Const(2.0) => self.emit(Op::Mul, a, a),
            Val::Const(p) if p.fract() == 0.0 && p.abs() <= f64::from(i32::MAX) => {
                self.emit(Op::Powi(p as i32), a, a)
            }
            Val::Const(p) => self.emit(Op::Powf(p), a, a),
            _ => self.emit(Op::Pow, a, b),
        }
    }

    fn call(&mut self, ctx: &Context, name: &str, column: usize, args: &[Ast]) -> Lowered {
        let Some((op, arity)) = function::lookup(name) else {
            return Err((
                column,
                ErrorKind::UnknownFunction {
                    name: name.to_string(),
                    known: FUNCTION_NAMES,
                },
            ));
        };
        if !arity.accepts(args.len()) {
            return Err((
                column,
                ErrorKind::Arity {
                    name: name.to_string(),
                    expected: arity.describe(),
                    found: args.len(),
                },
            ));
        }
        let mut vals = Vec::with_capacity(args.len());
        for a in args {
            vals.push(self.lower(ctx, a)?);
        }
        let first = vals[0];
        Ok(match op {
            Op::Pow => self.power(first, vals[1]),
            _ if vals.len() == 1 => self.emit(op, first, first),
            _ => vals[1..]
                .iter()
                .fold(first, |acc, &v| self.emit(op, acc, v)),
        })
    }

    /// Allocates registers (a node's register is freed after its last
    /// use; outputs live to the end), lays the slots out and rewrites
    /// locations as slot indices.
    fn finish(self, ctx: &Context, outputs: &[Loc]) -> Tape {
        let n = self.nodes.len();
        let mut last_use = vec![0; n];
        for (j, &(_, a, b)) in self.nodes.iter().enumerate() {
            for l in [a, b] {
                if let Loc::Node(i) = l {
                    last_use[i] = j;
                }
            }
        }
        for l in outputs {
            if let Loc::Node(i) = l {
                last_use[*i] = usize::MAX;
            }
        }
        let mut reg = vec![0; n];
        let (mut free, mut temps) = (Vec::new(), 0);
        for (j, &(_, a, b)) in self.nodes.iter().enumerate() {
            let operands = if a == b {
                [Some(a), None]
            } else {
                [Some(a), Some(b)]
            };
            for l in operands.into_iter().flatten() {
                if let Loc::Node(i) = l {
                    if last_use[i] == j {
                        free.push(reg[i]);
                    }
                }
            }
            reg[j] = free.pop().unwrap_or_else(|| {
                temps += 1;
                temps - 1
            });
        }
        let inputs = ctx.inputs();
        let temps_base = inputs + self.constants.len();
        let slot = |l: Loc| -> u32 {
            let s = match l {
                Loc::Input(i) => i,
                Loc::Const(k) => inputs + k,
                Loc::Node(i) => temps_base + reg[i],
            };
            u32::try_from(s).unwrap_or(u32::MAX)
        };
        Tape {
            inputs,
            time_slot: ctx.time_slot(),
            instrs: self
                .nodes
                .iter()
                .enumerate()
                .map(|(j, &(op, a, b))| Instr {
                    op,
                    a: slot(a),
                    b: slot(b),
                    dst: slot(Loc::Node(j)),
                })
                .collect(),
            outputs: outputs.iter().map(|&l| slot(l)).collect(),
            slots: temps_base + temps,
            constants: self.constants,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::context::Vector;
    use super::*;

    fn tape(f: &[&str]) -> Tape {
        let x = Vector {
            prefix: "x",
            name: "the state",
            dim: 2,
        };
        let u = Vector {
            prefix: "u",
            name: "the input",
            dim: 2,
        };
        let ctx = Context::new(vec![x, u], false, &[] as &[(&str, f64)])
            .unwrap_or_else(|e| panic!("{e}"));
        Tape::compile(&ctx, f).unwrap_or_else(|e| panic!("{e}"))
    }

    fn count(t: &Tape, op: Op) -> usize {
        t.instrs.iter().filter(|i| i.op == op).count()
    }

    #[test]
    fn common_subexpressions_are_computed_once() {
        let t = tape(&[
            "(0.1 - 0.1*exp(-x2))/(1 + exp(-x2)) + 0.25*x1^2 + 2*u1",
            "0.25*x1^2 + u2 + 0.1*u2^3",
        ]);
        assert_eq!(count(&t, Op::Exp), 1);
        assert_eq!(count(&t, Op::Neg), 1);
        // x1*x1 is shared by both components, and so is 0.25*(x1*x1).
        assert_eq!(count(&t, Op::Mul), 1);
        assert_eq!(count(&t, Op::MulC(0.25)), 1);
        // Commutative operands are ordered: x1*x2 and x2*x1 are one node.
        assert_eq!(tape(&["x1*x2 + x2*x1", "0"]).len(), 2);
        assert_eq!(tape(&["x1 - x2 + (x2 - x1)", "0"]).len(), 3);
    }

    #[test]
    fn constants_fold_and_temporaries_are_reused() {
        let t = tape(&["2*pi*3 + 0*1", "x1"]);
        assert!(t.is_empty());
        let mut out = [0.0; 2];
        t.eval_on_stack(&[&[5.0, 0.0][..], &[0.0, 0.0][..]], 0.0, &mut out);
        assert_eq!(out, [6.0 * std::f64::consts::PI, 5.0]);
        // A long chain needs few temporaries.
        let chain = (1..=40)
            .map(|k| format!("sin(x1 + {k})"))
            .collect::<Vec<_>>()
            .join(" + ");
        let t = tape(&[chain.as_str(), "0"]);
        assert!(t.slots() <= 4 + 40 + 3, "{} slots", t.slots());
    }
}
