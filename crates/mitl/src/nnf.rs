//! Negation normal form: negations pushed down to the atoms (see [`nnf()`]).

use crate::formula::Formula;
use crate::interval::Interval;

/// The negation normal form of `f`: an equivalent formula built only from
/// `True`, `False`, `Atom`, `Not(Atom)`, `And`, `Or`, `Eventually`, `Always`,
/// `Until` and `Release`, with the same intervals.
///
/// The MITL grammar of thesis Section 2.6 has `¬` and `∧` as its only boolean
/// connectives and `◇_I`, `□_I`, `U_I` as its temporal ones. In negation
/// normal form `¬` may only stand on an atom, so the duals `∨` and `R_I` are
/// needed, and `→`, `↔` are expanded:
///
/// | formula       | NNF                               |
/// |---------------|-----------------------------------|
/// | `¬⊤`, `¬⊥`    | `⊥`, `⊤`                          |
/// | `¬¬φ`         | `φ`                               |
/// | `¬(a ∧ b)`    | `¬a ∨ ¬b` (and dually for `∨`)    |
/// | `a → b`       | `¬a ∨ b`                          |
/// | `a ↔ b`       | `(¬a ∨ b) ∧ (a ∨ ¬b)`             |
/// | `¬◇_I φ`      | `□_I ¬φ`                          |
/// | `¬□_I φ`      | `◇_I ¬φ`                          |
/// | `¬(a U_I b)`  | `¬a R_I ¬b`                       |
/// | `¬(a R_I b)`  | `¬a U_I ¬b`                       |
///
/// Marmot defines `□_I` and `R_I` as the duals of `◇_I` and `U_I` in both its
/// weak and strict [`Semantics`](crate::Semantics), so these rewritings hold
/// in both and NNF does not depend on the semantics.
///
/// `nnf` is idempotent, and `nnf(¬¬f) == nnf(f)`.
///
/// # Complexity
///
/// Linear in the size of `f`, except that each `↔` copies both of its
/// operands, so nested `↔` grow the result exponentially in their nesting.
/// The traversal keeps its work on the heap, not the call stack, so deep
/// formulas cannot overflow the stack.
///
/// ```
/// use mitl::{nnf, parse};
///
/// let f = parse("!(p U[0,3] (q -> r))").unwrap();
/// assert_eq!(nnf(&f).to_string(), "!p R[0,3] (q && !r)");
/// ```
pub fn nnf(f: &Formula) -> Formula {
    let mut tasks = vec![Task::Visit(f, false)];
    let mut done = Vec::new();
    while let Some(task) = tasks.pop() {
        match task {
            Task::Visit(f, negated) => visit(f, negated, &mut tasks, &mut done),
            Task::Build(op) => build(op, &mut done),
        }
    }
    pop(&mut done)
}

/// The number of nodes [`nnf()`] would build for `f`, saturating at `u64::MAX`,
/// computed in one pass without building it: callers use it to refuse
/// formulas whose `↔` nesting makes the normal form explode.
pub fn nnf_size(f: &Formula) -> u64 {
    sizes(f).0
}

/// The NNF sizes of `f` and of `¬f`.
fn sizes(f: &Formula) -> (u64, u64) {
    let add = |parts: &[u64]| parts.iter().fold(1u64, |acc, p| acc.saturating_add(*p));
    match f {
        Formula::True | Formula::False => (1, 1),
        Formula::Atom(_) => (1, 2),
        Formula::Not(a) => {
            let (pos, neg) = sizes(a);
            (neg, pos)
        }
        Formula::Eventually(_, a) | Formula::Always(_, a) => {
            let (pos, neg) = sizes(a);
            (add(&[pos]), add(&[neg]))
        }
        Formula::And(a, b)
        | Formula::Or(a, b)
        | Formula::Until(_, a, b)
        | Formula::Release(_, a, b) => {
            let ((ap, an), (bp, bn)) = (sizes(a), sizes(b));
            (add(&[ap, bp]), add(&[an, bn]))
        }
        Formula::Implies(a, b) => {
            let ((ap, an), (bp, bn)) = (sizes(a), sizes(b));
            (add(&[an, bp]), add(&[ap, bn]))
        }
        Formula::Iff(a, b) => {
            let ((ap, an), (bp, bn)) = (sizes(a), sizes(b));
            let all = add(&[ap, an, bp, bn]).saturating_add(2);
            (all, all)
        }
    }
}

/// A step of the traversal: normalise a subformula (of its negation when the
/// flag is set), or combine the normal forms on top of the result stack.
enum Task<'f> {
    Visit(&'f Formula, bool),
    Build(Op),
}

