//! One agent of the team as the closed loop sees it: its plant, the
//! disturbance acting on it, its DFHOCP (4.17) with the tightened sets, the
//! offline tube feedback `κ`, its initial state, and its coupling
//! constraints to its neighbours; and [`Team`], the agents in priority
//! (label) order.

use dynamics::Model;

use super::error::LoopError;
use crate::nmpc::Dfhocp;
use crate::tube::TubeFeedback;

/// The additive disturbance `δ_i` of (4.1), called as `(t, x, x̄, out)` with
/// the real state `x` and the nominal state `x̄`, writing one value per state
/// component (zero where the thesis has none, e.g. the positions of App. D).
/// Physical disturbances ignore `x̄`; it is passed so that tests can build
/// adversarial ones that push `x` away from `x̄`.
pub type DisturbanceFn = Box<dyn Fn(f64, &[f64], &[f64], &mut [f64]) + Send + Sync>;

/// A coupling constraint of (4.16) against neighbour `neighbour`, on the
/// nominal positions (already tightened by both tube radii, see
/// [`crate::tube::tighten_pair`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// The neighbour's index in the team.
    pub neighbour: usize,
    /// Nominal collision distance (`𝔯_i + 𝔯_j` plus both radii), if imposed.
    pub min_distance: Option<f64>,
    /// Nominal connectivity distance (`𝔡_i` minus both radii), if imposed.
    pub max_distance: Option<f64>,
}

/// One agent.
pub struct Agent<M> {
    /// The name used in reports and errors.
    pub label: String,
    /// The plant `f_i` (4.1); the nominal model (4.3) is the same without `δ`.
    pub model: M,
    /// `δ_i`, evaluated on the real (and nominal) state.
    pub disturbance: DisturbanceFn,
    /// The DFHOCP (4.17) with the tightened sets (4.18).
    pub ocp: Dfhocp,
    /// `κ_i` (4.12), (D.8), (E.8).
    pub feedback: TubeFeedback,
    /// `x_i(0)`; Step 0 of Algorithm 1 sets `x̄_i(0) = x_i(0)`.
    pub initial: Vec<f64>,
    /// Constraints against the neighbours `N_i`.
    pub links: Vec<Link>,
}

/// The agents in priority order: index 0 solves first (Section 4.3.2).
pub struct Team<M> {
    agents: Vec<Agent<M>>,
}

impl<M: Model> Team<M> {
    /// Checks that the agents fit together: model, DFHOCP and initial state
    /// agree in dimension; links name other existing agents; every agent
    /// has the same sampling period; linked agents have the same horizon and
    /// position dimension (a trajectory is compared instant by instant).
    pub fn new(agents: Vec<Agent<M>>) -> Result<Team<M>, LoopError> {
        let bad = |a: &Agent<M>, what: String| LoopError::Team {
            agent: a.label.clone(),
            what,
        };
        let step = agents.first().map(|a| a.ocp.data().horizon.step);
        for (i, a) in agents.iter().enumerate() {
            let (n, m) = (a.model.state_dim(), a.model.input_dim());
            if a.ocp.state_dim() != n || a.ocp.input_dim() != m || a.initial.len() != n {
                return Err(bad(
                    a,
                    format!(
                        "model has {n} states and {m} inputs, DFHOCP {} and {}, initial state {}",
                        a.ocp.state_dim(),
                        a.ocp.input_dim(),
                        a.initial.len()
                    ),
                ));
            }
            if Some(a.ocp.data().horizon.step) != step {
                return Err(bad(a, "all agents must share the sampling period h".into()));
            }
            for link in &a.links {
                let Some(b) = agents.get(link.neighbour).filter(|_| link.neighbour != i) else {
                    return Err(bad(a, format!("link to agent index {}", link.neighbour)));
                };
                let (ha, hb) = (a.ocp.data(), b.ocp.data());
                if ha.horizon.steps != hb.horizon.steps || ha.position.len() != hb.position.len() {
                    return Err(bad(
                        a,
                        format!(
                            "neighbour {} has another horizon or position dimension",
                            b.label
                        ),
                    ));
                }
            }
        }
        Ok(Team { agents })
    }

    /// The agents, in priority order.
    pub fn agents(&self) -> &[Agent<M>] {
        &self.agents
    }

    /// The agents back, to change and check again with [`Team::new`].
    pub fn into_agents(self) -> Vec<Agent<M>> {
        self.agents
    }
}
