//! The report page's animation of the run (Chapter 4): each agent's real
//! position with its body, the tube — the ball of radius `r` around the
//! nominal position that the real state stays in (4.11) — its target, the
//! state set `W`, the links to its neighbours `N_i` (Sec. 4.2), and the
//! trajectory it predicted at each sampling instant: the positions of its
//! nominal state over the horizon (4.17), as it published them.

use super::figures::{plane, view};
use super::outcome::Outcome;
use crate::report::animation::{Animation, Frame, Region, Robot, Shape};

impl Outcome<'_> {
    /// The run as the page animates it.
    pub(super) fn animation(&self) -> Animation {
        let s = self.scenario;
        let (c0, c1) = plane(&s.roster.position);
        let at = |x: &[f64]| [x[c0], x[c1]];
        let robots = (0..s.roster.labels.len())
            .map(|i| Robot {
                tube: Some(s.design(i).radius),
                target: Some(at(&s.roster.targets[i])),
                ..Robot::new(
                    i,
                    format!("agent {}", s.roster.labels[i]),
                    s.roster.bodies[i].unwrap_or(0.0),
                )
            })
            .collect();
        let frame = self.workspace_box();
        let regions = frame
            .map(|(lo, hi)| Region {
                name: "W".into(),
                shape: Shape::Box {
                    lo: [lo.0, lo.1],
                    hi: [hi.0, hi.1],
                },
                unsafe_region: false,
            })
            .into_iter()
            .collect();
        let points: Vec<(f64, f64)> = self
            .trace
            .agents
            .iter()
            .flat_map(|a| a.states.iter().chain(&a.nominal))
            .map(|x| (x[c0], x[c1]))
            .collect();
        let ((x0, x1), (y0, y1)) = view(points.iter(), frame);
        let links: Vec<[usize; 2]> = s
            .roster
            .neighbours
            .iter()
            .enumerate()
            .flat_map(|(i, set)| set.iter().map(move |&j| [i.min(j), i.max(j)]))
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        Animation::sampled(
            [[x0, x1], [y0, y1]],
            regions,
            robots,
            self.trace.times.len(),
            |k| Frame {
                t: self.trace.times[k],
                positions: self.trace.agents.iter().map(|a| at(&a.states[k])).collect(),
                nominal: self
                    .trace
                    .agents
                    .iter()
                    .map(|a| at(&a.nominal[k]))
                    .collect(),
                predicted: self.predicted_at(k),
                links: links.clone(),
            },
        )
    }

    /// Each agent's predicted trajectory in the plane at sample `k` when it
    /// is a sampling instant `t_j` (sample `j · outputs_per_period`) with
    /// a recorded prediction; empty otherwise (the page holds the latest).
    fn predicted_at(&self, k: usize) -> Vec<Vec<[f64; 2]>> {
        let outputs = self.scenario.settings.outputs_per_period.max(1);
        if !k.is_multiple_of(outputs) {
            return Vec::new();
        }
        let p = self.scenario.roster.position.len().max(1);
        let plane = |row: &[f64]| [row[0], row[row.len().min(2) - 1]];
        self.trace
            .agents
            .iter()
            .map(|a| {
                a.predicted
                    .get(k / outputs)
                    .map_or_else(Vec::new, |flat| flat.chunks_exact(p).map(plane).collect())
            })
            .collect()
    }
}
