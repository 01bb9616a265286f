//! Random feasible teams on random trees, for scenarios, tests and benchmarks.
//!
//! Agent 1 sits at the origin; agent `k > 1` joins a uniformly drawn earlier
//! agent (its parent, giving a random recursive tree) at a uniformly drawn
//! direction and a distance uniform in `[d_col + gap, d_con − gap]`, and the
//! placement is redrawn (with a fresh parent) until every other agent is at
//! least `sensing` away. The sensing rule of Section 3.3.1 then yields exactly
//! the tree. Orientations are uniform in `[−q_max, q_max]` per angle.

use dynamics::SplitMix64;

use super::graph::distance;
use super::spec::AgentInit;

/// What to generate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TeamShape {
    /// `N`.
    pub agents: usize,
    /// Collision distance `d_col` of every edge.
    pub d_col: f64,
    /// Connectivity distance `d_con` of every edge.
    pub d_con: f64,
    /// Sensing radius of every agent (`≥ d_con`).
    pub sensing: f64,
    /// Distance kept from `d_col` and `d_con` at `t = 0`.
    pub gap: f64,
    /// Largest initial `|φ|, |θ|, |ψ|`.
    pub q_max: f64,
}

/// A generated team: edges `[parent, child]` (0-based), positions, orientations.
#[derive(Clone, Debug, PartialEq)]
pub struct Team {
    /// The tree, in the order agents joined.
    pub edges: Vec<[usize; 2]>,
    /// `p_i(0)`.
    pub positions: Vec<[f64; 3]>,
    /// `q_i(0)`.
    pub orientations: Vec<[f64; 3]>,
}

impl Team {
    /// The initial conditions of the agents, at rest.
    pub fn at_rest(&self) -> Vec<AgentInit> {
        self.positions
            .iter()
            .zip(&self.orientations)
            .map(|(&position, &orientation)| AgentInit {
                position,
                orientation,
                velocity: [0.0; 6],
            })
            .collect()
    }
}

/// Draws a team; `None` when an agent found no place in 10 000 tries.
pub fn random_team(shape: &TeamShape, rng: &mut SplitMix64) -> Option<Team> {
    let mut team = Team {
        edges: Vec::new(),
        positions: vec![[0.0; 3]],
        orientations: Vec::new(),
    };
    for k in 1..shape.agents {
        let (parent, p) = (0..10_000).find_map(|_| place(shape, &team.positions, rng))?;
        team.edges.push([parent, k]);
        team.positions.push(p);
    }
    for _ in 0..shape.agents {
        let q = [0; 3].map(|_| rng.uniform(-shape.q_max, shape.q_max));
        team.orientations.push(q);
    }
    Some(team)
}

fn place(
    shape: &TeamShape,
    placed: &[[f64; 3]],
    rng: &mut SplitMix64,
) -> Option<(usize, [f64; 3])> {
    let parent = rng.below(placed.len());
    let z = rng.uniform(-1.0, 1.0);
    let phi = rng.uniform(0.0, std::f64::consts::TAU);
    let s = (1.0 - z * z).sqrt();
    let r = rng.uniform(shape.d_col + shape.gap, shape.d_con - shape.gap);
    let o = placed[parent];
    let p = [
        o[0] + r * s * phi.cos(),
        o[1] + r * s * phi.sin(),
        o[2] + r * z,
    ];
    let clear = placed
        .iter()
        .enumerate()
        .all(|(j, &q)| j == parent || distance(p, q) >= shape.sensing);
    clear.then_some((parent, p))
}

#[cfg(test)]
mod tests {
    use super::super::graph::Graph;
    use super::*;

    #[test]
    fn the_sensing_rule_recovers_the_tree() {
        let shape = TeamShape {
            agents: 30,
            d_col: 1.0,
            d_con: 4.0,
            sensing: 4.0,
            gap: 0.2,
            q_max: 0.3,
        };
        let team =
            random_team(&shape, &mut SplitMix64::new(3)).unwrap_or_else(|| panic!("no team"));
        let sensed = Graph::from_sensing(&team.positions, &[4.0; 30]);
        assert_eq!(sensed.check_tree(), Ok(()));
        let mut given: Vec<[usize; 2]> = team
            .edges
            .iter()
            .map(|e| [e[0].min(e[1]), e[0].max(e[1])])
            .collect();
        given.sort();
        assert_eq!(sensed.edges(), given.as_slice());
        assert!(team.orientations.iter().flatten().all(|q| q.abs() <= 0.3));
    }
}
