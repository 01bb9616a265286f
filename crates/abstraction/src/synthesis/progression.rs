//! Step 1 of Section 6.5.4 for the synchronous runs of the abstraction: a
//! deterministic Büchi automaton of an MITL formula over the words whose
//! letters lie at `τ(k) = k δt`, which is every word a run of `T_i` or `T_p`
//! generates (Def. 6.4).
//!
//! On such words the pointwise semantics (Def. 2.14) makes `φ₁ U_I φ₂` at
//! position `l` mean: some `k` in the step window `K(I) = {k : kδt ∈ I}`
//! (`k ≥ 1` in the strict semantics) has `φ₂` at `l + k`, and `φ₁` holds at
//! `l + j` for `0 ≤ j < k` (`0 < j < k` strict). The automaton's states are
//! *residuals*: what must hold from the next position on, computed by
//! formula progression, `w ⊨ φ  ⇔  w[1..] ⊨ prog(φ, w(0))`, with windows
//! shifted by one step. Residuals are kept in a normal form (flattened,
//! sorted, deduplicated `∧`/`∨`, constants absorbed), so there are
//! finitely many.
//!
//! Acceptance: a run is accepting when no residual is `false` and from
//! some point on the residual has no until left (only `□`/`R`, literals,
//! `∧`, `∨`): such a safety residual is violated only by a finite bad
//! prefix, which progression would turn into `false`. This is exact for
//! every formula whose untils (after pushing negations inward) do not lie
//! under an unbounded `□`/`R` (all of Section 6.6); for recurrence such as
//! `□◇p` it is sound but finds no run. Every run is re-checked by the
//! monitor anyway.
//!
//! The generic MITL → TBA translation of `mitl` accepts the same words but
//! needs clocks for arbitrary time stamps (12 for `◇[1.2,1.7] meet ∧
//! □[0,2] ¬obs`), which multiply the product's states; this automaton has
//! none (`docs/coupled-synthesis.md`).

use std::collections::{BTreeSet, HashMap};
use std::hash::Hash;

use mitl::graph::{optimal_lasso, Arc, Cost, Graph, Search, StateMap};
use mitl::{Formula, Interval, Semantics, Time, Upper};

use crate::synthesis::SynthesisError;

/// A residual formula over step windows.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
enum Node {
    True,
    False,
    /// An atom, or its negation when `false`.
    Lit(String, bool),
    And(Vec<Node>),
    Or(Vec<Node>),
    /// `∃k ∈ [lo, hi]: right@k ∧ ∀j ∈ [from, k): left@j`.
    Until(Window, Box<Node>, Box<Node>),
    /// `∀k ∈ [lo, hi]: right@k ∨ ∃j ∈ [from, k): left@j`.
    Release(Window, Box<Node>, Box<Node>),
}

/// A step window `[lo, hi]` (`hi = None`: unbounded) and where the left
/// operand's obligation starts (0 weak, 1 strict, then 0 once shifted).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
struct Window {
    lo: u64,
    hi: Option<u64>,
    from: u8,
}

impl Window {
    /// The window one step later, or `None` when it has closed.
    fn shifted(self) -> Option<Window> {
        match self.hi {
            Some(0) => None,
            hi => Some(Window {
                lo: self.lo.saturating_sub(1),
                hi: hi.map(|h| h - 1),
                from: 0,
            }),
        }
    }
}

fn and(parts: impl IntoIterator<Item = Node>) -> Node {
    let mut out = Vec::new();
    for p in parts {
        match p {
            Node::True => {}
            Node::False => return Node::False,
            Node::And(inner) => out.extend(inner),
            other => out.push(other),
        }
    }
    junction(out, Node::True, Node::And)
}

fn or(parts: impl IntoIterator<Item = Node>) -> Node {
    let mut out = Vec::new();
    for p in parts {
        match p {
            Node::False => {}
            Node::True => return Node::True,
            Node::Or(inner) => out.extend(inner),
            other => out.push(other),
        }
    }
    junction(out, Node::False, Node::Or)
}

fn junction(mut parts: Vec<Node>, unit: Node, make: fn(Vec<Node>) -> Node) -> Node {
    parts.sort();
    parts.dedup();
    match parts.len() {
        0 => unit,
        1 => parts.pop().expect("one part"),
        _ => make(parts),
    }
}

