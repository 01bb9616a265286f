//! The closed loop's Jacobian and its linear solves, for the linearly
//! implicit integrator ([`dynamics::Rosenbrock`]).
//!
//! Agent `i`'s right-hand side (its law (3.17), (3.22) and its plant (3.1))
//! reads its own 12 states and, of each neighbour `j ∈ N_i(0)` of the tree,
//! only the position and orientation (Section 3.3.1: `p_i − p_j`,
//! `q_j − q_i`). So `J = ∂f/∂x` is a [`BlockTree`] of 12 × 12 blocks
//! along the communication tree (Assumption 3.2), with coupling blocks whose
//! last six columns vanish: `O(N)` entries, factorised leaves first without
//! fill-in in `O(N)`.
//!
//! Each agent's blocks come from one-sided finite differences of that agent's
//! right-hand side alone (`12 + 6 |N_i|` evaluations of one agent, not of the
//! team), stepping backwards when the forward step leaves an envelope. The
//! agents are split over up to `threads` threads ([`super::parallel`]).

use dynamics::block_tree::BlockTree;
use dynamics::rigid_body::STATE_LEN;

use super::closed_loop::ClosedLoop;
use super::parallel::for_agents;

/// The entries of one coupling block that can be non-zero: the neighbour's
/// position and orientation columns.
const SENSED: usize = 6;

/// `J` as evaluated, the factorised `s·I − J`, and the per-agent scratch.
#[derive(Clone, Debug)]
pub(super) struct TreeJacobian {
    jacobian: BlockTree,
    matrix: BlockTree,
    /// Agent `i`'s rows: its diagonal block then one `12 × 6` block per
    /// neighbour, in the order of its neighbour list; `offsets[i]` is where they start.
    rows: Vec<f64>,
    offsets: Vec<usize>,
    threads: usize,
}

impl TreeJacobian {
    /// Buffers for `closed`'s team, evaluated on `threads` threads (at least 1).
    pub(super) fn new(closed: &ClosedLoop<'_>, threads: usize) -> TreeJacobian {
        let graph = closed.formation.graph();
        let jacobian = BlockTree::new(STATE_LEN, graph.agents(), graph.edges())
            .unwrap_or_else(|e| panic!("a validated formation is a tree: {e}"));
        let mut offsets = Vec::with_capacity(graph.agents() + 1);
        let mut at = 0;
        for i in 0..graph.agents() {
            offsets.push(at);
            at += STATE_LEN * (STATE_LEN + SENSED * closed.formation.neighbours_of(i).len());
        }
        offsets.push(at);
        TreeJacobian {
            matrix: jacobian.clone(),
            jacobian,
            rows: vec![0.0; at],
            offsets,
            threads: threads.max(1),
        }
    }

    /// Evaluates `J` at `(t, x)`.
    pub(super) fn evaluate(&mut self, closed: &ClosedLoop<'_>, t: f64, x: &[f64]) {
        let offsets = &self.offsets;
        for_agents(
            offsets.len() - 1,
            self.threads,
            &mut self.rows,
            |i| offsets[i],
            |agents, rows| {
                let mut state = x.to_vec();
                let base = offsets[agents.start];
                for i in agents {
                    let mine = &mut rows[offsets[i] - base..offsets[i + 1] - base];
                    agent_rows(closed, i, t, &mut state, mine);
                }
            },
        );
        self.assemble(closed);
    }

    /// Copies the per-agent rows into the block matrix.
    fn assemble(&mut self, closed: &ClosedLoop<'_>) {
        const B: usize = STATE_LEN;
        for i in 0..self.offsets.len() - 1 {
            let rows = &self.rows[self.offsets[i]..self.offsets[i + 1]];
            self.jacobian
                .diagonal_mut(i)
                .copy_from_slice(&rows[..B * B]);
            for (k, inc) in closed.formation.neighbours_of(i).iter().enumerate() {
                let block = &rows[B * B + k * B * SENSED..B * B + (k + 1) * B * SENSED];
                let target = self.jacobian.coupling_mut(i, inc.other);
                for r in 0..B {
                    target[r * B..r * B + SENSED]
                        .copy_from_slice(&block[r * SENSED..(r + 1) * SENSED]);
                    target[r * B + SENSED..(r + 1) * B]
                        .iter_mut()
                        .for_each(|v| *v = 0.0);
                }
            }
        }
    }

    /// Factorises `shift·I − J`; `false` when an eliminated block is singular.
    pub(super) fn factor(&mut self, shift: f64) -> bool {
        self.matrix.set_shifted(shift, &self.jacobian);
        self.matrix.factor().is_ok()
    }

    /// `b ← (shift·I − J)⁻¹ b`.
    pub(super) fn solve(&self, b: &mut [f64]) {
        self.matrix.solve(b);
    }
}

