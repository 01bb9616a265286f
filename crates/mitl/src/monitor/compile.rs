//! Compilation of a [`Formula`] into a flat program: a DAG of subformulas in
//! post-order, with shared subformulas stored once and atoms indexed.
//!
//! The derived operators are reduced to the core of Def. 2.14 plus `∨` and `↔`,
//! exactly as the semantics defines them (see [`crate::Semantics`]):
//! `φ₁ → φ₂ = ¬φ₁ ∨ φ₂`, `◇_I φ = ⊤ U_I φ`, `□_I φ = ¬(⊤ U_I ¬φ)` and
//! `φ₁ R_I φ₂ = ¬(¬φ₁ U_I ¬φ₂)`. These identities also hold in Kleene's
//! three-valued logic used on finite words, so nothing is lost by reducing.
//! `¬¬φ` is folded to `φ`.
//!
//! Compilation is iterative (no recursion on the formula), so formulas nested
//! thousands deep compile without exhausting the stack.

use std::collections::HashMap;

use crate::formula::Formula;
use crate::interval::Interval;

/// The index of a node in [`Program::nodes`].
pub(crate) type NodeId = usize;

/// One subformula, its operands referring to earlier nodes.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Node {
    /// ⊤.
    True,
    /// ⊥.
    False,
    /// The atom with this index in [`Program::atoms`].
    Atom(usize),
    /// ¬φ.
    Not(NodeId),
    /// φ₁ ∧ φ₂.
    And(NodeId, NodeId),
    /// φ₁ ∨ φ₂.
    Or(NodeId, NodeId),
    /// φ₁ ↔ φ₂.
    Iff(NodeId, NodeId),
    /// φ₁ U_I φ₂.
    Until(Interval, NodeId, NodeId),
}

impl Node {
    /// The operands.
    pub(crate) fn operands(&self) -> impl Iterator<Item = NodeId> {
        let (a, b) = match *self {
            Node::True | Node::False | Node::Atom(_) => (None, None),
            Node::Not(a) => (Some(a), None),
            Node::And(a, b) | Node::Or(a, b) | Node::Iff(a, b) | Node::Until(_, a, b) => {
                (Some(a), Some(b))
            }
        };
        a.into_iter().chain(b)
    }
}

/// A compiled formula.
#[derive(Clone, Debug)]
pub(crate) struct Program {
    /// The distinct subformulas, every operand before its users.
    pub(crate) nodes: Vec<Node>,
    /// The atomic propositions, indexed by [`Node::Atom`].
    pub(crate) atoms: Vec<String>,
    /// The node of the whole formula.
    pub(crate) root: NodeId,
    /// For every node, the last node that reads it (itself if none): its
    /// values can be dropped once that node is evaluated.
    pub(crate) last_use: Vec<NodeId>,
}

/// Builds nodes, sharing equal ones.
#[derive(Default)]
struct Builder {
    nodes: Vec<Node>,
    ids: HashMap<Node, NodeId>,
    atoms: Vec<String>,
    atom_ids: HashMap<String, usize>,
}

impl Builder {
    fn intern(&mut self, node: Node) -> NodeId {
        if let Some(&id) = self.ids.get(&node) {
            return id;
        }
        let id = self.nodes.len();
        self.nodes.push(node.clone());
        self.ids.insert(node, id);
        id
    }

    fn not(&mut self, a: NodeId) -> NodeId {
        match self.nodes[a] {
            Node::Not(inner) => inner,
            Node::True => self.intern(Node::False),
            Node::False => self.intern(Node::True),
            _ => self.intern(Node::Not(a)),
        }
    }

    fn atom(&mut self, name: &str) -> NodeId {
        let index = match self.atom_ids.get(name) {
            Some(&i) => i,
            None => {
                let i = self.atoms.len();
                self.atoms.push(name.to_string());
                self.atom_ids.insert(name.to_string(), i);
                i
            }
        };
        self.intern(Node::Atom(index))
    }

    /// The node of `f`, whose operands compiled to `args` (left to right).
    fn build(&mut self, f: &Formula, args: &[NodeId]) -> NodeId {
        let arg = |i: usize| args.get(i).copied().unwrap_or_default();
        let (a, b) = (arg(0), arg(1));
        match f {
            Formula::True => self.intern(Node::True),
            Formula::False => self.intern(Node::False),
            Formula::Atom(name) => self.atom(name),
            Formula::Not(_) => self.not(a),
            Formula::And(..) => self.intern(Node::And(a, b)),
            Formula::Or(..) => self.intern(Node::Or(a, b)),
            Formula::Implies(..) => {
                let na = self.not(a);
                self.intern(Node::Or(na, b))
            }
            Formula::Iff(..) => self.intern(Node::Iff(a, b)),
            Formula::Eventually(i, _) => {
                let t = self.intern(Node::True);
                self.intern(Node::Until(*i, t, a))
            }
            Formula::Always(i, _) => {
                let t = self.intern(Node::True);
                let na = self.not(a);
                let u = self.intern(Node::Until(*i, t, na));
                self.not(u)
            }
            Formula::Until(i, _, _) => self.intern(Node::Until(*i, a, b)),
            Formula::Release(i, _, _) => {
                let (na, nb) = (self.not(a), self.not(b));
                let u = self.intern(Node::Until(*i, na, nb));
                self.not(u)
            }
        }
    }
}

