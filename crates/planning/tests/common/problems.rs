//! Random two-agent planning problems (Chapter 5): small WTSs, formulas over
//! each agent's atoms and a team formula over both, built from the public
//! API only. Shared by `tests/plan.rs` and by `tck-zone`'s agreement tests.

use std::collections::BTreeSet;

use mitl::{parse, Formula, Interval, Semantics, Time, Upper, Wts};
use planning::{Agent, Problem};
use proptest::prelude::*;

use super::formulas::formulas_with;

/// `n / 2`.
pub fn half(n: u64) -> Time {
    Time::from_fraction(n, 2).expect("nonzero")
}

/// Small intervals in halves, bounded ones with `a ≤ b − a`.
pub fn arb_interval() -> impl Strategy<Value = Interval> {
    let bounded = (0u64..3, 0u64..3).prop_map(|(lo, extra)| {
        let width = lo.max(1) + extra;
        Interval::new(
            half(lo),
            true,
            Upper::Finite {
                bound: half(lo + width),
                closed: true,
            },
        )
        .expect("lo < hi")
    });
    prop_oneof![2 => Just(Interval::UNBOUNDED), 3 => bounded]
}

/// A WTS over `atoms` with 2-3 states, every state with a successor.
pub fn arb_wts(atoms: [&'static str; 2]) -> impl Strategy<Value = Wts> {
    let state = prop::collection::vec(any::<bool>(), 2);
    (
        prop::collection::vec(state, 2..=3),
        prop::collection::vec((0usize..3, 0usize..3, 1u64..4), 1..4),
    )
        .prop_map(move |(labels, extra)| {
            let n = labels.len();
            let states = labels
                .iter()
                .enumerate()
                .map(|(i, l)| {
                    let props: BTreeSet<String> = atoms
                        .iter()
                        .zip(l)
                        .filter(|(_, &on)| on)
                        .map(|(a, _)| a.to_string())
                        .collect();
                    (format!("s{i}"), props)
                })
                .collect();
            let mut transitions: Vec<(String, Option<String>, String, Time)> = (0..n)
                .map(|i| (format!("s{i}"), None, format!("s{}", (i + 1) % n), half(2)))
                .collect();
            for (a, b, w) in extra {
                let (a, b) = (a % n, b % n);
                if !transitions
                    .iter()
                    .any(|x| x.0 == format!("s{a}") && x.2 == format!("s{b}"))
                {
                    transitions.push((format!("s{a}"), None, format!("s{b}"), half(w)));
                }
            }
            Wts::new(states, &["s0".to_string()], transitions).expect("valid")
        })
}

/// `f` over `p`, `q`, `r` with its atoms renamed to `names`.
pub fn rename(f: &Formula, names: [&str; 3]) -> Formula {
    let text = f.to_string();
    let mut out = String::new();
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        let boundary = |c: Option<&char>| c.is_none_or(|c| !c.is_alphanumeric() && *c != '_');
        let prev_ok = out
            .chars()
            .last()
            .is_none_or(|c| !c.is_alphanumeric() && c != '_');
        match c {
            'p' | 'q' | 'r' if prev_ok && boundary(chars.peek()) => {
                out.push_str(names[(c as u8 - b'p') as usize]);
            }
            _ => out.push(c),
        }
    }
    parse(&out).unwrap_or_else(|e| panic!("renamed `{out}`: {e}"))
}

/// Two agents `a1` (atoms `p1`, `q1`) and `a2` (`p2`, `q2`) with random WTSs
/// and formulas of depth 2, and a team formula over `p1`, `p2`, `q1`.
pub fn arb_problem() -> impl Strategy<Value = Problem> {
    let formulas = || formulas_with(2, 8, arb_interval().boxed());
    (
        arb_wts(["p1", "q1"]),
        arb_wts(["p2", "q2"]),
        formulas(),
        formulas(),
        formulas(),
    )
        .prop_map(|(w1, w2, f1, f2, fg)| Problem {
            agents: vec![
                Agent {
                    name: "a1".into(),
                    wts: w1,
                    formula: rename(&f1, ["p1", "q1", "p1"]),
                    propositions: ["p1", "q1"].map(String::from).into(),
                },
                Agent {
                    name: "a2".into(),
                    wts: w2,
                    formula: rename(&f2, ["p2", "q2", "q2"]),
                    propositions: ["p2", "q2"].map(String::from).into(),
                },
            ],
            team: Some(rename(&fg, ["p1", "p2", "q1"])),
            semantics: Semantics::Weak,
        })
}

/// [`arb_problem`] with its team task kept (`with_team`) or dropped.
pub fn arb_problem_with_team(with_team: bool) -> impl Strategy<Value = Problem> {
    arb_problem().prop_map(move |mut p| {
        if !with_team {
            p.team = None;
        }
        p
    })
}

/// A WTS with its first state initial; weights written as exact times.
pub fn wts(states: &[(&str, &[&str])], transitions: &[(&str, &str, &str)]) -> Wts {
    Wts::new(
        states
            .iter()
            .map(|(n, l)| (n.to_string(), l.iter().map(|s| s.to_string()).collect()))
            .collect(),
        &[states[0].0.to_string()],
        transitions
            .iter()
            .map(|(a, b, w)| (a.to_string(), None, b.to_string(), w.parse().expect("time")))
            .collect(),
    )
    .expect("valid WTS")
}

/// An agent with its formula parsed.
pub fn agent(name: &str, wts: Wts, formula: &str, props: &[&str]) -> Agent {
    Agent {
        name: name.into(),
        wts,
        formula: parse(formula).expect("formula"),
        propositions: props.iter().map(|s| s.to_string()).collect(),
    }
}

/// The two WTSs of Fig. 5.1 as far as the runs of Example 5.1 show them.
pub fn example_5_1(phi2: &str, team: Option<&str>, semantics: Semantics) -> Problem {
    let t1 = wts(
        &[("p1", &["green"]), ("p2", &[]), ("p3", &[])],
        &[
            ("p1", "p2", "1"),
            ("p2", "p3", "1.5"),
            ("p3", "p2", "0.5"),
            ("p2", "p1", "2"),
        ],
    );
    let t2 = wts(
        &[("p1", &[]), ("p2", &[]), ("p3", &["red"])],
        &[("p1", "p2", "2"), ("p2", "p3", "0.5"), ("p3", "p2", "2")],
    );
    Problem {
        agents: vec![
            agent("a1", t1, "G F[0,10] green", &["green"]),
            agent("a2", t2, phi2, &["red"]),
        ],
        team: team.map(|f| parse(f).expect("team formula")),
        semantics,
    }
}
