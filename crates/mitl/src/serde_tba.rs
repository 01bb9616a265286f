//! Serde support (feature `serde`): a timed Büchi automaton ([`Tba`],
//! Def. 2.15 with generalized acceptance) written in the JSON format of
//! `marmot translate --to json` (docs/translation.md, Exports):
//!
//! ```json
//! {"atoms": ["p"], "clocks": ["x0_1"],
//!  "locations": [{"id": 0, "name": "l0", "initial": true,
//!                 "invariant": [{"clock": "x0_1", "op": "<=", "bound": "1.5"}]}],
//!  "edges": [{"source": 0, "target": 0, "letter": {"present": ["p"], "absent": []},
//!             "guard": [], "resets": ["x0_1"]}],
//!  "acceptance": [{"kind": "edges", "members": [0]}]}
//! ```
//!
//! Constants are exact (strings, as [`Time`] writes them: `"1.5"`, `"1/3"`), clocks by name,
//! locations by id (their index). Writing only: an automaton is built by
//! the translation (Section 2.7), not read back.

use std::collections::BTreeSet;

use serde::ser::{Serialize, Serializer};

use crate::tba::{AcceptanceSet, ClockConstraint, LocId, Tba};
use crate::time::Time;

#[derive(serde::Serialize)]
struct Written<'a> {
    atoms: &'a BTreeSet<String>,
    clocks: &'a [String],
    locations: Vec<Location<'a>>,
    edges: Vec<Edge<'a>>,
    acceptance: Vec<Acceptance>,
}

#[derive(serde::Serialize)]
struct Location<'a> {
    id: usize,
    name: &'a str,
    initial: bool,
    invariant: Vec<Constraint<'a>>,
}

#[derive(serde::Serialize)]
struct Edge<'a> {
    source: usize,
    target: usize,
    letter: Letter<'a>,
    guard: Vec<Constraint<'a>>,
    resets: Vec<&'a str>,
}

#[derive(serde::Serialize)]
struct Letter<'a> {
    present: &'a BTreeSet<String>,
    absent: &'a BTreeSet<String>,
}

#[derive(serde::Serialize)]
struct Constraint<'a> {
    clock: &'a str,
    op: &'static str,
    bound: Time,
}

#[derive(serde::Serialize)]
struct Acceptance {
    kind: &'static str,
    members: Vec<usize>,
}

impl Serialize for Tba {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let constraints = |cs: &[ClockConstraint]| -> Vec<Constraint<'_>> {
            cs.iter()
                .map(|c| Constraint {
                    clock: &self.clocks()[c.clock.index()],
                    op: c.cmp.symbol(),
                    bound: c.bound,
                })
                .collect()
        };
        let locations = self
            .locations()
            .iter()
            .enumerate()
            .map(|(i, name)| {
                let id = LocId(i as u32);
                Location {
                    id: i,
                    name,
                    initial: self.initial().contains(&id),
                    invariant: constraints(self.invariant(id)),
                }
            })
            .collect();
        let edges = self
            .edges()
            .iter()
            .map(|e| Edge {
                source: e.source.index(),
                target: e.target.index(),
                letter: Letter {
                    present: &e.letter.present,
                    absent: &e.letter.absent,
                },
                guard: constraints(&e.guard),
                resets: e
                    .resets
                    .iter()
                    .map(|c| self.clocks()[c.index()].as_str())
                    .collect(),
            })
            .collect();
        let acceptance = self
            .acceptance()
            .iter()
            .map(|a| match a {
                AcceptanceSet::Edges(m) => Acceptance {
                    kind: "edges",
                    members: m.iter().copied().collect(),
                },
                AcceptanceSet::Locations(m) => Acceptance {
                    kind: "locations",
                    members: m.iter().map(|l| l.index()).collect(),
                },
            })
            .collect();
        Written {
            atoms: self.atoms(),
            clocks: self.clocks(),
            locations,
            edges,
            acceptance,
        }
        .serialize(s)
    }
}

#[cfg(test)]
mod tests {
    use crate::semantics::Semantics;
    use crate::tba::translate;

    #[test]
    fn an_automaton_writes_every_part_with_exact_constants() {
        let formula = crate::parse::parse("G (red -> G[0,3/2] !red)").expect("a formula");
        let tba = translate(&formula, Semantics::Strict).expect("translates");
        let v = serde_json::to_value(&tba).expect("writes");
        assert_eq!(v["atoms"], serde_json::json!(["red"]));
        assert_eq!(
            v["clocks"].as_array().map(Vec::len),
            Some(tba.clocks().len())
        );
        assert_eq!(
            v["locations"].as_array().map(Vec::len),
            Some(tba.locations().len())
        );
        assert_eq!(v["edges"].as_array().map(Vec::len), Some(tba.edges().len()));
        let initial: Vec<usize> = tba.initial().iter().map(|l| l.index()).collect();
        for (i, l) in v["locations"]
            .as_array()
            .expect("locations")
            .iter()
            .enumerate()
        {
            assert_eq!(l["id"], i);
            assert_eq!(l["initial"], initial.contains(&i));
        }
        let bounds: Vec<&str> = v["edges"]
            .as_array()
            .expect("edges")
            .iter()
            .chain(v["locations"].as_array().expect("locations"))
            .flat_map(|e| {
                let cs = if e.get("guard").is_some() {
                    &e["guard"]
                } else {
                    &e["invariant"]
                };
                cs.as_array().expect("constraints").iter()
            })
            .map(|c| c["bound"].as_str().expect("a string"))
            .collect();
        assert!(bounds.contains(&"1.5"), "the bound 3/2 exactly: {bounds:?}");
    }
}
