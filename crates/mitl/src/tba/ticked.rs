//! A [`Tba`] compiled for explicit-state exploration: guards and invariants
//! in integer ticks of a common time scale, letter constraints and
//! acceptance marks as bit masks. Shared by lasso acceptance ([`super::accepts()`])
//! and by the planning products of the `planning` crate, so that both read
//! the automaton the same way.

use std::collections::BTreeSet;

use crate::tba::automaton::{ClockConstraint, Cmp, LocId, Tba};

/// A clock constraint in ticks: `(clock, comparison, bound)`.
pub type Tick = (usize, Cmp, i128);

/// An edge with its letter as bit masks and its guard in ticks.
pub struct TickedEdge {
    /// The index of the edge in the automaton.
    pub index: usize,
    /// Atoms that must hold.
    pub present: u64,
    /// Atoms that must not hold.
    pub absent: u64,
    /// The guard in ticks.
    pub guard: Vec<Tick>,
    /// The clocks reset.
    pub resets: Vec<usize>,
    /// The target location.
    pub target: LocId,
    /// The acceptance sets the edge meets, as a bit mask.
    pub marks: u64,
}

/// The automaton in ticks, edges by source (at most 64 atoms and sets; the
/// callers check).
pub struct Ticked {
    /// Edges leaving each location.
    pub by_source: Vec<Vec<TickedEdge>>,
    /// The invariant of each location.
    pub invariants: Vec<Vec<Tick>>,
    /// Per location, the clocks whose value can still matter (see [`active_clocks`]).
    active: Vec<Vec<bool>>,
}

impl Ticked {
    /// Compiles `tba` with `denom` ticks per time unit (a common multiple of
    /// the denominators of its constants).
    pub fn new(tba: &Tba, denom: i128) -> Ticked {
        let ticks = |cs: &[ClockConstraint]| -> Vec<Tick> {
            cs.iter()
                .map(|c| {
                    let bound = c.bound.to_ticks(denom).unwrap_or(i128::MAX);
                    (c.clock.index(), c.cmp, bound)
                })
                .collect()
        };
        let mut by_source: Vec<Vec<TickedEdge>> =
            (0..tba.locations().len()).map(|_| Vec::new()).collect();
        for (i, e) in tba.edges().iter().enumerate() {
            by_source[e.source.index()].push(TickedEdge {
                index: i,
                present: atom_mask(tba, &e.letter.present),
                absent: atom_mask(tba, &e.letter.absent),
                guard: ticks(&e.guard),
                resets: e.resets.iter().map(|c| c.index()).collect(),
                target: e.target,
                marks: edge_marks(tba, i),
            });
        }
        let invariants: Vec<Vec<Tick>> = (0..tba.locations().len())
            .map(|l| ticks(tba.invariant(LocId(l as u32))))
            .collect();
        let active = active_clocks(tba, &by_source, &invariants);
        Ticked {
            by_source,
            invariants,
            active,
        }
    }

    /// [`Ticked::fire`], then `delay` ticks elapse (clocks capped at `cap`)
    /// and the clocks inactive at the target are set to 0: the clock values
    /// at the next position, in canonical form.
    pub fn step(
        &self,
        loc: LocId,
        edge: &TickedEdge,
        letter: u64,
        clocks: &[u64],
        elapsed: (u64, u64),
    ) -> Option<Vec<u64>> {
        let mut v = self.fire(loc, edge, letter, clocks)?;
        self.elapse(edge.target, &mut v, elapsed);
        Some(v)
    }

    /// The clocks after taking `edge` from `loc` on `letter` with clock
    /// ticks `clocks`: `None` unless the letter matches, the guard and the
    /// source invariant hold before and the target invariant after the resets.
    pub fn fire(
        &self,
        loc: LocId,
        edge: &TickedEdge,
        letter: u64,
        clocks: &[u64],
    ) -> Option<Vec<u64>> {
        let mut v = Vec::with_capacity(clocks.len());
        self.fire_into(loc, edge, letter, clocks, &mut v)
            .then_some(v)
    }

