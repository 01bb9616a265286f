//! The formation problem as the user states it ([`Problem`]), its validation
//! against the assumptions of Section 3.3 and the conditions (3.3), (3.13)
//! (each violation a [`ValidationError`] naming the edge or agent, 1-based),
//! and the validated controller ([`Formation`]) with its sensing step.

use dynamics::rigid_body::{check_pitch, PitchSingular, STATE_LEN};
use thiserror::Error;

use super::errors::{distance_error, orientation_error};
use super::graph::{distance, Graph, GraphError, Incident};
use super::law::{control_input, reference_velocity, AgentLaw, AgentOutput, EdgeLaw, Neighbour};
use super::performance::ExpDecay;

/// The parameters of one edge `k`, as given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeSpec {
    /// `d_{k,des}`.
    pub d_des: f64,
    /// `q_{k,des}`.
    pub q_des: [f64; 3],
    /// `d_{k,col}` (`r_ℓ + r_m` in the thesis).
    pub d_col: f64,
    /// `d_{k,con}` (`min(𝔡_ℓ, 𝔡_m)` in the thesis).
    pub d_con: f64,
    /// `C_{k,col}` ((3.12a) unless chosen otherwise).
    pub c_col: f64,
    /// `C_{k,con}` ((3.12b) unless chosen otherwise).
    pub c_con: f64,
    /// `ρ^p_{k,∞}`.
    pub rho_p_inf: f64,
    /// `l^p_k`.
    pub l_p: f64,
    /// `ρ^q_{k,0}`.
    pub rho_q0: f64,
    /// `ρ^q_{k,∞}`.
    pub rho_q_inf: f64,
    /// `l^q_k`.
    pub l_q: f64,
}

/// An agent's initial state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AgentInit {
    /// `p_i(0)`.
    pub position: [f64; 3],
    /// `q_i(0)`.
    pub orientation: [f64; 3],
    /// `v_i(0) = [ṗ_i(0); ω_i(0)]`.
    pub velocity: [f64; 6],
}

/// How `ρ^v_{i_m,0}` is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rho0 {
    /// The same value for every agent and component; must exceed `|e^v_{i_m}(0)|`.
    Fixed(f64),
    /// `times · |e^v_{i_m}(0)| + plus` (Section 3.6: `2|e^v(0)| + 0.5`), `times ≥ 1`, `plus > 0`.
    Scaled {
        /// The factor.
        times: f64,
        /// The offset.
        plus: f64,
    },
}

/// The velocity performance functions `ρ^v_{i_m}` of Section 3.4.3.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocitySpec {
    /// `ρ^v_{i_m,0}`.
    pub rho0: Rho0,
    /// `ρ^v_{i_m,∞}`.
    pub rho_inf: f64,
    /// `l^v_{i_m}`.
    pub rate: f64,
}

/// A formation problem as stated: graph, edges' parameters, initial states, gains.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The graph; its edges are numbered as `edges`.
    pub graph: Graph,
    /// One per edge of `graph`.
    pub edges: Vec<EdgeSpec>,
    /// One per agent.
    pub initial: Vec<AgentInit>,
    /// The velocity performance functions.
    pub velocity: VelocitySpec,
    /// `γ_i`, one per agent.
    pub gains: Vec<f64>,
    /// `ε` of Assumption 3.1: runs stop when `|θ_i| ≥ π/2 − ε`.
    pub pitch_margin: f64,
}

