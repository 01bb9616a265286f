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

use crate::tba::automaton::{ClockConstraint, Cmp, LocId, Tba};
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
    let compiled = Compiled::new(tba, &lasso);
    let graph = Product::explore(tba, &compiled, &lasso, max_states)?;
    let full = if tba.acceptance().len() == 64 {
        u64::MAX
    } else {
        (1u64 << tba.acceptance().len()) - 1
    };
    Ok(graph.has_accepting_scc(full))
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

/// The atoms of `tba` in `props`, as a bit mask (at most 64 atoms).
fn atom_mask(tba: &Tba, props: &std::collections::BTreeSet<String>) -> u64 {
    tba.atoms()
        .iter()
        .enumerate()
        .filter(|(_, a)| props.contains(*a))
        .fold(0, |m, (i, _)| m | (1 << i))
}

/// A clock constraint in ticks.
type Tick = (usize, Cmp, i128);

/// An edge with its letter as bit masks and its guard in ticks.
struct CompiledEdge {
    present: u64,
    absent: u64,
    guard: Vec<Tick>,
    resets: Vec<usize>,
    target: LocId,
    marks: u64,
}

/// The automaton in ticks, edges by source.
struct Compiled {
    by_source: Vec<Vec<CompiledEdge>>,
    invariants: Vec<Vec<Tick>>,
}

impl Compiled {
    fn new(tba: &Tba, lasso: &Lasso) -> Compiled {
        let ticks = |cs: &[ClockConstraint]| -> Vec<Tick> {
            cs.iter()
                .map(|c| {
                    (
                        c.clock.index(),
                        c.cmp,
                        c.bound.to_ticks(lasso.denom).unwrap_or(i128::MAX),
                    )
                })
                .collect()
        };
        let mut by_source: Vec<Vec<CompiledEdge>> =
            (0..tba.locations().len()).map(|_| Vec::new()).collect();
        for (i, e) in tba.edges().iter().enumerate() {
            by_source[e.source.index()].push(CompiledEdge {
                present: atom_mask(tba, &e.letter.present),
                absent: atom_mask(tba, &e.letter.absent),
                guard: ticks(&e.guard),
                resets: e.resets.iter().map(|c| c.index()).collect(),
                target: e.target,
                marks: marks(tba, i),
            });
        }
        let invariants = (0..tba.locations().len())
            .map(|l| ticks(tba.invariant(LocId(l as u32))))
            .collect();
        Compiled {
            by_source,
            invariants,
        }
    }
}

/// Whether every constraint holds on the clock ticks `v`.
fn holds(cs: &[Tick], v: &[u64]) -> bool {
    cs.iter()
        .all(|&(c, cmp, bound)| cmp.holds(i128::from(v[c]), bound))
}

/// A product state: location, position, clock ticks.
type State = (LocId, usize, Vec<u64>);

/// The reachable product graph: successors with their acceptance marks.
struct Product {
    succ: Vec<Vec<(usize, u64)>>,
}

impl Product {
    fn explore(
        tba: &Tba,
        compiled: &Compiled,
        lasso: &Lasso,
        max_states: usize,
    ) -> Result<Product, AcceptError> {
        let mut ids: HashMap<State, usize> = HashMap::new();
        let mut states: Vec<State> = Vec::new();
        let mut succ = Vec::new();
        let start = vec![lasso.first.min(lasso.cap); tba.clocks().len()];
        for &l in tba.initial() {
            intern(&mut ids, &mut states, (l, 0, start.clone()));
        }
        let mut next = 0;
        while next < states.len() {
            let (loc, pos, clocks) = states[next].clone();
            let mut out = Vec::new();
            for e in &compiled.by_source[loc.index()] {
                if let Some(target) = step(compiled, lasso, e, (loc, pos), &clocks) {
                    let id = intern(&mut ids, &mut states, target);
                    out.push((id, e.marks));
                }
            }
            if states.len() > max_states {
                return Err(AcceptError::TooLarge(max_states));
            }
            succ.push(out);
            next += 1;
        }
        Ok(Product { succ })
    }

