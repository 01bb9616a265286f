//! The coupled dynamics `ẋ_i = f_i(x_i, x_j) + u_i` of (6.6), and its
//! consensus instance (6.2), `f_i = -Σ_{j ∈ N_i} (x_i - x_j)`.
//!
//! Neighbour positions are passed flattened: `N_i` blocks of `n` numbers in
//! the order of [`Graph::neighbours`].

use crate::graph::Graph;

/// The coupling term `f_i` of the general form (6.6).
///
/// Implement it for a nonlinear coupling; give its constants `M`, `L1`, `L2`
/// of (C1)-(C3) with [`crate::Constants::given`].
pub trait Coupling {
    /// The communication graph (Assumption 6.1).
    fn graph(&self) -> &Graph;

    /// `n`, the dimension of each agent's position.
    fn dim(&self) -> usize;

    /// Writes `f_i(x_i, x_j)` into `out` (length `n`); `neighbours` holds the
    /// positions of `N_i` in the order of [`Graph::neighbours`].
    fn drift(&self, agent: usize, x_i: &[f64], neighbours: &[f64], out: &mut [f64]);

    /// The reference trajectory `χ(t)` of a transition: the solution of
    /// `χ' = f_i(χ, x̂_j)` from `χ(0) = x0` with the neighbours frozen at
    /// `frozen`, written into `out`.
    ///
    /// The default integrates with 64 classical Runge–Kutta steps (error
    /// of order `(L2 t / 64)^4` relative); override it
    /// where the flow is known in closed form, as [`Consensus`] does.
    fn reference(&self, agent: usize, x0: &[f64], frozen: &[f64], t: f64, out: &mut [f64]) {
        const STEPS: usize = 64;
        let n = x0.len();
        let h = t / STEPS as f64;
        let mut x = x0.to_vec();
        let mut k = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let mut stage = vec![0.0; n];
        for _ in 0..STEPS {
            self.drift(agent, &x, frozen, &mut k[0]);
            for ((s, xi), ki) in stage.iter_mut().zip(&x).zip(&k[0]) {
                *s = xi + 0.5 * h * ki;
            }
            self.drift(agent, &stage, frozen, &mut k[1]);
            for ((s, xi), ki) in stage.iter_mut().zip(&x).zip(&k[1]) {
                *s = xi + 0.5 * h * ki;
            }
            self.drift(agent, &stage, frozen, &mut k[2]);
            for ((s, xi), ki) in stage.iter_mut().zip(&x).zip(&k[2]) {
                *s = xi + h * ki;
            }
            self.drift(agent, &stage, frozen, &mut k[3]);
            for (a, xi) in x.iter_mut().enumerate() {
                *xi += h / 6.0 * (k[0][a] + 2.0 * k[1][a] + 2.0 * k[2][a] + k[3][a]);
            }
        }
        out.copy_from_slice(&x);
    }
}

/// The consensus coupling of (6.2): `ẋ_i = -Σ_{j ∈ N_i} (x_i - x_j) + u_i`.
#[derive(Clone, Debug, PartialEq)]
pub struct Consensus {
    graph: Graph,
    dim: usize,
}

impl Consensus {
    /// The consensus coupling over `graph` for positions in `R^dim`.
    ///
    /// # Panics
    /// When `dim == 0`.
    pub fn new(graph: Graph, dim: usize) -> Consensus {
        assert!(dim > 0, "positions need at least one dimension");
        Consensus { graph, dim }
    }
}

impl Coupling for Consensus {
    fn graph(&self) -> &Graph {
        &self.graph
    }

    fn dim(&self) -> usize {
        self.dim
    }

    /// `-Σ_j (x_i - x_j) = Σ_j x_j - N_i x_i` (6.2).
    fn drift(&self, agent: usize, x_i: &[f64], neighbours: &[f64], out: &mut [f64]) {
        let degree = self.graph.neighbours(agent).len();
        assert_eq!(
            neighbours.len(),
            degree * self.dim,
            "neighbour positions of the wrong length"
        );
        for (a, o) in out.iter_mut().enumerate() {
            let sum: f64 = neighbours.chunks_exact(self.dim).map(|x_j| x_j[a]).sum();
            *o = sum - degree as f64 * x_i[a];
        }
    }

    /// With the neighbours frozen, `χ' = N_i (a - χ)` for their mean `a`, so
    /// `χ(t) = a + (x0 - a) e^{-N_i t}` exactly.
    fn reference(&self, agent: usize, x0: &[f64], frozen: &[f64], t: f64, out: &mut [f64]) {
        let degree = self.graph.neighbours(agent).len() as f64;
        let decay = (-degree * t).exp();
        for (a, o) in out.iter_mut().enumerate() {
            let mean = frozen.chunks_exact(self.dim).map(|x_j| x_j[a]).sum::<f64>() / degree;
            *o = mean + (x0[a] - mean) * decay;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The same coupling without the closed-form flow, to check the default.
    struct Integrated(Consensus);
    impl Coupling for Integrated {
        fn graph(&self) -> &Graph {
            self.0.graph()
        }
        fn dim(&self) -> usize {
            2
        }
        fn drift(&self, agent: usize, x_i: &[f64], neighbours: &[f64], out: &mut [f64]) {
            self.0.drift(agent, x_i, neighbours, out);
        }
    }

    #[test]
    fn closed_form_reference_matches_the_integrated_one() {
        let c = Consensus::new(Graph::path(3).expect("path"), 2);
        let (x0, frozen) = ([0.3, -1.0], [2.0, 1.0, -4.0, 0.5]);
        let (mut exact, mut rk) = ([0.0; 2], [0.0; 2]);
        c.reference(1, &x0, &frozen, 0.1, &mut exact);
        Integrated(c).reference(1, &x0, &frozen, 0.1, &mut rk);
        for (e, r) in exact.iter().zip(&rk) {
            assert!((e - r).abs() < 1e-12, "{e} vs {r}");
        }
        // Agent 1 of the path has neighbours 0 and 2: mean (-1, 0.75).
        assert!((exact[0] - (-1.0 + 1.3 * (-0.2f64).exp())).abs() < 1e-14);
    }

    #[test]
    fn drift_is_the_consensus_term() {
        let c = Consensus::new(Graph::path(3).expect("path"), 2);
        let mut out = [0.0; 2];
        c.drift(1, &[1.0, 1.0], &[0.0, 0.0, 4.0, 2.0], &mut out);
        assert_eq!(out, [-(1.0 - 0.0) - (1.0 - 4.0), -(1.0) - (1.0 - 2.0)]);
    }
}
