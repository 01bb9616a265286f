//! The decentralized control law of Section 3.4.3, written per agent: agent
//! `i` uses only its own measurements (`q_i`, `v_i`) and, for each initial
//! neighbour `j ∈ N_i(0)`, the relative position `p_i − p_j` and the relative
//! orientation `q_j − q_i` (Section 3.3.1: what agent `i` senses).
//!
//! * (3.17) `v_{i,des} = −J_i⁻¹ [ Σ_j (ρ^p_k)⁻¹ r^p_k ε^p_k p_{i,j} ; Σ_k d_{ik} (ρ^q_k)⁻¹ r^q_k ε^q_k ]`,
//!   `k = k_ij` the edge joining `i` and `j`, `d_{ik}` its incidence sign
//!   (`+1` when `i` is the head). The thesis writes the orientation term
//!   with `ℓ_{k_ij} = i`; with `e^q_k = q_m − q_ℓ − q_des` the gradient of
//!   `e^q_k` with respect to `q_i` is exactly `d_{ik}`, the sign used here and in (3.18).
//! * (3.19) `ξ^v_i = (ρ^v_i)⁻¹ (v_i − v_{i,des})`, (3.21) `ε^v`, `r^v`;
//! * (3.22) `u_i = −γ_i (ρ^v_i)⁻¹ r^v_i ε^v_i`.

use dynamics::rigid_body::{euler_jacobian_inverse, mat_vec};

use super::errors::{distance_error, orientation_error};
use super::performance::ExpDecay;
use super::transform;

/// What the law needs to know about one edge (built once from the problem).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeLaw {
    /// `d_{k,des}`.
    pub d_des: f64,
    /// `q_{k,des}`.
    pub q_des: [f64; 3],
    /// `C_{k,col}`.
    pub c_col: f64,
    /// `C_{k,con}`.
    pub c_con: f64,
    /// `ρ^p_k`.
    pub rho_p: ExpDecay,
    /// `ρ^q_k`.
    pub rho_q: ExpDecay,
}

/// What agent `i` senses about one neighbour `j`.
#[derive(Clone, Copy, Debug)]
pub struct Neighbour<'a> {
    /// The joining edge.
    pub edge: &'a EdgeLaw,
    /// Whether `i` is the edge's tail `ℓ_k`.
    pub tail: bool,
    /// `p_i − p_j`.
    pub relative_position: [f64; 3],
    /// `q_j − q_i`.
    pub relative_orientation: [f64; 3],
}

/// The per-agent gains: `γ_i` and the velocity performance functions `ρ^v_{i_m}`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AgentLaw {
    /// `γ_i`.
    pub gamma: f64,
    /// `ρ^v_{i_m}`, `m = 1..6`.
    pub rho_v: [ExpDecay; 6],
}

/// An agent's control input and the velocity error that produced it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AgentOutput {
    /// `u_i` (3.22).
    pub input: [f64; 6],
    /// `e^v_i = v_i − v_{i,des}`.
    pub velocity_error: [f64; 6],
}

/// `v_{i,des}` of (3.17) from agent `i`'s orientation and its neighbours.
pub fn reference_velocity<'a>(
    t: f64,
    orientation: [f64; 3],
    neighbours: impl IntoIterator<Item = Neighbour<'a>>,
) -> [f64; 6] {
    let mut p_sum = [0.0; 3];
    let mut q_sum = [0.0; 3];
    for n in neighbours {
        let e = n.edge;
        let rho_p = e.rho_p.at(t);
        let xi_p = distance_error(n.relative_position, e.d_des) / rho_p; // (3.14a)
        let (eps_p, r_p) = transform::distance(xi_p, e.c_col, e.c_con); // (3.16a)
        let gain = r_p * eps_p / rho_p;
        let sign = if n.tail { -1.0 } else { 1.0 };
        let head_minus_tail = n.relative_orientation.map(|d| -sign * d);
        let e_q = orientation_error(head_minus_tail, e.q_des);
        let rho_q = e.rho_q.at(t);
        for c in 0..3 {
            p_sum[c] += gain * n.relative_position[c];
            let (eps_q, r_q) = transform::unit(e_q[c] / rho_q); // (3.14b), (3.16b)
            q_sum[c] += sign * r_q * eps_q / rho_q;
        }
    }
    let omega = mat_vec(&euler_jacobian_inverse(orientation), q_sum);
    [
        -p_sum[0], -p_sum[1], -p_sum[2], -omega[0], -omega[1], -omega[2],
    ]
}