/// `K(I) = {k ∈ ℕ : k δt ∈ I}` as `[lo, hi]`, `None` when empty.
fn window(i: &Interval, dt: Time, semantics: Semantics) -> Option<(u64, Option<u64>)> {
    // q = t / δt as the exact fraction num/den.
    let ratio = |t: Time| -> (i128, i128) { (t.numer() * dt.denom(), t.denom() * dt.numer()) };
    let (n, d) = ratio(i.lower());
    let lo = if i.lower_closed() {
        n.div_euclid(d) + i128::from(n.rem_euclid(d) != 0)
    } else {
        n.div_euclid(d) + 1
    };
    let lo = if semantics == Semantics::Strict {
        lo.max(1)
    } else {
        lo
    };
    let hi = match i.upper() {
        Upper::Infinite => None,
        Upper::Finite { bound, closed } => {
            let (n, d) = ratio(bound);
            let floor = n.div_euclid(d);
            Some(if closed || n.rem_euclid(d) != 0 {
                floor
            } else {
                floor - 1
            })
        }
    };
    match hi {
        Some(h) if h < lo => None,
        _ => Some((lo as u64, hi.map(|h| h as u64))),
    }
}

/// `f` (negated when `negate`) as a residual, negations pushed to the atoms.
fn node(f: &Formula, negate: bool, dt: Time, semantics: Semantics) -> Node {
    let go = |g: &Formula, n: bool| node(g, n, dt, semantics);
    let from = u8::from(semantics == Semantics::Strict);
    let temporal = |i: &Interval, l: Node, r: Node, until: bool| {
        let Some((lo, hi)) = window(i, dt, semantics) else {
            return if until { Node::False } else { Node::True };
        };
        let w = Window { lo, hi, from };
        if until {
            Node::Until(w, Box::new(l), Box::new(r))
        } else {
            Node::Release(w, Box::new(l), Box::new(r))
        }
    };
    match (f, negate) {
        (Formula::True, false) | (Formula::False, true) => Node::True,
        (Formula::True, true) | (Formula::False, false) => Node::False,
        (Formula::Atom(a), n) => Node::Lit(a.clone(), !n),
        (Formula::Not(g), n) => go(g, !n),
        (Formula::And(a, b), false) | (Formula::Or(a, b), true) => {
            and([go(a, negate), go(b, negate)])
        }
        (Formula::Or(a, b), false) | (Formula::And(a, b), true) => {
            or([go(a, negate), go(b, negate)])
        }
        (Formula::Implies(a, b), false) => or([go(a, true), go(b, false)]),
        (Formula::Implies(a, b), true) => and([go(a, false), go(b, true)]),
        (Formula::Iff(a, b), n) => {
            let same = or([
                and([go(a, false), go(b, false)]),
                and([go(a, true), go(b, true)]),
            ]);
            let differ = or([
                and([go(a, false), go(b, true)]),
                and([go(a, true), go(b, false)]),
            ]);
            if n {
                differ
            } else {
                same
            }
        }
        (Formula::Eventually(i, g), false) | (Formula::Always(i, g), true) => {
            temporal(i, Node::True, go(g, negate), true)
        }
        (Formula::Always(i, g), false) | (Formula::Eventually(i, g), true) => {
            temporal(i, Node::False, go(g, negate), false)
        }
        (Formula::Until(i, a, b), false) | (Formula::Release(i, a, b), true) => {
            temporal(i, go(a, negate), go(b, negate), true)
        }
        (Formula::Release(i, a, b), false) | (Formula::Until(i, a, b), true) => {
            temporal(i, go(a, negate), go(b, negate), false)
        }
    }
}

