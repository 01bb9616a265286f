//! Steps 1-2 of Section 6.5.4: the TBA of a formula (`mitl::translate`,
//! Step 1) and the local Büchi WTS of a system with it (Defs. 5.4-5.5,
//! `planning::optimal_run`, Step 2), searched for its optimal accepting
//! lasso.
//!
//! Every transition of the abstraction lasts exactly `δt` (Def. 6.2), so
//! the systems of Steps 3 and 4 take `δt` in ticks of `1/scale`, `scale`
//! the least common multiple of the denominators of `δt` and of the TBA's
//! constants: the product's clocks then take exact integer values, capped
//! just above the largest constant.

use std::hash::Hash;

use mitl::{translate, Formula, Semantics, Tba, Time};
use planning::{optimal_run, Budget, LabelledSystem, SystemPlan, SystemRunError, TickScale};

use crate::synthesis::SynthesisError;

/// The automaton of one formula (Step 1) with the time scale of its
/// product with a system of `δt`-transitions.
pub(crate) struct Automaton {
    tba: Tba,
    scale: TickScale,
    formula: String,
}

impl Automaton {
    /// Step 1: the TBA of `formula` (exact, Def. 2.15), and the tick common
    /// to its constants and `dt`.
    ///
    /// # Errors
    /// A formula beyond the translation's limits, or times without a
    /// common integer tick.
    pub fn new(
        formula: &Formula,
        semantics: Semantics,
        dt: Time,
    ) -> Result<Automaton, SynthesisError> {
        let tba = translate(formula, semantics).map_err(|e| SynthesisError::Translate {
            formula: formula.to_string(),
            reason: e.to_string(),
        })?;
        let times: Vec<Time> = tba.constants().chain([dt]).collect();
        let scale = TickScale::of(&times).ok_or(SynthesisError::Overflow)?;
        if step_ticks(dt, scale).is_none() {
            return Err(SynthesisError::Overflow);
        }
        Ok(Automaton {
            tba,
            scale,
            formula: formula.to_string(),
        })
    }

    /// Step 2: the optimal accepting lasso of `system` (whose transitions
    /// take [`step_ticks`] of `δt`) in its local Büchi WTS with this
    /// automaton; `what` names the product in errors.
    ///
    /// # Errors
    /// More product or search states, or bytes, than `budget` allows.
    pub fn plan<Y: LabelledSystem>(
        &self,
        system: &mut Y,
        budget: Budget,
        what: &str,
    ) -> Result<SystemPlan<Y::State>, SynthesisError>
    where
        Y::State: Clone + Eq + Hash,
    {
        optimal_run(system, &self.tba, self.scale, budget).map_err(|e| match e {
            SystemRunError::TooManyStates { what: part, limit } => SynthesisError::TooManyStates {
                what: format!("{what} ({part})"),
                limit,
            },
            SystemRunError::TooManyBytes {
                what: part,
                limit,
                states,
            } => SynthesisError::TooManyBytes {
                what: format!("{what} ({part})"),
                limit,
                states,
            },
            SystemRunError::Word(_) => SynthesisError::Overflow,
            SystemRunError::TooLarge { .. } => SynthesisError::Translate {
                formula: self.formula.clone(),
                reason: e.to_string(),
            },
            SystemRunError::Scale { .. } => SynthesisError::Bug(e.to_string()),
        })
    }
}

/// `dt` in ticks of `1/scale`, if whole and within `u64`.
pub(crate) fn step_ticks(dt: Time, scale: TickScale) -> Option<u64> {
    scale.whole_ticks(&dt)
}
