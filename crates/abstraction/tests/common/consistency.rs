//! Def. 6.4 checked from `Abstraction::successors` alone, independently of
//! the synthesis's own consistency check and joint-lasso horizon.

use abstraction::synthesis::CellRun;
use abstraction::{Abstraction, CellId, Coupling};

/// Def. 6.4 recomputed here: at every step of the joint lasso, each agent's
/// next cell is among `Abstraction::successors` for the cells its
/// neighbour actually occupies.
pub fn assert_consistent<C: Coupling>(abs: &Abstraction<C>, runs: &[CellRun]) {
    let p = runs.iter().map(|r| r.prefix.len()).max().expect("runs");
    let c = runs.iter().fold(1, |c, r| num_lcm(c, r.cycle.len()));
    let at = |r: &CellRun, k: usize| {
        if k < r.prefix.len() {
            r.prefix[k]
        } else {
            r.cycle[(k - r.prefix.len()) % r.cycle.len()]
        }
    };
    for k in 0..p + c {
        for (i, run) in runs.iter().enumerate() {
            let nb: Vec<CellId> = abs
                .coupling()
                .graph()
                .neighbours(i)
                .iter()
                .map(|&j| at(&runs[j], k))
                .collect();
            let succ = abs.successors(i, at(run, k), &nb);
            assert!(
                succ.contains(&at(run, k + 1)),
                "agent {i} step {k}: {:?} -> {:?} with neighbours {nb:?}",
                at(run, k),
                at(run, k + 1)
            );
        }
    }
}

fn num_lcm(a: usize, b: usize) -> usize {
    let gcd = |mut a: usize, mut b: usize| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    a / gcd(a, b) * b
}
