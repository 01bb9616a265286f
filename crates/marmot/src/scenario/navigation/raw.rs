//! The navigation scenario as written: serde types for each table, with
//! their positions kept for error messages.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

use crate::input::semantics_value::SemanticsValue;
use crate::scenario::tube_nmpc::raw::RawModel;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    #[allow(dead_code)]
    kind: String,
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    #[serde(default)]
    pub(super) semantics: SemanticsValue,
    pub(super) workspace: Spanned<RawWorkspace>,
    #[serde(default)]
    pub(super) rois: Vec<Spanned<RawRoi>>,
    pub(super) classes: Vec<Spanned<RawClass>>,
    #[serde(default)]
    pub(super) robots: Vec<Spanned<RawRobot>>,
    /// Draws RoI and robots instead of listing them.
    pub(super) random: Option<Spanned<RawRandom>>,
    pub(super) transitions: Option<Spanned<RawTransitions>>,
    pub(super) planning: Option<Spanned<RawPlanning>>,
    pub(super) execution: Option<Spanned<RawExecution>>,
    pub(super) thesis: Option<Spanned<RawThesis>>,
}

/// `W`, a box.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawWorkspace {
    pub(super) lower: Vec<f64>,
    pub(super) upper: Vec<f64>,
}

/// A RoI `B(y_z, p_z)`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRoi {
    pub(super) name: Spanned<String>,
    pub(super) centre: Vec<f64>,
    pub(super) radius: f64,
    /// Propositions that hold here for every robot (e.g. `obs`).
    #[serde(default)]
    pub(super) labels: Vec<String>,
    /// An unsafe region: no transition ends here, no ball may meet it.
    #[serde(default, rename = "unsafe")]
    pub(super) unsafe_region: bool,
}

/// A set: a box `{ lower, upper }`, a symmetric box `{ bound }` or a
/// Euclidean ball `{ radius }` (entered as its inscribed box).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSet {
    pub(super) lower: Option<Vec<f64>>,
    pub(super) upper: Option<Vec<f64>>,
    pub(super) bound: Option<f64>,
    pub(super) radius: Option<f64>,
}

/// A weight: `0.5` (times the identity) or a diagonal `[...]`.
#[derive(Clone, Deserialize)]
#[serde(untagged)]
pub(super) enum RawWeight {
    Scalar(f64),
    Diagonal(Vec<f64>),
}

/// Robots that share a transition table.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawClass {
    pub(super) name: Spanned<String>,
    pub(super) model: Spanned<RawModel>,
    /// The state components (from 1) that form the position.
    pub(super) position: Option<Vec<usize>>,
    pub(super) radius: f64,
    /// The desired state with the position still to be set (default zeros).
    pub(super) rest: Option<Vec<f64>>,
    /// `U_i`.
    pub(super) input: Spanned<RawSet>,
    /// `V_i` (second-order models).
    pub(super) velocity: Option<Spanned<RawSet>>,
    /// `h`, exact.
    pub(super) sampling: Spanned<mitl::Time>,
    /// `N` (`T = N h`).
    pub(super) horizon: Spanned<usize>,
    /// The most `horizon` steps.
    #[serde(default = "default_max_horizon")]
    pub(super) max_horizon: usize,
    #[serde(default = "one")]
    pub(super) substeps: usize,
    /// The most `substeps`.
    #[serde(default = "default_max_substeps")]
    pub(super) max_substeps: usize,
    pub(super) q: RawWeight,
    pub(super) r: RawWeight,
    pub(super) p: Option<RawWeight>,
    /// Multiply `Q` and `R` by `h` (the rectangle rule for (7.8a)).
    #[serde(default)]
    pub(super) integral: bool,
    /// This class's tube in the execution (instead of `[execution] tube`).
    pub(super) tube: Option<Spanned<RawTube>>,
}

fn one() -> usize {
    1
}

/// Default of `classes.max_horizon`.
pub(super) const MAX_HORIZON: usize = 1_000;
/// Default of `classes.max_substeps`.
pub(super) const MAX_SUBSTEPS: usize = 100;
/// Default of `transitions.max_time_limit` and `execution.max_duration`, seconds.
pub(super) const MAX_DURATION: f64 = 3600.0;
/// Default of `execution.max_samples_per_period`.
pub(super) const MAX_SAMPLES_PER_PERIOD: usize = 100;
/// Default of `random.max_robots` and `random.max_rois` (placement is
/// quadratic in their number).
pub(super) const MAX_RANDOM: usize = 10_000;
/// Default of `planning.max_replan_rounds`.
pub(super) const MAX_REPLAN_ROUNDS: usize = 20;

fn default_max_horizon() -> usize {
    MAX_HORIZON
}
fn default_max_substeps() -> usize {
    MAX_SUBSTEPS
}

