//! The explicit feedback law that realises a transition `l_i → l'_i` of
//! Def. 6.2 in exactly `δt`, which the thesis defers to its reference \[116\].
//! The derivation and the proof that it respects `‖u_i‖ <= v_max` under
//! (6.9) are in `docs/abstraction.md`; in short, with `x̂_i`, `x̂_j` the
//! centres of the cells of agent `i` and its neighbours (the reference
//! points), `χ` the reference trajectory `χ' = f_i(χ, x̂_j)`, `χ(0) = x̂_i`,
//! and `p` an endpoint with `‖p - χ(δt)‖ <= λ v_max δt`:
//!
//! ```text
//! u_i(t, x_i, x_j) = f_i(χ(t), x̂_j) - f_i(x_i, x_j)      coupling drift cancelled
//!                  - (x_i(0) - x̂_i) / δt                  initial offset removed
//!                  + (p - χ(δt)) / δt                     the λ-part, ‖·‖ <= λ v_max
//! ```
//!
//! Along the closed loop `x_i(t) = χ(t) + (1 - t/δt)(x_i(0) - x̂_i) + (t/δt)(p - χ(δt))`
//! whatever the neighbours do, so `x_i(δt) = p`.

use crate::coupling::Coupling;
use crate::cuboid::distance;
use crate::discretization::Discretization;
use crate::error::AbstractionError;

/// The feedback law of one transition of agent `i`, started at `x_i(0)`.
#[derive(Clone, Debug)]
pub struct TransitionLaw<'a, C: Coupling> {
    coupling: &'a C,
    agent: usize,
    dt: f64,
    centre: Vec<f64>,
    frozen: Vec<f64>,
    /// `(p - χ(δt) - x_i(0) + x̂_i) / δt`: the two constant terms together.
    constant: Vec<f64>,
    endpoint: Vec<f64>,
}

/// The reference endpoint `χ(δt)`: the centre of the ball of reachable
/// endpoints.
pub fn reference_endpoint<C: Coupling>(
    coupling: &C,
    agent: usize,
    centre: &[f64],
    frozen: &[f64],
    dt: f64,
) -> Vec<f64> {
    let mut out = vec![0.0; centre.len()];
    coupling.reference(agent, centre, frozen, dt, &mut out);
    out
}

/// The a priori bound on `‖u_i(t)‖` over `[0, δt]` for an agent with
/// `degree` neighbours (docs/abstraction.md, (A.3)):
/// `λ v + d/(2δt) + L2 max(d/2, λ v δt) + L1 sqrt(N_i) (d/2 + (M + v) δt)`,
/// which (6.9) keeps below `v_max`.
pub fn input_bound(disc: &Discretization, degree: usize) -> f64 {
    let c = &disc.constants;
    let (v, d, dt) = (disc.v_max, disc.d_max, disc.dt);
    let lambda_part = disc.lambda * v;
    let own = c.l2 * (0.5 * d).max(lambda_part * dt);
    let neighbours = c.l1 * (degree as f64).sqrt() * (0.5 * d + (c.m + v) * dt);
    lambda_part + 0.5 * d / dt + own + neighbours
}

impl<'a, C: Coupling> TransitionLaw<'a, C> {
    /// The law for `agent` with reference points `centre` (its cell's) and
    /// `frozen` (its neighbours' cells', flattened), started at `x0`, ending
    /// at `endpoint`.
    ///
    /// # Errors
    /// `endpoint` farther than `λ v_max δt` from `χ(δt)`.
    ///
    /// # Panics
    /// Slices of the wrong length.
    pub fn new(
        coupling: &'a C,
        disc: &Discretization,
        agent: usize,
        centre: &[f64],
        frozen: &[f64],
        x0: &[f64],
        endpoint: &[f64],
    ) -> Result<TransitionLaw<'a, C>, AbstractionError> {
        let n = coupling.dim();
        assert!(
            centre.len() == n && x0.len() == n && endpoint.len() == n,
            "points of the wrong dimension"
        );
        assert_eq!(
            frozen.len(),
            n * coupling.graph().neighbours(agent).len(),
            "neighbour points of the wrong length"
        );
        let chi = reference_endpoint(coupling, agent, centre, frozen, disc.dt);
        let (gap, radius) = (distance(endpoint, &chi), disc.radius());
        if gap > radius * (1.0 + 1e-12) {
            return Err(AbstractionError::OutsideBall {
                point: endpoint.to_vec(),
                distance: gap,
                radius,
            });
        }
        let constant = (0..n)
            .map(|a| (endpoint[a] - chi[a] - x0[a] + centre[a]) / disc.dt)
            .collect();
        Ok(TransitionLaw {
            coupling,
            agent,
            dt: disc.dt,
            centre: centre.to_vec(),
            frozen: frozen.to_vec(),
            constant,
            endpoint: endpoint.to_vec(),
        })
    }

    /// `u_i(t, x_i, x_j)` for `t ∈ [0, δt]` measured from the start of the
    /// transition, written into `out`; `neighbours` holds the neighbours'
    /// current positions in the order of the graph.
    pub fn input(&self, t: f64, x_i: &[f64], neighbours: &[f64], out: &mut [f64]) {
        let n = self.centre.len();
        let mut chi = vec![0.0; n];
        self.coupling
            .reference(self.agent, &self.centre, &self.frozen, t, &mut chi);
        let mut along = vec![0.0; n];
        self.coupling
            .drift(self.agent, &chi, &self.frozen, &mut along);
        self.coupling.drift(self.agent, x_i, neighbours, out);
        for a in 0..n {
            out[a] = along[a] - out[a] + self.constant[a];
        }
    }

    /// `x_i(δt)`, the endpoint the law reaches.
    pub fn endpoint(&self) -> &[f64] {
        &self.endpoint
    }

    /// `δt`, the duration of the transition.
    pub fn duration(&self) -> f64 {
        self.dt
    }

    /// The agent.
    pub fn agent(&self) -> usize {
        self.agent
    }
}
