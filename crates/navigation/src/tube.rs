//! The tube of Chapter 4 (and App. D) as an option of the online
//! execution, one tube per robot class: every robot of a class with a
//! tube carries a nominal state `x̄` driven by the DFHOCP's input `ū`
//! alone, the real state gets `u = ū + κ(x, x̄)` (4.8) with the class's
//! [`Feedback`], and the DFHOCP, solved from `x̄` (Algorithm 1), has its
//! constraints tightened by the tube radius `r` (the bound on `‖x − x̄‖`
//! the design guarantees):
//!
//! * collisions `‖p̄_i − p̄_j‖ ≥ 𝔯_i + 𝔯_j + margin + r_i + r_j`, with each
//!   robot's own class radius ([`control::tube::tighten_pair`]; a robot
//!   of a class without a tube has `r = 0`);
//! * RoI avoidance `‖p̄_i − c_z‖ ≥ 𝔯_i + p_z + margin + r_i`;
//! * the position bounds of `W` and every finite state bound shrunk by
//!   `r_i` (the ball of the robot is `𝔯_i + r_i` for the nominal);
//! * the input box shrunk by [`Tube::kappa_bound`], the largest `|κ_j|`
//!   inside the tube (4.18b).
//!
//! Radii: [`Tube::integrator`] for `ẋ = u` (the omnidirectional robot
//! with world-frame inputs), where (4.14) reduces to `r = δ̃ / k`;
//! [`Tube::body_frame`] for the body-frame Nexus `ẋ = R(θ) u`, where the
//! world-frame feedback rotated into the body frame gives (4.14) with
//! `J̲ = 1` and `L = max ‖(u_x, u_y)‖` over `U`; otherwise the caller's
//! radius, e.g. from [`control::tube::FirstOrderProblem`] or
//! [`control::tube::SecondOrderProblem`]. [`check_team`] refuses tubes
//! that do not fit: an input box left empty, a start RoI too small for
//! the tightened ball, two robots that start closer than the tightened
//! clearance.

use control::nmpc::{Bounds, Dfhocp, Horizon};
use control::tube::{tighten_pair, TubeFeedback};
use dynamics::{rk4_step, Model};

use crate::error::NavError;
use crate::execution::ExecutionSettings;
use crate::ids::{ClassId, RobotId};
use crate::nominal::{Disturbed, Noise};
use crate::robot::Team;
use crate::workspace::distance;

/// How `κ` enters the input.
#[derive(Clone, Debug, PartialEq)]
pub enum Feedback {
    /// `u = ū + κ` with `κ` of (4.12) or (D.8) as it is.
    Direct(TubeFeedback),
    /// For `ẋ = R(θ) u` with state `[x, y, θ]` and input `[u_x, u_y, ω]`
    /// (the body-frame Nexus, Sec. 7.4): the world-frame feedback
    /// `κ = −k (x − x̄)` (4.12) on all three components, rotated into the
    /// body frame, `u = ū + R(θ)ᵀ κ`. Then `J S = R(θ) R(θ)ᵀ = I` and the
    /// error obeys `ė = (R(θ) − R(θ̄)) ū − k e + w` (see [`Tube::body_frame`]).
    BodyFrame {
        /// The gain `k`.
        gain: f64,
    },
}

impl Feedback {
    /// Writes `u = ū + κ(x, x̄)` (4.8) into `out`.
    pub fn control(&self, u_bar: &[f64], x: &[f64], nominal: &[f64], out: &mut [f64]) {
        match self {
            Feedback::Direct(f) => f.control(u_bar, x, nominal, out),
            Feedback::BodyFrame { gain } => {
                let kappa: [f64; 3] = std::array::from_fn(|j| -gain * (x[j] - nominal[j]));
                let (s, c) = x[2].sin_cos();
                out[0] = u_bar[0] + c * kappa[0] + s * kappa[1];
                out[1] = u_bar[1] - s * kappa[0] + c * kappa[1];
                out[2] = u_bar[2] + kappa[2];
            }
        }
    }