/// `prog(r, σ)`: what must hold from the next position for `r` to hold here.
fn prog(r: &Node, letter: &BTreeSet<String>) -> Node {
    match r {
        Node::True | Node::False => r.clone(),
        Node::Lit(a, positive) => {
            if letter.contains(a) == *positive {
                Node::True
            } else {
                Node::False
            }
        }
        Node::And(parts) => and(parts.iter().map(|p| prog(p, letter))),
        Node::Or(parts) => or(parts.iter().map(|p| prog(p, letter))),
        Node::Until(w, l, rt) => {
            let now = if w.lo == 0 {
                prog(rt, letter)
            } else {
                Node::False
            };
            let later = match w.shifted() {
                None => Node::False,
                Some(next) => {
                    let hold = if w.from == 0 {
                        prog(l, letter)
                    } else {
                        Node::True
                    };
                    and([hold, Node::Until(next, l.clone(), rt.clone())])
                }
            };
            or([now, later])
        }
        Node::Release(w, l, rt) => {
            let now = if w.lo == 0 {
                prog(rt, letter)
            } else {
                Node::True
            };
            let later = match w.shifted() {
                None => Node::True,
                Some(next) => {
                    let met = if w.from == 0 {
                        prog(l, letter)
                    } else {
                        Node::False
                    };
                    or([met, Node::Release(next, l.clone(), rt.clone())])
                }
            };
            and([now, later])
        }
    }
}

/// Whether `r` has no until left (a safety residual).
fn safe(r: &Node) -> bool {
    match r {
        Node::Until(..) => false,
        Node::And(p) | Node::Or(p) => p.iter().all(safe),
        Node::Release(_, l, rt) => safe(l) && safe(rt),
        _ => true,
    }
}

/// An accepting lasso of a system: its states step by step (prefix, then
/// one pass of the cycle).
#[derive(Clone, Debug)]
pub(crate) struct Found<S> {
    /// The states of the prefix, then of one pass of the cycle.
    pub states: Vec<S>,
    /// Where the cycle starts in `states`.
    pub cycle_start: usize,
}

