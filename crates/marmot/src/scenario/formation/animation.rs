//! The report page's animation of the formation (Chapter 3), seen from
//! above: each rigid body's position `p_i` projected on the `(x, y)` plane
//! with its ball of radius `r_i`, and the edges of the graph `G`, the
//! neighbour pairs whose distance the controller (3.19) keeps inside its
//! funnel.

use super::outcome::{position, Outcome};
use crate::report::animation::{Animation, Frame, Robot};

impl Outcome<'_> {
    /// The run as the page animates it; `None` without samples.
    pub(super) fn animation(&self) -> Option<Animation> {
        let s = self.scenario;
        let n = s.problem.initial.len();
        let at = |k: usize, i: usize| {
            let p = position(&self.trace.states[k], i);
            [p[0], p[1]]
        };
        let samples = self.trace.times.len();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for k in 0..samples {
            for i in 0..n {
                let (p, r) = (at(k, i), s.radii.get(i).copied().unwrap_or(0.0));
                for c in 0..2 {
                    lo[c] = lo[c].min(p[c] - r);
                    hi[c] = hi[c].max(p[c] + r);
                }
            }
        }
        if !(lo[0].is_finite() && lo[1].is_finite() && hi[0].is_finite() && hi[1].is_finite()) {
            return None;
        }
        let pad = ((hi[0] - lo[0]).max(hi[1] - lo[1]) / 20.0).max(1e-3);
        let robots = (0..n)
            .map(|i| {
                let radius = s.radii.get(i).copied().unwrap_or(0.0);
                Robot::new(i, format!("agent {}", i + 1), radius)
            })
            .collect();
        let edges = s.problem.graph.edges().to_vec();
        Some(Animation::sampled(
            [[lo[0] - pad, hi[0] + pad], [lo[1] - pad, hi[1] + pad]],
            Vec::new(),
            robots,
            samples,
            |k| Frame {
                t: self.trace.times[k],
                positions: (0..n).map(|i| at(k, i)).collect(),
                links: edges.clone(),
                ..Frame::default()
            },
        ))
    }
}
