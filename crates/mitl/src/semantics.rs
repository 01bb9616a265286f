//! The two readings of the temporal operators, and the three-valued verdict.

use std::fmt;
use std::str::FromStr;

/// Where the witnesses of a temporal operator may lie, relative to the current position `l`.
///
/// `Weak` is Def. 2.14 exactly: `φ₁ U_I φ₂` holds at `l` when some `l' ≥ l` with
/// `τ(l') − τ(l) ∈ I` satisfies `φ₂` and `φ₁` holds at every `l ≤ l'' < l'`.
/// `Strict` asks for `l' > l` and `φ₁` at every `l < l'' < l'`, the convention of
/// MightyL and of several of the thesis's examples. `◇`, `□` and `R` follow as
/// `◇_I φ = ⊤ U_I φ`, `□_I φ = ¬◇_I ¬φ` and `φ₁ R_I φ₂ = ¬(¬φ₁ U_I ¬φ₂)`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Semantics {
    /// Witnesses at `l' ≥ l` (Def. 2.14).
    #[default]
    Weak,
    /// Witnesses at `l' > l`.
    Strict,
}

impl Semantics {
    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Semantics::Weak => "weak",
            Semantics::Strict => "strict",
        }
    }
}

impl fmt::Display for Semantics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a text names no semantics.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown semantics `{0}`: expected `weak` or `strict`")]
pub struct UnknownSemantics(pub String);

impl FromStr for Semantics {
    type Err = UnknownSemantics;

    fn from_str(s: &str) -> Result<Semantics, UnknownSemantics> {
        match s {
            "weak" => Ok(Semantics::Weak),
            "strict" => Ok(Semantics::Strict),
            other => Err(UnknownSemantics(other.to_string())),
        }
    }
}

/// The monitor's answer for a formula on a word.
///
/// On an infinite (lasso) word it is always `Satisfied` or `Violated`. On a
/// finite word it is `Satisfied` (`Violated`) only when every infinite
/// continuation of the word satisfies (violates) the formula; see the monitor
/// for the exact rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Verdict {
    /// The formula holds at position 0.
    Satisfied,
    /// The formula does not hold at position 0.
    Violated,
    /// The finite word does not decide the formula.
    Inconclusive,
}

impl Verdict {
    /// The name used in reports: `satisfied`, `violated`, `inconclusive`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Satisfied => "satisfied",
            Verdict::Violated => "violated",
            Verdict::Inconclusive => "inconclusive",
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a text names no verdict.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown verdict `{0}`: expected `satisfied`, `violated` or `inconclusive`")]
pub struct UnknownVerdict(pub String);

impl FromStr for Verdict {
    type Err = UnknownVerdict;

    fn from_str(s: &str) -> Result<Verdict, UnknownVerdict> {
        match s {
            "satisfied" => Ok(Verdict::Satisfied),
            "violated" => Ok(Verdict::Violated),
            "inconclusive" => Ok(Verdict::Inconclusive),
            other => Err(UnknownVerdict(other.to_string())),
        }
    }
}
