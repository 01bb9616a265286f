//! The receiving side of the networked sequential priority procedure
//! (Section 4.3.2): the trajectories each neighbour published, by period,
//! and which of them agent `me` reads at period `k`.
//!
//! Rule (what [`control::decentralized::run`] reads, so that a fault-free
//! distributed run equals it): neighbour `j < me` (higher priority) is read
//! at its period-`k` trajectory, `j > me` at its period-`k − 1` one (none at
//! `k = 0`: its initial position held). A newer trajectory of a neighbour
//! that runs ahead is kept for later, never read early.
//!
//! A neighbour whose presence ends, or that misses a deadline, is *silent*:
//! it is no longer waited for and is read as an obstacle standing at its
//! last known position (its last trajectory's position at the period it
//! fell silent), until it publishes the period it is needed at again.
//!
//! A trajectory known to be lost (an injected loss,
//! [`control::decentralized::FaultPlan`]) is not waited for: the newest
//! older one is read in its place, and the closed loop applies the rule for
//! a missing prediction ([`control::decentralized::stale`]).

use std::collections::{BTreeMap, BTreeSet};

/// What one neighbour sent and whether it is waited for.
#[derive(Clone, Debug, Default)]
struct Neighbour {
    /// Trajectories by period.
    published: BTreeMap<usize, Vec<f64>>,
    /// The newest period received.
    newest: Option<usize>,
    /// Periods whose trajectory is known lost.
    lost: BTreeSet<usize>,
    /// The period since which it is silent, if it is.
    silent: Option<usize>,
    present: bool,
}

/// The trajectories received by agent `me`, and its faults.
#[derive(Clone, Debug)]
pub struct Inbox {
    me: usize,
    dim: usize,
    neighbours: BTreeMap<usize, Neighbour>,
    /// Periods at which a neighbour fell silent, by neighbour.
    pub silenced: Vec<(usize, usize)>,
    /// Periods at which a silent neighbour was read again, by neighbour.
    pub rejoined: Vec<(usize, usize)>,
}

/// What agent `me` reads of a neighbour at a period.
#[derive(Clone, Debug, PartialEq)]
pub enum View {
    /// Nothing yet (the initial position held, before the first message).
    Nothing,
    /// Its trajectory of the given period.
    Trajectory(usize, Vec<f64>),
    /// Silent: an obstacle at this position.
    Obstacle(Vec<f64>),
}

impl Inbox {
    /// An inbox of agent `me` for the given neighbours, positions of `dim` components.
    pub fn new(me: usize, dim: usize, neighbours: &[usize]) -> Inbox {
        Inbox {
            me,
            dim,
            neighbours: neighbours
                .iter()
                .map(|&j| (j, Neighbour::default()))
                .collect(),
            silenced: Vec::new(),
            rejoined: Vec::new(),
        }
    }

    /// The period of `j`'s trajectory that `me` reads at period `k`.
    pub fn needed(&self, j: usize, k: usize) -> Option<usize> {
        if j < self.me {
            Some(k)
        } else {
            k.checked_sub(1)
        }
    }

    /// Stores `j`'s trajectory of `period` (ignored for a non-neighbour).
    pub fn receive(&mut self, j: usize, period: usize, positions: Vec<f64>) {
        if let Some(n) = self.neighbours.get_mut(&j) {
            n.published.insert(period, positions);
            n.newest = n.newest.max(Some(period));
        }
    }

    /// The newest period received from `j`.
    pub fn newest(&self, j: usize) -> Option<usize> {
        self.neighbours.get(&j)?.newest
    }

    /// Records that `j`'s trajectory of `period` is lost (ignored for a
    /// non-neighbour).
    pub fn lose(&mut self, j: usize, period: usize) {
        if let Some(n) = self.neighbours.get_mut(&j) {
            n.lost.insert(period);
        }
    }

    /// Whether `j`'s trajectory of `period` arrived or is known lost.
    fn settled(n: &Neighbour, period: usize) -> bool {
        n.published.contains_key(&period) || n.lost.contains(&period)
    }

    /// Records that `j`'s presence began or ended.
    pub fn presence(&mut self, j: usize, present: bool) {
        if let Some(n) = self.neighbours.get_mut(&j) {
            n.present = present;
        }
    }

    /// Whether every neighbour in `among` is present.
    pub fn all_present(&self, among: &[usize]) -> bool {
        among
            .iter()
            .all(|j| self.neighbours.get(j).is_some_and(|n| n.present))
    }

    /// Whether `me` can read every neighbour at period `k`: each has sent
    /// the trajectory needed or is silent (absent neighbours become silent).
    pub fn ready(&mut self, k: usize) -> bool {
        let me = self.me;
        let mut ready = true;
        for (&j, n) in &mut self.neighbours {
            let need = if j < me { Some(k) } else { k.checked_sub(1) };
            let Some(need) = need else { continue };
            if Inbox::settled(n, need) {
                continue;
            }
            if n.silent.is_none() && !n.present && !n.published.is_empty() {
                n.silent = Some(k);
                self.silenced.push((j, k));
            }
            ready &= n.silent.is_some();
        }
        ready
    }

    /// Marks every neighbour not ready at `k` silent (a missed deadline);
    /// returns how many.
    pub fn expire(&mut self, k: usize) -> usize {
        let me = self.me;
        let mut count = 0;
        for (&j, n) in &mut self.neighbours {
            let need = if j < me { Some(k) } else { k.checked_sub(1) };
            if let Some(need) = need {
                if n.silent.is_none() && !Inbox::settled(n, need) {
                    n.silent = Some(k);
                    self.silenced.push((j, k));
                    count += 1;
                }
            }
        }
        count
    }

