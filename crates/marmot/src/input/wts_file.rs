//! The WTS file format (TOML or JSON), Def. 2.11:
//!
//! ```toml
//! initial = ["s0"]
//! [states]            # state = its labels L(s)
//! s0 = ["green"]
//! s1 = []
//! [[transitions]]     # action is optional
//! from = "s0"
//! to = "s1"
//! weight = 1.0
//! [runs.r1]           # named runs, optional
//! cycle = ["s0", "s1"]
//! ```

use std::collections::{BTreeMap, BTreeSet};

use mitl::Wts;
use serde::Deserialize;

use super::run_spec::RawRun;

/// A WTS as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWts {
    /// Names of the initial states.
    pub initial: Vec<String>,
    /// Each state with its labels.
    pub states: BTreeMap<String, BTreeSet<String>>,
    /// The transition relation with weights.
    #[serde(default)]
    pub transitions: Vec<RawTransition>,
    /// Named runs of this WTS.
    #[serde(default)]
    pub runs: BTreeMap<String, RawRun>,
}

/// A transition as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTransition {
    /// Source state.
    pub from: String,
    /// Target state.
    pub to: String,
    /// Duration, positive.
    pub weight: mitl::Time,
    /// Action label.
    pub action: Option<String>,
}

impl RawWts {
    /// The validated WTS; the message says what is wrong.
    pub fn build(&self) -> Result<Wts, String> {
        let states = self
            .states
            .iter()
            .map(|(n, l)| (n.clone(), l.clone()))
            .collect();
        let transitions = self
            .transitions
            .iter()
            .map(|t| (t.from.clone(), t.action.clone(), t.to.clone(), t.weight))
            .collect();
        Wts::new(states, &self.initial, transitions).map_err(|e| e.to_string())
    }

    /// The run named `name` in the file, or else `name` read as an inline run.
    pub fn run(&self, name: &str) -> Result<RawRun, String> {
        match self.runs.get(name) {
            Some(run) => Ok(run.clone()),
            None => RawRun::parse_inline(name).map_err(|e| {
                format!("`{name}` is neither a run of the file nor an inline run: {e}")
            }),
        }
    }
}
