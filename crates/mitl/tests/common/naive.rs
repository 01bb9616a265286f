//! A deliberately naive evaluator: Def. 2.14 transcribed clause by clause
//! over a finite list of letters, with a memo table and nothing else clever.
//! It is the independent reference the monitor is tested against (and raced
//! in `benches/monitor.rs`), so it shares no code with the monitor.
//!
//! # Why a finite unrolling decides a lasso exactly
//!
//! Take a lasso with `m` prefix letters, `k` cycle letters and period `P`;
//! index `i ≥ m` has time `c_r + rep·P`, and every subformula's value at `i`
//! equals its value at `i + k` (the suffixes are equal up to a time shift,
//! and MITL is shift-invariant).
//!
//! Give each temporal operator the *reach* `R = m + k·(⌈t/P⌉ + 2)`, with `t = b`
//! for a bounded interval `⟨a, b⟩` and `t = a` for an unbounded one `⟨a, ∞)`,
//! and each subformula the *horizon* `h`: atoms 0, booleans the max of their
//! operands, temporal operators the max of their operands plus `R`. The
//! evaluator below searches the witnesses `l'` of an operator at `l` only in
//! `[l, l + R]` (and never past the unrolled letters). Claim: if
//! `l + h(φ) < N` (the number of unrolled letters), the evaluator's value of
//! `φ` at `l` is the true one. By induction on `φ`; the operands are only
//! read at `l' ≤ l + R`, where `l' + h(operand) ≤ l + h(φ) < N`, so their
//! values are true ones. It remains to see that the cut at `l + R` loses no
//! witness. Let `i₀ = max(l, m) ≤ l + m`; then `τ(i₀ + q·k) = τ(i₀) + q·P`.
//!
//! * Bounded `I`: with `q = ⌈b/P⌉ + 1`, `τ(i₀ + q·k) ≥ τ(l) + b + P`, so every
//!   index of the window lies below `l + m + q·k < l + R`: the window is read
//!   whole, and `∃`/`∀` over it are exact.
//! * Unbounded `I = ⟨a, ∞)`: the window's first index `lo` is `≤ l + m + q·k`
//!   with `q = ⌈a/P⌉ + 1` (same argument). If `φ₁ U_I φ₂` has a witness, the
//!   least one `l'` is `< max(lo, l + 1, m) + k ≤ l + m + k·(⌈a/P⌉ + 2) = l + R`:
//!   otherwise `l' − k` is also in the window (`τ` only grows, `I` has no upper
//!   end), has the same residue, hence `φ₂` at `l' − k`, and `φ₁` holds before
//!   it, contradicting minimality. `◇` is the case `φ₁ = ⊤`; `□` and `R` are
//!   the duals (`□_I φ = ¬◇_I ¬φ`, `φ₁ R_I φ₂ = ¬(¬φ₁ U_I ¬φ₂)`), whose least
//!   counter-witness is bounded the same way.
//!
//! So `N = h(φ) + 1` letters decide `φ` at position 0.

use std::collections::HashMap;

use mitl::{Formula, Interval, Letter, Semantics, Time, TimedWord, Upper};

/// `⌈x / y⌉` for `y > 0`.
fn ceil_div(x: Time, y: Time) -> usize {
    let num = x.numer() * y.denom();
    let den = x.denom() * y.numer();
    usize::try_from((num + den - 1) / den).expect("small")
}

/// The reach `m + k·(⌈t/P⌉ + 2)` of an operator with interval `i` on `word`
/// (a lasso).
pub fn lasso_reach(word: &TimedWord, i: &Interval) -> usize {
    let cycle = word.cycle().expect("a lasso word");
    let (m, k, p) = (word.prefix().len(), cycle.letters().len(), cycle.period());
    let t = match i.upper() {
        Upper::Finite { bound, .. } => bound,
        Upper::Infinite => i.lower(),
    };
    m + k * (ceil_div(t, p) + 2)
}

/// The horizon of `f`: how many positions past `l` its value at `l` reads.
pub fn horizon(f: &Formula, reach: &dyn Fn(&Interval) -> usize) -> usize {
    let below = f
        .children()
        .into_iter()
        .map(|c| horizon(c, reach))
        .max()
        .unwrap_or(0);
    below + f.interval().map_or(0, |i| reach(&i))
}

/// Whether the lasso `word` satisfies `f` (Def. 2.14), by evaluating the
/// first `horizon(f) + 1` letters naively.
pub fn check_lasso(f: &Formula, word: &TimedWord, semantics: Semantics) -> bool {
    let reach = |i: &Interval| lasso_reach(word, i);
    let n = horizon(f, &reach) + 1;
    let letters = word.unroll(n).expect("small times");
    Naive::new(&letters, semantics, &reach).holds(f, 0)
}

