//! The semantics a scenario asks for: `"weak"` (Def. 2.14 exactly, the
//! default) or `"strict"`.

use mitl::Semantics;
use serde::Deserialize;

/// `semantics = "weak" | "strict"` as written.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SemanticsValue {
    /// Witnesses at `l' ≥ l`.
    #[default]
    Weak,
    /// Witnesses at `l' > l`.
    Strict,
}

impl From<SemanticsValue> for Semantics {
    fn from(s: SemanticsValue) -> Semantics {
        match s {
            SemanticsValue::Weak => Semantics::Weak,
            SemanticsValue::Strict => Semantics::Strict,
        }
    }
}
