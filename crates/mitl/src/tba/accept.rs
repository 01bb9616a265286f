//! Exact acceptance of a lasso word by a [`Tba`]: a finite product and an SCC search.
//!
//! All times of the word, its period and every constant of the automaton are
//! scaled to integer ticks of their common denominator. Clock values are kept
//! as ticks and capped at `cap = c_max + 1` (`c_max` the largest constant in
//! ticks): a value above `c_max` satisfies exactly the same constraints
//! `x ⋈ c` (`c ≤ c_max`) as `cap` does, strict or not, so the cap loses
//! nothing. A product state is `(location, position, clocks)`, where the
//! position is a prefix index or a cycle residue and the clocks are valued at
//! the time of that position, before its edge. Successors take an edge whose
//! letter constraint matches the letter, whose guard and the source's
//! invariant hold and whose target invariant holds after the resets, then let
//! the clocks advance to the next position's time (a constant per position of
//! the lasso). The product is finite (`|S| · (m + k) · (cap + 1)^|X|` states at
//! most); its infinite paths from the initial states are exactly the runs on
//! the word, and every cycle of it reads the word's cycle at least once.
//!
//! The word is accepted iff some reachable strongly connected component with
//! at least one internal edge has, for every acceptance set, an internal edge
//! meeting it (Tarjan's algorithm, iterative).

use std::collections::HashMap;

use crate::graph::{accepting_components, tarjan, Arc, Graph};
use crate::tba::automaton::{LocId, Tba};
use crate::tba::ticked::{atom_mask, full_mask, Ticked, TickedEdge};
use crate::time::{common_denominator, Time};
use crate::word::TimedWord;

/// Why acceptance could not be decided.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AcceptError {
    /// The word is finite; acceptance is defined for infinite (lasso) words.
    #[error("acceptance is decided on lasso words only; this word is finite")]
    FiniteWord,
    /// Times or constants cannot be scaled to one integer tick.
    #[error("the word's times and the automaton's constants overflow a common integer tick")]
    Overflow,
    /// More than 64 atomic propositions.
    #[error("at most 64 atomic propositions are supported, the automaton reads {0}")]
    TooManyAtoms(usize),
    /// More than 64 acceptance sets.
    #[error("at most 64 acceptance sets are supported, the automaton has {0}")]
    TooManySets(usize),
    /// The product grew beyond the given number of states.
    #[error("the product of the automaton and the word exceeds {0} states")]
    TooLarge(usize),
}

/// The default bound on product states for [`accepts`].
pub const DEFAULT_MAX_STATES: usize = 5_000_000;

/// Whether `tba` accepts the lasso word `word` (see the module docs).
///
/// # Errors
/// [`AcceptError`] for finite words, overflow, more than 64 acceptance sets,
/// or a product above [`DEFAULT_MAX_STATES`] states.
///
/// # Complexity
/// Linear in the reachable product (bounded in the module docs).
pub fn accepts(tba: &Tba, word: &TimedWord) -> Result<bool, AcceptError> {
    accepts_within(tba, word, DEFAULT_MAX_STATES)
}

/// [`accepts`] with an explicit bound on product states.
///
/// # Errors
/// As [`accepts`], with `max_states` as the bound.
pub fn accepts_within(tba: &Tba, word: &TimedWord, max_states: usize) -> Result<bool, AcceptError> {
    if tba.acceptance().len() > 64 {
        return Err(AcceptError::TooManySets(tba.acceptance().len()));
    }
    if tba.atoms().len() > 64 {
        return Err(AcceptError::TooManyAtoms(tba.atoms().len()));
    }
    let lasso = Lasso::new(tba, word)?;
    let compiled = Ticked::new(tba, lasso.denom);
    let graph = explore(tba, &compiled, &lasso, max_states)?;
    let comp = tarjan(&graph);
    let full = full_mask(tba.acceptance().len());
    Ok(accepting_components(&graph, &comp, full).contains(&true))
}

/// The lasso in ticks: per position, its letter and the delay to the next.
struct Lasso {
    /// Each position's letter as a bit mask over the automaton's atoms.
    props: Vec<u64>,
    /// Ticks from position `p` to its successor.
    delay: Vec<u64>,
    /// The successor of the last position (the first cycle position).
    cycle_start: usize,
    /// Ticks of `τ(0)`.
    first: u64,
    /// `c_max + 1` in ticks.
    cap: u64,
    /// Ticks per time unit.
    denom: i128,
}

