//! Degeneralisation: a generalized Büchi condition `F₁ … F_n` becomes one set
//! of locations, by the usual counter (the language is unchanged).
//!
//! Locations are pairs `(l, i)`, `0 ≤ i ≤ n`: the counter `i` waits for set
//! `F_{i+1}`. An edge `e` from `(l, i)` (read `i = 0` when `i = n`) advances
//! the counter over every consecutive set `e` meets; reaching `n` enters
//! `(l', n)`, and the single acceptance set is `{(l, n)}`. With `n = 0` every
//! location is accepting. Only reachable pairs are built:
//! at most `|S|·(n + 1)` locations and `|E|·(n + 1)` edges.

use std::collections::{BTreeSet, HashMap};

use crate::tba::automaton::{AcceptanceSet, Edge, LocId, Tba};

/// The automaton with one acceptance set of locations, accepting the same words.
pub fn degeneralize(tba: &Tba) -> Tba {
    let n = tba.acceptance().len();
    let mut out = Tba::new(tba.atoms().iter().cloned());
    for c in tba.clocks() {
        out.add_clock(c.clone());
    }
    let mut ids: HashMap<(LocId, usize), LocId> = HashMap::new();
    let mut queue: Vec<(LocId, usize)> = Vec::new();
    let mut intern = |out: &mut Tba, queue: &mut Vec<_>, key: (LocId, usize)| {
        *ids.entry(key).or_insert_with(|| {
            let name = if n == 0 {
                tba.locations()[key.0.index()].clone()
            } else {
                format!("{} #{}", tba.locations()[key.0.index()], key.1)
            };
            let id = out.add_location(name);
            out.set_invariant(id, tba.invariant(key.0).to_vec());
            queue.push(key);
            id
        })
    };
    for &l in tba.initial() {
        let id = intern(&mut out, &mut queue, (l, 0));
        out.add_initial(id);
    }
    let mut by_source = vec![Vec::new(); tba.locations().len()];
    for (index, e) in tba.edges().iter().enumerate() {
        by_source[e.source.index()].push(index);
    }
    let mut accepting = BTreeSet::new();
    let mut next = 0;
    let mut pending = Vec::new();
    while next < queue.len() {
        let (l, i) = queue[next];
        let source = intern(&mut out, &mut queue, (l, i));
        if n == 0 || i == n {
            accepting.insert(source);
        }
        for (index, e) in tba
            .edges()
            .iter()
            .enumerate()
            .filter(|(_, e)| e.source == l)
        {
            let mut j = if i == n { 0 } else { i };
            while j < n && tba.acceptance()[j].contains(index, e) {
                j += 1;
            }
            let target = intern(&mut out, &mut queue, (e.target, j));
            pending.push(Edge {
                source,
                target,
                ..e.clone()
            });
        }
        next += 1;
    }
    for e in pending {
        out.add_edge(e);
    }
    out.add_acceptance(AcceptanceSet::Locations(accepting));
    out
}