    /// Whether some SCC with an internal edge has internal edges meeting every set.
    fn has_accepting_scc(&self, full: u64) -> bool {
        let comp = tarjan(&self.succ);
        let mut seen: HashMap<usize, u64> = HashMap::new();
        for (v, out) in self.succ.iter().enumerate() {
            for &(w, m) in out {
                if comp[v] == comp[w] {
                    let acc = seen.entry(comp[v]).or_insert(0);
                    *acc |= m;
                    if *acc == full {
                        return true;
                    }
                }
            }
        }
        false
    }
}

fn intern(ids: &mut HashMap<State, usize>, states: &mut Vec<State>, s: State) -> usize {
    if let Some(&id) = ids.get(&s) {
        return id;
    }
    ids.insert(s.clone(), states.len());
    states.push(s);
    states.len() - 1
}

/// The bitmask of acceptance sets met by taking edge `e`.
fn marks(tba: &Tba, e: usize) -> u64 {
    let edge = &tba.edges()[e];
    tba.acceptance()
        .iter()
        .enumerate()
        .filter(|(_, s)| s.contains(e, edge))
        .fold(0, |m, (i, _)| m | (1 << i))
}

/// The successor of `(loc, pos, clocks)` by `edge`, if enabled.
fn step(
    compiled: &Compiled,
    lasso: &Lasso,
    edge: &CompiledEdge,
    (loc, pos): (LocId, usize),
    clocks: &[u64],
) -> Option<State> {
    let letter = lasso.props[pos];
    let enabled = letter & edge.present == edge.present
        && letter & edge.absent == 0
        && holds(&edge.guard, clocks)
        && holds(&compiled.invariants[loc.index()], clocks);
    if !enabled {
        return None;
    }
    let mut v = clocks.to_vec();
    for &r in &edge.resets {
        v[r] = 0;
    }
    if !holds(&compiled.invariants[edge.target.index()], &v) {
        return None;
    }
    let d = lasso.delay[pos];
    v.iter_mut()
        .for_each(|x| *x = x.saturating_add(d).min(lasso.cap));
    Some((edge.target, lasso.next(pos), v))
}

/// Tarjan's strongly connected components, iteratively: the component of each vertex.
pub(crate) fn tarjan(succ: &[Vec<(usize, u64)>]) -> Vec<usize> {
    const NONE: usize = usize::MAX;
    let n = succ.len();
    let (mut index, mut low, mut comp) = (vec![NONE; n], vec![0; n], vec![NONE; n]);
    let (mut stack, mut on_stack) = (Vec::new(), vec![false; n]);
    let (mut counter, mut comps) = (0, 0);
    for root in 0..n {
        if index[root] != NONE {
            continue;
        }
        let mut call: Vec<(usize, usize)> = vec![(root, 0)];
        index[root] = counter;
        low[root] = counter;
        counter += 1;
        stack.push(root);
        on_stack[root] = true;
        while let Some(&mut (v, ref mut i)) = call.last_mut() {
            if let Some(&(w, _)) = succ[v].get(*i) {
                *i += 1;
                if index[w] == NONE {
                    index[w] = counter;
                    low[w] = counter;
                    counter += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    call.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            call.pop();
            if let Some(&(u, _)) = call.last() {
                low[u] = low[u].min(low[v]);
            }
            if low[v] == index[v] {
                while let Some(w) = stack.pop() {
                    on_stack[w] = false;
                    comp[w] = comps;
                    if w == v {
                        break;
                    }
                }
                comps += 1;
            }
        }
    }
    comp
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tarjan_finds_cycles_and_singletons() {
        let g = vec![vec![(1, 0)], vec![(2, 0)], vec![(1, 0), (3, 0)], vec![]];
        let c = tarjan(&g);
        assert_eq!(c[1], c[2]);
        assert_ne!(c[0], c[1]);
        assert_ne!(c[3], c[1]);
    }
}