/// A connective of NNF, waiting for the normal forms of its operands.
#[derive(Clone, Copy)]
enum Op {
    And,
    Or,
    Eventually(Interval),
    Always(Interval),
    Until(Interval),
    Release(Interval),
}

/// Normalises a leaf at once, or schedules the operands of `f` and the
/// connective that combines them, dualised when `negated`.
fn visit<'f>(f: &'f Formula, negated: bool, tasks: &mut Vec<Task<'f>>, done: &mut Vec<Formula>) {
    let n = negated;
    let (and, or) = if n {
        (Op::Or, Op::And)
    } else {
        (Op::And, Op::Or)
    };
    match f {
        Formula::True | Formula::False => done.push(constant(f, n)),
        Formula::Atom(_) if n => done.push(Formula::not(f.clone())),
        Formula::Atom(_) => done.push(f.clone()),
        Formula::Not(a) => tasks.push(Task::Visit(a, !n)),
        Formula::And(a, b) => binary(tasks, and, (a, n), (b, n)),
        Formula::Or(a, b) => binary(tasks, or, (a, n), (b, n)),
        // a → b is ¬a ∨ b, and ¬(a → b) is a ∧ ¬b.
        Formula::Implies(a, b) => binary(tasks, or, (a, !n), (b, n)),
        // a ↔ b is (¬a ∨ b) ∧ (a ∨ ¬b), and ¬(a ↔ b) is (a ∧ ¬b) ∨ (¬a ∧ b).
        Formula::Iff(a, b) => {
            tasks.push(Task::Build(and));
            binary(tasks, or, (a, n), (b, !n));
            binary(tasks, or, (a, !n), (b, n));
        }
        Formula::Eventually(i, a) if n => unary(tasks, Op::Always(*i), a, n),
        Formula::Eventually(i, a) => unary(tasks, Op::Eventually(*i), a, n),
        Formula::Always(i, a) if n => unary(tasks, Op::Eventually(*i), a, n),
        Formula::Always(i, a) => unary(tasks, Op::Always(*i), a, n),
        Formula::Until(i, a, b) if n => binary(tasks, Op::Release(*i), (a, n), (b, n)),
        Formula::Until(i, a, b) => binary(tasks, Op::Until(*i), (a, n), (b, n)),
        Formula::Release(i, a, b) if n => binary(tasks, Op::Until(*i), (a, n), (b, n)),
        Formula::Release(i, a, b) => binary(tasks, Op::Release(*i), (a, n), (b, n)),
    }
}

/// `⊤`/`⊥`, flipped under negation.
fn constant(f: &Formula, negated: bool) -> Formula {
    match (f, negated) {
        (Formula::True, false) | (Formula::False, true) => Formula::True,
        _ => Formula::False,
    }
}

/// Schedules `op` of the normal form of `a` (of `¬a` when `negated`).
fn unary<'f>(tasks: &mut Vec<Task<'f>>, op: Op, a: &'f Formula, negated: bool) {
    tasks.push(Task::Build(op));
    tasks.push(Task::Visit(a, negated));
}

/// Schedules `op` of two normal forms, each `(formula, negated)`: the left
/// operand is visited first, so its result lies beneath the right one's.
fn binary<'f>(tasks: &mut Vec<Task<'f>>, op: Op, a: (&'f Formula, bool), b: (&'f Formula, bool)) {
    tasks.push(Task::Build(op));
    tasks.push(Task::Visit(b.0, b.1));
    tasks.push(Task::Visit(a.0, a.1));
}

/// Replaces the operands on top of the result stack by `op` of them.
fn build(op: Op, done: &mut Vec<Formula>) {
    let b = pop(done);
    let node = match op {
        Op::Eventually(i) => Formula::eventually(i, b),
        Op::Always(i) => Formula::always(i, b),
        Op::And => Formula::and(pop(done), b),
        Op::Or => Formula::or(pop(done), b),
        Op::Until(i) => Formula::until(i, pop(done), b),
        Op::Release(i) => Formula::release(i, pop(done), b),
    };
    done.push(node);
}

/// The top result. Each visit leaves exactly one result and each `Build` is
/// scheduled beneath the visits of its operands, so the stack is never empty
/// here whatever the formula: reaching the panic would be a bug of this file.
fn pop(done: &mut Vec<Formula>) -> Formula {
    match done.pop() {
        Some(f) => f,
        None => unreachable!("nnf: a connective was built without its operands"),
    }
}
