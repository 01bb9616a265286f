//! The tube of Chapter 4 (and App. D) as an option of the online
//! execution: every robot carries a nominal state `x̄` driven by the
//! DFHOCP's input `ū` alone, the real state gets `u = ū + κ(x, x̄)` (4.8)
//! with the feedback [`TubeFeedback`], and the DFHOCP, solved from `x̄`
//! (Algorithm 1), has its constraints tightened by the tube radius `r`
//! (the bound on `‖x − x̄‖` the design guarantees):
//!
//! * collisions `‖p̄_i − p̄_j‖ ≥ 𝔯_i + 𝔯_j + margin + r_i + r_j`
//!   ([`control::tube::tighten_pair`]);
//! * RoI avoidance `‖p̄_i − c_z‖ ≥ 𝔯_i + p_z + margin + r_i`;
//! * the position bounds of `W` and every finite state bound shrunk by
//!   `r_i` (the ball of the robot is `𝔯_i + r_i` for the nominal);
//! * the input box shrunk by [`Tube::kappa_bound`], the largest `|κ_j|`
//!   inside the tube.
//!
//! The radius is the caller's: this module does not re-derive it for a
//! model. [`Tube::integrator`] gives it for `ẋ = u` (the omnidirectional
//! robot with world-frame inputs), where (4.14) reduces to `r = δ̃ / k`
//! (Lipschitz constant 0, `J = 1`, no safety factor); otherwise use the
//! design of [`control::tube::FirstOrderProblem`] or
//! [`control::tube::SecondOrderProblem`] and pass its `radius`.

use control::nmpc::{Bounds, Dfhocp};
use control::tube::TubeFeedback;
use dynamics::{rk4_step, Model};

use crate::error::NavError;
use crate::nominal::{Disturbed, Noise};

/// The tube option of [`crate::ExecutionSettings::tube`].
#[derive(Clone, Debug, PartialEq)]
pub struct Tube {
    /// The feedback `κ` (4.12) or (D.8).
    pub feedback: TubeFeedback,
    /// The tube radius `r`: the bound on `‖x − x̄‖` (whole state,
    /// Euclidean) the design guarantees under the disturbance.
    pub radius: f64,
}

impl Tube {
    /// `κ = −k (x − x̄)` on all `n` state components of `ẋ = u + w` with
    /// every `|w_j| ≤ bound`: `‖w‖ ≤ δ̃ = bound √n`, the error obeys
    /// `ė = −k e + w`, so `‖e‖` decreases whenever `‖e‖ > δ̃ / k` and the
    /// radius is `r = δ̃ / k` ((4.14) with `L = 0`, `J = 1`).
    ///
    /// # Errors
    /// [`NavError::Assumption`] unless `gain > 0`, `bound ≥ 0` (finite) and
    /// `n ≥ 1`.
    pub fn integrator(gain: f64, n: usize, bound: f64) -> Result<Tube, NavError> {
        if !(gain.is_finite() && gain > 0.0 && bound.is_finite() && bound >= 0.0 && n >= 1) {
            return Err(NavError::Assumption {
                what: format!("a tube needs a positive gain, a non-negative bound and a state (gain {gain}, bound {bound}, n = {n})"),
            });
        }
        Ok(Tube {
            feedback: TubeFeedback::Proportional {
                gain,
                directions: vec![1.0; n],
            },
            radius: bound * (n as f64).sqrt() / gain,
        })
    }

    /// The gain `k`.
    pub fn gain(&self) -> f64 {
        match &self.feedback {
            TubeFeedback::Proportional { gain, .. } | TubeFeedback::PositionVelocity { gain } => {
                *gain
            }
        }
    }

    /// The largest `|κ_j|` with `‖x − x̄‖ ≤ r`: `k r` for
    /// [`TubeFeedback::Proportional`] (`S = diag(±1)`), `k √2 r` for
    /// [`TubeFeedback::PositionVelocity`] (`|e_j + v_j| ≤ √2 ‖(e, v)‖`).
    pub fn kappa_bound(&self) -> f64 {
        match &self.feedback {
            TubeFeedback::Proportional { gain, .. } => gain * self.radius,
            TubeFeedback::PositionVelocity { gain } => {
                gain * std::f64::consts::SQRT_2 * self.radius
            }
        }
    }

