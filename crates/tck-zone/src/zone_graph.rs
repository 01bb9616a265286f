//! The zone graph of a [`System`] under TChecker's semantics (its
//! `doc/file-format.md`, "Semantics"), with Extra_M^+ extrapolation.
//!
//! A symbolic state is a tuple of locations, a valuation of the integer
//! variables and a zone, time-elapsed ("elapsed semantics"). The initial
//! states: every tuple of initial locations, the initial integer values
//! (which must satisfy the invariants' integer part), the zone `{0}`
//! intersected with the invariants, let time elapse unless a location is
//! urgent, intersected with the invariants again. A transition of one
//! process's edge `l → l'` (events are asynchronous: one edge at a time)
//! from `(L, V, Z)`:
//! 1. the guard's integer part holds on `V`;
//! 2. the statements run in order; an assignment out of a variable's domain
//!    makes the edge not executable (TChecker: "illegal statements are
//!    deemed invalid and not executable");
//! 3. the new valuation satisfies the integer part of every invariant of `L'`;
//! 4. `Z ∩ inv(L) ∩ guard`, then the resets, then `∩ inv(L')`, must be non-empty;
//! 5. time elapses unless some location of `L'` is urgent, then `∩ inv(L')`;
//! 6. Extra_M^+ with each clock's greatest constant.

use std::collections::HashMap;

use crate::dbm::Dbm;
use crate::expr::{Guard, Statement};
use crate::system::System;

/// The integer values after an edge's statements, and its clock resets `(clock, value)` in order.
type Executed = (Vec<i64>, Vec<(usize, i64)>);

/// A symbolic state.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct State {
    /// Each process's location.
    pub locations: Vec<usize>,
    /// The integer variables' values.
    pub ints: Vec<i64>,
    /// The (extrapolated, canonical) zone.
    pub zone: Dbm,
}

/// The zone graph's transition relation.
pub struct ZoneGraph<'a> {
    system: &'a System,
    max: Vec<i64>,
}

