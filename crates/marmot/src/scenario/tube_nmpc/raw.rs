//! The scenario file as written: serde types for each table, with their
//! positions kept for error messages.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    #[allow(dead_code)]
    kind: String,
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    pub(super) simulation: Spanned<RawSimulation>,
    pub(super) model: Spanned<RawModel>,
    pub(super) sets: Spanned<RawSets>,
    pub(super) tube: Spanned<RawTube>,
    pub(super) weights: Spanned<RawWeights>,
    pub(super) team: Option<Spanned<RawTeam>>,
    pub(super) agents: Vec<Spanned<RawAgent>>,
    #[serde(default)]
    pub(super) thesis: Option<RawThesis>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSimulation {
    /// `h`.
    pub(super) sampling: Spanned<f64>,
    pub(super) duration: Spanned<f64>,
    /// `N` (the horizon is `T = N h`).
    pub(super) horizon: Spanned<usize>,
    #[serde(default = "one")]
    pub(super) substeps: usize,
    #[serde(default = "ten")]
    pub(super) outputs_per_period: usize,
    #[serde(default)]
    pub(super) feedback: RawFeedback,
    #[serde(default = "default_rtol")]
    pub(super) rtol: f64,
    #[serde(default = "default_atol")]
    pub(super) atol: f64,
    /// Allowed excess of `‖x − x̄‖` over the tube radius (integration error).
    #[serde(default = "default_tolerance")]
    pub(super) tube_tolerance: f64,
    /// The most RK4 steps `N × substeps` of one horizon.
    #[serde(default = "default_max_horizon")]
    pub(super) max_horizon: usize,
    /// The most periods `duration / h`.
    #[serde(default = "default_max_periods")]
    pub(super) max_periods: usize,
    /// The most memory of the recorded traces, in MiB (estimated before the run).
    #[serde(default = "default_max_trace_mb")]
    pub(super) max_trace_mb: usize,
}

/// Default of `simulation.max_horizon`.
pub(super) const MAX_HORIZON: usize = 10_000;
/// Default of `simulation.max_periods`.
pub(super) const MAX_PERIODS: usize = 100_000;
/// Default of `simulation.max_trace_mb`.
pub(super) const MAX_TRACE_MB: usize = 2048;

fn default_max_horizon() -> usize {
    MAX_HORIZON
}
fn default_max_periods() -> usize {
    MAX_PERIODS
}
fn default_max_trace_mb() -> usize {
    MAX_TRACE_MB
}

fn one() -> usize {
    1
}
fn ten() -> usize {
    10
}
fn default_rtol() -> f64 {
    1e-9
}
fn default_atol() -> f64 {
    1e-10
}
fn default_tolerance() -> f64 {
    1e-6
}

#[derive(Clone, Copy, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(super) enum RawFeedback {
    #[default]
    Continuous,
    Sampled,
}

/// A model: `builtin = "..."` with its parameters, or expressions.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawModel {
    pub(crate) builtin: Option<Spanned<String>>,
    /// First order: `ẋ = f(x, u)`, one expression per state.
    pub(crate) f: Option<Spanned<Vec<Spanned<String>>>>,
    /// First order: the number of inputs (default: the number of states).
    pub(crate) inputs: Option<usize>,
    /// Second order (App. D): `f(x, v)` of (D.1b), one expression per position.
    pub(crate) field: Option<Spanned<Vec<Spanned<String>>>>,
    /// Second order: `G` by rows.
    pub(crate) g: Option<Spanned<Vec<Vec<f64>>>>,
    /// `damped`: spring, damper and drag coefficients.
    pub(crate) k: Option<Vec<f64>>,
    pub(crate) d: Option<Vec<f64>>,
    pub(crate) c: Option<Vec<f64>>,
    /// `auv-error`: `"thesis"` or `"flipped"`.
    pub(crate) sign: Option<Spanned<String>>,
    /// `omnidirectional`: commands in the body frame (default) or the world frame.
    pub(crate) body_frame: Option<bool>,
    /// The disturbance `δ(t, x)`: one expression per state (first order) or
    /// per velocity (second order).
    pub(crate) w: Option<Spanned<Vec<Spanned<String>>>>,
    #[serde(default)]
    pub(crate) params: BTreeMap<String, f64>,
}

