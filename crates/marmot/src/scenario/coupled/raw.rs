//! The `coupled-abstraction` scenario as written (serde), before validation.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

use crate::input::semantics_value::SemanticsValue;

/// The whole file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    #[allow(dead_code)]
    pub(super) kind: String,
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    /// `"weak"` (default) or `"strict"`, for every formula.
    #[serde(default)]
    pub(super) semantics: SemanticsValue,
    /// Where the data come from and what was chosen, reported in summary.json.
    #[serde(default)]
    pub(super) notes: Vec<String>,
    pub(super) graph: Spanned<RawGraph>,
    pub(super) abstraction: Spanned<RawAbstraction>,
    #[serde(default = "default_synthesis")]
    pub(super) synthesis: Spanned<RawSynthesis>,
    #[serde(default)]
    pub(super) regions: Vec<Spanned<RawRegion>>,
    pub(super) agents: Vec<Spanned<RawAgent>>,
}

/// The communication graph: 1-based edges.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawGraph {
    pub(super) edges: Vec<[usize; 2]>,
}

/// The discretization and its constants.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAbstraction {
    /// The free-input bound.
    pub(super) v_max: f64,
    /// `R̄ = (1 + margin) K2 v_max` (Theorem 6.1).
    #[serde(default = "default_margin")]
    pub(super) r_bar_margin: f64,
    /// The design parameter λ of (6.8)-(6.9).
    pub(super) lambda: f64,
    /// The cell diameter of (6.8).
    pub(super) d_max: f64,
    /// The time step of (6.9); default τ+. A time value: a number or an
    /// exact string such as `"1/10000"`.
    pub(super) dt: Option<mitl::Time>,
    /// The region of interest, a box.
    pub(super) lo: Vec<f64>,
    pub(super) hi: Vec<f64>,
    /// The most grid cells of `Ŝ` (Section 6.5.2), counted before building.
    #[serde(default = "default_max_grid_cells")]
    pub(super) max_grid_cells: usize,
}

fn default_max_grid_cells() -> usize {
    abstraction::MAX_GRID_CELLS
}

fn default_margin() -> f64 {
    0.01
}

/// The settings of the synthesis and of the exploration of `T_p`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSynthesis {
    /// `R_selec`.
    #[serde(default = "default_selections")]
    pub(super) selections: usize,
    #[serde(default = "default_seed")]
    pub(super) seed: u64,
    /// The most states of any synthesis model (`--max-states` overrides).
    pub(super) max_states: Option<usize>,
    /// The most MiB of a product with an automaton or its search
    /// (`--max-memory` overrides).
    pub(super) max_memory: Option<usize>,
    /// Steps of the layered exploration of `T_p` (Table 6.1).
    #[serde(default = "default_steps")]
    pub(super) product_steps: usize,
    /// The most tuples of a layer (`--max-states` overrides).
    pub(super) max_product_states: Option<usize>,
    /// Output instants per step of the closed-loop simulation.
    #[serde(default = "default_samples")]
    pub(super) samples_per_step: usize,
    /// The most `product_steps`.
    #[serde(default = "default_max_product_steps")]
    pub(super) max_product_steps: usize,
    /// The most `selections`.
    #[serde(default = "default_max_selections")]
    pub(super) max_selections: usize,
    /// The most `samples_per_step`.
    #[serde(default = "default_max_samples_per_step")]
    pub(super) max_samples_per_step: usize,
    /// The most transitions one selection search may enumerate.
    #[serde(default = "default_max_transitions")]
    pub(super) max_transitions: usize,
}

fn default_max_transitions() -> usize {
    abstraction::synthesis::Options::DEFAULT_TRANSITIONS
}

/// Default of `synthesis.max_product_steps`.
pub(super) const MAX_PRODUCT_STEPS: usize = 10_000;
/// Default of `synthesis.max_selections`.
pub(super) const MAX_SELECTIONS: usize = 10_000;
/// Default of `synthesis.max_samples_per_step`.
pub(super) const MAX_SAMPLES_PER_STEP: usize = 10_000;

fn default_max_product_steps() -> usize {
    MAX_PRODUCT_STEPS
}
fn default_max_selections() -> usize {
    MAX_SELECTIONS
}
fn default_max_samples_per_step() -> usize {
    MAX_SAMPLES_PER_STEP
}

impl Default for RawSynthesis {
    fn default() -> RawSynthesis {
        RawSynthesis {
            selections: default_selections(),
            seed: default_seed(),
            max_states: None,
            max_memory: None,
            product_steps: default_steps(),
            max_product_states: None,
            samples_per_step: default_samples(),
            max_product_steps: MAX_PRODUCT_STEPS,
            max_selections: MAX_SELECTIONS,
            max_samples_per_step: MAX_SAMPLES_PER_STEP,
            max_transitions: default_max_transitions(),
        }
    }
}

fn default_synthesis() -> Spanned<RawSynthesis> {
    Spanned::new(0..0, RawSynthesis::default())
}

fn default_selections() -> usize {
    10
}
fn default_seed() -> u64 {
    2019
}
fn default_steps() -> usize {
    15
}
fn default_samples() -> usize {
    8
}

/// A labelled region of `S`: services per agent (1-based agent numbers as keys).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRegion {
    pub(super) name: String,
    pub(super) lo: Vec<f64>,
    pub(super) hi: Vec<f64>,
    #[serde(default)]
    pub(super) services: BTreeMap<String, Vec<String>>,
}

/// One agent: its initial position and its task.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAgent {
    pub(super) position: Vec<f64>,
    pub(super) formula: Spanned<String>,
}
