//! Injected network faults for the exchange of predicted trajectories
//! (Section 4.3.2): seeded message loss, delay and, from unequal delays,
//! reordering. The thesis assumes the exchange is "always available,
//! accurate and without delay" (Remark 4.3); these faults break that
//! assumption on purpose, so that the rule for a missing prediction
//! ([`super::stale`]) can be tested.
//!
//! The fate of a publication is a pure function of the seed, the sender and
//! the period ([`FaultPlan::fate`]): every reader loses the same messages
//! (a lost broadcast), and a run in one process ([`Unreliable`]) and a run
//! of one process per robot (the `runtime` crate's peer) lose the same ones.
//! The start (period 0) is exempt.

use std::collections::BTreeMap;

use dynamics::SplitMix64;

use super::transport::{Message, Transport};

/// What happens to the prediction agent `sender` publishes at a period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fate {
    /// Never delivered.
    Lost,
    /// Delivered after this many seconds.
    Delayed(f64),
}

/// Seeded faults: each publication is lost with probability `loss`, else
/// delayed by a delay drawn uniformly in `delay` (seconds).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultPlan {
    /// Loss probability, in `[0, 1]`.
    pub loss: f64,
    /// The delay range `[a, b]`, seconds, `0 ≤ a ≤ b`.
    pub delay: (f64, f64),
    /// The seed.
    pub seed: u64,
}

/// A [`FaultPlan`] out of range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FaultPlanError {
    /// A loss probability outside `[0, 1]`.
    #[error("loss probability {0} is not in [0, 1]")]
    Loss(f64),
    /// A delay range that is not `0 ≤ a ≤ b < ∞`.
    #[error("delay range {0}..{1} s is not 0 <= a <= b (finite)")]
    Delay(f64, f64),
}

impl FaultPlan {
    /// A checked plan.
    pub fn new(loss: f64, delay: (f64, f64), seed: u64) -> Result<FaultPlan, FaultPlanError> {
        if !(0.0..=1.0).contains(&loss) {
            return Err(FaultPlanError::Loss(loss));
        }
        let (a, b) = delay;
        if !(a >= 0.0 && a <= b && b.is_finite()) {
            return Err(FaultPlanError::Delay(a, b));
        }
        Ok(FaultPlan { loss, delay, seed })
    }

    /// The fate of `sender`'s publication of `period`: the first two draws
    /// of a [`SplitMix64`] seeded from the seed, the sender and the period.
    /// Period 0 is delivered at once: the start is reliable (a robot that
    /// misses a neighbour's first prediction has no earlier plan to fall
    /// back on, and at `t = 0` the neighbours are too close for the grown
    /// distance; a real deployment retries the start until it has them).
    pub fn fate(&self, sender: usize, period: usize) -> Fate {
        if period == 0 {
            return Fate::Delayed(0.0);
        }
        let mut draws = SplitMix64::new(
            self.seed
                ^ (sender as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
                ^ (period as u64).wrapping_mul(0x1656_67B1_9E37_79F9),
        );
        if draws.unit() < self.loss {
            return Fate::Lost;
        }
        Fate::Delayed(draws.uniform(self.delay.0, self.delay.1))
    }
}

/// What an [`Unreliable`] transport did to the publications.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FaultCounts {
    /// Publications lost.
    pub lost: u64,
    /// Publications delivered after a positive delay.
    pub delayed: u64,
    /// Delayed beyond the deadline: missed by the readers of their period.
    pub overdue: u64,
    /// Delayed publications that arrived after a newer one of the same
    /// sender and were discarded (a reader keeps the newest).
    pub reordered: u64,
}

/// A [`Transport`] between agents of one process whose publications meet
/// the faults of a [`FaultPlan`], with the waiting of the networked
/// protocol: a reader waits up to a deadline, so a prediction delayed by at
/// most the deadline is delivered in time; one delayed longer is missed by
/// the readers of its period and delivered when the simulated clock (the
/// latest period published, at `t_k = k h`) reaches its send time plus its
/// delay. Delivered out of order, an older prediction than the one held is
/// discarded (reordered).
pub struct Unreliable<T> {
    inner: T,
    plan: FaultPlan,
    step: f64,
    deadline: f64,
    /// Undelivered publications by (due time bits, sender, period).
    queue: BTreeMap<(u64, usize, usize), Vec<f64>>,
    /// Newest period delivered per sender.
    newest: BTreeMap<usize, usize>,
    counts: FaultCounts,
}

impl<T: Transport> Unreliable<T> {
    /// Wraps `inner`, for a sampling period `step` and readers that wait
    /// `deadline` (seconds).
    pub fn new(inner: T, plan: FaultPlan, step: f64, deadline: f64) -> Unreliable<T> {
        Unreliable {
            inner,
            plan,
            step,
            deadline,
            queue: BTreeMap::new(),
            newest: BTreeMap::new(),
            counts: FaultCounts::default(),
        }
    }

