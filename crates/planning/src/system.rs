//! The labelled systems that planning explores (Def. 2.11 seen from its
//! initial states): a [`Wts`] is one, and a client with a system too large
//! to list (a product of coupled agents, a system indexed by a phase)
//! implements [`LabelledSystem`] and explores it on the fly through
//! [`crate::optimal_run()`].

use std::collections::BTreeSet;
use std::hash::Hash;

use mitl::wts::{StateId, Wts};

use crate::scale::{ticks, TickScale};

/// A labelled transition system explored on the fly from its initial
/// states: each state has a letter (the set of atoms that hold there,
/// `L(s)` of Def. 2.11) and successors reached after integer durations.
pub trait LabelledSystem {
    /// A state; equal states are merged by the exploration.
    type State: Clone + Eq + Hash;

    /// The initial states.
    fn initial(&mut self) -> Vec<Self::State>;

    /// The atoms that hold at `state`.
    fn label(&mut self, state: &Self::State) -> BTreeSet<String>;

    /// The successors of `state`, each with the duration of its transition
    /// in ticks of `1/scale` (positive; `scale` is the one given to
    /// [`crate::optimal_run()`], a common multiple of every denominator).
    fn successors(&mut self, state: &Self::State, scale: TickScale) -> Vec<(Self::State, u64)>;
}

/// A WTS (Def. 5.1) is a labelled system; its successors are listed in the
/// order of [`Wts::outgoing_indices`].
impl LabelledSystem for &Wts {
    type State = StateId;

    fn initial(&mut self) -> Vec<StateId> {
        Wts::initial(self).to_vec()
    }

    fn label(&mut self, state: &StateId) -> BTreeSet<String> {
        Wts::label(self, *state).clone()
    }

    /// # Panics
    /// When `scale` does not give every weight as an integer of ticks.
    fn successors(&mut self, state: &StateId, scale: TickScale) -> Vec<(StateId, u64)> {
        self.outgoing(*state)
            .map(|t| (t.to, ticks(&t.weight, scale)))
            .collect()
    }
}
