//! An independent emptiness checker for the TChecker files Marmot exports
//! (`planning::tck`, `mitl::tba::tck`), so that their verdicts can be
//! confirmed without TChecker itself and by another algorithm than the
//! planner's: zones (difference-bound matrices) instead of integer clock
//! ticks on explicit products.
//!
//! * [`system`] parses the subset of TChecker's file format Marmot emits and
//!   refuses everything else with a located error;
//! * [`zone_graph`] gives TChecker's semantics (asynchronous product,
//!   bounded integers, guards, statements, invariants, urgent locations) on
//!   zones ([`dbm`]), with the Extra_M^+ extrapolation;
//! * [`buchi`] decides whether the finite abstract zone graph has a
//!   reachable cycle visiting every given label, as `tck-liveness -a
//!   couvscc -l LABELS` does. Like couvscc it does **not** check that time
//!   diverges on that cycle: Marmot's exports build divergence in (positive
//!   transition weights, the `div` process).
//!
//! See `docs/tck-zone.md` for the algorithm, its soundness and how it was used.

#![deny(missing_docs)]

pub mod buchi;
pub mod dbm;
pub mod expr;
pub mod system;
pub mod zone_graph;

pub use system::{parse, ParseError, System};

/// The answer: is the language of accepting runs empty?
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// No reachable cycle visits every label.
    Empty,
    /// Some reachable cycle visits every label.
    NonEmpty,
}

/// A verdict with the size of the abstract zone graph that gave it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Report {
    /// The verdict.
    pub verdict: Verdict,
    /// Reachable abstract symbolic states.
    pub states: usize,
    /// Transitions between them (without duplicates).
    pub transitions: usize,
}

/// Why a file could not be checked.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CheckError {
    /// The file is ill-formed or outside the subset.
    #[error(transparent)]
    Parse(#[from] ParseError),
    /// More than 64 labels.
    #[error("at most 64 labels are supported, {0} given")]
    TooManyLabels(usize),
    /// The zone graph outgrew the state limit.
    #[error("the zone graph exceeds {0} states (raise --max-states)")]
    TooManyStates(usize),
    /// The zone graph outgrew the memory budget.
    #[error("the zone graph exceeds the memory budget of {} MiB after {states} states of {clocks} clocks (each stores a {dim}x{dim} DBM, about {per_state} bytes in all); raise --max-memory or simplify the file", .budget >> 20, dim = .clocks + 1)]
    OverBudget {
        /// The budget, in bytes.
        budget: usize,
        /// The states stored when it was reached.
        states: usize,
        /// The clocks of the system.
        clocks: usize,
        /// The bytes stored per state (both copies of the state, its successor list).
        per_state: usize,
    },
}

/// How far [`check`] may explore: at most `states` abstract states, and at
/// most `bytes` bytes of stored states and edges (see
/// [`buchi::stored_bytes`]). A state count alone is no memory bound: a state
/// holds a DBM of `(n + 1)²` bounds for `n` clocks, 18 KiB for 47 clocks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// The most abstract states.
    pub states: usize,
    /// The most bytes stored.
    pub bytes: usize,
}

impl Budget {
    /// The default memory budget, 2 GiB.
    pub const DEFAULT_BYTES: usize = 2 << 30;
}

impl Default for Budget {
    /// No state limit, [`Budget::DEFAULT_BYTES`].
    fn default() -> Budget {
        Budget {
            states: usize::MAX,
            bytes: Budget::DEFAULT_BYTES,
        }
    }
}

impl From<usize> for Budget {
    /// At most `states` states, within the default memory budget.
    fn from(states: usize) -> Budget {
        Budget {
            states,
            ..Budget::default()
        }
    }
}

/// Parses `text` and decides generalized Büchi emptiness for `labels` (a
/// label no location carries is never visited, so the answer is then
/// [`Verdict::Empty`], as in TChecker), within `budget` (a number of
/// states, or a [`Budget`]).
///
/// # Errors
/// [`CheckError`] for ill-formed input, more than 64 labels, or a zone graph
/// beyond the budget.
pub fn check(
    text: &str,
    labels: &[String],
    budget: impl Into<Budget>,
) -> Result<Report, CheckError> {
    let system = parse(text)?;
    check_system(&system, labels, budget)
}

/// [`check`] on a parsed system.
///
/// # Errors
/// As [`check`], without the parse errors.
pub fn check_system(
    system: &System,
    labels: &[String],
    budget: impl Into<Budget>,
) -> Result<Report, CheckError> {
    if labels.len() > 64 {
        return Err(CheckError::TooManyLabels(labels.len()));
    }
    let graph = zone_graph::ZoneGraph::new(system);
    let explored = buchi::explore(&graph, labels, budget.into())?;
    let full = if labels.len() == 64 {
        u64::MAX
    } else {
        (1u64 << labels.len()) - 1
    };
    let verdict = if buchi::has_accepting_cycle(&explored, full) {
        Verdict::NonEmpty
    } else {
        Verdict::Empty
    };
    Ok(Report {
        verdict,
        states: explored.states.len(),
        transitions: explored.succ.iter().map(Vec::len).sum(),
    })
}
