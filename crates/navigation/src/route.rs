//! A robot's plan as the online execution follows it: the RoI of its
//! optimal accepting run (a lasso) with their planned arrival times
//! `τ_i(l)` (Def. 7.1, item 4), unrolled as far as the execution goes.

use mitl::Time;

use crate::ids::RoiId;

/// The planned timed run `(r_i(0), τ_i(0)) (r_i(1), τ_i(1)) …` as a lasso:
/// the prefix `visits[..cycle_start]`, then `visits[cycle_start..]`
/// repeated with its times shifted by `period` each pass.
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    /// The RoI in order; `visits[0]` is the start RoI.
    pub visits: Vec<RoiId>,
    /// The planned arrival times, `times[0] = 0`.
    pub times: Vec<Time>,
    /// Where the cycle starts in `visits`.
    pub cycle_start: usize,
    /// The duration of one pass of the cycle (positive).
    pub period: Time,
}

impl Route {
    /// The `l`-th visit of the unrolled run and its planned time, or `None`
    /// when the time overflows exact arithmetic.
    pub fn visit(&self, l: usize) -> Option<(RoiId, Time)> {
        if l < self.visits.len() {
            return Some((self.visits[l], self.times[l]));
        }
        let cycle = self.visits.len() - self.cycle_start;
        let pass = (l - self.cycle_start) / cycle;
        let at = self.cycle_start + (l - self.cycle_start) % cycle;
        let shift = self.period.checked_mul_int(u64::try_from(pass).ok()?)?;
        Some((self.visits[at], self.times[at].checked_add(&shift)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unrolls_the_cycle() {
        let t = Time::from_integer;
        let route = Route {
            visits: vec![RoiId(0), RoiId(2), RoiId(1)],
            times: vec![t(0), t(18), t(36)],
            cycle_start: 1,
            period: t(36),
        };
        assert_eq!(route.visit(1), Some((RoiId(2), t(18))));
        assert_eq!(route.visit(3), Some((RoiId(2), t(54))));
        assert_eq!(route.visit(4), Some((RoiId(1), t(72))));
    }
}