/// One robot.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRobot {
    pub(super) name: Spanned<String>,
    pub(super) class: Option<Spanned<String>>,
    /// Start at the centre of this RoI, in the class's rest state.
    pub(super) start: Option<Spanned<String>>,
    /// Or at this position, in the class's rest state.
    pub(super) position: Option<Vec<f64>>,
    /// Or in this initial state.
    pub(super) initial: Option<Vec<f64>>,
    pub(super) sensing: f64,
    /// `L_i` beyond the RoI's own labels: RoI name → propositions.
    pub(super) labels: Option<Spanned<BTreeMap<String, Vec<String>>>>,
    pub(super) formula: Spanned<String>,
}

/// Random RoI and robots (the scale study).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRandom {
    pub(super) seed: u64,
    pub(super) robots: usize,
    pub(super) rois: usize,
    /// RoI radii are drawn uniformly in this range.
    pub(super) roi_radius: [f64; 2],
    /// The least gap between two RoI.
    #[serde(default = "default_gap")]
    pub(super) gap: f64,
    /// The least gap between two robots' balls at the start (default `gap`).
    pub(super) robot_gap: Option<f64>,
    /// Every robot's sensing radius.
    pub(super) sensing: f64,
    /// Visits per robot task: `F[a, b] visit_k` conjunctions.
    #[serde(default = "two")]
    pub(super) visits: usize,
    /// Deadlines are drawn up to this time.
    pub(super) horizon: f64,
    /// RoI that are unsafe for every robot.
    #[serde(default)]
    pub(super) unsafe_rois: usize,
    /// The most `robots` (default [`MAX_RANDOM`]).
    pub(super) max_robots: Option<usize>,
    /// The most `rois` (default [`MAX_RANDOM`]).
    pub(super) max_rois: Option<usize>,
}

fn default_gap() -> f64 {
    0.2
}
fn two() -> usize {
    2
}

/// Algorithm 2's limits.
#[derive(Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTransitions {
    /// Seconds a transition may take before the pair is refused.
    pub(super) time_limit: Option<f64>,
    /// The most `time_limit`, seconds (default [`MAX_DURATION`]).
    pub(super) max_time_limit: Option<f64>,
    /// The most solves of the tables, `classes × Z (Z − 1) × periods`
    /// (default `TransitionSettings::max_work`).
    pub(super) max_work: Option<u64>,
}

/// Synthesis and Algorithm 3.
#[derive(Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPlanning {
    /// Allow waiting in a RoI for this long (a self-loop; beyond Def. 7.3).
    pub(super) dwell: Option<mitl::Time>,
    /// Re-planning rounds of Algorithm 3 before relaxing.
    pub(super) replan_rounds: Option<usize>,
    /// The most `replan_rounds` (default [`MAX_REPLAN_ROUNDS`]).
    pub(super) max_replan_rounds: Option<usize>,
}

/// The online execution.
#[derive(Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawExecution {
    /// Seconds to execute (default: long enough to decide the formulas).
    pub(super) duration: Option<f64>,
    /// The longest execution, given or computed, seconds (default [`MAX_DURATION`]).
    pub(super) max_duration: Option<f64>,
    pub(super) samples_per_period: Option<usize>,
    /// The most `samples_per_period` (default [`MAX_SAMPLES_PER_PERIOD`]).
    pub(super) max_samples_per_period: Option<usize>,
    /// The most MiB of the execution's trace (default `ExecutionSettings::max_bytes`).
    pub(super) max_trace_mb: Option<u64>,
    /// Added to `𝔯_i + 𝔯_j` in the collision constraints.
    pub(super) margin: Option<f64>,
    /// A bounded additive disturbance on the simulated plants.
    pub(super) disturbance: Option<RawDisturbance>,
    /// The tube of Chapter 4 for every class without its own.
    pub(super) tube: Option<RawTube>,
}

/// `{ gain, radius }`: the tube feedback `κ = −k (x − x̄)` (rotated into
/// the body frame for the body-frame omnidirectional robot, (D.8) for
/// second-order classes) and the tube radius (derived for the
/// omnidirectional robot: `δ̃ / k` for `ẋ = u`, `δ̃ / (k − L)` for
/// `ẋ = R(θ) u`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTube {
    pub(super) gain: f64,
    pub(super) radius: Option<f64>,
}

/// `{ bound, seed }`: every state derivative component disturbed by a
/// uniform value in `[-bound, bound]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawDisturbance {
    pub(super) bound: f64,
    #[serde(default)]
    pub(super) seed: u64,
}

/// Numbers the thesis prints.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawThesis {
    #[serde(default)]
    pub(super) transition_times: Vec<RawThesisTime>,
}

/// `t_i(R_s, R_d)` as printed in Section 7.4.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawThesisTime {
    pub(super) robot: String,
    pub(super) from: String,
    pub(super) to: String,
    pub(super) time: f64,
}
