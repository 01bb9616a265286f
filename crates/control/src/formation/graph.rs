//! The communication graph (thesis Sections 2.4 and 3.3.1).
//!
//! Edges are numbered `k = 1..M` in the order given; edge `k = {ℓ_k, m_k}` is
//! oriented with tail `ℓ_k` and head `m_k` (Section 2.4: "when selecting the
//! pair (i, j), i is the tail and j the head"), and the incidence matrix has
//! `d_{ik} = +1` if `i` is the head of `k`, `−1` if its tail. Agents are
//! 0-based inside the code and 1-based (the thesis's labels) in every message.

use thiserror::Error;

/// Why an edge list is not a valid graph, or not a tree (Assumption 3.2).
#[derive(Clone, Debug, Error, PartialEq)]
pub enum GraphError {
    /// An edge names an agent that does not exist.
    #[error("edge {{{}, {}}}: there are only {agents} agents (labels 1..{agents})", .edge[0], .edge[1])]
    UnknownAgent {
        /// The edge, 1-based.
        edge: [usize; 2],
        /// The number of agents.
        agents: usize,
    },
    /// An edge joins an agent to itself.
    #[error("edge {{{agent}, {agent}}} joins agent {agent} to itself")]
    SelfLoop {
        /// The agent, 1-based.
        agent: usize,
    },
    /// The same pair appears twice.
    #[error("edge {{{}, {}}} appears twice", .edge[0], .edge[1])]
    Duplicate {
        /// The edge, 1-based.
        edge: [usize; 2],
    },
    /// An edge closes a cycle.
    #[error("edge {{{}, {}}} closes a cycle: the graph is not a tree (Assumption 3.2)", .edge[0], .edge[1])]
    Cycle {
        /// The edge, 1-based.
        edge: [usize; 2],
    },
    /// Some agent is not connected to agent 1.
    #[error("agent {agent} is not connected to agent 1: the graph is not a tree (Assumption 3.2)")]
    Disconnected {
        /// The agent, 1-based.
        agent: usize,
    },
}

/// One edge as seen from one of its ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Incident {
    /// The edge's number (0-based).
    pub edge: usize,
    /// The agent at the other end (0-based).
    pub other: usize,
    /// Whether this end is the tail `ℓ_k`.
    pub tail: bool,
}

/// An undirected graph with numbered, oriented edges.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Graph {
    agents: usize,
    edges: Vec<[usize; 2]>,
}

impl Graph {
    /// A graph on `agents` agents with edges `[tail, head]` (0-based), numbered in order.
    pub fn new(agents: usize, edges: Vec<[usize; 2]>) -> Result<Graph, GraphError> {
        let label = |e: [usize; 2]| [e[0] + 1, e[1] + 1];
        for (k, &e) in edges.iter().enumerate() {
            if e[0] >= agents || e[1] >= agents {
                return Err(GraphError::UnknownAgent {
                    edge: label(e),
                    agents,
                });
            }
            if e[0] == e[1] {
                return Err(GraphError::SelfLoop { agent: e[0] + 1 });
            }
            let same =
                |f: &[usize; 2]| (f[0] == e[0] && f[1] == e[1]) || (f[0] == e[1] && f[1] == e[0]);
            if edges[..k].iter().any(same) {
                return Err(GraphError::Duplicate { edge: label(e) });
            }
        }
        Ok(Graph { agents, edges })
    }

