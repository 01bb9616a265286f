//! The abstract syntax of MITL (Section 2.6), extended with the derived
//! operators users write: `false`, `∨`, `→`, `↔` and release.
//!
//! Derived operators are kept as written rather than desugared, so that
//! printing a parsed formula gives back what the user wrote
//! (`parse(print(f)) == f`); [`crate::nnf`] and the monitor reduce them.

use std::collections::BTreeSet;

use crate::interval::Interval;

/// An MITL formula over atomic propositions named by strings.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Formula {
    /// ⊤.
    True,
    /// ⊥.
    False,
    /// An atomic proposition σ ∈ Σ.
    Atom(String),
    /// ¬φ.
    Not(Box<Formula>),
    /// φ₁ ∧ φ₂.
    And(Box<Formula>, Box<Formula>),
    /// φ₁ ∨ φ₂.
    Or(Box<Formula>, Box<Formula>),
    /// φ₁ → φ₂.
    Implies(Box<Formula>, Box<Formula>),
    /// φ₁ ↔ φ₂.
    Iff(Box<Formula>, Box<Formula>),
    /// ◇_I φ (Def. 2.14).
    Eventually(Interval, Box<Formula>),
    /// □_I φ (Def. 2.14).
    Always(Interval, Box<Formula>),
    /// φ₁ U_I φ₂ (Def. 2.14).
    Until(Interval, Box<Formula>, Box<Formula>),
    /// φ₁ R_I φ₂ = ¬(¬φ₁ U_I ¬φ₂), the dual of until.
    Release(Interval, Box<Formula>, Box<Formula>),
}

impl Formula {
    /// An atomic proposition.
    pub fn atom(name: impl Into<String>) -> Formula {
        Formula::Atom(name.into())
    }

    /// ¬φ. Named like its siblings `and` and `or`; a `std::ops::Not` impl is
    /// deliberately absent so that building a formula always reads as such.
    #[allow(clippy::should_implement_trait)]
    pub fn not(f: Formula) -> Formula {
        Formula::Not(Box::new(f))
    }

    /// φ₁ ∧ φ₂.
    pub fn and(a: Formula, b: Formula) -> Formula {
        Formula::And(Box::new(a), Box::new(b))
    }

    /// φ₁ ∨ φ₂.
    pub fn or(a: Formula, b: Formula) -> Formula {
        Formula::Or(Box::new(a), Box::new(b))
    }

    /// φ₁ → φ₂.
    pub fn implies(a: Formula, b: Formula) -> Formula {
        Formula::Implies(Box::new(a), Box::new(b))
    }

    /// φ₁ ↔ φ₂.
    pub fn iff(a: Formula, b: Formula) -> Formula {
        Formula::Iff(Box::new(a), Box::new(b))
    }

    /// ◇_I φ.
    pub fn eventually(i: Interval, f: Formula) -> Formula {
        Formula::Eventually(i, Box::new(f))
    }

    /// □_I φ.
    pub fn always(i: Interval, f: Formula) -> Formula {
        Formula::Always(i, Box::new(f))
    }

    /// φ₁ U_I φ₂.
    pub fn until(i: Interval, a: Formula, b: Formula) -> Formula {
        Formula::Until(i, Box::new(a), Box::new(b))
    }

    /// φ₁ R_I φ₂.
    pub fn release(i: Interval, a: Formula, b: Formula) -> Formula {
        Formula::Release(i, Box::new(a), Box::new(b))
    }

    /// The direct subformulas, left to right.
    pub fn children(&self) -> Vec<&Formula> {
        match self {
            Formula::True | Formula::False | Formula::Atom(_) => vec![],
            Formula::Not(f) | Formula::Eventually(_, f) | Formula::Always(_, f) => vec![f],
            Formula::And(a, b)
            | Formula::Or(a, b)
            | Formula::Implies(a, b)
            | Formula::Iff(a, b)
            | Formula::Until(_, a, b)
            | Formula::Release(_, a, b) => vec![a, b],
        }
    }

    /// The interval of a temporal operator at the root, if any.
    pub fn interval(&self) -> Option<Interval> {
        match self {
            Formula::Eventually(i, _)
            | Formula::Always(i, _)
            | Formula::Until(i, _, _)
            | Formula::Release(i, _, _) => Some(*i),
            _ => None,
        }
    }

    /// The atomic propositions that occur in the formula.
    pub fn atoms(&self) -> BTreeSet<&str> {
        let mut out = BTreeSet::new();
        let mut stack = vec![self];
        while let Some(f) = stack.pop() {
            if let Formula::Atom(a) = f {
                out.insert(a.as_str());
            }
            stack.extend(f.children());
        }
        out
    }

    /// The number of nodes of the syntax tree.
    pub fn size(&self) -> usize {
        1 + self.children().iter().map(|c| c.size()).sum::<usize>()
    }

    /// The nesting depth of the syntax tree (an atom has depth 1).
    pub fn depth(&self) -> usize {
        1 + self.children().iter().map(|c| c.depth()).max().unwrap_or(0)
    }
}