    /// The gain `k`.
    pub fn gain(&self) -> f64 {
        match self {
            Feedback::Direct(
                TubeFeedback::Proportional { gain, .. } | TubeFeedback::PositionVelocity { gain },
            )
            | Feedback::BodyFrame { gain } => *gain,
        }
    }
}

/// The tube of one robot class ([`ExecutionSettings::tubes`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Tube {
    /// The feedback `κ` and how it enters the input.
    pub feedback: Feedback,
    /// The tube radius `r`: the bound on `‖x − x̄‖` (whole state,
    /// Euclidean) the design guarantees under the disturbance.
    pub radius: f64,
}

impl Tube {
    /// `κ = −k (x − x̄)` on all `n` state components of `ẋ = u + w` with
    /// every `|w_j| ≤ bound`: `‖w‖ ≤ δ̃ = bound √n`, the error obeys
    /// `ė = −k e + w`, so `‖e‖` decreases whenever `‖e‖ > δ̃ / k` and the
    /// radius is `r = δ̃ / k` ((4.14) with `L = 0`, `J̲ = 1`).
    ///
    /// # Errors
    /// [`NavError::Assumption`] unless `gain > 0`, `bound ≥ 0` (finite) and
    /// `n ≥ 1`.
    pub fn integrator(gain: f64, n: usize, bound: f64) -> Result<Tube, NavError> {
        check_numbers(gain, bound, n)?;
        Ok(Tube {
            feedback: Feedback::Direct(TubeFeedback::Proportional {
                gain,
                directions: vec![1.0; n],
            }),
            radius: bound * (n as f64).sqrt() / gain,
        })
    }

    /// The tube of [`Feedback::BodyFrame`] for `ẋ = R(θ) u + w`, state
    /// `[x, y, θ]`, every `|w_j| ≤ bound` (`δ̃ = bound √3`), inputs in
    /// `input` (`[u_x, u_y, ω]`). With `u = ū + R(θ)ᵀ κ` and
    /// `κ = −k (x − x̄)`, the error `e = x − x̄` obeys
    ///
    /// `ė = R(θ) ū + κ + w − R(θ̄) ū = [f(x, ū) − f(x̄, ū)] − k e + w`,
    ///
    /// Lemma 4.1's error equation with `J S = R(θ) R(θ)ᵀ = I`, so `J̲ = 1`
    /// (4.5). `f(·, ū)` is Lipschitz (4.11) with
    /// `L = sup_{u ∈ U} ‖∂(R(θ) u)/∂x‖₂ = max_{u ∈ U} ‖(u_x, u_y)‖`: only the
    /// θ column of the Jacobian is non-zero, `(−u_x sin θ − u_y cos θ,
    /// u_x cos θ − u_y sin θ, 0)`, of norm `‖(u_x, u_y)‖`. Then
    /// `d/dt ½‖e‖² ≤ (L − k) ‖e‖² + δ̃ ‖e‖`, and (4.14) gives
    /// `r = δ̃ / (k − L)` for `k > L` (4.13). The angle: θ and θ̄ are
    /// integrated without wrapping, so `e_θ = θ − θ̄` is the plain
    /// difference, and `‖R(θ) − R(θ̄)‖₂ = 2 |sin(e_θ / 2)| ≤ |e_θ|` holds for
    /// every real `e_θ`; a model that wrapped θ would need the wrapped
    /// difference in `κ`. `|(R(θ)ᵀ κ)_j| ≤ ‖κ‖ ≤ k r`, so
    /// [`Tube::kappa_bound`] is `k r` as for (4.12).
    ///
    /// # Errors
    /// [`NavError::Assumption`] unless `gain > 0`, `bound ≥ 0` (finite),
    /// `input` has three finite components and `gain > L`.
    pub fn body_frame(gain: f64, input: &Bounds, bound: f64) -> Result<Tube, NavError> {
        check_numbers(gain, bound, 3)?;
        let l = planar_speed(input).ok_or_else(|| NavError::Assumption {
            what: format!(
                "the body-frame tube needs a finite input box [u_x, u_y, ω] (got {} components)",
                input.lower.len()
            ),
        })?;
        if gain <= l {
            return Err(NavError::Assumption {
                what: format!("the body-frame tube needs gain k = {gain} > L = {l} (4.13), the largest planar speed of the input box"),
            });
        }
        Ok(Tube {
            feedback: Feedback::BodyFrame { gain },
            radius: bound * 3f64.sqrt() / (gain - l),
        })
    }