    /// The edges of Section 3.3.1: `{i, j}` whenever each agent is inside the
    /// other's sensing ball at `t = 0`, `‖p_i − p_j‖ < min(𝔡_i, 𝔡_j)`;
    /// ordered by `(i, j)` with `i < j`, oriented from `i` to `j`.
    pub fn from_sensing(positions: &[[f64; 3]], sensing: &[f64]) -> Graph {
        assert_eq!(
            positions.len(),
            sensing.len(),
            "one sensing radius per agent"
        );
        let n = positions.len();
        let mut edges = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                let d = distance(positions[i], positions[j]);
                if d < sensing[i] && d < sensing[j] {
                    edges.push([i, j]);
                }
            }
        }
        Graph { agents: n, edges }
    }

    /// The number of agents `N`.
    pub fn agents(&self) -> usize {
        self.agents
    }

    /// The edges `[ℓ_k, m_k]` (0-based), in their numbering.
    pub fn edges(&self) -> &[[usize; 2]] {
        &self.edges
    }

    /// Checks Assumption 3.2: connected and without cycles.
    pub fn check_tree(&self) -> Result<(), GraphError> {
        let mut parent: Vec<usize> = (0..self.agents).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for &[a, b] in &self.edges {
            let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
            if ra == rb {
                return Err(GraphError::Cycle {
                    edge: [a + 1, b + 1],
                });
            }
            parent[ra] = rb;
        }
        let first = root(&mut parent, 0);
        match (1..self.agents).find(|&i| root(&mut parent, i) != first) {
            Some(i) => Err(GraphError::Disconnected { agent: i + 1 }),
            None => Ok(()),
        }
    }

    /// The `N × M` incidence matrix `D(G)` of Section 2.4.
    pub fn incidence(&self) -> Vec<Vec<i8>> {
        let mut d = vec![vec![0; self.edges.len()]; self.agents];
        for (k, &[tail, head]) in self.edges.iter().enumerate() {
            d[tail][k] = -1;
            d[head][k] = 1;
        }
        d
    }

    /// For each agent `i`, its initial neighbours `N_i(0)` with the joining edges.
    pub fn neighbours(&self) -> Vec<Vec<Incident>> {
        let mut n = vec![Vec::new(); self.agents];
        for (edge, &[tail, head]) in self.edges.iter().enumerate() {
            n[tail].push(Incident {
                edge,
                other: head,
                tail: true,
            });
            n[head].push(Incident {
                edge,
                other: tail,
                tail: false,
            });
        }
        n
    }
}

/// The Euclidean distance.
pub fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thesis_positions() -> Vec<[f64; 3]> {
        vec![
            [0.0, 0.0, 0.0],
            [2.0, 2.0, 2.0],
            [2.0, 4.0, 4.0],
            [2.0, 3.0, 2.5],
        ]
    }

    /// Section 3.6's data: the sensing rule also joins agents 3 and 4.
    #[test]
    fn sensing_edges_of_section_3_6() {
        let g = Graph::from_sensing(&thesis_positions(), &[4.0; 4]);
        assert_eq!(g.edges(), &[[0, 1], [1, 2], [1, 3], [2, 3]]);
        assert_eq!(g.check_tree(), Err(GraphError::Cycle { edge: [3, 4] }));
        let d34 = distance(thesis_positions()[2], thesis_positions()[3]);
        assert!((d34 - 3.25f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn the_stated_edges_form_a_tree() {
        let g = Graph::new(4, vec![[0, 1], [1, 2], [1, 3]]).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(g.check_tree(), Ok(()));
        let d = g.incidence();
        assert_eq!(d[1], vec![1, -1, -1]);
        assert_eq!(d[0], vec![-1, 0, 0]);
        // Lemma 2.2: DᵀD is positive definite on a tree; here it is 3×3 with
        // 2 on the diagonal and ±1 where edges share an agent.
        let m = g.edges().len();
        let dtd: Vec<Vec<i32>> = (0..m)
            .map(|a| {
                (0..m)
                    .map(|b| (0..4).map(|i| (d[i][a] * d[i][b]) as i32).sum())
                    .collect()
            })
            .collect();
        assert_eq!(dtd, vec![vec![2, -1, -1], vec![-1, 2, 1], vec![-1, 1, 2]]);
        let n = g.neighbours();
        assert_eq!(n[1].len(), 3);
        assert!(!n[1][0].tail && n[1][1].tail);
    }

    #[test]
    fn bad_edge_lists() {
        assert!(matches!(
            Graph::new(3, vec![[0, 3]]),
            Err(GraphError::UnknownAgent { .. })
        ));
        assert_eq!(
            Graph::new(3, vec![[1, 1]]),
            Err(GraphError::SelfLoop { agent: 2 })
        );
        assert_eq!(
            Graph::new(3, vec![[0, 1], [1, 0]]),
            Err(GraphError::Duplicate { edge: [2, 1] })
        );
        let g = Graph::new(4, vec![[0, 1], [2, 3]]).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(g.check_tree(), Err(GraphError::Disconnected { agent: 3 }));
    }
}
