//! The closed loop: each agent senses its neighbours, computes its own input
//! by the per-agent law, and the rigid bodies (3.1) move. The plant is
//! unknown to the controller: [`Formation`] never sees a [`RigidBody`].

use std::fmt;

use dynamics::rigid_body::{check_pitch, PitchSingular, STATE_LEN};
use dynamics::{Dopri5, IntegrationError, RigidBody, Stats, System};

use super::spec::Formation;

/// Controller and plant as one ODE on the stacked state `[p_i, q_i, ṗ_i, ω_i]_i`.
struct ClosedLoop<'a> {
    formation: &'a Formation,
    bodies: &'a [RigidBody],
    pitch_margin: f64,
}

impl System for ClosedLoop<'_> {
    type Error = PitchSingular;

    fn dim(&self) -> usize {
        STATE_LEN * self.bodies.len()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        for (i, body) in self.bodies.iter().enumerate() {
            let u = self.formation.input(i, t, x).input;
            let range = STATE_LEN * i..STATE_LEN * (i + 1);
            body.derivative(t, &x[range.clone()], &u, &mut dx[range]);
        }
    }

    /// Assumption 3.1 on every accepted step.
    fn admissible(&self, t: f64, x: &[f64]) -> Result<(), PitchSingular> {
        (0..self.bodies.len())
            .try_for_each(|i| check_pitch(i + 1, t, x[STATE_LEN * i + 4], self.pitch_margin))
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
/// Cost: each right-hand side evaluates `N` per-agent laws, `O(N + M)` in all.
///
/// # Panics
/// When `bodies` or `initial` do not match the formation's agents.
pub fn simulate(
    formation: &Formation,
    bodies: &[RigidBody],
    initial: &[f64],
    solver: &Dopri5,
    outputs: &[f64],
    pitch_margin: f64,
) -> Result<Trace, Box<SimulationError>> {
    assert_eq!(
        bodies.len(),
        formation.graph().agents(),
        "one body per agent"
    );
    let mut system = ClosedLoop {
        formation,
        bodies,
        pitch_margin,
    };
    let mut trace = Trace::default();
    let result = solver.integrate(
        &mut system,
        outputs.first().copied().unwrap_or(0.0),
        initial,
        outputs,
        |t, x| {
            let out: Vec<_> = (0..bodies.len())
                .map(|i| formation.input(i, t, x))
                .collect();
            trace.times.push(t);
            trace.states.push(x.to_vec());
            trace.inputs.push(out.iter().map(|o| o.input).collect());
            trace
                .velocity_errors
                .push(out.iter().map(|o| o.velocity_error).collect());
        },
    );
    match result {
        Ok(stats) => {
            trace.stats = stats;
            Ok(trace)
        }
        Err(error) => Err(Box::new(SimulationError { error, trace })),
    }
}
