//! Step 4 of Section 6.5.4: the centralised product `T̃_p = T_p ⊗ A_p` with
//! `A_p` the TBA of `φ = φ_1 ∧ … ∧ φ_N`, searched for an accepting run that
//! is projected onto consistent individual runs (Def. 6.4).
//!
//! `T_p` (Def. 6.3, [`super::product`]) is explored on the fly together
//! with the automaton of the conjunction, over the letters
//! `L_p(l) = ∪_i L_i(l_i)`. Because the agents' services are disjoint (Section 6.4),
//! each `φ_i` reads only agent `i`'s part of `L_p`, so this is the same as
//! the product of `T_p` with the agents' own TBAs: exact, and complete for
//! the abstraction (it searches all runs of `T_p`).

use std::collections::BTreeSet;

use mitl::{Formula, Semantics, TimedWord};

use crate::cells::CellId;
use crate::coupling::Coupling;
use crate::synthesis::product::{ProductWts, Tuple};
use crate::synthesis::progression::accepting_lasso;
use crate::synthesis::run::CellRun;
use crate::synthesis::{exact, word_of, SynthesisError};

/// What Step 4 explored and found.
#[derive(Clone, Debug)]
pub struct Centralized {
    /// The states of `T_p ⊗ A_p` explored (pairs of a reachable tuple and
    /// a residual of the conjunction).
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
    max_states: usize,
) -> Result<Centralized, SynthesisError> {
    let abs = product.abstraction();
    let n = initial.len();
    let conjunction = formulas
        .iter()
        .cloned()
        .reduce(Formula::and)
        .expect("at least two agents");
    let expand = |t: &Tuple| {
        let label: BTreeSet<String> = (0..n)
            .flat_map(|i| {
                abs.cells()
                    .services(i, CellId(t[i] as usize))
                    .iter()
                    .cloned()
            })
            .collect();
        let mut next = Vec::new();
        product.successors(t, |s| next.push(Tuple::from(s)));
        (label, next)
    };
    let start: Tuple = initial.iter().map(|l| l.0 as u32).collect();
    let (found, explored) = accepting_lasso(
        &conjunction,
        semantics,
        exact(abs.discretization().dt)?,
        start,
        expand,
        max_states,
        "product T_p ⊗ A_p",
    )?;
    let Some(found) = found else {
        return Ok(Centralized {
            buchi_states: explored,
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
        .map(|(i, r)| word_of(abs, i, r))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Centralized {
        buchi_states: explored,
        runs: Some((runs, words)),
    })
}