impl<'a> ZoneGraph<'a> {
    /// The zone graph of `system`, with each clock's greatest constant.
    pub fn new(system: &'a System) -> ZoneGraph<'a> {
        ZoneGraph {
            system,
            max: max_constants(system),
        }
    }

    /// The maximal constant of each clock, by DBM index (index 0 unused).
    pub fn max_constants(&self) -> &[i64] {
        &self.max
    }

    /// The initial states.
    pub fn initial(&self) -> Vec<State> {
        let mut tuples: Vec<Vec<usize>> = vec![Vec::new()];
        for p in &self.system.processes {
            let starts: Vec<usize> = (0..p.locations.len())
                .filter(|&l| p.locations[l].initial)
                .collect();
            tuples = tuples
                .into_iter()
                .flat_map(|t| {
                    starts.iter().map(move |&l| {
                        let mut t = t.clone();
                        t.push(l);
                        t
                    })
                })
                .collect();
        }
        let ints: Vec<i64> = self.system.ints.iter().map(|v| v.init).collect();
        tuples
            .into_iter()
            .filter_map(|locations| {
                let zone = Dbm::zero(self.system.clocks.len());
                self.settle(locations, ints.clone(), zone)
            })
            .collect()
    }

    /// The successors of `s` (steps 1-6 of the module docs).
    pub fn successors(&self, s: &State) -> Vec<State> {
        let mut out = Vec::new();
        for (p, process) in self.system.processes.iter().enumerate() {
            for edge in &process.edges[s.locations[p]] {
                if !edge.guard.ints_hold(&s.ints) {
                    continue;
                }
                let Some((ints, resets)) = self.execute(&edge.statements, &s.ints) else {
                    continue;
                };
                // The zone already lies in the source invariant (step 4's
                // first intersection): it was intersected with it, and the
                // extrapolation keeps every bound up to the constants.
                let mut zone = s.zone.clone();
                if !intersect(&mut zone, &edge.guard) {
                    continue;
                }
                for (x, c) in resets {
                    zone.reset(x + 1, c);
                }
                let mut locations = s.locations.clone();
                locations[p] = edge.target;
                out.extend(self.settle(locations, ints, zone));
            }
        }
        out
    }

    /// Runs `statements` on `ints`: the new values and the clock resets in
    /// order; `None` when an assignment leaves a domain or overflows.
    fn execute(&self, statements: &[Statement], ints: &[i64]) -> Option<Executed> {
        let mut ints = ints.to_vec();
        let mut resets = Vec::new();
        for st in statements {
            match st {
                Statement::Reset(x, c) => resets.push((*x, *c)),
                Statement::Assign(v, t) => {
                    let value = t.eval(&ints)?;
                    let var = &self.system.ints[*v];
                    if !(var.min..=var.max).contains(&value) {
                        return None;
                    }
                    ints[*v] = value;
                }
            }
        }
        Some((ints, resets))
    }

    /// Steps 3, 5 and 6 (and the target-invariant part of 4) for a state
    /// entering `locations` with `ints` and the zone `zone` after the resets.
    fn settle(&self, locations: Vec<usize>, ints: Vec<i64>, mut zone: Dbm) -> Option<State> {
        let invariants: Vec<&Guard> = self.locations(&locations).map(|l| &l.invariant).collect();
        if !invariants.iter().all(|g| g.ints_hold(&ints)) {
            return None;
        }
        if !invariants.iter().all(|g| intersect(&mut zone, g)) {
            return None;
        }
        if !self.locations(&locations).any(|l| l.urgent) {
            zone.up();
            if !invariants.iter().all(|g| intersect(&mut zone, g)) {
                return None;
            }
        }
        zone.extrapolate(&self.max);
        Some(State {
            locations,
            ints,
            zone,
        })
    }

    fn locations<'s>(
        &'s self,
        locations: &'s [usize],
    ) -> impl Iterator<Item = &'a crate::system::Location> + 's {
        self.system
            .processes
            .iter()
            .zip(locations)
            .map(|(p, &l)| &p.locations[l])
    }

    /// Interns label names: the bit of each location's labels among `wanted`.
    pub fn label_masks(&self, wanted: &[String]) -> Vec<Vec<u64>> {
        let index: HashMap<&str, usize> = wanted
            .iter()
            .enumerate()
            .map(|(i, l)| (l.as_str(), i))
            .collect();
        self.system
            .processes
            .iter()
            .map(|p| {
                p.locations
                    .iter()
                    .map(|l| {
                        l.labels
                            .iter()
                            .filter_map(|name| index.get(name.as_str()))
                            .fold(0u64, |m, &i| m | 1 << i)
                    })
                    .collect()
            })
            .collect()
    }
}

/// Intersects a canonical zone with the clock part of `g`; whether non-empty.
fn intersect(zone: &mut Dbm, g: &Guard) -> bool {
    g.clocks.iter().all(|&(i, j, b)| zone.intersect(i, j, b))
}

/// Each clock's greatest constant over every guard, invariant and reset
/// (0 for a clock never compared), by DBM index.
fn max_constants(system: &System) -> Vec<i64> {
    let mut max = vec![0i64; system.clocks.len() + 1];
    let mut note = |g: &Guard| {
        for &(i, j, b) in &g.clocks {
            let c = b.constant().unwrap_or(0).abs();
            let x = if i == 0 { j } else { i };
            max[x] = max[x].max(c);
        }
    };
    for p in &system.processes {
        for l in &p.locations {
            note(&l.invariant);
        }
        for e in p.edges.iter().flatten() {
            note(&e.guard);
        }
    }
    for p in &system.processes {
        for e in p.edges.iter().flatten() {
            for st in &e.statements {
                if let Statement::Reset(x, c) = st {
                    max[x + 1] = max[x + 1].max(*c);
                }
            }
        }
    }
    max
}
