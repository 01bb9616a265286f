//! Models and DFHOCPs shared by the NMPC tests and the `nmpc` bench: the
//! Section 4.4 agent (problem (i)) and a 4-state planar vehicle with cubic
//! drag among three moving neighbours (problem (ii)).
#![allow(dead_code, clippy::needless_range_loop)]

use control::nmpc::terminal::{terminal_ingredients, TerminalDesign};
use control::nmpc::*;
use dynamics::{Model, Scalar};
use nalgebra::DMatrix;

/// The nominal dynamics of Section 4.4:
/// `ẋ1 = (0.1 − 0.1 e^{−x2})/(1 + e^{−x2}) + 0.25 x1² + 2 u1`,
/// `ẋ2 = 0.25 x1² + u2 + 0.1 u2³`.
pub struct Agent44;

impl Model for Agent44 {
    fn state_dim(&self) -> usize {
        2
    }
    fn input_dim(&self) -> usize {
        2
    }
    fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        let e = (-x[1]).exp();
        dx[0] = (-e * 0.1 + 0.1) / (e + 1.0) + x[0] * x[0] * 0.25 + u[0] * 2.0;
        dx[1] = x[0] * x[0] * 0.25 + u[1] + u[1] * u[1] * u[1] * 0.1;
    }
}

/// A planar vehicle `ṗ = v`, `v̇ = u − c ‖v‖² v` (4 states, 2 inputs).
pub struct DragVehicle {
    /// Drag coefficient `c`.
    pub drag: f64,
}

impl Model for DragVehicle {
    fn state_dim(&self) -> usize {
        4
    }
    fn input_dim(&self) -> usize {
        2
    }
    fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        let speed2 = x[2] * x[2] + x[3] * x[3];
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = u[0] - speed2 * x[2] * self.drag;
        dx[3] = u[1] - speed2 * x[3] * self.drag;
    }
}

/// `ẋ = A x + B u` with row-major `A` (`n × n`) and `B` (`n × m`).
pub struct Linear {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
}

impl Model for Linear {
    fn state_dim(&self) -> usize {
        self.a.nrows()
    }
    fn input_dim(&self) -> usize {
        self.b.ncols()
    }
    fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        for i in 0..self.a.nrows() {
            let mut s = S::from(0.0);
            for j in 0..self.a.ncols() {
                s += x[j] * self.a[(i, j)];
            }
            for j in 0..self.b.ncols() {
                s += u[j] * self.b[(i, j)];
            }
            dx[i] = s;
        }
    }
}

/// Section 4.4 data.
pub const H: f64 = 0.1;
pub const X0: [[f64; 2]; 3] = [[-3.0, 2.9], [-2.5, -0.2], [-2.9, -4.0]];
pub const TARGETS: [[f64; 2]; 3] = [[0.1206, 1.1155], [2.0, 0.0], [0.9, -2.8]];
/// Tightened input bound of `Ū_i` (Section 4.4).
pub const INPUT_BOUND: f64 = 1.075;
/// Tube radius of Section 4.4.
pub const TUBE: f64 = 0.3;
/// Sensing radius `d_i` of Section 4.4.
pub const SENSING: f64 = 5.0;
/// Horizon of problem (i): the thesis does not state `T`. Theorem 4.1 needs
/// the DFHOCP feasible at t = 0; for agent 1 it is infeasible at N = 10, not
/// solved within the budget at N = 12 and solved for every N from 14 on
/// (docs/nmpc.md); N = 25 (T = 2.5 s) leaves a margin.
pub const AGENT_STEPS: usize = 25;

/// Agent 2's predicted positions (the neighbour of agent 1) at `t0 + k h`:
/// the straight line from its initial position to its target in 5 s.
pub fn agent2_prediction(t0: f64, steps: usize, out: &mut Vec<f64>) {
    out.clear();
    for k in 0..=steps {
        let s = ((t0 + k as f64 * H) / 5.0).min(1.0);
        for i in 0..2 {
            out.push(X0[1][i] + s * (TARGETS[1][i] - X0[1][i]));
        }
    }
}

/// Problem (i): agent 1 of Section 4.4 — `Ē_1` in state coordinates
/// (`[−4.7, 4.7]²`), `Ū`, stage weights `h·0.5 I`, `h·0.5 I` (rectangle
/// rule on (4.17a) with the thesis's `Q = R = 0.5 I`), the stage input
/// centred on the equilibrium input at the target, connectivity to agent 2
/// within `5 − 2·0.3`, and quasi-infinite-horizon terminal ingredients
/// (`κ = 1.5`). The thesis's `P = 0.5 I` admits no terminal set for these
/// weights (docs/nmpc.md), so `P` comes from the Lyapunov equation.
pub fn agent_ocp(steps: usize) -> Dfhocp {
    let model = Agent44;
    let target = TARGETS[0].to_vec();
    let u_d =
        equilibrium_input(&model, &target, &[0.0, 0.0]).expect("agent 1 has an equilibrium input");
    let horizon = Horizon {
        steps,
        step: H,
        substeps: 1,
    };
    let q = DMatrix::identity(2, 2) * (0.5 * H);
    let r = DMatrix::identity(2, 2) * (0.5 * H);
    let input_bounds = Bounds::symmetric(2, INPUT_BOUND);
    let state_bounds = Bounds::symmetric(2, 5.0 - TUBE);
    let design = TerminalDesign {
        horizon,
        q: &q,
        r: &r,
        scaling: 1.5,
        input_bounds: &input_bounds,
        state_bounds: Some(&state_bounds),
    };
    let local = terminal_ingredients(&model, &design, &target, &u_d).expect("terminal ingredients");
    Dfhocp::new(
        2,
        2,
        DfhocpData {
            horizon,
            target,
            input_reference: u_d,
            q,
            r,
            p: local.p,
            input_bounds,
            state_bounds: Some(state_bounds),
            terminal_level: Some(local.level),
            position: vec![0, 1],
        },
    )
    .expect("valid problem (i)")
}

