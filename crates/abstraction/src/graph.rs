//! The communication graph `G = (V, E)` of Assumption 6.1 (undirected,
//! connected, static) with the matrices the boundedness analysis needs: the
//! incidence matrix `D(G)` of (6.1), the Laplacian `L(G) = D(G) D(G)ᵀ`, its
//! second-smallest eigenvalue `λ2(G)` and `‖D(G)ᵀ‖ = sqrt(λ_max(L(G)))`
//! (Appendix C.3).

use nalgebra::DMatrix;

use crate::error::AbstractionError;

/// An undirected, connected, static communication graph (Assumption 6.1).
///
/// Agents are `0..agents()`; edges keep the order they were given in, which
/// is the order of the columns of [`Graph::incidence`] and of the stacked
/// relative positions `x̃` of (6.1).
#[derive(Clone, Debug, PartialEq)]
pub struct Graph {
    edges: Vec<(usize, usize)>,
    neighbours: Vec<Vec<usize>>,
}

impl Graph {
    /// The graph on `agents` agents with the given undirected edges.
    ///
    /// # Errors
    /// Fewer than two agents, an edge out of range, a self-loop, an edge
    /// given twice, or a graph that is not connected (Assumption 6.1).
    pub fn new(agents: usize, edges: &[(usize, usize)]) -> Result<Graph, AbstractionError> {
        if agents < 2 {
            return Err(AbstractionError::TooFewAgents(agents));
        }
        let mut neighbours = vec![Vec::new(); agents];
        for &(a, b) in edges {
            if a >= agents || b >= agents {
                return Err(AbstractionError::EdgeOutOfRange { a, b, agents });
            }
            if a == b {
                return Err(AbstractionError::SelfLoop(a));
            }
            if neighbours[a].contains(&b) {
                return Err(AbstractionError::DuplicateEdge { a, b });
            }
            neighbours[a].push(b);
            neighbours[b].push(a);
        }
        for list in &mut neighbours {
            list.sort_unstable();
        }
        let graph = Graph {
            edges: edges.to_vec(),
            neighbours,
        };
        match graph.unreached() {
            Some(agent) => Err(AbstractionError::Disconnected(agent)),
            None => Ok(graph),
        }
    }

    /// The path graph `0 - 1 - ... - (agents-1)` of Section 6.6.
    ///
    /// # Errors
    /// Fewer than two agents.
    pub fn path(agents: usize) -> Result<Graph, AbstractionError> {
        let edges: Vec<(usize, usize)> = (1..agents).map(|k| (k - 1, k)).collect();
        Graph::new(agents, &edges)
    }

    /// The first agent not reachable from agent 0, if any.
    fn unreached(&self) -> Option<usize> {
        let mut seen = vec![false; self.agents()];
        let mut stack = vec![0];
        seen[0] = true;
        while let Some(a) = stack.pop() {
            for &b in &self.neighbours[a] {
                if !seen[b] {
                    seen[b] = true;
                    stack.push(b);
                }
            }
        }
        seen.iter().position(|s| !s)
    }

    /// `N`, the number of agents.
    pub fn agents(&self) -> usize {
        self.neighbours.len()
    }

    /// The edges, in the order of the columns of `D(G)`.
    pub fn edges(&self) -> &[(usize, usize)] {
        &self.edges
    }

    /// `N_i`, the neighbours of `agent`, ascending.
    ///
    /// # Panics
    /// When `agent` is out of range.
    pub fn neighbours(&self, agent: usize) -> &[usize] {
        &self.neighbours[agent]
    }

    /// `max_i |N_i|`, the largest degree.
    pub fn max_degree(&self) -> usize {
        self.neighbours.iter().map(Vec::len).max().unwrap_or(0)
    }

    /// The `N × |E|` incidence matrix `D(G)` of (6.1): column `k` of edge
    /// `{a, b}` has `+1` at row `a` and `-1` at row `b`, so that
    /// `x̃ = (D(G)ᵀ ⊗ I_n) x` stacks `x_a - x_b`.
    pub fn incidence(&self) -> DMatrix<f64> {
        let mut d = DMatrix::zeros(self.agents(), self.edges.len());
        for (k, &(a, b)) in self.edges.iter().enumerate() {
            d[(a, k)] = 1.0;
            d[(b, k)] = -1.0;
        }
        d
    }

    /// The Laplacian `L(G) = D(G) D(G)ᵀ`: degrees on the diagonal, `-1` per edge.
    pub fn laplacian(&self) -> DMatrix<f64> {
        let d = self.incidence();
        &d * d.transpose()
    }

    /// The Laplacian's eigenvalues, ascending (the first is 0).
    pub fn spectrum(&self) -> Vec<f64> {
        let mut values: Vec<f64> = self
            .laplacian()
            .symmetric_eigenvalues()
            .iter()
            .copied()
            .collect();
        values.sort_by(f64::total_cmp);
        values
    }

    /// `λ2(G)`, the algebraic connectivity; positive since the graph is
    /// connected (Assumption 6.1).
    pub fn lambda2(&self) -> f64 {
        self.spectrum()[1]
    }

    /// `‖D(G)ᵀ‖ = sqrt(λ_max(L(G)))` (Appendix C.3), the spectral norm.
    pub fn incidence_norm(&self) -> f64 {
        self.spectrum()
            .last()
            .copied()
            .unwrap_or(0.0)
            .max(0.0)
            .sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_spectrum_matches_the_closed_form() {
        // The Laplacian of the path P_n has eigenvalues 2 - 2 cos(kπ/n).
        let g = Graph::path(5).expect("path");
        let expected: Vec<f64> = (0..5)
            .map(|k| 2.0 - 2.0 * (k as f64 * std::f64::consts::PI / 5.0).cos())
            .collect();
        for (got, want) in g.spectrum().iter().zip(&expected) {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
        assert!((g.incidence_norm() - expected[4].sqrt()).abs() < 1e-12);
        assert_eq!(g.neighbours(2), &[1, 3]);
        assert_eq!(g.max_degree(), 2);
    }

    #[test]
    fn incidence_stacks_relative_positions() {
        let g = Graph::new(3, &[(0, 1), (2, 1)]).expect("graph");
        let x = nalgebra::DVector::from_vec(vec![1.0, 5.0, 2.0]);
        let rel = g.incidence().transpose() * x;
        assert_eq!(rel.as_slice(), &[-4.0, -3.0]);
        assert_eq!(g.laplacian()[(1, 1)], 2.0);
    }

    #[test]
    fn rejects_graphs_outside_assumption_6_1() {
        assert_eq!(Graph::new(1, &[]), Err(AbstractionError::TooFewAgents(1)));
        assert_eq!(
            Graph::new(3, &[(0, 1)]),
            Err(AbstractionError::Disconnected(2))
        );
        assert_eq!(Graph::new(2, &[(1, 1)]), Err(AbstractionError::SelfLoop(1)));
        assert!(matches!(
            Graph::new(2, &[(0, 1), (1, 0)]),
            Err(AbstractionError::DuplicateEdge { .. })
        ));
        assert!(matches!(
            Graph::new(2, &[(0, 2)]),
            Err(AbstractionError::EdgeOutOfRange { .. })
        ));
    }
}
