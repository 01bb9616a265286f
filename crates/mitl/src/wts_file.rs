//! Serde support (feature `serde`): a weighted transition system ([`Wts`],
//! Def. 2.11) in the WTS file format of `marmot check --wts` (TOML or
//! JSON; `marmot check --help`):
//!
//! ```json
//! {"initial": ["s0"],
//!  "states": {"s0": ["green"], "s1": []},
//!  "transitions": [{"from": "s0", "to": "s1", "weight": 1.5, "action": "go"}]}
//! ```
//!
//! `states` maps each state to its labels `L(s)`, in the order written
//! (a state's [`crate::wts::StateId`] is its place there); `action` is
//! optional; weights are exact times (a number or a string like `"3/2"`,
//! as [`crate::Time`] reads them). Reading validates as [`Wts::new`] does:
//! a state defined twice, an unknown state, no initial state or a weight
//! of zero is an error naming it.

use std::collections::BTreeSet;
use std::fmt;

use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::ser::{SerializeMap, Serializer};
use serde::{Deserialize, Serialize};

use crate::time::Time;
use crate::wts::{Wts, WtsError};

/// A WTS as the file writes it.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WtsFile {
    /// Names of the initial states.
    pub initial: Vec<String>,
    /// Each state with its labels, in order.
    pub states: States,
    /// The transition relation with weights.
    #[serde(default)]
    pub transitions: Vec<TransitionFile>,
}

/// The states of a [`WtsFile`], a map from name to labels that keeps the
/// order written (and so sees a name written twice).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct States(pub Vec<(String, BTreeSet<String>)>);

/// A transition as the file writes it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransitionFile {
    /// Source state.
    pub from: String,
    /// Target state.
    pub to: String,
    /// Duration, positive.
    pub weight: Time,
    /// Action label.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub action: Option<String>,
}

impl WtsFile {
    /// The file of `wts`: its states in [`crate::wts::StateId`] order.
    pub fn of(wts: &Wts) -> WtsFile {
        let name = |s| wts.name(s).to_string();
        WtsFile {
            initial: wts.initial().iter().map(|&s| name(s)).collect(),
            states: States(
                (0..wts.num_states())
                    .map(|i| {
                        let s = crate::wts::StateId(i);
                        (name(s), wts.label(s).clone())
                    })
                    .collect(),
            ),
            transitions: wts
                .transitions()
                .iter()
                .map(|t| TransitionFile {
                    from: name(t.from),
                    to: name(t.to),
                    weight: t.weight,
                    action: t.action.clone(),
                })
                .collect(),
        }
    }

    /// The validated WTS.
    pub fn build(&self) -> Result<Wts, WtsError> {
        let transitions = self
            .transitions
            .iter()
            .map(|t| (t.from.clone(), t.action.clone(), t.to.clone(), t.weight))
            .collect();
        Wts::new(self.states.0.clone(), &self.initial, transitions)
    }
}

impl Serialize for States {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (name, labels) in &self.0 {
            map.serialize_entry(name, labels)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for States {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<States, D::Error> {
        d.deserialize_map(StatesVisitor)
    }
}

struct StatesVisitor;

impl<'de> Visitor<'de> for StatesVisitor {
    type Value = States;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a table of states, each with its list of labels")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<States, A::Error> {
        let mut states = Vec::new();
        while let Some(entry) = map.next_entry::<String, BTreeSet<String>>()? {
            states.push(entry);
        }
        Ok(States(states))
    }
}

impl Serialize for Wts {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        WtsFile::of(self).serialize(s)
    }
}

impl<'de> Deserialize<'de> for Wts {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Wts, D::Error> {
        WtsFile::deserialize(d)?.build().map_err(de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = r#"{"initial": ["b"],
        "states": {"b": ["green"], "a": []},
        "transitions": [{"from": "b", "to": "a", "weight": "3/2", "action": "go"},
                        {"from": "a", "to": "b", "weight": 2}]}"#;

    #[test]
    fn a_wts_reads_in_the_order_written_and_writes_the_same_system() {
        let wts: Wts = serde_json::from_str(FILE).expect("a WTS");
        assert_eq!(wts.name(crate::wts::StateId(0)), "b");
        assert_eq!(wts.transitions()[0].weight, "3/2".parse().expect("a time"));
        assert_eq!(wts.transitions()[0].action.as_deref(), Some("go"));
        let written = serde_json::to_string(&wts).expect("writes");
        assert!(
            written.contains(r#"{"b":["green"],"a":[]}"#)
                && written.contains(r#"{"from":"a","to":"b","weight":"2"}"#),
            "{written}"
        );
        let again: Wts = serde_json::from_str(&written).expect("reads back");
        assert_eq!(serde_json::to_string(&again).expect("writes"), written);
        assert_eq!(again.transitions(), wts.transitions());
    }

    #[test]
    fn a_file_that_is_no_wts_is_refused_with_the_reason() {
        for (edit, message) in [
            (("\"a\": []", "\"b\": []"), "state `b` is defined twice"),
            (("\"to\": \"a\"", "\"to\": \"c\""), "`c` is not a state"),
            (("\"weight\": 2", "\"weight\": 0"), "weight 0"),
            (("[\"b\"],", "[],"), "no initial state"),
            (("\"action\"", "\"verb\""), "unknown field `verb`"),
        ] {
            let text = FILE.replacen(edit.0, edit.1, 1);
            let error = serde_json::from_str::<Wts>(&text)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default();
            assert!(error.contains(message), "`{message}` not in `{error}`");
        }
    }
}
