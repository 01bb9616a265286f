//! The rigid bodies of thesis (3.1): position `p` and ZYX Euler angles
//! `q = [φ, θ, ψ]`, `x = [p; q]`, `v = [ṗ; ω]` with `ω` the body angular
//! velocity, and
//!
//! * (3.1a) `ẋ = J(x) v`, `J = diag(I₃, J_q(q))`;
//! * (3.1b) `M v̇ + C(x, ẋ) v + g(x) + δ(x, ẋ, t) = u`, with Newton–Euler
//!   terms `M = diag(m I₃, I_b)` (positive definite), `C v = [0; ω × I_b ω]`
//!   (the gyroscopic term), `g = [0, 0, m g, 0, 0, 0]` (gravity along −z), and
//!   the disturbance `δ = A sin(ω_c t)(a₁ x − a₂ ẋ)` of Section 3.6.
//!
//! The state of one body is `[p, q, ṗ, ω]` (12 numbers).

use thiserror::Error;

use crate::random::SplitMix64;

/// Length of one body's state `[p, q, ṗ, ω]`.
pub const STATE_LEN: usize = 12;

/// Standard gravity, m/s².
pub const STANDARD_GRAVITY: f64 = 9.81;

/// `J_q(q)` of (3.1a): body angular velocity to ZYX Euler-angle rates, `q̇ = J_q ω`.
pub fn euler_jacobian(q: [f64; 3]) -> [[f64; 3]; 3] {
    let (sf, cf) = q[0].sin_cos();
    let (st, ct) = q[1].sin_cos();
    let tt = st / ct;
    [
        [1.0, sf * tt, cf * tt],
        [0.0, cf, -sf],
        [0.0, sf / ct, cf / ct],
    ]
}

/// `J_q(q)⁻¹`, well defined when `cos θ ≠ 0` (Assumption 3.1): `ω = J_q⁻¹ q̇`.
pub fn euler_jacobian_inverse(q: [f64; 3]) -> [[f64; 3]; 3] {
    let (sf, cf) = q[0].sin_cos();
    let (st, ct) = q[1].sin_cos();
    [[1.0, 0.0, -st], [0.0, cf, sf * ct], [0.0, -sf, cf * ct]]
}

/// `m · v` for a 3×3 matrix.
pub fn mat_vec(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|r| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2])
}

/// The disturbance of Section 3.6: `δ = A sin(ω_c t)(a₁ x − a₂ ẋ)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disturbance {
    /// `A`.
    pub amplitude: f64,
    /// `ω_c`, rad/s.
    pub frequency: f64,
    /// `a₁`, on the configuration `x = [p; q]`.
    pub a1: f64,
    /// `a₂`, on its rate `ẋ = [ṗ; q̇]`.
    pub a2: f64,
}

impl Disturbance {
    /// No disturbance.
    pub const NONE: Disturbance = Disturbance {
        amplitude: 0.0,
        frequency: 0.0,
        a1: 0.0,
        a2: 0.0,
    };

    /// `δ(x, ẋ, t)`.
    pub fn value(&self, t: f64, x: &[f64], x_dot: &[f64; 6]) -> [f64; 6] {
        let s = self.amplitude * (self.frequency * t).sin();
        std::array::from_fn(|k| s * (self.a1 * x[k] - self.a2 * x_dot[k]))
    }
}

/// A body's parameters are not physical.
#[derive(Debug, Error, PartialEq)]
#[error("{what} must be positive and finite, got {value}")]
pub struct InvalidBody {
    /// Which parameter.
    pub what: &'static str,
    /// Its value.
    pub value: f64,
}

/// Assumption 3.1 fails: the pitch reached the singularity of `J_q`.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("agent {agent}: pitch θ = {theta:.6} rad reached |θ| ≥ π/2 − {margin} at t = {t:.6} s (Assumption 3.1: J_q is singular at |θ| = π/2)")]
pub struct PitchSingular {
    /// The agent's 1-based label.
    pub agent: usize,
    /// Time.
    pub t: f64,
    /// The pitch angle.
    pub theta: f64,
    /// The margin `ε` below `π/2`.
    pub margin: f64,
}

/// Checks Assumption 3.1 for one body: `|θ| < π/2 − margin`.
pub fn check_pitch(agent: usize, t: f64, theta: f64, margin: f64) -> Result<(), PitchSingular> {
    if theta.abs() < std::f64::consts::FRAC_PI_2 - margin {
        Ok(())
    } else {
        Err(PitchSingular {
            agent,
            t,
            theta,
            margin,
        })
    }
}

/// One rigid body of (3.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBody {
    mass: f64,
    inertia: [f64; 3],
    gravity: f64,
    disturbance: Disturbance,
}

