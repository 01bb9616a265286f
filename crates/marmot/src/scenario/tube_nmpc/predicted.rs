//! The predicted trajectories of a run: what each agent published after its
//! DFHOCP (4.17) at every sampling instant `t_k` — the positions of its
//! nominal state `x̄_i(t_k + s h)`, `s = 0, …, N` (Section 4.3.2) — recorded
//! on their way through the transport, so that the loop itself is run
//! unchanged.

use control::decentralized::{InProcess, Message, Transport};

/// Per agent, per period `k`, the `(N + 1) × p` positions published last
/// at `k` (Step 0's initial position held is overwritten by the solve's).
pub(super) type Predictions = Vec<Vec<Vec<f64>>>;

/// [`InProcess`] delivery that keeps every trajectory published.
pub(super) struct Recording {
    inner: InProcess,
    /// What [`Predictions`] holds.
    pub(super) published: Predictions,
}

impl Recording {
    /// A transport for `agents` agents.
    pub(super) fn new(agents: usize) -> Recording {
        Recording {
            inner: InProcess::new(agents),
            published: vec![Vec::new(); agents],
        }
    }
}

impl Transport for Recording {
    fn publish(&mut self, agent: usize, period: usize, positions: &[f64]) {
        self.inner.publish(agent, period, positions);
        let Some(periods) = self.published.get_mut(agent) else {
            return;
        };
        if periods.len() <= period {
            periods.resize(period + 1, Vec::new());
        }
        periods[period] = positions.to_vec();
    }

    fn latest(&self, agent: usize) -> Option<Message<'_>> {
        self.inner.latest(agent)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_last_trajectory_of_each_period_is_kept_and_delivered() {
        let mut t = Recording::new(2);
        t.publish(1, 0, &[0.0, 0.0]);
        t.publish(1, 0, &[1.0, 2.0]);
        t.publish(1, 1, &[3.0, 4.0]);
        assert_eq!(t.published[1], [vec![1.0, 2.0], vec![3.0, 4.0]]);
        assert!(t.published[0].is_empty());
        let m = t.latest(1).expect("delivered");
        assert_eq!((m.period, m.positions), (1, &[3.0, 4.0][..]));
    }
}
