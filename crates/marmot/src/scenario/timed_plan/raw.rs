//! The `timed-plan` scenario as written (serde), before validation.

use serde::Deserialize;
use toml::Spanned;

use crate::input::semantics_value::SemanticsValue;
use crate::input::wts_file::RawTransition;

/// The whole file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScenario {
    #[allow(dead_code)]
    pub kind: String,
    pub name: Option<String>,
    pub description: Option<String>,
    /// `"weak"` (default) or `"strict"`, for every formula.
    #[serde(default)]
    pub semantics: SemanticsValue,
    /// The team task φ_G, optional.
    pub team: Option<Spanned<String>>,
    /// The weight β of the cycle duration in the cost (default 1).
    pub beta: Option<Spanned<mitl::Time>>,
    /// The most states of any product (default 5,000,000; `--max-states` overrides).
    pub max_states: Option<Spanned<usize>>,
    /// The most MiB any product or the search may store (default 4096;
    /// `--max-memory` overrides).
    pub max_memory: Option<Spanned<usize>>,
    /// Write TChecker exports of the products into `--out DIR/products/`.
    #[serde(default)]
    pub tck: bool,
    /// Notes about where the scenario comes from, reported in summary.json.
    #[serde(default)]
    pub notes: Vec<String>,
    pub agents: Vec<Spanned<RawAgent>>,
}

/// One agent: its WTS (Def. 5.1) and its task.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAgent {
    pub name: String,
    pub formula: Spanned<String>,
    /// Atoms the agent knows besides its labels.
    #[serde(default)]
    pub propositions: Vec<String>,
    /// Spanned to locate an unknown initial state at its entry.
    pub initial: Vec<Spanned<String>>,
    pub states: Vec<RawState>,
    /// Spanned to locate a bad weight or target at its entry.
    pub transitions: Vec<Spanned<RawTransition>>,
}

/// A state with its labels.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawState {
    pub name: String,
    #[serde(default)]
    pub labels: Vec<String>,
}