/// The connectivity constraint of agent 1 to agent 2 (tightened by both tubes).
pub fn agent_neighbour(positions: &[f64]) -> Neighbour<'_> {
    Neighbour {
        positions,
        min_distance: None,
        max_distance: Some(SENSING - 2.0 * TUBE),
    }
}

/// Problem (ii): the drag vehicle from `(−4, 0)` at rest to `(4, 0)`,
/// horizon 30, `|u| ≤ 2`, `|v| ≤ 1.5`, positions in `[−6, 6]²`, weights
/// `h·diag(1, 1, 0.1, 0.1)`, `h·0.1 I`, `P` from the Lyapunov equation of
/// the LQR loop at the target, no terminal set (the target is out of reach
/// within 3 s), collision distance 1 to three neighbours.
pub const VEHICLE: DragVehicle = DragVehicle { drag: 0.1 };
pub const VEHICLE_STEPS: usize = 30;
pub const VEHICLE_X0: [f64; 4] = [-4.0, 0.0, 0.0, 0.0];
pub const COLLISION: f64 = 1.0;

pub fn vehicle_ocp(steps: usize) -> Dfhocp {
    let target = vec![4.0, 0.0, 0.0, 0.0];
    let horizon = Horizon {
        steps,
        step: H,
        substeps: 1,
    };
    let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 1.0, 0.1, 0.1])) * H;
    let r = DMatrix::identity(2, 2) * (0.1 * H);
    let input_bounds = Bounds::symmetric(2, 2.0);
    let state_bounds = Bounds::new(vec![-6.0, -6.0, -1.5, -1.5], vec![6.0, 6.0, 1.5, 1.5]);
    let design = TerminalDesign {
        horizon,
        q: &q,
        r: &r,
        scaling: 1.5,
        input_bounds: &input_bounds,
        state_bounds: Some(&state_bounds),
    };
    let local = terminal_ingredients(&VEHICLE, &design, &target, &[0.0, 0.0])
        .expect("terminal ingredients");
    Dfhocp::new(
        4,
        2,
        DfhocpData {
            horizon,
            target,
            input_reference: vec![0.0, 0.0],
            q,
            r,
            p: local.p,
            input_bounds,
            state_bounds: Some(state_bounds),
            terminal_level: None,
            position: vec![0, 1],
        },
    )
    .expect("valid problem (ii)")
}

/// The three neighbours of problem (ii) at absolute time `t`: one crossing
/// the vehicle's path, one coming head-on with an offset, one slow.
pub fn vehicle_neighbour_position(i: usize, t: f64) -> [f64; 2] {
    match i {
        0 => [0.0, -3.0 + t],
        1 => [4.0 - t, 0.3],
        _ => [2.0 + 0.1 * t, -0.6],
    }
}

/// Fills the three neighbour trajectories of problem (ii) from `t0`.
pub fn vehicle_predictions(t0: f64, steps: usize, out: &mut [Vec<f64>; 3]) {
    for (i, traj) in out.iter_mut().enumerate() {
        traj.clear();
        for k in 0..=steps {
            traj.extend_from_slice(&vehicle_neighbour_position(i, t0 + k as f64 * H));
        }
    }
}

/// Collision constraints against the three predictions.
pub fn vehicle_neighbours(out: &[Vec<f64>; 3]) -> [Neighbour<'_>; 3] {
    std::array::from_fn(|i| Neighbour {
        positions: &out[i],
        min_distance: Some(COLLISION),
        max_distance: None,
    })
}

/// One nominal period from `x` under the constant input `u` (RK4, one substep).
pub fn advance<M: Model>(model: &M, t: f64, x: &mut [f64], u: &[f64]) {
    dynamics::rk4_step(model, t, H, x, u);
}

/// Connectivity distance of problem (iii).
pub const CONNECTIVITY: f64 = 1.5;

/// The leader of problem (iii) at absolute time `t`: it starts 1 m beside
/// the vehicle and drives towards the vehicle's target at 0.5 m/s, slower
/// than the vehicle wants to go, so that the connectivity bound is active.
pub fn leader_position(t: f64) -> [f64; 2] {
    [-4.0 + 0.5 * t, 1.0]
}

/// Fills the leader's trajectory of problem (iii) from `t0`.
pub fn leader_prediction(t0: f64, steps: usize, out: &mut Vec<f64>) {
    out.clear();
    for k in 0..=steps {
        out.extend_from_slice(&leader_position(t0 + k as f64 * H));
    }
}

/// The connectivity constraint of problem (iii) to the leader.
pub fn leader_neighbour(positions: &[f64]) -> Neighbour<'_> {
    Neighbour {
        positions,
        min_distance: None,
        max_distance: Some(CONNECTIVITY),
    }
}
