//! The exact monitor: does a timed word satisfy an MITL formula (Def. 2.14)?
//!
//! * **Lasso words** (infinite, `prefix · cycle^ω`, Def. 2.10) are decided
//!   exactly: the verdict is [`Verdict::Satisfied`] or [`Verdict::Violated`],
//!   never a guess from a finite unrolling. Every subformula's value at a cycle
//!   position depends only on its residue in the cycle (the suffixes from two
//!   repetitions differ by a time shift, and MITL is shift-invariant), so each
//!   subformula is a vector over the `m` prefix and `k` cycle positions,
//!   computed bottom-up; the until scans a virtual, infinite index space with
//!   repetition arithmetic (see `until.rs`).
//! * **Finite words** get a sound three-valued verdict: see [`check`].
//!
//! All times and interval bounds are first scaled to integer ticks of their
//! common denominator, with checked `i128` arithmetic throughout.
//!
//! The readings of the operators are fixed by [`Semantics`]: `Weak` is
//! Def. 2.14 (witnesses at `l' ≥ l`), `Strict` asks for `l' > l`.

mod compile;
mod evaluate;
mod trace;
mod truth;
mod until;

/// Words shared by the unit tests of the monitor's modules.
#[cfg(test)]
mod fixtures {
    use crate::time::Time;
    use crate::word::{Letter, TimedWord};

    /// A time from its text.
    pub(crate) fn t(s: &str) -> Time {
        s.parse().expect("time")
    }

    /// Letters without propositions at the given times.
    pub(crate) fn letters(times: &[&str]) -> Vec<Letter> {
        times
            .iter()
            .map(|x| Letter::new(Vec::<String>::new(), t(x)))
            .collect()
    }

    /// Prefix at 0, 1; cycle at 3, 4 with period 2: times 0 1 3 4 5 6 7 8 …
    pub(crate) fn lasso_word() -> TimedWord {
        TimedWord::lasso(letters(&["0", "1"]), letters(&["3", "4"]), t("2")).expect("valid")
    }
}

use crate::formula::Formula;
use crate::interval::Upper;
use crate::semantics::{Semantics, Verdict};
use crate::time::Time;
use crate::word::{Letter, TimedWord};

use compile::{Node, Program};
use evaluate::evaluate;
use trace::{FiniteTrace, LassoTrace, Scale};
use truth::Truth;

/// Why the monitor could not decide a formula on a word.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MonitorError {
    /// The word's times, its period and the formula's interval bounds cannot
    /// all be scaled to one integer tick, or a sum of them overflows `i128`.
    #[error(
        "the word's times and the formula's interval bounds are too large or too precise \
         to scale to a common integer tick exactly (128-bit overflow)"
    )]
    Overflow,
}

/// A formula compiled once and checked against many words.
///
/// Compilation flattens the formula into a DAG (shared subformulas are
/// evaluated once), indexes its atoms, and reduces the derived operators as
/// [`Semantics`] defines them. The batch mode of the CLI checks thousands of
/// (formula, word) pairs per second with it.
///
/// ```
/// use mitl::{Formula, Interval, Letter, Monitor, Semantics, Time, TimedWord, Upper, Verdict};
///
/// let t = |s: &str| s.parse::<Time>().unwrap();
/// // φ₁ = ◇[2,5] green on r₁ = ({green},0)({},1)({green},3)({},4)…, Example 2.1.
/// let within = Interval::new(t("2"), true, Upper::Finite { bound: t("5"), closed: true }).unwrap();
/// let phi = Formula::eventually(within, Formula::atom("green"));
/// let r1 = TimedWord::lasso(
///     vec![],
///     vec![Letter::new(["green"], t("0")), Letter::new(Vec::<String>::new(), t("1"))],
///     t("3"),
/// ).unwrap();
/// let monitor = Monitor::new(&phi, Semantics::Weak);
/// assert_eq!(monitor.check(&r1), Ok(Verdict::Satisfied));
/// ```
#[derive(Clone, Debug)]
pub struct Monitor {
    program: Program,
    semantics: Semantics,
    /// The lcm of the denominators of the formula's bounds (`None`: overflow).
    denom: Option<i128>,
}

impl Monitor {
    /// Compiles `formula` for checking under `semantics`. `O(|formula|)`.
    pub fn new(formula: &Formula, semantics: Semantics) -> Monitor {
        let program = Program::compile(formula);
        let mut bounds = Vec::new();
        for node in &program.nodes {
            if let Node::Until(i, _, _) = node {
                bounds.push(i.lower());
                if let Upper::Finite { bound, .. } = i.upper() {
                    bounds.push(bound);
                }
            }
        }
        let denom = Scale::lcm(1, &bounds).ok();
        Monitor {
            program,
            semantics,
            denom,
        }
    }

    /// The verdict of the compiled formula on `word`, at position 0; see [`check`].
    ///
    /// # Errors
    /// [`MonitorError::Overflow`] when the times cannot be scaled exactly.
    pub fn check(&self, word: &TimedWord) -> Result<Verdict, MonitorError> {
        self.judge(word, None)
    }