/// A box `{ lower = [...], upper = [...] }` or a ball `{ radius = R }`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRegion {
    pub(super) lower: Option<Vec<f64>>,
    pub(super) upper: Option<Vec<f64>>,
    pub(super) radius: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSets {
    /// `W` (Ch. 4, App. E) or the position set `X` (App. D), a box.
    pub(super) state: Spanned<RawRegion>,
    /// `V` (App. D).
    pub(super) velocity: Option<Spanned<RawRegion>>,
    /// `U`.
    pub(super) input: Spanned<RawRegion>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTube {
    /// `δ̃` (4.2).
    pub(super) disturbance_bound: Spanned<f64>,
    /// `k` given; or
    pub(super) gain: Option<f64>,
    /// `ρ` of (D.9), with `gain`, second order.
    pub(super) rho: Option<f64>,
    /// the radius the gain is chosen for.
    pub(super) radius: Option<f64>,
    pub(super) lipschitz: Option<f64>,
    pub(super) j_lower: Option<f64>,
    pub(super) lipschitz_position: Option<f64>,
    pub(super) lipschitz_velocity: Option<f64>,
    pub(super) g_lower: Option<f64>,
    /// `S` of `κ = −k S (e − ē)`.
    pub(super) feedback_directions: Option<Vec<f64>>,
}

/// A weight: `0.5` (times the identity), a diagonal `[...]` or a matrix `[[...], ...]`.
#[derive(Clone, Deserialize)]
#[serde(untagged)]
pub(super) enum RawWeight {
    Scalar(f64),
    Diagonal(Vec<f64>),
    Matrix(Vec<Vec<f64>>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawWeights {
    pub(super) q: RawWeight,
    pub(super) r: RawWeight,
    pub(super) p: Option<RawWeight>,
    /// `"none"` (default) or `"quasi-infinite"`.
    #[serde(default)]
    pub(super) terminal: RawTerminal,
    #[serde(default = "default_scaling")]
    pub(super) terminal_scaling: f64,
    /// Multiply `Q` and `R` by `h` (the rectangle rule for the integral of (4.17a)); default true.
    #[serde(default = "yes")]
    pub(super) integral: bool,
    /// The input the stage cost is centred on; default: the equilibrium input at the target.
    pub(super) input_reference: Option<Vec<f64>>,
}

fn default_scaling() -> f64 {
    1.5
}
fn yes() -> bool {
    true
}

#[derive(Clone, Copy, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub(super) enum RawTerminal {
    #[default]
    None,
    QuasiInfinite,
}

#[derive(Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTeam {
    /// `𝔡_i` for every agent (default: no neighbours).
    pub(super) sensing: Option<f64>,
    /// `𝔯_i` for every agent.
    pub(super) body_radius: Option<f64>,
    /// Impose connectivity `‖x_i − x_j‖ < 𝔡_i` (4.16); default true.
    pub(super) connectivity: Option<bool>,
    /// Impose collision avoidance `‖x_i − x_j‖ > 𝔯_i + 𝔯_j`; default false (Ch. 4 has none).
    pub(super) collision: Option<bool>,
    /// The state components (from 1) that form the position.
    pub(super) position: Option<Vec<usize>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAgent {
    pub(super) label: Option<String>,
    /// This agent's own model (Remark 4.9: heterogeneous agents), with the
    /// same state and input dimensions as `[model]`.
    pub(super) model: Option<Spanned<RawModel>>,
    /// This agent's own `[tube]` (for its own model).
    pub(super) tube: Option<Spanned<RawTube>>,
    pub(super) initial: Vec<f64>,
    pub(super) target: Vec<f64>,
    pub(super) sensing: Option<f64>,
    pub(super) body_radius: Option<f64>,
}

/// Numbers the thesis prints, compared with the computed ones in the summary.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawThesis {
    pub(super) tube_radius: Option<f64>,
    pub(super) tightened_input: Option<[f64; 2]>,
    /// `Ē_i` in error coordinates, per agent: `[[lo_1, hi_1], [lo_2, hi_2], ...]`.
    pub(super) tightened_error_sets: Option<Vec<Vec<[f64; 2]>>>,
}
