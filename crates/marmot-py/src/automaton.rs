//! The timed Büchi automaton of a formula (Def. 2.15), as `marmot translate`
//! prints it: JSON, Graphviz DOT, TChecker.

use marmot::commands::translate::stats;
use mitl::tba::{dot, tck};
use mitl::{Formula, Semantics, Tba};
use serde_json::Value;

use crate::Error;

/// A translated formula.
pub struct Automaton {
    tba: Tba,
}

impl Automaton {
    /// Translates `formula` under `semantics`, with the limits of `marmot translate`.
    pub fn new(formula: &Formula, semantics: Semantics) -> Result<Automaton, Error> {
        let tba =
            mitl::translate(formula, semantics).map_err(|e| Error(format!("formula: {e}")))?;
        Ok(Automaton { tba })
    }

    /// An automaton read back from the JSON of `marmot translate --to json`
    /// (checked: every location, clock and edge it names exists).
    pub fn from_json(json: Value) -> Result<Automaton, Error> {
        let tba = serde_json::from_value(json).map_err(|e| Error(format!("automaton: {e}")))?;
        Ok(Automaton { tba })
    }

    /// `marmot translate --to dot`.
    pub fn dot(&self) -> String {
        dot::to_dot(&self.tba)
    }

    /// `marmot translate --to tck`, the system named `name`.
    pub fn tchecker(&self, name: &str) -> Result<String, Error> {
        tck::to_tck(&self.tba, name).map_err(|e| Error(e.to_string()))
    }

    /// `marmot translate --to json`: atoms, clocks, locations, edges, acceptance.
    pub fn json(&self) -> Result<Value, Error> {
        serde_json::to_value(&self.tba).map_err(|e| Error(e.to_string()))
    }

    /// Locations, edges, clocks, largest constant, acceptance sets.
    pub fn stats(&self) -> Value {
        stats(&self.tba)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formula::parse;

    #[test]
    fn the_counts_are_those_of_the_json() {
        let f = parse("G (red -> F[0,2] green)").expect("parses");
        let a = Automaton::new(&f, Semantics::Weak).expect("translates");
        let (json, stats) = (a.json().expect("writes"), a.stats());
        let len = |k: &str| json[k].as_array().map(Vec::len);
        assert_eq!(
            stats["locations"].as_u64(),
            len("locations").map(|n| n as u64)
        );
        assert_eq!(stats["edges"].as_u64(), len("edges").map(|n| n as u64));
        assert!(a.dot().starts_with("digraph"));
        assert!(a.tchecker("mitl").expect("exports").contains("system:mitl"));
        let back = Automaton::from_json(json.clone()).expect("reads back");
        assert_eq!(back.json().expect("writes"), json);
        assert_eq!(back.dot(), a.dot());
    }
}