    /// What the faults did so far.
    pub fn counts(&self) -> FaultCounts {
        self.counts
    }

    /// The wrapped transport.
    pub fn inner(&self) -> &T {
        &self.inner
    }

    /// Delivers every publication due at time `now`, in due order.
    fn release(&mut self, now: f64) {
        while let Some(entry) = self.queue.first_entry() {
            let (due, sender, period) = *entry.key();
            if f64::from_bits(due) > now {
                break;
            }
            let positions = entry.remove();
            if self.newest.get(&sender).is_some_and(|&p| p > period) {
                self.counts.reordered += 1;
                continue;
            }
            self.newest.insert(sender, period);
            self.inner.publish(sender, period, &positions);
        }
    }
}

impl<T: Transport> Transport for Unreliable<T> {
    fn publish(&mut self, agent: usize, period: usize, positions: &[f64]) {
        let sent = period as f64 * self.step;
        match self.plan.fate(agent, period) {
            Fate::Lost => self.counts.lost += 1,
            Fate::Delayed(d) => {
                self.counts.delayed += u64::from(d > 0.0);
                let waited_for = d <= self.deadline;
                self.counts.overdue += u64::from(!waited_for);
                let due = if waited_for { sent } else { sent + d };
                // Non-negative finite times order as their bit patterns.
                let due = due.to_bits();
                self.queue.insert((due, agent, period), positions.to_vec());
            }
        }
        self.release(sent);
    }

    fn latest(&self, agent: usize) -> Option<Message<'_>> {
        self.inner.latest(agent)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decentralized::InProcess;

    #[test]
    fn fates_are_seeded_and_lose_about_the_probability() {
        let plan = FaultPlan::new(0.3, (0.0, 0.05), 7).expect("valid");
        let lost = (0..10_000)
            .filter(|&k| plan.fate(k % 3, 1 + k / 3) == Fate::Lost)
            .count();
        assert!((2_700..3_300).contains(&lost), "{lost} of 10000 lost");
        assert_eq!(plan.fate(0, 0), Fate::Delayed(0.0), "the start is reliable");
        assert_eq!(plan.fate(1, 5), plan.fate(1, 5));
        let other = FaultPlan { seed: 8, ..plan };
        assert!((0..100).any(|k| plan.fate(0, k) != other.fate(0, k)));
        for k in 0..100 {
            if let Fate::Delayed(d) = plan.fate(2, k) {
                assert!((0.0..=0.05).contains(&d), "{d}");
            }
        }
        assert_eq!(
            FaultPlan::new(1.5, (0.0, 0.0), 0),
            Err(FaultPlanError::Loss(1.5))
        );
        assert_eq!(
            FaultPlan::new(0.0, (0.2, 0.1), 0),
            Err(FaultPlanError::Delay(0.2, 0.1))
        );
    }

    #[test]
    fn delays_hide_reorder_and_loss_drops() {
        // Every message delayed by 0 to 2.5 periods, none lost; the readers
        // wait 0.05 s.
        let plan = FaultPlan::new(0.0, (0.0, 0.25), 3).expect("valid");
        let mut t = Unreliable::new(InProcess::new(1), plan, 0.1, 0.05);
        let mut seen = Vec::new();
        for k in 0..200 {
            t.publish(0, k, &[k as f64]);
            if let Some(m) = t.latest(0) {
                assert!(m.period <= k, "delivered before it was sent");
                let due = |p: usize| match plan.fate(0, p) {
                    Fate::Delayed(d) if d <= 0.05 => p as f64 * 0.1,
                    Fate::Delayed(d) => p as f64 * 0.1 + d,
                    Fate::Lost => f64::INFINITY,
                };
                assert!(due(m.period) <= k as f64 * 0.1, "period {} early", m.period);
                seen.push(m.period);
            }
        }
        assert!(seen.windows(2).all(|w| w[0] <= w[1]), "never back in time");
        let c = t.counts();
        assert!(c.delayed > 150 && c.reordered > 0 && c.lost == 0, "{c:?}");
        assert!(c.overdue > 100 && c.overdue < c.delayed, "{c:?}");
        // Certain loss: nothing arrives.
        let plan = FaultPlan::new(1.0, (0.0, 0.0), 3).expect("valid");
        let mut t = Unreliable::new(InProcess::new(1), plan, 0.1, 0.0);
        t.publish(0, 0, &[1.0]);
        t.publish(0, 1, &[2.0]);
        assert_eq!(t.latest(0).map(|m| m.period), Some(0));
        assert_eq!(t.counts().lost, 1);
    }
}