impl Lasso {
    fn new(tba: &Tba, word: &TimedWord) -> Result<Lasso, AcceptError> {
        let cycle = word.cycle().ok_or(AcceptError::FiniteWord)?;
        let letters: Vec<_> = word.prefix().iter().chain(cycle.letters()).collect();
        let times: Vec<Time> = letters.iter().map(|l| l.time).collect();
        let constants: Vec<Time> = tba.constants().collect();
        let period = cycle.period();
        let all = times.iter().chain(&constants).chain([&period]);
        let denom = common_denominator(all).ok_or(AcceptError::Overflow)?;
        let tick = |t: &Time| -> Result<u64, AcceptError> {
            t.to_ticks(denom)
                .and_then(|v| u64::try_from(v).ok())
                .ok_or(AcceptError::Overflow)
        };
        let ticks = times.iter().map(tick).collect::<Result<Vec<_>, _>>()?;
        let m = word.prefix().len();
        let wrap = tick(&cycle.period())? + ticks[m] - ticks[ticks.len() - 1];
        let mut delay: Vec<u64> = ticks.windows(2).map(|w| w[1] - w[0]).collect();
        delay.push(wrap);
        let cmax = constants
            .iter()
            .map(tick)
            .try_fold(0u64, |a, c| c.map(|c| a.max(c)))?;
        Ok(Lasso {
            props: letters.iter().map(|l| atom_mask(tba, &l.props)).collect(),
            delay,
            cycle_start: m,
            first: ticks[0],
            cap: cmax.checked_add(1).ok_or(AcceptError::Overflow)?,
            denom,
        })
    }

    fn next(&self, p: usize) -> usize {
        if p + 1 < self.props.len() {
            p + 1
        } else {
            self.cycle_start
        }
    }
}

/// A product state: location, position, clock ticks.
type State = (LocId, usize, Vec<u64>);

/// Explores the reachable product into a graph whose arcs carry the
/// acceptance marks of the edges taken.
fn explore(
    tba: &Tba,
    compiled: &Ticked,
    lasso: &Lasso,
    max_states: usize,
) -> Result<Graph, AcceptError> {
    let mut ids: HashMap<State, usize> = HashMap::new();
    let mut states: Vec<State> = Vec::new();
    let mut graph = Graph::default();
    let start = vec![lasso.first.min(lasso.cap); tba.clocks().len()];
    for &l in tba.initial() {
        let id = intern(&mut ids, &mut states, (l, 0, start.clone()));
        graph.initial.push(id as u32);
    }
    let mut next = 0;
    while next < states.len() {
        let (loc, pos, clocks) = states[next].clone();
        let mut out = Vec::new();
        for e in &compiled.by_source[loc.index()] {
            if let Some(target) = step(compiled, lasso, e, (loc, pos), &clocks) {
                let id = intern(&mut ids, &mut states, target);
                let delay = lasso.delay[pos];
                out.push(Arc {
                    to: id as u32,
                    delay,
                    marks: e.marks,
                });
            }
        }
        if states.len() > max_states {
            return Err(AcceptError::TooLarge(max_states));
        }
        graph.succ.push(out);
        next += 1;
    }
    Ok(graph)
}

fn intern(ids: &mut HashMap<State, usize>, states: &mut Vec<State>, s: State) -> usize {
    if let Some(&id) = ids.get(&s) {
        return id;
    }
    ids.insert(s.clone(), states.len());
    states.push(s);
    states.len() - 1
}

/// The successor of `(loc, pos, clocks)` by `edge`, if enabled.
fn step(
    compiled: &Ticked,
    lasso: &Lasso,
    edge: &TickedEdge,
    (loc, pos): (LocId, usize),
    clocks: &[u64],
) -> Option<State> {
    let v = compiled.step(
        loc,
        edge,
        lasso.props[pos],
        clocks,
        (lasso.delay[pos], lasso.cap),
    )?;
    Some((edge.target, lasso.next(pos), v))
}
