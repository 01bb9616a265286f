//! The closed loop: each agent senses its neighbours, computes its own input
//! by the per-agent law, and the rigid bodies (3.1) move. The plant is
//! unknown to the controller: [`Formation`] never sees a [`RigidBody`].
//!
//! Two integrators: the explicit Dormand–Prince 5(4) ([`Dopri5`]) and the
//! linearly implicit Rosenbrock–W method ([`Rosenbrock`]) with the
//! tree-structured Jacobian of `formation::jacobian`, which the stiff closed
//! loop needs for large teams (see `docs/benchmarks.md`).

use std::fmt;

use dynamics::rigid_body::{check_pitch, PitchSingular, STATE_LEN};
use dynamics::{Dopri5, IntegrationError, Linearised, RigidBody, Rosenbrock, Stats, System};

use super::jacobian::TreeJacobian;
use super::parallel::for_agents;
use super::spec::Formation;

/// Which integrator [`simulate`] runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrator {
    /// Explicit Dormand–Prince 5(4): cheap steps, but the stiff loop keeps
    /// them near `1e-4 s`.
    Explicit(Dopri5),
    /// Linearly implicit ROS34PW2 with the tree-structured Jacobian; the
    /// right-hand side and the Jacobian's blocks are evaluated on up to
    /// `threads` threads (at least 200 agents each).
    LinearlyImplicit {
        /// The integrator's settings.
        solver: Rosenbrock,
        /// Threads for the per-agent evaluations (at least 1).
        threads: usize,
    },
}

impl From<Dopri5> for Integrator {
    fn from(solver: Dopri5) -> Integrator {
        Integrator::Explicit(solver)
    }
}

/// Controller and plant as one ODE on the stacked state `[p_i, q_i, ṗ_i, ω_i]_i`.
pub(super) struct ClosedLoop<'a> {
    pub(super) formation: &'a Formation,
    bodies: &'a [RigidBody],
    pitch_margin: f64,
}

impl<'a> ClosedLoop<'a> {
    /// The loop of `formation` on `bodies`, stopping at `|θ_i| ≥ π/2 − pitch_margin`.
    pub(super) fn new(
        formation: &'a Formation,
        bodies: &'a [RigidBody],
        pitch_margin: f64,
    ) -> ClosedLoop<'a> {
        ClosedLoop {
            formation,
            bodies,
            pitch_margin,
        }
    }

    /// Agent `i`'s part of `f(t, x)`: its law (3.22) and its plant (3.1).
    pub(super) fn agent_rhs(&self, i: usize, t: f64, x: &[f64], dx: &mut [f64]) {
        let u = self.formation.input(i, t, x).input;
        self.bodies[i].derivative(t, &x[STATE_LEN * i..STATE_LEN * (i + 1)], &u, dx);
    }
}

impl System for ClosedLoop<'_> {
    type Error = PitchSingular;

    fn dim(&self) -> usize {
        STATE_LEN * self.bodies.len()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        for (i, d) in dx.chunks_exact_mut(STATE_LEN).enumerate() {
            self.agent_rhs(i, t, x, d);
        }
    }

    /// Assumption 3.1 on every accepted step.
    fn admissible(&self, t: f64, x: &[f64]) -> Result<(), PitchSingular> {
        (0..self.bodies.len())
            .try_for_each(|i| check_pitch(i + 1, t, x[STATE_LEN * i + 4], self.pitch_margin))
    }
}

/// The closed loop with its Jacobian, for [`Rosenbrock`]; its right-hand
/// side is evaluated on `threads` threads.
struct Linearisable<'a> {
    closed: ClosedLoop<'a>,
    jacobian: TreeJacobian,
    threads: usize,
}

impl System for Linearisable<'_> {
    type Error = PitchSingular;

    fn dim(&self) -> usize {
        self.closed.dim()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let closed = &self.closed;
        let n = closed.bodies.len();
        for_agents(
            n,
            self.threads,
            dx,
            |i| STATE_LEN * i,
            |agents, part| {
                for (i, d) in agents.zip(part.chunks_exact_mut(STATE_LEN)) {
                    closed.agent_rhs(i, t, x, d);
                }
            },
        );
    }

    fn admissible(&self, t: f64, x: &[f64]) -> Result<(), PitchSingular> {
        self.closed.admissible(t, x)
    }
}

impl Linearised for Linearisable<'_> {
    fn linearise(&mut self, t: f64, x: &[f64]) {
        self.jacobian.evaluate(&self.closed, t, x);
    }

    fn factor(&mut self, shift: f64) -> bool {
        self.jacobian.factor(shift)
    }

    fn solve(&mut self, b: &mut [f64]) {
        self.jacobian.solve(b);
    }
}

