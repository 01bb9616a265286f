//! Serde support (feature `serde`): a timed Büchi automaton ([`Tba`],
//! Def. 2.15 with generalized acceptance) in the JSON format of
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
//! Constants are exact (strings, as [`Time`] writes them: `"1.5"`, `"1/3"`),
//! clocks by name, locations by id (their index). Reading checks what the
//! builder of [`Tba`] would panic on, and refuses with the place named: ids
//! not `0, 1, …` in order, an edge or acceptance set naming a location or an
//! edge that does not exist, an unknown clock (declared twice, or not at
//! all), an unknown comparison or acceptance kind, an atom of a letter not
//! among `atoms`. An automaton read back writes the same JSON.

use std::borrow::Cow;
use std::collections::{BTreeSet, HashMap};

use serde::de::{Deserialize, Deserializer, Error as _};
use serde::ser::{Serialize, Serializer};

use crate::tba::{AcceptanceSet, ClockConstraint, ClockId, Cmp, LocId, Tba};
use crate::time::Time;

/// The file: borrowed from an automaton when written, owned when read.
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Format<'a> {
    atoms: Cow<'a, BTreeSet<String>>,
    clocks: Cow<'a, [String]>,
    locations: Vec<Location<'a>>,
    edges: Vec<Edge<'a>>,
    acceptance: Vec<Acceptance>,
}

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Location<'a> {
    id: usize,
    name: Cow<'a, str>,
    initial: bool,
    invariant: Vec<Constraint<'a>>,
}

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Edge<'a> {
    source: usize,
    target: usize,
    letter: Letter<'a>,
    guard: Vec<Constraint<'a>>,
    resets: Vec<Cow<'a, str>>,
}

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Letter<'a> {
    present: Cow<'a, BTreeSet<String>>,
    absent: Cow<'a, BTreeSet<String>>,
}

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Constraint<'a> {
    clock: Cow<'a, str>,
    op: Cow<'a, str>,
    bound: Time,
}

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Acceptance {
    kind: String,
    members: Vec<usize>,
}

impl Serialize for Tba {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let constraints = |cs: &[ClockConstraint]| -> Vec<Constraint<'_>> {
            cs.iter()
                .map(|c| Constraint {
                    clock: Cow::Borrowed(&self.clocks()[c.clock.index()]),
                    op: Cow::Borrowed(c.cmp.symbol()),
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
                    name: Cow::Borrowed(name),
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
                    present: Cow::Borrowed(&e.letter.present),
                    absent: Cow::Borrowed(&e.letter.absent),
                },
                guard: constraints(&e.guard),
                resets: e
                    .resets
                    .iter()
                    .map(|c| Cow::Borrowed(self.clocks()[c.index()].as_str()))
                    .collect(),
            })
            .collect();
        let acceptance = self.acceptance().iter().map(acceptance_written).collect();
        Format {
            atoms: Cow::Borrowed(self.atoms()),
            clocks: Cow::Borrowed(self.clocks()),
            locations,
            edges,
            acceptance,
        }
        .serialize(s)
    }
}

fn acceptance_written(a: &AcceptanceSet) -> Acceptance {
    let (kind, members) = match a {
        AcceptanceSet::Edges(m) => ("edges", m.iter().copied().collect()),
        AcceptanceSet::Locations(m) => ("locations", m.iter().map(|l| l.index()).collect()),
    };
    Acceptance {
        kind: kind.into(),
        members,
    }
}

impl<'de> Deserialize<'de> for Tba {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Tba, D::Error> {
        Format::deserialize(d)?.build().map_err(D::Error::custom)
    }
}

impl Format<'_> {
    /// The automaton, or what is wrong and where.
    fn build(&self) -> Result<Tba, String> {
        let mut tba = Tba::new(self.atoms.iter().cloned());
        let mut clocks = HashMap::new();
        for (i, name) in self.clocks.iter().enumerate() {
            if clocks
                .insert(name.as_str(), tba.add_clock(name.clone()))
                .is_some()
            {
                return Err(format!("clocks[{i}]: `{name}` is declared twice"));
            }
        }
        for (i, l) in self.locations.iter().enumerate() {
            if l.id != i {
                return Err(format!(
                    "locations[{i}]: id {} (ids are 0, 1, … in order)",
                    l.id
                ));
            }
            let id = tba.add_location(l.name.clone());
            let at = |what: &str| format!("locations[{i}].{what}");
            tba.set_invariant(id, constraints(&l.invariant, &clocks, &at("invariant"))?);
            if l.initial {
                tba.add_initial(id);
            }
        }
        let count = self.locations.len();
        for (i, e) in self.edges.iter().enumerate() {
            let at = |what: &str| format!("edges[{i}].{what}");
            let loc = |v: usize, what: &str| {
                (v < count)
                    .then_some(LocId(v as u32))
                    .ok_or_else(|| format!("{}: {v} is not a location ({count})", at(what)))
            };
            let letter = crate::tba::LetterConstraint {
                present: e.letter.present.clone().into_owned(),
                absent: e.letter.absent.clone().into_owned(),
            };
            if let Some(a) = letter
                .present
                .iter()
                .chain(&letter.absent)
                .find(|a| !self.atoms.contains(*a))
            {
                return Err(format!("{}: `{a}` is not among the atoms", at("letter")));
            }
            let edge = crate::tba::Edge {
                source: loc(e.source, "source")?,
                target: loc(e.target, "target")?,
                guard: constraints(&e.guard, &clocks, &at("guard"))?,
                resets: e
                    .resets
                    .iter()
                    .map(|c| clock(c, &clocks, &at("resets")))
                    .collect::<Result<_, _>>()?,
                letter,
            };
            tba.add_edge(edge);
        }
        for (i, a) in self.acceptance.iter().enumerate() {
            tba.add_acceptance(acceptance_read(a, count, self.edges.len(), i)?);
        }
        Ok(tba)
    }
}