/// Drops the nodes `root` does not read (left behind by `¬¬` folding and the
/// reduction of derived operators), keeping the order; returns the new root.
fn prune(nodes: Vec<Node>, root: NodeId) -> (Vec<Node>, NodeId) {
    let mut live = vec![false; nodes.len()];
    if let Some(r) = live.get_mut(root) {
        *r = true;
    }
    for id in (0..nodes.len()).rev() {
        if live[id] {
            for operand in nodes[id].operands() {
                live[operand] = true;
            }
        }
    }
    let mut renumber = vec![0; nodes.len()];
    let mut kept = Vec::new();
    for (id, node) in nodes.into_iter().enumerate() {
        if !live[id] {
            continue;
        }
        renumber[id] = kept.len();
        let r = |x: NodeId| renumber[x];
        kept.push(match node {
            Node::True | Node::False | Node::Atom(_) => node,
            Node::Not(a) => Node::Not(r(a)),
            Node::And(a, b) => Node::And(r(a), r(b)),
            Node::Or(a, b) => Node::Or(r(a), r(b)),
            Node::Iff(a, b) => Node::Iff(r(a), r(b)),
            Node::Until(i, a, b) => Node::Until(i, r(a), r(b)),
        });
    }
    let root = renumber.get(root).copied().unwrap_or_default();
    (kept, root)
}

impl Program {
    /// Compiles `formula`. Linear in its size (expected, with hashing).
    pub(crate) fn compile(formula: &Formula) -> Program {
        enum Step<'a> {
            Enter(&'a Formula),
            Exit(&'a Formula, usize),
        }
        let mut builder = Builder::default();
        let mut results: Vec<NodeId> = Vec::new();
        let mut stack = vec![Step::Enter(formula)];
        while let Some(step) = stack.pop() {
            match step {
                Step::Enter(f) => {
                    let children = f.children();
                    stack.push(Step::Exit(f, children.len()));
                    stack.extend(children.into_iter().rev().map(Step::Enter));
                }
                Step::Exit(f, arity) => {
                    let args = results.split_off(results.len().saturating_sub(arity));
                    let id = builder.build(f, &args);
                    results.push(id);
                }
            }
        }
        let root = results.pop().unwrap_or_default();
        let (nodes, root) = prune(builder.nodes, root);
        let mut last_use: Vec<NodeId> = (0..nodes.len()).collect();
        for (id, node) in nodes.iter().enumerate() {
            for operand in node.operands() {
                last_use[operand] = id;
            }
        }
        Program {
            nodes,
            atoms: builder.atoms,
            root,
            last_use,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> Formula {
        Formula::atom("p")
    }

    #[test]
    fn shares_equal_subformulas_and_indexes_atoms() {
        // (F p && F p) || q: one `F p`, one `true`, two atoms.
        let fp = Formula::eventually(Interval::UNBOUNDED, p());
        let f = Formula::or(Formula::and(fp.clone(), fp), Formula::atom("q"));
        let prog = Program::compile(&f);
        assert_eq!(prog.atoms, ["p", "q"]);
        let untils = prog
            .nodes
            .iter()
            .filter(|n| matches!(n, Node::Until(..)))
            .count();
        assert_eq!(untils, 1);
        assert_eq!(prog.nodes.len(), 6, "{:?}", prog.nodes);
        assert_eq!(prog.root, prog.nodes.len() - 1);
    }

    #[test]
    fn reduces_derived_operators_and_folds_double_negation() {
        let g = Formula::always(Interval::UNBOUNDED, Formula::not(p()));
        let prog = Program::compile(&g);
        // ¬(⊤ U ¬¬p) = ¬(⊤ U p)
        let expected = [
            Node::Atom(0),
            Node::True,
            Node::Until(Interval::UNBOUNDED, 1, 0),
            Node::Not(2),
        ];
        assert_eq!(prog.nodes, expected);
        assert_eq!(prog.root, 3);
        assert_eq!(prog.last_use, [2, 2, 3, 3]);
    }

    #[test]
    fn compiles_very_deep_formulas_without_recursion() {
        let mut f = p();
        for _ in 0..20_000 {
            f = Formula::not(Formula::and(f, Formula::atom("q")));
        }
        let prog = Program::compile(&f);
        assert_eq!(prog.nodes.len(), 2 + 2 * 20_000);
        // Formula's own drop is recursive: leak it rather than overflow the test stack.
        std::mem::forget(f);
    }
}