/// Agent `i`'s Jacobian rows at `(t, state)` by one-sided differences of
/// its own right-hand side; `state` is restored afterwards.
fn agent_rows(closed: &ClosedLoop<'_>, i: usize, t: f64, state: &mut [f64], rows: &mut [f64]) {
    const B: usize = STATE_LEN;
    let mut base = [0.0; B];
    closed.agent_rhs(i, t, state, &mut base);
    let column = |index: usize, state: &mut [f64]| -> [f64; B] {
        let x = state[index];
        let mut out = [0.0; B];
        for sign in [1.0, -1.0] {
            let h = sign * f64::EPSILON.sqrt() * x.abs().max(1.0);
            state[index] = x + h;
            closed.agent_rhs(i, t, state, &mut out);
            state[index] = x;
            if out.iter().all(|v| v.is_finite()) {
                return std::array::from_fn(|r| (out[r] - base[r]) / h);
            }
        }
        [f64::NAN; B]
    };
    for c in 0..B {
        let col = column(B * i + c, state);
        for r in 0..B {
            rows[r * B + c] = col[r];
        }
    }
    for (k, inc) in closed.formation.neighbours_of(i).iter().enumerate() {
        let block = &mut rows[B * B + k * B * SENSED..B * B + (k + 1) * B * SENSED];
        for c in 0..SENSED {
            let col = column(B * inc.other + c, state);
            for r in 0..B {
                block[r * SENSED + c] = col[r];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formation::{AgentInit, EdgeSpec, Graph, Problem, Rho0, VelocitySpec};
    use dynamics::{Disturbance, RigidBody, System};

    /// A star of four agents around agent 2, slightly off the formation and moving.
    fn problem() -> Problem {
        let edge = EdgeSpec {
            d_des: 2.5,
            q_des: [0.3, 0.1, -0.2],
            d_col: 1.0,
            d_con: 4.0,
            c_col: 5.25,
            c_con: 9.75,
            rho_p_inf: 0.1,
            l_p: 1.0,
            rho_q0: 1.5,
            rho_q_inf: 0.1,
            l_q: 1.0,
        };
        let at = |p: [f64; 3], q: [f64; 3], v: f64| AgentInit {
            position: p,
            orientation: q,
            velocity: [v, -v, 0.5 * v, 0.1 * v, 0.2, -0.1],
        };
        Problem {
            graph: Graph::new(4, vec![[1, 0], [1, 2], [3, 1]]).unwrap_or_else(|e| panic!("{e}")),
            edges: vec![edge; 3],
            initial: vec![
                at([0.0, 0.0, 0.0], [0.1, 0.0, 0.2], 0.3),
                at([2.0, 1.0, 0.5], [0.0, 0.2, -0.1], -0.2),
                at([4.0, 2.0, 0.0], [0.2, 0.1, 0.0], 0.1),
                at([2.0, -1.5, 1.0], [-0.1, 0.3, 0.4], 0.4),
            ],
            velocity: VelocitySpec {
                rho0: Rho0::Scaled {
                    times: 2.0,
                    plus: 0.5,
                },
                rho_inf: 0.1,
                rate: 1.0,
            },
            gains: vec![5.0; 4],
            pitch_margin: 0.01,
        }
    }

    /// Every column of the block Jacobian, `J e_k`, against a central
    /// difference of the whole team's right-hand side: the neighbours' velocity
    /// columns and the blocks of non-adjacent agents are zero there too.
    #[test]
    fn blocks_match_the_whole_rhs() {
        let p = problem();
        let formation = p.validate().unwrap_or_else(|e| panic!("{e:?}"));
        let body = |m: f64| {
            let d = Disturbance {
                amplitude: 0.5,
                frequency: 1.0,
                a1: 0.3,
                a2: 0.2,
            };
            RigidBody::new(m, [0.2, 0.3, 0.4], 9.81, d).unwrap_or_else(|e| panic!("{e}"))
        };
        let bodies = [body(0.5), body(0.8), body(0.3), body(1.0)];
        let mut closed = ClosedLoop::new(&formation, &bodies, 0.01);
        let x = p.initial_state();
        let t = 0.05;
        for threads in [1, 3] {
            let mut j = TreeJacobian::new(&closed, threads);
            j.evaluate(&closed, t, &x);
            let n = x.len();
            let (mut e, mut jcol) = (vec![0.0; n], vec![0.0; n]);
            let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
            for k in 0..n {
                e.iter_mut().for_each(|v| *v = 0.0);
                e[k] = 1.0;
                j.jacobian.multiply(&e, &mut jcol);
                let h = 1e-6;
                let mut y = x.clone();
                y[k] += h;
                closed.rhs(t, &y, &mut plus);
                y[k] -= 2.0 * h;
                closed.rhs(t, &y, &mut minus);
                for r in 0..n {
                    let fd = (plus[r] - minus[r]) / (2.0 * h);
                    let tol = 1e-5 * fd.abs().max(1.0);
                    assert!(
                        (jcol[r] - fd).abs() < tol,
                        "J[{r},{k}] = {} vs {fd}",
                        jcol[r]
                    );
                }
            }
        }
    }
}
