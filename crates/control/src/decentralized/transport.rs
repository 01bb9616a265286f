//! The message layer of the sequential priority procedure (Section 4.3.2):
//! after solving its DFHOCP, an agent publishes its predicted (nominal)
//! positions over the horizon; before solving, an agent reads the latest
//! trajectory each neighbour published. Controllers only see the
//! [`Transport`] trait, so a networked implementation can replace
//! [`InProcess`] without touching them. The thesis assumes the exchange is
//! "always available, accurate and without delay"; [`InProcess`] is exactly
//! that.

/// A published trajectory: the sampling period it was computed at and the
/// predicted positions at `t_k + s h`, `s = 0, …, N`, row after row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Message<'a> {
    /// The period `k` whose DFHOCP produced it.
    pub period: usize,
    /// `(N + 1) × p` predicted positions.
    pub positions: &'a [f64],
}

/// How agents exchange their predicted trajectories (Remark 4.3).
pub trait Transport {
    /// Agent `agent` announces the trajectory it predicted at period `period`.
    fn publish(&mut self, agent: usize, period: usize, positions: &[f64]);

    /// The latest trajectory agent `agent` published, if any. When it
    /// returns `None`, a controller keeps the buffer it filled last, not
    /// shifted (before any message: the neighbour's initial position held).
    fn latest(&self, agent: usize) -> Option<Message<'_>>;
}

/// Delivery in the same process, without loss or delay: one slot per agent
/// holding its latest trajectory (allocated on the first publication, reused after).
#[derive(Clone, Debug, Default)]
pub struct InProcess {
    slots: Vec<Option<(usize, Vec<f64>)>>,
    delivered: u64,
}

impl InProcess {
    /// A transport for `agents` agents.
    pub fn new(agents: usize) -> InProcess {
        InProcess {
            slots: vec![None; agents],
            delivered: 0,
        }
    }

    /// How many trajectories were published.
    pub fn messages(&self) -> u64 {
        self.delivered
    }
}

impl Transport for InProcess {
    fn publish(&mut self, agent: usize, period: usize, positions: &[f64]) {
        self.delivered += 1;
        match &mut self.slots[agent] {
            Some((p, buffer)) if buffer.len() == positions.len() => {
                *p = period;
                buffer.copy_from_slice(positions);
            }
            slot => *slot = Some((period, positions.to_vec())),
        }
    }

    fn latest(&self, agent: usize) -> Option<Message<'_>> {
        self.slots
            .get(agent)?
            .as_ref()
            .map(|(period, positions)| Message {
                period: *period,
                positions,
            })
    }
}

/// Writes `message`'s trajectory as seen at period `now` into `out`: shifted
/// by `now − period` steps, the last position held beyond its horizon (the
/// shifted previous solution of Section 4.3.2 for agents that have not yet
/// solved in this period).
///
/// Public so that other sequential-procedure loops (the online execution of
/// Chapter 7 in `navigation`) read neighbours exactly as Algorithm 1 does.
///
/// Panics if `message` holds no position or `out` is not a whole number of
/// `dim`-rows.
pub fn shifted_into(message: Message<'_>, now: usize, dim: usize, out: &mut [f64]) {
    let rows = out.len() / dim.max(1);
    let have = message.positions.len() / dim.max(1);
    let shift = now.saturating_sub(message.period);
    for (s, row) in out.chunks_mut(dim.max(1)).enumerate().take(rows) {
        let from = (s + shift).min(have - 1);
        row.copy_from_slice(&message.positions[from * dim..(from + 1) * dim]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latest_and_shift() {
        let mut t = InProcess::new(2);
        assert!(t.latest(0).is_none());
        t.publish(0, 3, &[0.0, 1.0, 2.0]);
        t.publish(0, 4, &[5.0, 6.0, 7.0]);
        let m = t.latest(0).expect("published");
        assert_eq!((m.period, m.positions), (4, &[5.0, 6.0, 7.0][..]));
        let mut out = [0.0; 3];
        shifted_into(m, 4, 1, &mut out);
        assert_eq!(out, [5.0, 6.0, 7.0]);
        shifted_into(m, 5, 1, &mut out);
        assert_eq!(out, [6.0, 7.0, 7.0]);
        assert_eq!(t.messages(), 2);
    }
}
