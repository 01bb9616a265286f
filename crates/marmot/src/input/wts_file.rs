//! The WTS file format (TOML or JSON), Def. 2.11, as the library reads it
//! ([`mitl::wts_file`]) with named runs besides; states are numbered in
//! name order:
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

use mitl::wts_file::{States, TransitionFile, WtsFile};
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

/// A transition as written: the library's ([`mitl::wts_file`]).
pub type RawTransition = TransitionFile;

impl RawWts {
    /// The validated WTS; the message says what is wrong.
    pub fn build(&self) -> Result<Wts, String> {
        let file = WtsFile {
            initial: self.initial.clone(),
            states: States(self.states.clone().into_iter().collect()),
            transitions: self.transitions.clone(),
        };
        file.build().map_err(|e| e.to_string())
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