impl RigidBody {
    /// A body of mass `m`, principal moments of inertia `I_b = diag(inertia)`,
    /// gravity `g` (m/s²) and a disturbance.
    pub fn new(
        mass: f64,
        inertia: [f64; 3],
        gravity: f64,
        disturbance: Disturbance,
    ) -> Result<RigidBody, InvalidBody> {
        let positive = |what, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(InvalidBody { what, value })
            }
        };
        positive("mass", mass)?;
        for i in inertia {
            positive("moment of inertia", i)?;
        }
        Ok(RigidBody {
            mass,
            inertia,
            gravity,
            disturbance,
        })
    }

    /// The mass `m`.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The principal moments of inertia.
    pub fn inertia(&self) -> [f64; 3] {
        self.inertia
    }

    /// The disturbance.
    pub fn disturbance(&self) -> Disturbance {
        self.disturbance
    }

    /// Writes the derivative of `state = [p, q, ṗ, ω]` under input
    /// `u = [f; τ]` (force in the inertial frame, torque in the body frame):
    /// `[ṗ, J_q ω, v̇]` with `v̇ = M⁻¹(u − C v − g − δ)` (3.1).
    pub fn derivative(&self, t: f64, state: &[f64], u: &[f64; 6], d: &mut [f64]) {
        let q = [state[3], state[4], state[5]];
        let omega = [state[9], state[10], state[11]];
        let q_dot = mat_vec(&euler_jacobian(q), omega);
        let x_dot = [state[6], state[7], state[8], q_dot[0], q_dot[1], q_dot[2]];
        let delta = self.disturbance.value(t, &state[..6], &x_dot);
        let i = self.inertia;
        let l = [i[0] * omega[0], i[1] * omega[1], i[2] * omega[2]];
        let gyro = [
            omega[1] * l[2] - omega[2] * l[1],
            omega[2] * l[0] - omega[0] * l[2],
            omega[0] * l[1] - omega[1] * l[0],
        ];
        d[..6].copy_from_slice(&x_dot);
        for k in 0..3 {
            let weight = if k == 2 {
                self.mass * self.gravity
            } else {
                0.0
            };
            d[6 + k] = (u[k] - weight - delta[k]) / self.mass;
            d[9 + k] = (u[3 + k] - gyro[k] - delta[3 + k]) / i[k];
        }
    }
}

/// Ranges `[lo, hi]` from which random bodies are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyRanges {
    /// Mass, kg.
    pub mass: (f64, f64),
    /// Each principal moment of inertia, kg m².
    pub inertia: (f64, f64),
    /// Disturbance amplitude `A`.
    pub amplitude: (f64, f64),
    /// Disturbance frequency `ω_c`.
    pub frequency: (f64, f64),
    /// `a₁`.
    pub a1: (f64, f64),
    /// `a₂`.
    pub a2: (f64, f64),
}