/// `u_i` of (3.22) from agent `i`'s velocity `v_i = [ṗ_i; ω_i]` and its reference.
pub fn control_input(
    law: &AgentLaw,
    t: f64,
    velocity: [f64; 6],
    reference: [f64; 6],
) -> AgentOutput {
    let mut input = [0.0; 6];
    let mut velocity_error = [0.0; 6];
    for m in 0..6 {
        let rho = law.rho_v[m].at(t);
        velocity_error[m] = velocity[m] - reference[m];
        let (eps, r) = transform::unit(velocity_error[m] / rho); // (3.19), (3.21)
        input[m] = -law.gamma * r * eps / rho; // (3.22)
    }
    AgentOutput {
        input,
        velocity_error,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edge() -> EdgeLaw {
        EdgeLaw {
            d_des: 2.5,
            q_des: [0.5, 0.0, -0.3],
            c_col: 5.25,
            c_con: 9.75,
            rho_p: ExpDecay::distance(5.25, 9.75, 0.1, 1.0),
            rho_q: ExpDecay {
                rho0: 1.5,
                rho_inf: 0.1,
                rate: 1.0,
            },
        }
    }

    /// The reference descends the edge's potential: moving both ends along
    /// their references decreases |ε^p| and |ε^q| (the two ends agree).
    #[test]
    fn both_ends_reduce_the_errors() {
        let e = edge();
        let (p1, p2) = ([0.0, 0.0, 0.0], [3.0, 1.0, 0.5]);
        let (q1, q2) = ([0.1, 0.0, 0.2], [0.2, 0.05, 0.4]);
        let rel = |a: [f64; 3], b: [f64; 3]| std::array::from_fn(|c| a[c] - b[c]);
        let v1 = reference_velocity(
            0.0,
            q1,
            [Neighbour {
                edge: &e,
                tail: true,
                relative_position: rel(p1, p2),
                relative_orientation: rel(q2, q1),
            }],
        );
        let v2 = reference_velocity(
            0.0,
            q2,
            [Neighbour {
                edge: &e,
                tail: false,
                relative_position: rel(p2, p1),
                relative_orientation: rel(q1, q2),
            }],
        );
        let h = 1e-4;
        let step =
            |p: [f64; 3], v: &[f64; 6]| -> [f64; 3] { std::array::from_fn(|c| p[c] + h * v[c]) };
        let before = distance_error(rel(p1, p2), 2.5).abs();
        let after = distance_error(rel(step(p1, &v1), step(p2, &v2)), 2.5).abs();
        assert!(after < before, "{before} -> {after}");
        // q̇ = J_q ω: the Euler rates are the negated sums, opposite at the two ends.
        let rate = |q: [f64; 3], v: &[f64; 6]| {
            mat_vec(&dynamics::rigid_body::euler_jacobian(q), [v[3], v[4], v[5]])
        };
        let (r1, r2) = (rate(q1, &v1), rate(q2, &v2));
        for c in 0..3 {
            assert!((r1[c] + r2[c]).abs() < 1e-12);
            let err = q2[c] - q1[c] - e.q_des[c];
            let err_after = (q2[c] + h * r2[c]) - (q1[c] + h * r1[c]) - e.q_des[c];
            assert!(err_after.abs() < err.abs() || err == 0.0, "component {c}");
        }
    }

    #[test]
    fn at_the_formation_the_reference_is_zero() {
        let e = edge();
        let v = reference_velocity(
            0.3,
            [0.2, 0.1, -1.0],
            [Neighbour {
                edge: &e,
                tail: false,
                relative_position: [0.0, 2.5, 0.0],
                relative_orientation: [-0.5, 0.0, 0.3],
            }],
        );
        assert!(v.iter().all(|x| x.abs() < 1e-12), "{v:?}");
    }

    #[test]
    fn control_opposes_the_velocity_error() {
        let law = AgentLaw {
            gamma: 5.0,
            rho_v: [ExpDecay {
                rho0: 2.0,
                rho_inf: 0.1,
                rate: 1.0,
            }; 6],
        };
        let out = control_input(&law, 0.0, [1.0, -0.5, 0.0, 0.2, 0.0, 0.0], [0.0; 6]);
        assert!(
            out.input[0] < 0.0 && out.input[1] > 0.0 && out.input[2] == 0.0 && out.input[3] < 0.0
        );
        let xi: f64 = 0.5;
        let want = -5.0 * (2.0 / (1.0 - xi * xi)) * ((1.0 + xi) / (1.0 - xi)).ln() / 2.0;
        assert!((out.input[0] - want).abs() < 1e-12);
        let outside = control_input(&law, 0.0, [3.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0; 6]);
        assert!(outside.input[0].is_nan());
    }
}
