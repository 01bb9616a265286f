//! Step 4 of Section 6.5.4: the centralised product `T̃_p = T_p ⊗ A_p` with
//! `A_p` the TBA of `φ = φ_1 ∧ … ∧ φ_N`, searched for an accepting run that
//! is projected onto consistent individual runs (Def. 6.4).
//!
//! `T_p` (Def. 6.3, [`super::product`]) is explored on the fly together
//! with the TBA of the conjunction (`mitl::translate`), over the letters
//! `L_p(l) = ∪_i L_i(l_i)`, every transition lasting `δt` (`buchi`:
//! the local Büchi WTS of Def. 5.4 with `T_p` as the system). Because the
//! agents' services are disjoint (Section 6.4), each `φ_i` reads only agent
//! `i`'s part of `L_p`, so the conjunction accepts exactly the runs whose
//! every agent's word satisfies its formula: the search is exact, and
//! complete for the abstraction (it searches all runs of `T_p`).

use std::collections::BTreeSet;

use mitl::{Formula, Semantics, Time, TimedWord};
use planning::{Budget, LabelledSystem, TickScale};

use crate::cells::CellId;
use crate::coupling::Coupling;
use crate::synthesis::buchi::{step_ticks, Automaton};
use crate::synthesis::product::{ProductWts, Tuple};
use crate::synthesis::run::CellRun;
use crate::synthesis::{exact, SynthesisError};

/// What Step 4 explored and found.
#[derive(Clone, Debug)]
pub struct Centralized {
    /// The states of `T_p ⊗ A_p` explored (triples of a reachable tuple, a
    /// location of the TBA of the conjunction and its clock ticks).
    pub buchi_states: usize,
    /// The projected runs and their words, or `None` when no run of `T_p`
    /// satisfies the conjunction.
    pub runs: Option<(Vec<CellRun>, Vec<TimedWord>)>,
}

/// Step 4 from the initial cells.
pub(crate) fn centralized<C: Coupling>(
    product: &mut ProductWts<'_, C>,
    initial: &[CellId],
    formulas: &[Formula],
    semantics: Semantics,
    budget: Budget,
) -> Result<Centralized, SynthesisError> {
    let abs = product.abstraction();
    let n = initial.len();
    let conjunction = formulas
        .iter()
        .cloned()
        .reduce(Formula::and)
        .expect("at least two agents");
    let dt = exact(abs.discretization().dt)?;
    let automaton = Automaton::new(&conjunction, semantics, dt)?;
    let mut system = Joint {
        product,
        start: initial.iter().map(|l| l.0 as u32).collect(),
        dt,
        limit: budget.max_states,
        over_limit: None,
    };
    let plan = automaton.plan(&mut system, budget, "product T_p ⊗ A_p");
    // A run found is a run of T_p even with a tuple left unexpanded; without
    // one, the tuple over the limit leaves satisfiability undecided.
    let found = matches!(&plan, Ok(p) if p.run.is_some());
    if let (Some(count), false) = (system.over_limit, found) {
        return Err(SynthesisError::TooManyStates {
            what: format!("product T_p ⊗ A_p (one tuple of T_p has {count} successors)"),
            limit: budget.max_states,
        });
    }
    let plan = plan?;
    let buchi_states = plan.product.states;
    let Some(found) = plan.run else {
        return Ok(Centralized {
            buchi_states,
            runs: None,
        });
    };
    let runs: Vec<CellRun> = (0..n)
        .map(|i| {
            let path: Vec<CellId> = found.states.iter().map(|t| CellId(t[i] as usize)).collect();
            CellRun {
                prefix: path[..found.cycle_start].to_vec(),
                cycle: path[found.cycle_start..].to_vec(),
            }
        })
        .collect();
    let words = runs
        .iter()
        .enumerate()
        .map(|(i, r)| super::word_of(abs, i, r))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Centralized {
        buchi_states,
        runs: Some((runs, words)),
    })
}

/// `T_p` (Def. 6.3) as a labelled system: tuples of cells, the letter
/// `L_p(l) = ∪_i L_i(l_i)`, every transition of `δt`.
struct Joint<'p, 'a, C: Coupling> {
    product: &'p mut ProductWts<'a, C>,
    start: Tuple,
    dt: Time,
    /// The state limit: a tuple with more successors is not enumerated.
    limit: usize,
    /// The successor count of the first tuple found above `limit`.
    over_limit: Option<u128>,
}

impl<C: Coupling> LabelledSystem for Joint<'_, '_, C> {
    type State = Tuple;

    fn initial(&mut self) -> Vec<Tuple> {
        vec![self.start.clone()]
    }

    fn label(&mut self, t: &Tuple) -> BTreeSet<String> {
        let cells = self.product.abstraction().cells();
        t.iter()
            .enumerate()
            .flat_map(|(i, &l)| cells.services(i, CellId(l as usize)).iter().cloned())
            .collect()
    }

    fn successors(&mut self, t: &Tuple, scale: TickScale) -> Vec<(Tuple, u64)> {
        let dt = step_ticks(self.dt, scale).expect("the automaton's scale covers δt");
        let mut next = Vec::new();
        let count = self.product.successor_count(t);
        if count > self.limit as u128 {
            // Counted before enumerating: the product has more than `limit`
            // states. Stop the search here; `centralized` reports it.
            self.over_limit.get_or_insert(count);
            return next;
        }
        self.product
            .successors(t, |s| next.push((Tuple::from(s), dt)));
        next
    }
}
