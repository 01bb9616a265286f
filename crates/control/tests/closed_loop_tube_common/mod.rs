//! The Section 4.4 team for the closed-loop tests, and checks of a trace
//! written here, independently of the code that produced it.
#![allow(dead_code)]

use control::decentralized::{neighbour_sets, Agent, DisturbanceFn, Link, Team, Trace};
use control::nmpc::{equilibrium_input, Bounds, Dfhocp, DfhocpData, Horizon};
use control::tube::{
    tighten_pair, BoxSet, Disturbance, FirstOrderProblem, Gain, Region, TubeDesign,
};
use dynamics::models::{Section44Agent, Section44Setup};
use nalgebra::DMatrix;

/// The printed set-up.
pub const S: Section44Setup = Section44Setup::THESIS;

/// How the tube is designed.
#[derive(Clone, Copy, Debug)]
pub enum Constants {
    /// The thesis's `L = 2.5`, `J̲ = 1`, `δ̃ = 0.3`, `k = 3.5` given.
    Thesis,
    /// `L`, `J̲` estimated, `k` chosen for a 0.3 tube (guaranteed up to the estimate).
    Computed,
}

/// The tube design of one Section 4.4 agent.
pub fn design(constants: Constants) -> TubeDesign {
    let mut p = FirstOrderProblem::new(
        &Section44Agent,
        BoxSet::symmetric(2, S.workspace),
        Region::Box(BoxSet::symmetric(2, S.input_bound)),
        Disturbance::Norm(S.disturbance_bound),
        Gain::Given(S.gain),
    );
    match constants {
        Constants::Thesis => {
            p.lipschitz = Some(S.lipschitz);
            p.j_lower = Some(S.j_lower);
        }
        Constants::Computed => p.gain = Gain::ForRadius(S.tube_radius),
    }
    p.design().unwrap_or_else(|e| panic!("{e}"))
}

fn bounds(b: &BoxSet) -> Bounds {
    Bounds::new(b.lo.clone(), b.hi.clone())
}

/// The three agents with targets `targets`, horizon `steps`, disturbances from `w(i)`.
pub fn team(
    constants: Constants,
    targets: [[f64; 2]; 3],
    steps: usize,
    mut w: impl FnMut(usize) -> DisturbanceFn,
) -> (Team<Section44Agent>, TubeDesign) {
    let design = design(constants);
    let Region::Box(input) = &design.tightened_input else {
        panic!("box input set")
    };
    let initial: Vec<Vec<f64>> = S.initial.iter().map(|x| x.to_vec()).collect();
    let sets = neighbour_sets(&initial, &[S.sensing_radius; 3]);
    let pair = tighten_pair(
        S.sensing_radius,
        2.0 * S.body_radius,
        design.radius,
        design.radius,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let agents = (0..3)
        .map(|i| {
            let target = targets[i].to_vec();
            let u_ref = equilibrium_input(&Section44Agent, &target, &[0.0, 0.0])
                .unwrap_or_else(|e| panic!("{e}"));
            let ocp = Dfhocp::new(
                2,
                2,
                DfhocpData {
                    horizon: Horizon {
                        steps,
                        step: S.sampling,
                        substeps: 1,
                    },
                    target,
                    input_reference: u_ref,
                    q: DMatrix::identity(2, 2) * (S.weight * S.sampling),
                    r: DMatrix::identity(2, 2) * (S.weight * S.sampling),
                    p: DMatrix::identity(2, 2) * S.weight,
                    input_bounds: bounds(input),
                    state_bounds: Some(bounds(&design.tightened_state)),
                    terminal_level: None,
                    position: vec![0, 1],
                },
            )
            .unwrap_or_else(|e| panic!("{e}"));
            Agent {
                label: format!("{}", i + 1),
                model: Section44Agent,
                disturbance: w(i),
                ocp,
                feedback: design.feedback.clone(),
                initial: initial[i].clone(),
                links: sets[i]
                    .iter()
                    .map(|&j| Link {
                        neighbour: j,
                        min_distance: None,
                        max_distance: Some(pair.connectivity),
                    })
                    .collect(),
            }
        })
        .collect();
    (Team::new(agents).unwrap_or_else(|e| panic!("{e}")), design)
}

/// The thesis's disturbance `[0.3 cos t, 0.2 cos 2t]`.
pub fn thesis_disturbance() -> DisturbanceFn {
    Box::new(|t, _x, _xb, out| out.copy_from_slice(&Section44Agent::disturbance(t)))
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The largest `‖x − x̄‖` of every agent over the trace.
pub fn max_deviation(trace: &Trace) -> Vec<f64> {
    trace
        .agents
        .iter()
        .map(|a| {
            a.states
                .iter()
                .zip(&a.nominal)
                .map(|(x, xb)| norm(&[x[0] - xb[0], x[1] - xb[1]]))
                .fold(0.0, f64::max)
        })
        .collect()
}

/// Counts the samples where the real trajectory breaks a constraint of
/// Problem 4.1: `x ∈ W`, `u ∈ U`, `‖x_i − x_j‖ < 𝔡` for `j ∈ N_i`.
pub fn real_violations(trace: &Trace) -> usize {
    let initial: Vec<Vec<f64>> = S.initial.iter().map(|x| x.to_vec()).collect();
    let sets = neighbour_sets(&initial, &[S.sensing_radius; 3]);
    let mut count = 0;
    for s in 0..trace.times.len() {
        for (i, a) in trace.agents.iter().enumerate() {
            let x = &a.states[s];
            let u = &a.inputs[s];
            count += usize::from(x.iter().any(|v| v.abs() > S.workspace));
            count += usize::from(u.iter().any(|v| v.abs() > S.input_bound));
            for &j in &sets[i] {
                let y = &trace.agents[j].states[s];
                count += usize::from(norm(&[x[0] - y[0], x[1] - y[1]]) >= S.sensing_radius);
            }
        }
    }
    count
}