/// The sampled run: states, inputs and velocity errors at each output time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// Output times.
    pub times: Vec<f64>,
    /// The stacked state at each time.
    pub states: Vec<Vec<f64>>,
    /// `u_i` at each time, per agent.
    pub inputs: Vec<Vec<[f64; 6]>>,
    /// `e^v_i` at each time, per agent.
    pub velocity_errors: Vec<Vec<[f64; 6]>>,
    /// Integrator statistics.
    pub stats: Stats,
}

/// A run that stopped early, with what was recorded until then.
#[derive(Debug)]
pub struct SimulationError {
    /// Why it stopped.
    pub error: IntegrationError<PitchSingular>,
    /// The samples before the stop.
    pub trace: Trace,
}

impl fmt::Display for SimulationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "simulation stopped: {}", self.error)
    }
}

impl std::error::Error for SimulationError {}

/// Simulates `formation` on `bodies` from `initial` and records every output time.
///
/// Cost: each right-hand side evaluates `N` per-agent laws, `O(N + M)` in
/// all; with [`Integrator::LinearlyImplicit`] each Jacobian costs about
/// `12 + 6·deg` agent evaluations per agent and each factorisation and
/// solve is `O(N)`.
///
/// # Panics
/// When `bodies` or `initial` do not match the formation's agents.
///
/// # Example
/// Two bodies 3 m apart settle at 2.5 m, inside their envelopes.
/// ```
/// use control::formation::{simulate, verify, AgentInit, EdgeSpec, Graph, Problem, Rho0, VelocitySpec};
/// use dynamics::{Disturbance, Dopri5, RigidBody};
///
/// let edge = EdgeSpec {
///     d_des: 2.5, q_des: [0.0, 0.0, 0.3], d_col: 1.0, d_con: 4.0, c_col: 5.25, c_con: 9.75,
///     rho_p_inf: 0.1, l_p: 1.0, rho_q0: 1.0, rho_q_inf: 0.1, l_q: 1.0,
/// };
/// let at = |x: f64| AgentInit { position: [x, 0.0, 0.0], orientation: [0.0; 3], velocity: [0.0; 6] };
/// let problem = Problem {
///     graph: Graph::new(2, vec![[0, 1]]).unwrap(),
///     edges: vec![edge],
///     initial: vec![at(0.0), at(3.0)],
///     velocity: VelocitySpec { rho0: Rho0::Scaled { times: 2.0, plus: 0.5 }, rho_inf: 0.1, rate: 1.0 },
///     gains: vec![5.0; 2],
///     pitch_margin: 0.01,
/// };
/// let formation = problem.validate().unwrap();
/// let body = RigidBody::new(1.0, [0.5; 3], 9.81, Disturbance::NONE).unwrap();
/// let outputs: Vec<f64> = (0..=20).map(|k| k as f64 * 0.25).collect();
/// let trace = simulate(&formation, &[body; 2], &problem.initial_state(), Dopri5::default(), &outputs, 0.01).unwrap();
/// let rho_v: Vec<_> = formation.agents().iter().map(|a| a.rho_v).collect();
/// let check = verify(problem.graph.edges(), &problem.edges, &rho_v, &trace, 1e6);
/// assert_eq!(check.envelope_violations(), 0);
/// assert!((check.edges[0].final_distance - 2.5).abs() < 0.05);
/// ```
pub fn simulate(
    formation: &Formation,
    bodies: &[RigidBody],
    initial: &[f64],
    solver: impl Into<Integrator>,
    outputs: &[f64],
    pitch_margin: f64,
) -> Result<Trace, Box<SimulationError>> {
    assert_eq!(
        bodies.len(),
        formation.graph().agents(),
        "one body per agent"
    );
    let mut closed = ClosedLoop::new(formation, bodies, pitch_margin);
    let mut trace = Trace::default();
    progress::expect(Some(outputs.len() as u64), "samples");
    let observe = |t: f64, x: &[f64]| {
        progress::advance(1);
        let out: Vec<_> = (0..bodies.len())
            .map(|i| formation.input(i, t, x))
            .collect();
        trace.times.push(t);
        trace.states.push(x.to_vec());
        trace.inputs.push(out.iter().map(|o| o.input).collect());
        trace
            .velocity_errors
            .push(out.iter().map(|o| o.velocity_error).collect());
    };
    let t0 = outputs.first().copied().unwrap_or(0.0);
    let result = match solver.into() {
        Integrator::Explicit(dopri) => dopri.integrate(&mut closed, t0, initial, outputs, observe),
        Integrator::LinearlyImplicit { solver, threads } => {
            let jacobian = TreeJacobian::new(&closed, threads);
            let mut system = Linearisable {
                closed,
                jacobian,
                threads,
            };
            solver.integrate(&mut system, t0, initial, outputs, observe)
        }
    };
    match result {
        Ok(stats) => {
            trace.stats = stats;
            Ok(trace)
        }
        Err(error) => Err(Box::new(SimulationError { error, trace })),
    }
}