/// The two-valued value of `f` at 0 when the quantifiers range over exactly
/// the letters of the finite `word` (the usual finite-trace reading; the
/// benchmarks race it against the monitor on finite words).
pub fn check_finite(f: &Formula, word: &TimedWord, semantics: Semantics) -> bool {
    Naive::new(word.prefix(), semantics, &|_| usize::MAX).holds(f, 0)
}

/// The naive evaluator over a finite list of letters.
pub struct Naive<'a> {
    letters: &'a [Letter],
    semantics: Semantics,
    reach: &'a dyn Fn(&Interval) -> usize,
    memo: HashMap<(*const Formula, usize), bool>,
}

impl<'a> Naive<'a> {
    /// An evaluator searching witnesses up to `reach(I)` positions ahead.
    pub fn new(
        letters: &'a [Letter],
        semantics: Semantics,
        reach: &'a dyn Fn(&Interval) -> usize,
    ) -> Naive<'a> {
        Naive {
            letters,
            semantics,
            reach,
            memo: HashMap::new(),
        }
    }

    /// `(w, l) ⊨ f`, Def. 2.14.
    pub fn holds(&mut self, f: &Formula, l: usize) -> bool {
        let key = (f as *const Formula, l);
        if let Some(&v) = self.memo.get(&key) {
            return v;
        }
        let v = self.eval(f, l);
        self.memo.insert(key, v);
        v
    }

    /// The candidate witnesses `l'` of a temporal operator at `l`: `l' ≥ l`
    /// (weak) or `l' > l` (strict), within the reach, stopping after the
    /// window (times only grow).
    fn candidates(&self, i: &Interval, l: usize) -> impl Iterator<Item = usize> + 'a {
        let start = match self.semantics {
            Semantics::Weak => l,
            Semantics::Strict => l + 1,
        };
        let end = l
            .saturating_add((self.reach)(i))
            .min(self.letters.len().saturating_sub(1));
        let (letters, i, t0) = (self.letters, *i, self.letters[l].time);
        (start..=end).take_while(move |&lp| match i.upper() {
            Upper::Infinite => true,
            Upper::Finite { bound, .. } => {
                letters[lp].time.checked_sub(&t0).expect("later") <= bound
            }
        })
    }

    fn in_window(&self, i: &Interval, l: usize, lp: usize) -> bool {
        let d = self.letters[lp]
            .time
            .checked_sub(&self.letters[l].time)
            .expect("later");
        i.contains(d)
    }

    fn eval(&mut self, f: &Formula, l: usize) -> bool {
        match f {
            Formula::True => true,
            Formula::False => false,
            Formula::Atom(a) => self.letters[l].props.contains(a),
            Formula::Not(g) => !self.holds(g, l),
            Formula::And(a, b) => self.holds(a, l) && self.holds(b, l),
            Formula::Or(a, b) => self.holds(a, l) || self.holds(b, l),
            Formula::Implies(a, b) => !self.holds(a, l) || self.holds(b, l),
            Formula::Iff(a, b) => self.holds(a, l) == self.holds(b, l),
            // ∃ l' ≥ l: τ(l') − τ(l) ∈ I and (w, l') ⊨ g.
            Formula::Eventually(i, g) => {
                let c: Vec<usize> = self.candidates(i, l).collect();
                c.into_iter()
                    .any(|lp| self.in_window(i, l, lp) && self.holds(g, lp))
            }
            // ∀ l' ≥ l: τ(l') − τ(l) ∈ I ⇒ (w, l') ⊨ g.
            Formula::Always(i, g) => {
                let c: Vec<usize> = self.candidates(i, l).collect();
                c.into_iter()
                    .all(|lp| !self.in_window(i, l, lp) || self.holds(g, lp))
            }
            // ∃ l' ≥ l: (w, l') ⊨ b, τ(l') − τ(l) ∈ I, and (w, l'') ⊨ a for
            // l ≤ l'' < l': scanning l' upwards, the first l' where `a` fails
            // is the last candidate.
            Formula::Until(i, a, b) => {
                for lp in self.candidates(i, l).collect::<Vec<_>>() {
                    if self.in_window(i, l, lp) && self.holds(b, lp) {
                        return true;
                    }
                    if !self.holds(a, lp) {
                        return false;
                    }
                }
                false
            }
            // ¬(¬a U_I ¬b): no l' in the window with ¬b at l' and ¬a before it.
            Formula::Release(i, a, b) => {
                for lp in self.candidates(i, l).collect::<Vec<_>>() {
                    if self.in_window(i, l, lp) && !self.holds(b, lp) {
                        return false;
                    }
                    if self.holds(a, lp) {
                        return true;
                    }
                }
                true
            }
        }
    }
}