    /// [`Ticked::fire`] without allocating: the clocks after the edge are
    /// written to `out` (replacing its content) and `true` is returned when
    /// the edge is enabled; `false` (and `out` unspecified) otherwise.
    /// Whether an edge is enabled does not depend on the duration that
    /// follows it, so an exploration fires each edge once per state and
    /// lets every successor's duration [`Ticked::elapse`] on the result.
    pub fn fire_into(
        &self,
        loc: LocId,
        edge: &TickedEdge,
        letter: u64,
        clocks: &[u64],
        out: &mut Vec<u64>,
    ) -> bool {
        let enabled = letter & edge.present == edge.present
            && letter & edge.absent == 0
            && holds(&edge.guard, clocks)
            && holds(&self.invariants[loc.index()], clocks);
        if !enabled {
            return false;
        }
        out.clear();
        out.extend_from_slice(clocks);
        for &r in &edge.resets {
            out[r] = 0;
        }
        holds(&self.invariants[edge.target.index()], out)
    }

    /// Lets `delay` ticks elapse on `clocks` (capped at `cap`: a value above
    /// the largest constant satisfies the same constraints as the cap does)
    /// after an edge into `target`, and sets the clocks inactive at `target`
    /// to 0: the canonical clock values at the next position.
    pub fn elapse(&self, target: LocId, clocks: &mut [u64], (delay, cap): (u64, u64)) {
        // One pass, without branches: an active clock advances, capped; an
        // inactive one is 0.
        for (x, &on) in clocks.iter_mut().zip(&self.active[target.index()]) {
            *x = x.saturating_add(delay).min(cap) * u64::from(on);
        }
    }
}

/// The clocks active at each location: those whose current value some
/// continuation tests before resetting them (least fixpoint of
/// `active(l) = inv(l) ∪ ⋃_e guard(e) ∪ ((inv(e.target) ∪ active(e.target)) ∖ resets(e))`).
/// An inactive clock's value never influences acceptance, so states that
/// differ only there are bisimilar and are merged by zeroing it.
fn active_clocks(
    tba: &Tba,
    by_source: &[Vec<TickedEdge>],
    invariants: &[Vec<Tick>],
) -> Vec<Vec<bool>> {
    let n = tba.clocks().len();
    let mut active: Vec<Vec<bool>> = invariants
        .iter()
        .map(|inv| {
            let mut a = vec![false; n];
            inv.iter().for_each(|&(c, _, _)| a[c] = true);
            a
        })
        .collect();
    let mut changed = true;
    while changed {
        changed = false;
        for (l, edges) in by_source.iter().enumerate() {
            for e in edges {
                let t = e.target.index();
                let mut add: Vec<usize> = e.guard.iter().map(|&(c, _, _)| c).collect();
                let later = invariants[t]
                    .iter()
                    .map(|&(c, _, _)| c)
                    .chain((0..n).filter(|&c| active[t][c]));
                add.extend(later.filter(|c| !e.resets.contains(c)).collect::<Vec<_>>());
                for c in add {
                    if !active[l][c] {
                        active[l][c] = true;
                        changed = true;
                    }
                }
            }
        }
    }
    active
}

/// Whether every constraint holds on the clock ticks `v`.
pub(crate) fn holds(cs: &[Tick], v: &[u64]) -> bool {
    cs.iter()
        .all(|&(c, cmp, bound)| cmp.holds(i128::from(v[c]), bound))
}

/// The atoms of `tba` in `props`, as a bit mask (at most 64 atoms).
pub fn atom_mask(tba: &Tba, props: &BTreeSet<String>) -> u64 {
    tba.atoms()
        .iter()
        .enumerate()
        .filter(|(_, a)| props.contains(*a))
        .fold(0, |m, (i, _)| m | (1 << i))
}

/// The bitmask of acceptance sets met by taking edge `e`.
pub fn edge_marks(tba: &Tba, e: usize) -> u64 {
    let edge = &tba.edges()[e];
    tba.acceptance()
        .iter()
        .enumerate()
        .filter(|(_, s)| s.contains(e, edge))
        .fold(0, |m, (i, _)| m | (1 << i))
}

/// The full mask of `n` acceptance sets (`n ≤ 64`).
pub fn full_mask(n: usize) -> u64 {
    if n >= 64 {
        u64::MAX
    } else {
        (1u64 << n) - 1
    }
}