    /// Checks the tube against a model with `n` states and `m` inputs.
    pub(crate) fn check(&self, n: usize, m: usize, robot: &str) -> Result<(), NavError> {
        let fits = match &self.feedback {
            TubeFeedback::Proportional { directions, .. } => {
                directions.len() == n && n == m && directions.iter().all(|d| d.abs() == 1.0)
            }
            TubeFeedback::PositionVelocity { .. } => n == 2 * m,
        };
        let gain = self.gain();
        if !(gain.is_finite() && gain > 0.0 && self.radius.is_finite() && self.radius >= 0.0) {
            return Err(NavError::Robot {
                robot: robot.into(),
                what: format!(
                    "its tube needs a positive gain and a non-negative radius (gain {gain}, radius {})",
                    self.radius
                ),
            });
        }
        if !fits {
            return Err(NavError::Robot {
                robot: robot.into(),
                what: format!("its tube feedback does not fit a model with {n} states and {m} inputs (Proportional: n = m, directions ±1; PositionVelocity: n = 2m)"),
            });
        }
        Ok(())
    }

    /// `ocp` with its input box shrunk by [`Tube::kappa_bound`] and its
    /// finite state bounds by the radius (the position bounds, `W` shrunk
    /// by the robot's radius, become `W` shrunk by `𝔯_i + r`).
    pub(crate) fn tighten(&self, ocp: &Dfhocp, robot: &str) -> Result<Dfhocp, NavError> {
        let mut data = ocp.data().clone();
        let shrink = |b: &mut Bounds, by: f64| {
            for (lo, hi) in b.lower.iter_mut().zip(b.upper.iter_mut()) {
                *lo += by;
                *hi -= by;
            }
            b.lower.iter().zip(&b.upper).all(|(lo, hi)| lo < hi)
        };
        let empty = |what: &str| NavError::Robot {
            robot: robot.into(),
            what: format!(
                "its {what} is empty once tightened by the tube (radius {}, |κ| ≤ {})",
                self.radius,
                self.kappa_bound()
            ),
        };
        if !shrink(&mut data.input_bounds, self.kappa_bound()) {
            return Err(empty("input box"));
        }
        if let Some(b) = &mut data.state_bounds {
            if !shrink(b, self.radius) {
                return Err(empty("state box"));
            }
        }
        Dfhocp::new(ocp.state_dim(), ocp.input_dim(), data).map_err(|e| NavError::Robot {
            robot: robot.into(),
            what: format!("its tightened DFHOCP: {e}"),
        })
    }
}

/// Integrates the real state `x` and the nominal `x̄` together over one
/// period of `ocp` from `t0`: `ẋ̄ = f(x̄, ū)`,
/// `ẋ = f(x, ū + κ(x, x̄)) + w`, `κ` re-evaluated at every RK4 step (the
/// sampled form of Lemma 4.1's continuous feedback; for `ẋ = u` the bound
/// `δ̃ / k` holds exactly when `k · dt ≤ 1`) and `w` held over each output
/// sample interval, as [`crate::nominal::advance`]; `observe(x, x̄)` at the
/// `samples` outputs.
#[allow(clippy::too_many_arguments)]
pub(crate) fn advance_tube<M: Model>(
    model: &M,
    ocp: &Dfhocp,
    feedback: &TubeFeedback,
    t0: f64,
    x: &mut [f64],
    nominal: &mut [f64],
    u_bar: &[f64],
    samples: usize,
    mut w: Option<Noise<'_>>,
    mut observe: impl FnMut(&[f64], &[f64]),
) {
    let (samples, dt, steps) = substep(ocp, samples);
    let mut u = vec![0.0; u_bar.len()];
    let zero = vec![0.0; x.len()];
    for j in 0..samples {
        if let Some((w, draw)) = &mut w {
            draw(w);
        }
        for s in 0..steps {
            let t = t0 + (j * steps + s) as f64 * dt;
            feedback.control(u_bar, x, nominal, &mut u);
            let w: &[f64] = w.as_ref().map_or(&zero, |(w, _)| w);
            rk4_step(&Disturbed { model, w }, t, dt, x, &u);
            rk4_step(model, t, dt, nominal, u_bar);
        }
        observe(x, nominal);
    }
}

/// The samples, RK4 step and steps per sample of [`crate::nominal::advance`].
pub(crate) fn substep(ocp: &Dfhocp, samples: usize) -> (usize, f64, usize) {
    let horizon = ocp.data().horizon;
    let samples = samples.max(1);
    let steps = horizon.substeps.div_ceil(samples).max(1);
    (samples, horizon.step / (samples * steps) as f64, steps)
}
