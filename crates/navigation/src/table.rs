//! The transition table of a robot class (Algorithm 2, (7.5)): for every
//! ordered pair of RoI `(R_s, R_d)`, `s ≠ d`, the time `t_i(R_s, R_d)` the
//! nominal DFHOCP (7.8) with the RoI constraints (7.9) needs to bring the
//! robot's whole ball inside `R_d`, as a whole number of sampling periods,
//! or why the pair is not a transition.

use mitl::Time;

use crate::ids::{ClassId, RoiId};

/// Why an ordered pair of RoI is not a transition of the WTS (Def. 7.3).
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// The target is an unsafe RoI: no transition ends there.
    UnsafeTarget,
    /// The DFHOCP found no feasible input at the given period.
    Infeasible {
        /// The sampling period `k` of the failed solve.
        period: u64,
        /// The solver's status.
        status: String,
    },
    /// The robot's ball met another RoI (7.9) at the given period.
    Blocked {
        /// The RoI it met.
        roi: RoiId,
        /// The sampling period.
        period: u64,
    },
    /// The robot stopped short of the target (a local minimum of (7.8a)
    /// under the RoI constraints): it moved less than the stall tolerance
    /// over the stall window, still outside the target.
    Stuck {
        /// The sampling period at which it was declared stuck.
        period: u64,
        /// How far its ball still was from being inside the target
        /// (`‖x − y_d‖ + 𝔯 − p_d`).
        shortfall: f64,
    },
    /// The time limit of the simulation was reached before arrival.
    TimeLimit {
        /// The limit, in sampling periods.
        periods: u64,
        /// How far its ball still was from being inside the target.
        shortfall: f64,
    },
}

/// One ordered pair's entry.
#[derive(Clone, Debug, PartialEq)]
pub enum Entry {
    /// Arrival after `periods` sampling periods: `t(R_s, R_d) = periods · h`.
    Reached {
        /// Sampling periods to arrival (Algorithm 2, line 16).
        periods: u64,
    },
    /// Not a transition, and why.
    Unreachable(Failure),
}

/// The transition times of one robot class between every ordered pair of RoI.
#[derive(Clone, Debug, PartialEq)]
pub struct TransitionTable {
    /// The class the table belongs to.
    pub class: ClassId,
    /// The exact sampling period `h` of the class.
    pub h: Time,
    /// `entries[s][d]` for `s ≠ d`; `None` on the diagonal.
    pub entries: Vec<Vec<Option<Entry>>>,
}

impl TransitionTable {
    /// The entry of `(from, to)` (`None` when `from == to`).
    pub fn entry(&self, from: RoiId, to: RoiId) -> Option<&Entry> {
        self.entries.get(from.0)?.get(to.0)?.as_ref()
    }

    /// The sampling periods of the transition `(from, to)`, if it is one.
    pub fn periods(&self, from: RoiId, to: RoiId) -> Option<u64> {
        match self.entry(from, to)? {
            Entry::Reached { periods } => Some(*periods),
            Entry::Unreachable(_) => None,
        }
    }

    /// The exact time `t(from, to) = periods · h`, if `(from, to)` is a
    /// transition (and the product does not overflow).
    pub fn time(&self, from: RoiId, to: RoiId) -> Option<Time> {
        self.h.checked_mul_int(self.periods(from, to)?)
    }

    /// Every transition `(from, to, periods)`.
    pub fn transitions(&self) -> impl Iterator<Item = (RoiId, RoiId, u64)> + '_ {
        self.entries.iter().enumerate().flat_map(|(s, row)| {
            row.iter().enumerate().filter_map(move |(d, e)| match e {
                Some(Entry::Reached { periods }) => Some((RoiId(s), RoiId(d), *periods)),
                _ => None,
            })
        })
    }
}
