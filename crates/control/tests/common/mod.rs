//! Fixtures shared by the integration tests and the benchmark.
#![allow(dead_code)]

use std::f64::consts::PI;

use control::formation::generate::{random_team, TeamShape};
use control::formation::performance::{c_col, c_con};
use control::formation::{
    simulate, verify, AgentInit, EdgeSpec, Formation, Graph, Integrator, Problem, Rho0, Trace,
    VelocitySpec, Verification,
};
use dynamics::rigid_body::{BodyRanges, STANDARD_GRAVITY};
use dynamics::{Dopri5, RigidBody, Rosenbrock, SplitMix64};

/// The edge parameters of Section 3.6 (`ρ^q_∞ = 0.1`: the thesis gives none).
pub fn thesis_edge(q_des: [f64; 3]) -> EdgeSpec {
    EdgeSpec {
        d_des: 2.5,
        q_des,
        d_col: 1.0,
        d_con: 4.0,
        c_col: c_col(2.5, 1.0),
        c_con: c_con(2.5, 4.0),
        rho_p_inf: 0.1,
        l_p: 1.0,
        rho_q0: PI / 2.0,
        rho_q_inf: 0.1,
        l_q: 1.0,
    }
}

/// Section 3.6: four agents, `E = {{1,2},{2,3},{2,4}}`.
pub fn thesis_problem() -> Problem {
    let positions = [
        [0.0, 0.0, 0.0],
        [2.0, 2.0, 2.0],
        [2.0, 4.0, 4.0],
        [2.0, 3.0, 2.5],
    ];
    let graph = Graph::new(4, vec![[0, 1], [1, 2], [1, 3]]).unwrap_or_else(|e| panic!("{e}"));
    Problem {
        graph,
        edges: vec![thesis_edge([PI / 4.0, 0.0, PI / 3.0]); 3],
        initial: positions
            .iter()
            .map(|&position| AgentInit {
                position,
                orientation: [0.0; 3],
                velocity: [0.0; 6],
            })
            .collect(),
        velocity: thesis_velocity(),
        gains: vec![5.0; 4],
        pitch_margin: 0.01,
    }
}

/// `ρ^v_0 = 2|e^v(0)| + 0.5`, `l^v = 1`, `ρ^v_∞ = 0.1`.
pub fn thesis_velocity() -> VelocitySpec {
    VelocitySpec {
        rho0: Rho0::Scaled {
            times: 2.0,
            plus: 0.5,
        },
        rho_inf: 0.1,
        rate: 1.0,
    }
}

/// Plant parameters in `[0.1, 1]` (disturbances in `[0, 1]`).
pub const RANGES: BodyRanges = BodyRanges {
    mass: (0.1, 1.0),
    inertia: (0.1, 1.0),
    amplitude: (0.0, 1.0),
    frequency: (0.0, 1.0),
    a1: (0.0, 1.0),
    a2: (0.0, 1.0),
};

/// `n` random bodies from `seed`.
pub fn bodies(n: usize, seed: u64) -> Vec<RigidBody> {
    let mut rng = SplitMix64::new(seed);
    (0..n)
        .map(|_| {
            RANGES
                .sample(&mut rng, STANDARD_GRAVITY)
                .unwrap_or_else(|e| panic!("{e}"))
        })
        .collect()
}

/// A random feasible team of `n` agents on a random tree: `q_des` roll and
/// yaw drawn in ±0.5, pitch in ±`pitch` (pitch differences add up along the
/// tree, and Assumption 3.1 bounds their range by π: Remark 3.6).
pub fn random_problem(n: usize, seed: u64, pitch: f64) -> Problem {
    let mut rng = SplitMix64::new(seed);
    let shape = TeamShape {
        agents: n,
        d_col: 1.0,
        d_con: 4.0,
        sensing: 4.0,
        gap: 0.1,
        q_max: 0.3,
    };
    let team = random_team(&shape, &mut rng).unwrap_or_else(|| panic!("no team for {n} agents"));
    let q_des = [0.5, pitch, 0.5].map(|r| rng.uniform(-r, r));
    let graph = Graph::new(n, team.edges.clone()).unwrap_or_else(|e| panic!("{e}"));
    Problem {
        graph,
        edges: vec![thesis_edge(q_des); n - 1],
        initial: team.at_rest(),
        velocity: thesis_velocity(),
        gains: vec![5.0; n],
        pitch_margin: 0.01,
    }
}

/// The integrator of the tests and the bench: Dormand–Prince 5(4) at
/// rtol = 1e-6, atol = 1e-8.
pub fn solver() -> Dopri5 {
    Dopri5 {
        rtol: 1e-6,
        atol: 1e-8,
        ..Dopri5::default()
    }
}

/// The linearly implicit integrator at the same tolerances, on `threads` threads.
pub fn stiff_solver(threads: usize) -> Integrator {
    Integrator::LinearlyImplicit {
        solver: Rosenbrock {
            rtol: 1e-6,
            atol: 1e-8,
            ..Rosenbrock::default()
        },
        threads,
    }
}

/// Output times `0, 1/rate, 2/rate, …, duration`.
pub fn outputs(duration: f64, rate: f64) -> Vec<f64> {
    (0..=(duration * rate).round() as usize)
        .map(|k| k as f64 / rate)
        .collect()
}

/// Simulates `problem`, validated as `formation`, with `solver`, sampled at `outputs`.
pub fn run(
    problem: &Problem,
    formation: &Formation,
    bodies: &[RigidBody],
    solver: impl Into<Integrator>,
    outputs: &[f64],
) -> Result<Trace, String> {
    let x0 = problem.initial_state();
    simulate(formation, bodies, &x0, solver, outputs, 0.01).map_err(|e| e.to_string())
}

/// Theorem 3.1's claims checked on `trace` by the independent verifier.
pub fn check(problem: &Problem, formation: &Formation, trace: &Trace) -> Verification {
    let rho_v: Vec<_> = formation.agents().iter().map(|a| a.rho_v).collect();
    verify(problem.graph.edges(), &problem.edges, &rho_v, trace, 1e6)
}