    /// The gain `k`.
    pub fn gain(&self) -> f64 {
        self.feedback.gain()
    }

    /// The largest `|κ_j|` with `‖x − x̄‖ ≤ r` (4.18b): `k r` for
    /// [`TubeFeedback::Proportional`] (`S = diag(±1)`) and
    /// [`Feedback::BodyFrame`] (a rotation keeps `‖κ‖`), `k √2 r` for
    /// [`TubeFeedback::PositionVelocity`] (`|e_j + v_j| ≤ √2 ‖(e, v)‖`).
    pub fn kappa_bound(&self) -> f64 {
        match &self.feedback {
            Feedback::Direct(TubeFeedback::PositionVelocity { gain }) => {
                gain * std::f64::consts::SQRT_2 * self.radius
            }
            _ => self.gain() * self.radius,
        }
    }

    /// Checks the tube against a class with `n` states and `m` inputs.
    fn check_fit(&self, n: usize, m: usize, class: &str) -> Result<(), NavError> {
        let fits = match &self.feedback {
            Feedback::Direct(TubeFeedback::Proportional { directions, .. }) => {
                directions.len() == n && n == m && directions.iter().all(|d| d.abs() == 1.0)
            }
            Feedback::Direct(TubeFeedback::PositionVelocity { .. }) => n == 2 * m,
            Feedback::BodyFrame { .. } => n == 3 && m == 3,
        };
        let gain = self.gain();
        let bad = |what: String| NavError::Class {
            class: class.into(),
            what,
        };
        if !(gain.is_finite() && gain > 0.0 && self.radius.is_finite() && self.radius >= 0.0) {
            return Err(bad(format!(
                "its tube needs a positive gain and a non-negative radius (gain {gain}, radius {})",
                self.radius
            )));
        }
        if !fits {
            return Err(bad(format!("its tube feedback does not fit a model with {n} states and {m} inputs (Proportional: n = m, directions ±1; PositionVelocity: n = 2m; BodyFrame: [x, y, θ] and [u_x, u_y, ω])")));
        }
        Ok(())
    }

    /// `bounds` shrunk by `by` on every finite component; the first
    /// component left empty, if any.
    fn shrink(bounds: &mut Bounds, by: f64) -> Result<(), (usize, f64, f64)> {
        for (j, (lo, hi)) in bounds.lower.iter_mut().zip(&mut bounds.upper).enumerate() {
            let (l, h) = (*lo, *hi);
            *lo += by;
            *hi -= by;
            if *lo >= *hi {
                return Err((j, l, h));
            }
        }
        Ok(())
    }

    /// The error for a set that [`Tube::shrink`] emptied.
    fn emptied(&self, class: &str, set: &str, by: f64, (j, lo, hi): (usize, f64, f64)) -> NavError {
        NavError::Class {
            class: class.into(),
            what: format!(
                "its {set} is empty once tightened by the tube (gain {}, radius {}): component {} is [{lo}, {hi}], shrunk by {by} on each side",
                self.gain(),
                self.radius,
                j + 1
            ),
        }
    }

