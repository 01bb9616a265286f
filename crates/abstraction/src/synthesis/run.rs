//! Discrete runs of the agents' WTSs as lassos of cells: every transition
//! of Def. 6.2 lasts exactly `δt`, so a timed run is fixed by its cells at
//! the steps `0, 1, 2, …` (its time stamps are `τ(k) = k δt`, Def. 6.4).

use num_integer::Integer;

use crate::cells::CellId;

/// The cells `r(0) r(1) …` of a lasso run: the prefix, then a cycle
/// repeated forever.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CellRun {
    /// The cells of the prefix, from step 0.
    pub prefix: Vec<CellId>,
    /// The cells of one pass of the cycle; never empty.
    pub cycle: Vec<CellId>,
}

impl CellRun {
    /// The run that stays in `cell` forever.
    pub fn stay(cell: CellId) -> CellRun {
        CellRun {
            prefix: Vec::new(),
            cycle: vec![cell],
        }
    }

    /// The cell at step `k`.
    ///
    /// # Panics
    /// When the cycle is empty (not a run).
    pub fn at(&self, k: usize) -> CellId {
        match self.prefix.get(k) {
            Some(&c) => c,
            None => self.cycle[(k - self.prefix.len()) % self.cycle.len()],
        }
    }
}

/// The joint lasso of several runs, in steps: after `prefix` steps every
/// run is in its cycle, and the tuple of cells repeats with `period`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Horizon {
    /// The longest prefix.
    pub prefix: usize,
    /// The least common multiple of the cycle lengths.
    pub period: usize,
}

impl Horizon {
    /// The joint lasso of `runs` (an empty list stays at step 0 forever).
    pub fn of<'a>(runs: impl IntoIterator<Item = &'a CellRun>) -> Horizon {
        runs.into_iter().fold(
            Horizon {
                prefix: 0,
                period: 1,
            },
            |h, r| Horizon {
                prefix: h.prefix.max(r.prefix.len()),
                period: h.period.lcm(&r.cycle.len()),
            },
        )
    }

    /// The number of steps whose transitions determine every later one:
    /// transition `k → k+1` for `k < prefix + period` (the last one returns
    /// into the joint cycle).
    pub fn steps(&self) -> usize {
        self.prefix + self.period
    }

    /// The step after `k` on the joint lasso, folded back into the cycle.
    pub fn next(&self, k: usize) -> usize {
        if k + 1 < self.steps() {
            k + 1
        } else {
            self.prefix
        }
    }
}