/// The product of a system, given by `expand(s) = (L(s), successors)`, with
/// the automaton of `formula` (the local Büchi WTS of Def. 5.5, reading the
/// letter of the state left): its optimal accepting lasso (fewest steps of
/// prefix plus cycle) from `initial`, or `None`. Also returns the number of
/// product states explored.
///
/// # Errors
/// More than `max_states` product or search states.
pub(crate) fn accepting_lasso<S: Clone + Eq + Hash>(
    formula: &Formula,
    semantics: Semantics,
    dt: Time,
    initial: S,
    mut expand: impl FnMut(&S) -> (BTreeSet<String>, Vec<S>),
    max_states: usize,
    what: &str,
) -> Result<(Option<Found<S>>, usize), SynthesisError> {
    let too_many = || SynthesisError::TooManyStates {
        what: what.to_string(),
        limit: max_states,
    };
    let mut residuals: HashMap<Node, u32> = HashMap::new();
    let mut nodes: Vec<Node> = Vec::new();
    let mut intern = |r: Node, nodes: &mut Vec<Node>| -> u32 {
        *residuals.entry(r.clone()).or_insert_with(|| {
            nodes.push(r);
            nodes.len() as u32 - 1
        })
    };
    let mut steps: HashMap<(u32, BTreeSet<String>), u32> = HashMap::new();
    let start = intern(node(formula, false, dt, semantics), &mut nodes);
    let mut ids: StateMap<(u32, u32), u32> = StateMap::default();
    let mut systems: HashMap<S, u32> = HashMap::new();
    let mut system_states: Vec<S> = Vec::new();
    let mut sys = |s: S, all: &mut Vec<S>| -> u32 {
        *systems.entry(s.clone()).or_insert_with(|| {
            all.push(s);
            all.len() as u32 - 1
        })
    };
    let mut keys: Vec<(u32, u32)> = Vec::new();
    let mut graph = Graph::default();
    let first = (sys(initial, &mut system_states), start);
    if nodes[start as usize] != Node::False {
        ids.insert(first, 0);
        keys.push(first);
        graph.initial.push(0);
    }
    let mut next = 0;
    while next < keys.len() {
        let (s, r) = keys[next];
        let (label, successors) = expand(&system_states[s as usize]);
        let key = (r, label);
        let residual = match steps.get(&key) {
            Some(&id) => id,
            None => {
                let p = prog(&nodes[key.0 as usize], &key.1);
                let id = intern(p, &mut nodes);
                steps.insert(key, id);
                id
            }
        };
        let mut arcs = Vec::new();
        if nodes[residual as usize] != Node::False {
            let marks = u64::from(safe(&nodes[residual as usize]));
            for t in successors {
                let k = (sys(t, &mut system_states), residual);
                let to = *ids.entry(k).or_insert_with(|| {
                    keys.push(k);
                    keys.len() as u32 - 1
                });
                arcs.push(Arc {
                    to,
                    delay: 1,
                    marks,
                });
            }
        }
        if keys.len() > max_states {
            return Err(too_many());
        }
        graph.succ.push(arcs);
        next += 1;
    }
    let explored = keys.len();
    match optimal_lasso(&graph, 1, Cost::MAKESPAN, max_states) {
        Search::Empty => Ok((None, explored)),
        Search::Exhausted(_) => Err(too_many()),
        Search::Found(lasso, _) => {
            let state = |v: u32| system_states[keys[v as usize].0 as usize].clone();
            let mut states: Vec<S> = lasso.prefix.iter().map(|&(v, _)| state(v)).collect();
            let cycle_start = states.len();
            states.extend(lasso.cycle.iter().map(|&(v, _)| state(v)));
            Ok((
                Some(Found {
                    states,
                    cycle_start,
                }),
                explored,
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dt() -> Time {
        "0.1".parse().expect("time")
    }

    fn window_of(text: &str, semantics: Semantics) -> Option<(u64, Option<u64>)> {
        match mitl::parse(text).expect("formula") {
            Formula::Eventually(i, _) => window(&i, dt(), semantics),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn step_windows_respect_open_and_closed_ends() {
        assert_eq!(
            window_of("F[0.1,0.5] p", Semantics::Weak),
            Some((1, Some(5)))
        );
        assert_eq!(
            window_of("F(0.1,0.5) p", Semantics::Weak),
            Some((2, Some(4)))
        );
        assert_eq!(
            window_of("F[0.15,0.25] p", Semantics::Weak),
            Some((2, Some(2)))
        );
        assert_eq!(window_of("F[0.11,0.19] p", Semantics::Weak), None);
        assert_eq!(
            window_of("F[0,0.3) p", Semantics::Strict),
            Some((1, Some(2)))
        );
        assert_eq!(window_of("F[2,inf) p", Semantics::Weak), Some((20, None)));
    }

    /// Progression agrees with the monitor on every word of length 6 over
    /// {p, q} (as a lasso ending in the empty letter repeated).
    #[test]
    fn progression_agrees_with_the_monitor_on_short_words() {
        let formulas = [
            "F[0.1,0.3] p",
            "G[0,0.2] !p",
            "p U[0.1,0.4] q",
            "p R[0,0.3] q",
            "F[0.2,0.4] p & G[0,0.5] !q",
            "G[0,0.3] (p -> F[0.1,0.2] q)",
            "!(p U q)",
            "F p",
        ];
        let letters = [vec![], vec!["p"], vec!["q"], vec!["p", "q"]];
        for semantics in [Semantics::Weak, Semantics::Strict] {
            for text in formulas {
                let f = mitl::parse(text).expect("formula");
                for code in 0..4usize.pow(6) {
                    let word: Vec<BTreeSet<String>> = (0..6)
                        .map(|k| {
                            letters[(code / 4usize.pow(k)) % 4]
                                .iter()
                                .map(|s| s.to_string())
                                .collect()
                        })
                        .collect();
                    let mut r = node(&f, false, dt(), semantics);
                    for l in &word {
                        r = prog(&r, l);
                    }
                    // Then ∅ forever: iterate to a fixpoint.
                    for _ in 0..20 {
                        r = prog(&r, &BTreeSet::new());
                    }
                    let ours = r != Node::False && safe(&r);
                    let ws: Vec<mitl::Letter> = word
                        .iter()
                        .enumerate()
                        .map(|(k, l)| mitl::Letter {
                            props: l.clone(),
                            time: dt().checked_mul_int(k as u64).expect("time"),
                        })
                        .collect();
                    let tail = mitl::Letter {
                        props: BTreeSet::new(),
                        time: dt().checked_mul_int(6).expect("time"),
                    };
                    let w = mitl::TimedWord::lasso(ws, vec![tail], dt()).expect("word");
                    let verdict = mitl::Monitor::new(&f, semantics)
                        .check(&w)
                        .expect("decided");
                    assert_eq!(
                        ours,
                        verdict == mitl::Verdict::Satisfied,
                        "{text} ({semantics}) on {word:?}"
                    );
                }
            }
        }
    }
}