    /// `ocp` with its input box shrunk by [`Tube::kappa_bound`] (4.18b)
    /// and its finite state bounds by the radius (4.18a; the position
    /// bounds, `W` shrunk by the robot's radius, become `W` shrunk by
    /// `𝔯_i + r`).
    pub(crate) fn tighten(&self, ocp: &Dfhocp, class: &str) -> Result<Dfhocp, NavError> {
        let mut data = ocp.data().clone();
        let by = self.kappa_bound();
        Tube::shrink(&mut data.input_bounds, by)
            .map_err(|e| self.emptied(class, "input box", by, e))?;
        if let Some(b) = &mut data.state_bounds {
            Tube::shrink(b, self.radius)
                .map_err(|e| self.emptied(class, "state box", self.radius, e))?;
        }
        Dfhocp::new(ocp.state_dim(), ocp.input_dim(), data).map_err(|e| NavError::Class {
            class: class.into(),
            what: format!("its tightened DFHOCP: {e}"),
        })
    }
}

/// `gain > 0`, `bound ≥ 0` (finite), `n ≥ 1`.
fn check_numbers(gain: f64, bound: f64, n: usize) -> Result<(), NavError> {
    if gain.is_finite() && gain > 0.0 && bound.is_finite() && bound >= 0.0 && n >= 1 {
        Ok(())
    } else {
        Err(NavError::Assumption {
            what: format!("a tube needs a positive gain, a non-negative bound and a state (gain {gain}, bound {bound}, n = {n})"),
        })
    }
}

/// `max_{u ∈ U} ‖(u_x, u_y)‖` of a finite three-component box.
fn planar_speed(input: &Bounds) -> Option<f64> {
    let finite = input.lower.len() == 3
        && input.upper.len() == 3
        && input
            .lower
            .iter()
            .chain(&input.upper)
            .all(|v| v.is_finite());
    finite.then(|| {
        (0..2)
            .map(|k| input.lower[k].abs().max(input.upper[k].abs()).powi(2))
            .sum::<f64>()
            .sqrt()
    })
}

/// The tube radius of robot `id`'s class (0 without a tube).
pub(crate) fn radius_of<M: Model>(
    team: &Team<M>,
    settings: &ExecutionSettings,
    id: RobotId,
) -> f64 {
    settings
        .tube_of(team.robot(id).class)
        .map_or(0.0, |t| t.radius)
}