fn clock(name: &str, clocks: &HashMap<&str, ClockId>, at: &str) -> Result<ClockId, String> {
    clocks
        .get(name)
        .copied()
        .ok_or_else(|| format!("{at}: clock `{name}` is not declared in `clocks`"))
}

fn constraints(
    cs: &[Constraint<'_>],
    clocks: &HashMap<&str, ClockId>,
    at: &str,
) -> Result<Vec<ClockConstraint>, String> {
    cs.iter()
        .enumerate()
        .map(|(j, c)| {
            let at = format!("{at}[{j}]");
            let cmp = [Cmp::Lt, Cmp::Le, Cmp::Ge, Cmp::Gt]
                .into_iter()
                .find(|cmp| cmp.symbol() == c.op)
                .ok_or_else(|| format!("{at}: op `{}` (one of <, <=, >=, >)", c.op))?;
            Ok(ClockConstraint {
                clock: clock(&c.clock, clocks, &at)?,
                cmp,
                bound: c.bound,
            })
        })
        .collect()
}

fn acceptance_read(
    a: &Acceptance,
    locations: usize,
    edges: usize,
    i: usize,
) -> Result<AcceptanceSet, String> {
    let within = |bound: usize, what: &str| match a.members.iter().find(|&&m| m >= bound) {
        Some(m) => Err(format!(
            "acceptance[{i}].members: {m} is not {what} ({bound})"
        )),
        None => Ok(a.members.iter().copied()),
    };
    match a.kind.as_str() {
        "edges" => Ok(AcceptanceSet::Edges(within(edges, "an edge")?.collect())),
        "locations" => Ok(AcceptanceSet::Locations(
            within(locations, "a location")?
                .map(|m| LocId(m as u32))
                .collect(),
        )),
        other => Err(format!(
            "acceptance[{i}]: kind `{other}` (edges or locations)"
        )),
    }
}

#[cfg(test)]
mod tests {
    use crate::semantics::Semantics;
    use crate::tba::{translate, Tba};
    use serde_json::json;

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

    #[test]
    fn an_automaton_read_back_writes_the_same_file_and_accepts_the_same_words() {
        use crate::tba::accepts;
        use crate::word::TimedWord;
        let word: TimedWord = serde_json::from_str(
            r#"{"prefix": [{"props": ["p"], "time": 0}], "cycle": [{"props": ["q"], "time": "3/2"}, {"time": 2}], "period": 2}"#,
        )
        .expect("a word");
        for (text, semantics) in [
            ("G (p -> F[1,2] q)", Semantics::Weak),
            ("G (p -> F[1,2] q)", Semantics::Strict),
            ("p U[0,3/2] q", Semantics::Weak),
            ("G F q && F[0,1] p", Semantics::Strict),
            ("false", Semantics::Weak),
        ] {
            let formula = crate::parse::parse(text).expect("a formula");
            let tba = translate(&formula, semantics).expect("translates");
            let written = serde_json::to_string(&tba).expect("writes");
            let read: Tba = serde_json::from_str(&written).expect("reads back");
            assert_eq!(
                serde_json::to_string(&read).expect("writes"),
                written,
                "{text}"
            );
            assert_eq!(
                accepts(&read, &word).expect("decides"),
                accepts(&tba, &word).expect("decides"),
                "{text}"
            );
        }
    }

    #[test]
    fn a_broken_automaton_file_is_refused_with_the_place() {
        let formula = crate::parse::parse("G (p -> F[1,2] q)").expect("a formula");
        let tba = translate(&formula, Semantics::Weak).expect("translates");
        let good = serde_json::to_value(&tba).expect("writes");
        let edges = good["edges"].as_array().map_or(0, Vec::len);
        let cases = [
            (
                "/edges/0/target",
                json!(999),
                "edges[0].target: 999 is not a location",
            ),
            ("/locations/0/id", json!(5), "locations[0]: id 5"),
            (
                "/edges/0/resets",
                json!(["nope"]),
                "edges[0].resets: clock `nope`",
            ),
            (
                "/clocks",
                json!(["a", "a"]),
                "clocks[1]: `a` is declared twice",
            ),
            (
                "/edges/0/letter/present",
                json!(["r"]),
                "edges[0].letter: `r`",
            ),
            (
                "/acceptance",
                json!([{"kind": "edges", "members": [edges]}]),
                "is not an edge",
            ),
            (
                "/acceptance",
                json!([{"kind": "states", "members": []}]),
                "kind `states`",
            ),
        ];
        for (pointer, value, message) in cases {
            let mut v = good.clone();
            *v.pointer_mut(pointer).expect(pointer) = value;
            let error = serde_json::from_value::<Tba>(v)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default();
            assert!(error.contains(message), "`{message}` not in `{error}`");
        }
    }
}