    /// What `me` reads of `j` at period `k` (after [`Inbox::ready`] or
    /// [`Inbox::expire`]); drops what no later period reads.
    pub fn view(&mut self, j: usize, k: usize) -> View {
        let need = self.needed(j, k);
        let dim = self.dim.max(1);
        let Some(n) = self.neighbours.get_mut(&j) else {
            return View::Nothing;
        };
        let Some(need) = need else {
            return View::Nothing;
        };
        if let Some(positions) = n.published.get(&need) {
            if n.silent.take().is_some() {
                self.rejoined.push((j, k));
            }
            let view = View::Trajectory(need, positions.clone());
            n.published = n.published.split_off(&need);
            n.lost = n.lost.split_off(&need);
            return view;
        }
        if n.silent.is_none() && n.lost.contains(&need) {
            return match n.published.range(..need).next_back() {
                Some((&p, positions)) => View::Trajectory(p, positions.clone()),
                None => View::Nothing,
            };
        }
        match (n.silent, n.published.range(..need).next_back()) {
            (Some(since), Some((&p, positions))) => {
                let rows = positions.len() / dim;
                let row = since.saturating_sub(p).min(rows.saturating_sub(1));
                View::Obstacle(positions[row * dim..(row + 1) * dim].to_vec())
            }
            _ => View::Nothing,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_periods_the_procedure_prescribes() {
        let mut inbox = Inbox::new(1, 1, &[0, 2]);
        inbox.presence(0, true);
        inbox.presence(2, true);
        assert!(!inbox.ready(0), "agent 0's period 0 is missing");
        inbox.receive(0, 0, vec![1.0, 2.0]);
        assert!(inbox.ready(0), "agent 2 is not read at period 0");
        assert_eq!(inbox.view(0, 0), View::Trajectory(0, vec![1.0, 2.0]));
        assert_eq!(inbox.view(2, 0), View::Nothing);
        // Agent 2 runs ahead: its period 1 must not be read at period 1.
        inbox.receive(0, 1, vec![3.0, 4.0]);
        inbox.receive(2, 1, vec![9.0, 9.0]);
        assert!(!inbox.ready(1));
        inbox.receive(2, 0, vec![5.0, 6.0]);
        assert!(inbox.ready(1));
        assert_eq!(inbox.view(2, 1), View::Trajectory(0, vec![5.0, 6.0]));
        assert_eq!(inbox.view(2, 2), View::Trajectory(1, vec![9.0, 9.0]));
    }

    #[test]
    fn a_late_or_absent_neighbour_becomes_an_obstacle_at_its_last_position() {
        let mut inbox = Inbox::new(1, 2, &[0]);
        inbox.presence(0, true);
        inbox.receive(0, 3, vec![0.0, 0.0, 1.0, 1.0, 2.0, 2.0]);
        assert!(inbox.ready(3));
        inbox.view(0, 3);
        assert!(!inbox.ready(4));
        assert_eq!(inbox.expire(4), 1);
        assert!(inbox.ready(5), "a silent neighbour is not waited for");
        assert_eq!(inbox.view(0, 5), View::Obstacle(vec![1.0, 1.0]));
        assert_eq!(inbox.silenced, [(0, 4)]);
        // Back: read again, no longer silent.
        inbox.receive(0, 6, vec![7.0, 7.0]);
        assert_eq!(inbox.view(0, 6), View::Trajectory(6, vec![7.0, 7.0]));
        assert_eq!(inbox.rejoined, [(0, 6)]);
        assert!(!inbox.ready(7));
        // Presence lost: silent without waiting for a deadline.
        inbox.presence(0, false);
        assert!(inbox.ready(7));
        assert_eq!(inbox.silenced, [(0, 4), (0, 7)]);
        assert_eq!(inbox.view(0, 7), View::Obstacle(vec![7.0, 7.0]));
    }

    #[test]
    fn a_lost_trajectory_is_not_waited_for_and_the_newest_older_one_is_read() {
        let mut inbox = Inbox::new(1, 1, &[0, 2]);
        inbox.presence(0, true);
        inbox.presence(2, true);
        inbox.lose(0, 0);
        assert!(inbox.ready(0));
        assert_eq!(inbox.view(0, 0), View::Nothing, "nothing older");
        inbox.receive(0, 1, vec![1.0, 2.0]);
        inbox.receive(2, 0, vec![5.0, 6.0]);
        assert!(inbox.ready(1));
        assert_eq!(inbox.view(0, 1), View::Trajectory(1, vec![1.0, 2.0]));
        inbox.lose(0, 2);
        inbox.lose(2, 1);
        inbox.receive(2, 2, vec![8.0, 8.0]);
        assert!(inbox.ready(2), "both needed trajectories are lost");
        assert_eq!(inbox.view(0, 2), View::Trajectory(1, vec![1.0, 2.0]));
        assert_eq!(inbox.view(2, 2), View::Trajectory(0, vec![5.0, 6.0]));
        assert!(inbox.silenced.is_empty(), "a loss silences nobody");
        // Arrived after all (reordered): read when needed.
        inbox.receive(0, 3, vec![3.0]);
        assert!(inbox.ready(3));
        assert_eq!(inbox.view(2, 3), View::Trajectory(2, vec![8.0, 8.0]));
    }
}