impl BodyRanges {
    /// Draws one body (mass, three moments, `A`, `ω_c`, `a₁`, `a₂`, in that order).
    pub fn sample(&self, rng: &mut SplitMix64, gravity: f64) -> Result<RigidBody, InvalidBody> {
        let mut draw = |r: (f64, f64)| rng.uniform(r.0, r.1);
        let mass = draw(self.mass);
        let inertia = [draw(self.inertia), draw(self.inertia), draw(self.inertia)];
        let disturbance = Disturbance {
            amplitude: draw(self.amplitude),
            frequency: draw(self.frequency),
            a1: draw(self.a1),
            a2: draw(self.a2),
        };
        RigidBody::new(mass, inertia, gravity, disturbance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        std::array::from_fn(|r| std::array::from_fn(|c| (0..3).map(|k| a[r][k] * b[k][c]).sum()))
    }

    /// The rotation body→inertial for ZYX angles: `R = Rz(ψ) Ry(θ) Rx(φ)`.
    fn rotation(q: [f64; 3]) -> [[f64; 3]; 3] {
        let (sf, cf) = q[0].sin_cos();
        let (st, ct) = q[1].sin_cos();
        let (sp, cp) = q[2].sin_cos();
        let rz = [[cp, -sp, 0.0], [sp, cp, 0.0], [0.0, 0.0, 1.0]];
        let ry = [[ct, 0.0, st], [0.0, 1.0, 0.0], [-st, 0.0, ct]];
        let rx = [[1.0, 0.0, 0.0], [0.0, cf, -sf], [0.0, sf, cf]];
        mat_mul(&rz, &mat_mul(&ry, &rx))
    }

    #[test]
    fn inverse_is_the_inverse() {
        for q in [[0.3, -0.7, 2.0], [-1.2, 1.3, -0.4], [0.0, 0.0, 0.0]] {
            let p = mat_mul(&euler_jacobian(q), &euler_jacobian_inverse(q));
            for (r, row) in p.iter().enumerate() {
                for (c, v) in row.iter().enumerate() {
                    let want = if r == c { 1.0 } else { 0.0 };
                    assert!((v - want).abs() < 1e-12, "{q:?}: {p:?}");
                }
            }
        }
    }

    /// `J_q` agrees with the kinematics `Ṙ = R [ω]×` by finite differences.
    #[test]
    fn jacobian_matches_rotation_kinematics() {
        let q = [0.4, -0.3, 1.1];
        let omega = [0.2, -0.5, 0.9];
        let q_dot = mat_vec(&euler_jacobian(q), omega);
        let h = 1e-6;
        let plus = rotation(std::array::from_fn(|k| q[k] + h * q_dot[k]));
        let minus = rotation(std::array::from_fn(|k| q[k] - h * q_dot[k]));
        let r = rotation(q);
        let skew = [
            [0.0, -omega[2], omega[1]],
            [omega[2], 0.0, -omega[0]],
            [-omega[1], omega[0], 0.0],
        ];
        let want = mat_mul(&r, &skew);
        for i in 0..3 {
            for j in 0..3 {
                let fd = (plus[i][j] - minus[i][j]) / (2.0 * h);
                assert!(
                    (fd - want[i][j]).abs() < 1e-8,
                    "{i}{j}: {fd} vs {}",
                    want[i][j]
                );
            }
        }
    }

    #[test]
    fn determinant_is_one_over_cos_theta() {
        let q = [0.7, 0.9, -2.0];
        let j = euler_jacobian(q);
        let det = j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
            - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
            + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0]);
        assert!((det - 1.0 / q[1].cos()).abs() < 1e-12);
    }

    #[test]
    fn free_fall_and_hover() {
        let body = RigidBody::new(0.5, [0.1, 0.2, 0.3], 9.81, Disturbance::NONE)
            .unwrap_or_else(|e| panic!("{e}"));
        let state = [0.0; STATE_LEN];
        let mut d = [0.0; STATE_LEN];
        body.derivative(0.0, &state, &[0.0; 6], &mut d);
        assert!((d[8] + 9.81).abs() < 1e-12);
        body.derivative(0.0, &state, &[0.0, 0.0, 0.5 * 9.81, 0.0, 0.0, 0.0], &mut d);
        assert!(d.iter().all(|x| x.abs() < 1e-12));
    }

    /// Torque-free rotation conserves kinetic energy and angular momentum norm.
    #[test]
    fn gyroscopic_term_conserves_energy() {
        let body = RigidBody::new(1.0, [0.2, 0.5, 0.9], 0.0, Disturbance::NONE)
            .unwrap_or_else(|e| panic!("{e}"));
        let mut state = [0.0; STATE_LEN];
        state[9..].copy_from_slice(&[0.3, -1.0, 0.7]);
        let mut d = [0.0; STATE_LEN];
        body.derivative(0.0, &state, &[0.0; 6], &mut d);
        let i = body.inertia();
        let energy_rate: f64 = (0..3).map(|k| i[k] * state[9 + k] * d[9 + k]).sum();
        let momentum_rate: f64 = (0..3).map(|k| i[k] * state[9 + k] * i[k] * d[9 + k]).sum();
        assert!(energy_rate.abs() < 1e-12, "{energy_rate}");
        assert!(momentum_rate.abs() < 1e-12, "{momentum_rate}");
        assert!(d[9..].iter().any(|x| x.abs() > 1e-3));
    }

    #[test]
    fn disturbance_of_section_3_6() {
        let dist = Disturbance {
            amplitude: 0.5,
            frequency: 2.0,
            a1: 0.3,
            a2: 0.7,
        };
        let x = [1.0, 2.0, 3.0, 0.1, 0.2, 0.3];
        let xd = [0.5; 6];
        let v = dist.value(0.4, &x, &xd);
        let s = 0.5 * (0.8f64).sin();
        assert!((v[1] - s * (0.6 - 0.35)).abs() < 1e-15);
    }

    #[test]
    fn non_physical_bodies_are_refused() {
        assert!(RigidBody::new(0.0, [1.0; 3], 9.81, Disturbance::NONE).is_err());
        assert!(RigidBody::new(1.0, [1.0, -1.0, 1.0], 9.81, Disturbance::NONE).is_err());
        assert!(check_pitch(2, 1.0, 1.57, 0.01).is_err());
        assert!(check_pitch(2, 1.0, 1.5, 0.01).is_ok());
    }
}