/// Checks [`ExecutionSettings::tubes`] against `team` before anything
/// runs: one entry per class (or none); every tube fits its class's
/// model, has `k · dt ≤ 1` for the RK4 step `dt` at which `κ` is
/// re-evaluated, and leaves its class a non-empty input box (4.18b) and
/// state box (4.18a); every robot's tightened ball `B(p_i, 𝔯_i + r_i)`
/// is inside its start RoI (so that the nominal can start there, and the
/// real ball is inside wherever the nominal's tightened ball is); every
/// two robots start at least `𝔯_i + 𝔯_j + margin + r_i + r_j` apart (the
/// tightened collision constraint holds at `t = 0`).
///
/// # Errors
/// [`NavError::Assumption`] for a list of the wrong length,
/// [`NavError::Class`] for a tube that does not fit its class,
/// [`NavError::Robot`] for a robot that cannot start.
pub fn check_team<M: Model>(team: &Team<M>, settings: &ExecutionSettings) -> Result<(), NavError> {
    if settings.tubes.is_empty() {
        return Ok(());
    }
    let classes = team.classes();
    if settings.tubes.len() != classes.len() {
        return Err(NavError::Assumption {
            what: format!(
                "{} tubes for {} classes (give one per class, or none)",
                settings.tubes.len(),
                classes.len()
            ),
        });
    }
    for (c, class) in classes.iter().enumerate() {
        let Some(tube) = settings.tube_of(ClassId(c)) else {
            continue;
        };
        tube.check_fit(
            class.model.state_dim(),
            class.model.input_dim(),
            &class.name,
        )?;
        let (_, dt, _) = substep(&class.horizon, settings.samples_per_period);
        if tube.gain() * dt > 1.0 {
            return Err(NavError::Class {
                class: class.name.clone(),
                what: format!(
                    "its tube gain {} times the integration step {dt} s exceeds 1: κ, re-evaluated at every step, would overshoot",
                    tube.gain()
                ),
            });
        }
        let by = tube.kappa_bound();
        Tube::shrink(&mut class.input_bounds.clone(), by)
            .map_err(|e| tube.emptied(&class.name, "input box", by, e))?;
        if let Some(b) = &class.state_bounds {
            Tube::shrink(&mut b.clone(), tube.radius)
                .map_err(|e| tube.emptied(&class.name, "state box", tube.radius, e))?;
        }
    }
    let ws = team.workspace();
    let position = |id: RobotId| team.class_of(id).position_of(&team.robot(id).initial);
    for id in team.robot_ids() {
        let (r, ball) = (radius_of(team, settings, id), team.class_of(id).radius);
        let start = team.start(id);
        if r > 0.0 && !ws.ball_inside(start, &position(id), ball + r) {
            let roi = ws.roi(start);
            return Err(NavError::Robot {
                robot: team.robot(id).name.clone(),
                what: format!(
                    "its ball tightened by the tube (radius {ball} + tube {r}) is not inside its start RoI {} (radius {}, centre {} away)",
                    roi.name,
                    roi.radius,
                    distance(&position(id), &roi.centre)
                ),
            });
        }
        for other in team.robot_ids().skip(id.0 + 1) {
            let (ri, rj) = (r, radius_of(team, settings, other));
            let collision = ball + team.class_of(other).radius + settings.margin;
            let need = tighten_pair(f64::INFINITY, collision, ri, rj)
                .map_or(f64::INFINITY, |p| p.collision);
            let apart = distance(&position(id), &position(other));
            if ri + rj > 0.0 && apart < need {
                return Err(NavError::Robot {
                    robot: team.robot(id).name.clone(),
                    what: format!(
                        "it starts {apart} from robot {}, less than the clearance tightened by their tubes ({collision} + {ri} + {rj} = {need})",
                        team.robot(other).name
                    ),
                });
            }
        }
    }
    Ok(())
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
    feedback: &Feedback,
    t0: f64,
    x: &mut [f64],
    nominal: &mut [f64],
    u_bar: &[f64],
    samples: usize,
    mut w: Option<Noise<'_>>,
    mut observe: impl FnMut(&[f64], &[f64]),
) {
    let (samples, dt, steps) = substep(&ocp.data().horizon, samples);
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

/// The samples, RK4 step and steps per sample of [`crate::nominal::advance`]
/// for a DFHOCP of `horizon`.
pub(crate) fn substep(horizon: &Horizon, samples: usize) -> (usize, f64, usize) {
    let samples = samples.max(1);
    let steps = horizon.substeps.div_ceil(samples).max(1);
    (samples, horizon.step / (samples * steps) as f64, steps)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_body_frame_radius_is_4_14_with_the_planar_speed() {
        let input = Bounds::symmetric(3, 0.15);
        let t = Tube::body_frame(2.0, &input, 0.01).expect("k > L");
        let l = 0.15 * 2f64.sqrt();
        assert!((t.radius - 0.01 * 3f64.sqrt() / (2.0 - l)).abs() < 1e-15);
        assert!((t.kappa_bound() - 2.0 * t.radius).abs() < 1e-15);
        // (4.13): k > L.
        assert!(Tube::body_frame(0.2, &input, 0.01).is_err());
        assert!(Tube::body_frame(2.0, &Bounds::symmetric(2, 0.15), 0.01).is_err());
    }

    #[test]
    fn the_body_frame_feedback_cancels_the_rotation() {
        // ū = 0 and x̄ = x + (δ, 0, 0): R(θ) u = −k (x − x̄), whatever θ.
        let f = Feedback::BodyFrame { gain: 2.0 };
        let (x, xb) = ([0.0, 0.0, 1.0], [0.1, 0.0, 1.0]);
        let mut u = [0.0; 3];
        f.control(&[0.0; 3], &x, &xb, &mut u);
        let (s, c) = 1f64.sin_cos();
        let world = [c * u[0] - s * u[1], s * u[0] + c * u[1], u[2]];
        for (w, e) in world.iter().zip([0.2, 0.0, 0.0]) {
            assert!((w - e).abs() < 1e-15, "{world:?}");
        }
    }
}