    /// The verdict on a finite `word` observed until `end`: nothing
    /// happened in `(τ(n−1), end]`, so its continuations have letters
    /// strictly after `end` only (a robot's log that ends later than its
    /// last event, say). With `end ≤ τ(n−1)` this is [`Monitor::check`];
    /// a lasso word is judged exactly and `end` is not read.
    ///
    /// # Errors
    /// [`MonitorError::Overflow`] when the times cannot be scaled exactly.
    pub fn check_observed(&self, word: &TimedWord, end: &Time) -> Result<Verdict, MonitorError> {
        self.judge(word, Some(end))
    }

    fn judge(&self, word: &TimedWord, end: Option<&Time>) -> Result<Verdict, MonitorError> {
        let denom = self.denom.ok_or(MonitorError::Overflow)?;
        let cycle = word.cycle();
        let letters: Vec<&Letter> = word
            .prefix()
            .iter()
            .chain(cycle.map_or(&[][..], |c| c.letters()))
            .collect();
        let period = cycle.map(|c| c.period());
        let denom = Scale::lcm(
            denom,
            letters.iter().map(|l| &l.time).chain(&period).chain(end),
        )?;
        let scale = Scale::new(denom);
        let value = match (cycle, end) {
            (Some(cycle), _) => {
                let trace = LassoTrace::new(word.prefix(), cycle, scale)?;
                evaluate(&self.program, self.semantics, &trace, &letters, scale)?
            }
            (None, None) => {
                let trace = FiniteTrace::new(word.prefix(), scale)?;
                evaluate(&self.program, self.semantics, &trace, &letters, scale)?
            }
            (None, Some(end)) => {
                let trace = FiniteTrace::observed_until(word.prefix(), end, scale)?;
                evaluate(&self.program, self.semantics, &trace, &letters, scale)?
            }
        };
        Ok(match value {
            Truth::True => Verdict::Satisfied,
            Truth::False => Verdict::Violated,
            Truth::Unknown => Verdict::Inconclusive,
        })
    }

    /// The semantics the monitor was compiled for.
    pub fn semantics(&self) -> Semantics {
        self.semantics
    }
}

/// Whether `word` satisfies `formula` at position 0 (Def. 2.14, read under
/// `semantics`).
///
/// **Lasso words** are decided exactly: `Satisfied` or `Violated`.
///
/// **Finite words** stand for all their infinite continuations: any letters,
/// with any propositions, at any strictly later times. Values are computed
/// bottom-up in Kleene's three-valued logic (`F < ? < T`, `∧` = min, `∨` = max,
/// `¬` swaps `T` and `F`; atoms are definite on the observed letters). For
/// `φ₁ U_I φ₂` at `l`, with `start = l` (weak) or `l + 1` (strict),
/// `l_?`/`l_F` the first index `≥ start` where `φ₁` is not `T`/is `F`
/// (possibly past the end), the value is
/// * `T` if `φ₂ = T` at some observed index in the window of `I` within `[start, l_?]`;
/// * else `?` if `φ₂ ≠ F` at some observed index in the window within `[start, l_F]`,
///   or if `φ₁` has no `F` in `[start, n)` and the window has room strictly after
///   `τ(n−1)` (`I` unbounded, or `τ(l) + sup I > τ(n−1)`): an unobserved letter could land there;
/// * else `F`.
///
/// The root's value at position 0 gives `Satisfied` (`T`), `Violated` (`F`) or
/// `Inconclusive` (`?`). This is **sound**: `Satisfied` (`Violated`) means every
/// continuation satisfies (violates) the formula. It is **not complete**: Kleene
/// logic does not see tautologies, so `◇p ∨ ¬◇p` is `Inconclusive` on a word
/// without `p`. For formulas with bounded intervals only, it is conclusive once
/// the word spans the sum of the upper bounds along every nesting path.
///
/// Runs in `O(|φ|·(m + k)·log(m + k))` for `m + k` stored letters (after
/// sharing equal subformulas); [`Monitor`] compiles once for many words.
///
/// # Errors
/// [`MonitorError::Overflow`] when the word's times, its period and the
/// formula's bounds cannot be scaled to a common integer tick in `i128`.
///
/// ```
/// use mitl::{check, Formula, Interval, Letter, Semantics, Time, TimedWord, Verdict};
///
/// let t = |s: &str| s.parse::<Time>().unwrap();
/// let p = Formula::atom("p");
/// let word = TimedWord::finite(vec![Letter::new(["p"], t("0")), Letter::new(["q"], t("1"))]).unwrap();
/// let f = Formula::eventually(Interval::UNBOUNDED, Formula::atom("q"));
/// assert_eq!(check(&f, &word, Semantics::Weak), Ok(Verdict::Satisfied));
/// let g = Formula::always(Interval::UNBOUNDED, p);
/// assert_eq!(check(&g, &word, Semantics::Weak), Ok(Verdict::Violated));
/// let h = Formula::eventually(Interval::UNBOUNDED, Formula::atom("r"));
/// assert_eq!(check(&h, &word, Semantics::Weak), Ok(Verdict::Inconclusive));
/// ```
pub fn check(
    formula: &Formula,
    word: &TimedWord,
    semantics: Semantics,
) -> Result<Verdict, MonitorError> {
    Monitor::new(formula, semantics).check(word)
}