/// A violated assumption or initial condition. Edges and agents are 1-based.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ValidationError {
    /// The graph is not a tree (Assumption 3.2).
    #[error(transparent)]
    Graph(#[from] GraphError),
    /// `d_col < d_des < d_con` fails (Problem 3.1).
    #[error("edge {{{}, {}}}: need d_col < d_des < d_con, got d_col = {d_col}, d_des = {d_des}, d_con = {d_con}", .edge[0], .edge[1])]
    Bounds {
        /// The edge.
        edge: [usize; 2],
        /// `d_col`.
        d_col: f64,
        /// `d_des`.
        d_des: f64,
        /// `d_con`.
        d_con: f64,
    },
    /// A performance parameter of an edge is out of range.
    #[error("edge {{{}, {}}}: {what}, got {value}", .edge[0], .edge[1])]
    EdgeParameter {
        /// The edge.
        edge: [usize; 2],
        /// The requirement.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// (3.3): the initial distance is not in `(d_col, d_con)`.
    #[error("edge {{{}, {}}}: initial distance {distance:.6} is not in (d_col, d_con) = ({d_col}, {d_con}) (3.3)", .edge[0], .edge[1])]
    InitialDistance {
        /// The edge.
        edge: [usize; 2],
        /// `‖p_ℓ(0) − p_m(0)‖`.
        distance: f64,
        /// `d_col`.
        d_col: f64,
        /// `d_con`.
        d_con: f64,
    },
    /// (3.13a): `e^p(0)` is not in `(−C_col ρ^p(0), C_con ρ^p(0)) = (−C_col, C_con)`.
    #[error("edge {{{}, {}}}: initial distance error e^p(0) = {error:.6} is not in (-C_col, C_con) = ({}, {c_con}) (3.13a)", .edge[0], .edge[1], -.c_col)]
    InitialDistanceEnvelope {
        /// The edge.
        edge: [usize; 2],
        /// `e^p(0)`.
        error: f64,
        /// `C_col`.
        c_col: f64,
        /// `C_con`.
        c_con: f64,
    },
    /// (3.13b): `ρ^q_0 ≤ |e^q_n(0)|`.
    #[error("edge {{{}, {}}}: orientation error component {component} is e^q(0) = {error:.6}, not strictly inside ±rho_q0 = ±{rho_q0:.6} (3.13b)", .edge[0], .edge[1])]
    InitialOrientation {
        /// The edge.
        edge: [usize; 2],
        /// `n = 1, 2, 3` (roll, pitch, yaw).
        component: usize,
        /// `e^q_{k_n}(0)`.
        error: f64,
        /// `ρ^q_{k,0}`.
        rho_q0: f64,
    },
    /// Assumption 3.1 fails at `t = 0`.
    #[error("{0}")]
    InitialPitch(PitchSingular),
    /// The desired pitch differences along the tree cannot all hold with
    /// `|θ_i| < π/2 − ε` (Assumption 3.1): the formation is infeasible.
    #[error("the formation needs θ_{high} − θ_{low} = {spread:.6} rad (the sum of the pitch components of q_des along the tree path from agent {low} to agent {high}), but Assumption 3.1 allows less than π − 2ε = {limit:.6}")]
    PitchInfeasible {
        /// The agent with the smallest desired pitch.
        low: usize,
        /// The agent with the largest desired pitch.
        high: usize,
        /// Their difference.
        spread: f64,
        /// `π − 2ε`.
        limit: f64,
    },
    /// A per-agent parameter is out of range.
    #[error("agent {agent}: {what}, got {value}")]
    AgentParameter {
        /// The agent.
        agent: usize,
        /// The requirement.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A parameter of the velocity performance functions is out of range.
    #[error("velocity performance functions: {what}, got {value}")]
    VelocityParameter {
        /// The requirement.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// `ρ^v_{i_m,0} ≤ |e^v_{i_m}(0)|`.
    #[error("agent {agent}: velocity error component {component} is e^v(0) = {error:.6}, not strictly inside ±rho_v0 = ±{rho_v0} (Remark 3.3)")]
    InitialVelocity {
        /// The agent.
        agent: usize,
        /// `m = 1..6` (`ṗ_x, ṗ_y, ṗ_z, ω_x, ω_y, ω_z`).
        component: usize,
        /// `e^v_{i_m}(0)`.
        error: f64,
        /// `ρ^v_{i_m,0}`.
        rho_v0: f64,
    },
}

/// The validated controller: per-edge and per-agent laws and the neighbour lists.
#[derive(Clone, Debug, PartialEq)]
pub struct Formation {
    graph: Graph,
    edges: Vec<EdgeLaw>,
    neighbours: Vec<Vec<Incident>>,
    agents: Vec<AgentLaw>,
}

impl Problem {
    /// Checks every condition of Section 3.3 and (3.13) and builds the controller.
    ///
    /// # Panics
    /// When `edges`, `initial` or `gains` do not match the graph's sizes.
    pub fn validate(&self) -> Result<Formation, Vec<ValidationError>> {
        let n = self.graph.agents();
        assert_eq!(
            self.edges.len(),
            self.graph.edges().len(),
            "one EdgeSpec per edge"
        );
        assert_eq!(self.initial.len(), n, "one initial state per agent");
        assert_eq!(self.gains.len(), n, "one gain per agent");
        let mut errors = Vec::new();
        match self.graph.check_tree() {
            Ok(()) => self.check_pitch_spread(&mut errors),
            Err(e) => errors.push(e.into()),
        }
        for (k, spec) in self.edges.iter().enumerate() {
            self.check_edge(k, spec, &mut errors);
        }
        for (i, init) in self.initial.iter().enumerate() {
            if let Err(e) = check_pitch(i + 1, 0.0, init.orientation[1], self.pitch_margin) {
                errors.push(ValidationError::InitialPitch(e));
            }
            if !(self.gains[i] > 0.0 && self.gains[i].is_finite()) {
                errors.push(agent_parameter(i, "gamma must be positive", self.gains[i]));
            }
        }
        self.check_velocity_spec(&mut errors);
        if !errors.is_empty() {
            return Err(errors);
        }
        let formation = self.build();
        match self.velocity_errors(&formation) {
            Ok(agents) => Ok(Formation {
                agents,
                ..formation
            }),
            Err(e) => Err(e),
        }
    }

    fn check_edge(&self, k: usize, s: &EdgeSpec, errors: &mut Vec<ValidationError>) {
        let [a, b] = self.graph.edges()[k];
        let edge = [a + 1, b + 1];
        if !(s.d_col < s.d_des && s.d_des < s.d_con) {
            errors.push(ValidationError::Bounds {
                edge,
                d_col: s.d_col,
                d_des: s.d_des,
                d_con: s.d_con,
            });
        }
        let mut need = |ok: bool, what, value| {
            if !ok {
                errors.push(ValidationError::EdgeParameter { edge, what, value });
            }
        };
        need(s.c_col > 0.0, "C_col must be positive", s.c_col);
        need(s.c_con > 0.0, "C_con must be positive", s.c_con);
        need(
            s.rho_p_inf > 0.0 && s.rho_p_inf < s.c_col.max(s.c_con),
            "rho_p_inf must be in (0, max(C_col, C_con))",
            s.rho_p_inf,
        );
        need(s.l_p > 0.0, "l_p must be positive", s.l_p);
        need(
            s.rho_q_inf > 0.0 && s.rho_q_inf < s.rho_q0,
            "rho_q_inf must be in (0, rho_q0)",
            s.rho_q_inf,
        );
        need(s.l_q > 0.0, "l_q must be positive", s.l_q);
        let (pa, pb) = (self.initial[a].position, self.initial[b].position);
        let d = distance(pa, pb);
        if !(s.d_col < d && d < s.d_con) {
            errors.push(ValidationError::InitialDistance {
                edge,
                distance: d,
                d_col: s.d_col,
                d_con: s.d_con,
            });
        }
        let e_p = distance_error(std::array::from_fn(|c| pa[c] - pb[c]), s.d_des);
        if !(-s.c_col < e_p && e_p < s.c_con) {
            errors.push(ValidationError::InitialDistanceEnvelope {
                edge,
                error: e_p,
                c_col: s.c_col,
                c_con: s.c_con,
            });
        }
        let (qa, qb) = (self.initial[a].orientation, self.initial[b].orientation);
        let e_q = orientation_error(std::array::from_fn(|c| qb[c] - qa[c]), s.q_des);
        for (c, &e) in e_q.iter().enumerate() {
            if e.abs() >= s.rho_q0 || e.is_nan() {
                errors.push(ValidationError::InitialOrientation {
                    edge,
                    component: c + 1,
                    error: e,
                    rho_q0: s.rho_q0,
                });
            }
        }
    }

    /// On a tree the formation fixes every `θ_i − θ_1`; their range must fit
    /// inside `(−π/2 + ε, π/2 − ε)`.
    fn check_pitch_spread(&self, errors: &mut Vec<ValidationError>) {
        let n = self.graph.agents();
        let neighbours = self.graph.neighbours();
        let mut offset = vec![f64::NAN; n];
        offset[0] = 0.0;
        let mut stack = vec![0];
        while let Some(i) = stack.pop() {
            for inc in &neighbours[i] {
                if offset[inc.other].is_nan() {
                    let theta = self.edges[inc.edge].q_des[1];
                    offset[inc.other] = offset[i] + if inc.tail { theta } else { -theta };
                    stack.push(inc.other);
                }
            }
        }
        let by = |a: &(usize, &f64), b: &(usize, &f64)| a.1.total_cmp(b.1);
        let (Some((low, lo)), Some((high, hi))) = (
            offset.iter().enumerate().min_by(by),
            offset.iter().enumerate().max_by(by),
        ) else {
            return;
        };
        let limit = std::f64::consts::PI - 2.0 * self.pitch_margin;
        if hi - lo >= limit {
            errors.push(ValidationError::PitchInfeasible {
                low: low + 1,
                high: high + 1,
                spread: hi - lo,
                limit,
            });
        }
    }

    fn check_velocity_spec(&self, errors: &mut Vec<ValidationError>) {
        let v = &self.velocity;
        let floor = match v.rho0 {
            Rho0::Fixed(r) => r,
            Rho0::Scaled { times, plus } => {
                if !(times.is_finite() && times >= 1.0) {
                    errors.push(velocity_parameter(
                        "rho_v0 factor must be at least 1",
                        times,
                    ));
                }
                plus
            }
        };
        if !(v.rho_inf > 0.0 && v.rho_inf < floor) {
            errors.push(velocity_parameter(
                "rho_v_inf must be in (0, rho_v0)",
                v.rho_inf,
            ));
        }
        if !(v.rate.is_finite() && v.rate > 0.0) {
            errors.push(velocity_parameter("l_v must be positive", v.rate));
        }
    }

    fn build(&self) -> Formation {
        let edges = self
            .edges
            .iter()
            .map(|s| EdgeLaw {
                d_des: s.d_des,
                q_des: s.q_des,
                c_col: s.c_col,
                c_con: s.c_con,
                rho_p: ExpDecay::distance(s.c_col, s.c_con, s.rho_p_inf, s.l_p),
                rho_q: ExpDecay {
                    rho0: s.rho_q0,
                    rho_inf: s.rho_q_inf,
                    rate: s.l_q,
                },
            })
            .collect();
        Formation {
            graph: self.graph.clone(),
            edges,
            neighbours: self.graph.neighbours(),
            agents: Vec::new(),
        }
    }

    /// `ρ^v_{i_m,0}` from `e^v(0)`, checked to lie strictly above it.
    fn velocity_errors(&self, f: &Formation) -> Result<Vec<AgentLaw>, Vec<ValidationError>> {
        let state = self.initial_state();
        let mut errors = Vec::new();
        let mut agents = Vec::new();
        for (i, init) in self.initial.iter().enumerate() {
            let reference = f.reference(i, 0.0, &state);
            let rho_v = std::array::from_fn(|m| {
                let e = init.velocity[m] - reference[m];
                let rho0 = match self.velocity.rho0 {
                    Rho0::Fixed(r) => r,
                    Rho0::Scaled { times, plus } => times * e.abs() + plus,
                };
                if !(e.is_finite() && e.abs() < rho0) {
                    errors.push(ValidationError::InitialVelocity {
                        agent: i + 1,
                        component: m + 1,
                        error: e,
                        rho_v0: rho0,
                    });
                }
                ExpDecay {
                    rho0,
                    rho_inf: self.velocity.rho_inf,
                    rate: self.velocity.rate,
                }
            });
            agents.push(AgentLaw {
                gamma: self.gains[i],
                rho_v,
            });
        }
        if errors.is_empty() {
            Ok(agents)
        } else {
            Err(errors)
        }
    }

    /// The stacked initial state `[p_i, q_i, ṗ_i, ω_i]_i`.
    pub fn initial_state(&self) -> Vec<f64> {
        let mut x = Vec::with_capacity(STATE_LEN * self.initial.len());
        for a in &self.initial {
            x.extend_from_slice(&a.position);
            x.extend_from_slice(&a.orientation);
            x.extend_from_slice(&a.velocity);
        }
        x
    }
}

fn agent_parameter(i: usize, what: &'static str, value: f64) -> ValidationError {
    ValidationError::AgentParameter {
        agent: i + 1,
        what,
        value,
    }
}

fn velocity_parameter(what: &'static str, value: f64) -> ValidationError {
    ValidationError::VelocityParameter { what, value }
}

impl Formation {
    /// The graph.
    pub fn graph(&self) -> &Graph {
        &self.graph
    }

    /// The per-edge laws, in the edge numbering.
    pub fn edges(&self) -> &[EdgeLaw] {
        &self.edges
    }

    /// The per-agent laws.
    pub fn agents(&self) -> &[AgentLaw] {
        &self.agents
    }

    /// Agent `i`'s initial neighbours `N_i(0)` with the joining edges.
    pub(super) fn neighbours_of(&self, i: usize) -> &[Incident] {
        &self.neighbours[i]
    }

    /// Agent `i`'s sensing at `state`: its neighbours' relative positions and orientations.
    fn sensed<'a>(
        &'a self,
        i: usize,
        state: &'a [f64],
    ) -> impl Iterator<Item = Neighbour<'a>> + 'a {
        let own = &state[STATE_LEN * i..STATE_LEN * i + 6];
        self.neighbours[i].iter().map(move |inc| {
            let other = &state[STATE_LEN * inc.other..STATE_LEN * inc.other + 6];
            Neighbour {
                edge: &self.edges[inc.edge],
                tail: inc.tail,
                relative_position: std::array::from_fn(|c| own[c] - other[c]),
                relative_orientation: std::array::from_fn(|c| other[3 + c] - own[3 + c]),
            }
        })
    }

    /// `v_{i,des}(t)` of (3.17) at the stacked `state`.
    pub fn reference(&self, i: usize, t: f64, state: &[f64]) -> [f64; 6] {
        let q = [
            state[STATE_LEN * i + 3],
            state[STATE_LEN * i + 4],
            state[STATE_LEN * i + 5],
        ];
        reference_velocity(t, q, self.sensed(i, state))
    }

    /// Agent `i`'s input `u_i` (3.22) at the stacked `state`, from its own
    /// measurements and what it senses of its neighbours.
    pub fn input(&self, i: usize, t: f64, state: &[f64]) -> AgentOutput {
        let own = &state[STATE_LEN * i..STATE_LEN * (i + 1)];
        let velocity = std::array::from_fn(|m| own[6 + m]);
        control_input(&self.agents[i], t, velocity, self.reference(i, t, state))
    }
}
