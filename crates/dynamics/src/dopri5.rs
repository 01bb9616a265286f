//! The Dormand–Prince 5(4) explicit Runge–Kutta method with adaptive step
//! size (Dormand and Prince 1980; Hairer, Nørsett and Wanner, *Solving ODEs I*,
//! Sec. II.5), error control per component `atol + rtol·|x|`, FSAL, and the
//! fourth-order continuous extension of Hairer's `dopri5` for dense output.

use thiserror::Error;

use crate::system::System;

/// How output times are reached.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Stepping {
    /// Step freely and interpolate the output times (4th-order dense output).
    #[default]
    Dense,
    /// Shorten steps to land exactly on each output time.
    Exact,
}

/// Integrator settings. [`Dopri5::default`] gives `rtol = 1e-6`, `atol = 1e-9`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dopri5 {
    /// Relative tolerance per component.
    pub rtol: f64,
    /// Absolute tolerance per component.
    pub atol: f64,
    /// The smallest step the controller may propose before giving up.
    pub min_step: f64,
    /// The largest step taken.
    pub max_step: f64,
    /// The most steps (accepted and rejected) before giving up.
    pub max_steps: u64,
    /// How output times are reached.
    pub stepping: Stepping,
}

impl Default for Dopri5 {
    fn default() -> Dopri5 {
        Dopri5 {
            rtol: 1e-6,
            atol: 1e-9,
            min_step: 1e-12,
            max_step: f64::INFINITY,
            max_steps: 100_000_000,
            stepping: Stepping::Dense,
        }
    }
}

/// What an integration cost.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps (error too large, or a non-finite trial state).
    pub rejected: u64,
    /// Evaluations of the right-hand side.
    pub rhs_evaluations: u64,
    /// The smallest accepted step.
    pub smallest_step: f64,
    /// The largest accepted step.
    pub largest_step: f64,
    /// Jacobian evaluations (implicit methods only).
    pub jacobians: u64,
    /// Matrix factorisations (implicit methods only).
    pub factorizations: u64,
}

/// Why an integration stopped early.
#[derive(Debug, Error, PartialEq)]
pub enum IntegrationError<E> {
    /// The step-size controller asked for a step below `min_step`.
    #[error("step size underflow at t = {t}: the error control asks for h = {step:e} < min_step = {min_step:e} (the system is too stiff or leaves its domain)")]
    StepUnderflow {
        /// Time reached.
        t: f64,
        /// The step asked for.
        step: f64,
        /// The configured minimum.
        min_step: f64,
    },
    /// `max_steps` steps were taken before the last output time.
    #[error("more than {max_steps} steps before reaching the end (stopped at t = {t})")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// The configured limit.
        max_steps: u64,
    },
    /// An accepted state was not admissible for the system.
    #[error("{error}")]
    Inadmissible {
        /// Time of the state.
        t: f64,
        /// The system's reason.
        error: E,
    },
}

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A2: [f64; 1] = [0.2];
const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
const A5: [f64; 4] = [
    19372.0 / 6561.0,
    -25360.0 / 2187.0,
    64448.0 / 6561.0,
    -212.0 / 729.0,
];
const A6: [f64; 5] = [
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
];
/// The fifth-order weights (also the last stage, FSAL).
const B: [f64; 6] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
];
/// Fifth- minus fourth-order weights: the local error estimate.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Hairer's dense-output coefficients.
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Scratch vectors, allocated once per integration.
struct Work {
    k: [Vec<f64>; 7],
    y: Vec<f64>,
    y_new: Vec<f64>,
    stage: Vec<f64>,
    dense: [Vec<f64>; 5],
    out: Vec<f64>,
}

impl Work {
    fn new(x0: &[f64]) -> Work {
        let n = x0.len();
        let z = || vec![0.0; n];
        Work {
            k: [z(), z(), z(), z(), z(), z(), z()],
            y: x0.to_vec(),
            y_new: z(),
            stage: z(),
            dense: [z(), z(), z(), z(), z()],
            out: z(),
        }
    }
}

impl Dopri5 {
    /// Integrates `system` from `(t0, x0)` and calls `observe(t, x)` at each
    /// time of `outputs` (ascending, the first `>= t0`; the last is the end).
    ///
    /// Returns the step statistics, or why it stopped: step-size underflow,
    /// too many steps, or an accepted state the system rejects.
    ///
    /// # Panics
    /// When `x0.len() != system.dim()` or `outputs` is not ascending from `t0`.
    ///
    /// # Example
    /// ```
    /// use dynamics::{Dopri5, System};
    ///
    /// /// `x' = -x`.
    /// struct Decay;
    /// impl System for Decay {
    ///     type Error = std::convert::Infallible;
    ///     fn dim(&self) -> usize { 1 }
    ///     fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) { dx[0] = -x[0]; }
    /// }
    ///
    /// let mut at_one = 0.0;
    /// let stats = Dopri5::default()
    ///     .integrate(&mut Decay, 0.0, &[1.0], &[0.5, 1.0], |t, x| if t == 1.0 { at_one = x[0] })
    ///     .unwrap();
    /// assert!((at_one - (-1.0f64).exp()).abs() < 1e-6);
    /// assert!(stats.accepted > 0);
    /// ```
    pub fn integrate<S: System>(
        &self,
        system: &mut S,
        t0: f64,
        x0: &[f64],
        outputs: &[f64],
        mut observe: impl FnMut(f64, &[f64]),
    ) -> Result<Stats, IntegrationError<S::Error>> {
        assert_eq!(x0.len(), system.dim(), "initial state of the wrong length");
        assert!(
            outputs.windows(2).all(|w| w[0] <= w[1]) && outputs.first().is_none_or(|&s| s >= t0),
            "output times must ascend from t0"
        );
        let mut w = Work::new(x0);
        let mut stats = Stats {
            smallest_step: f64::INFINITY,
            ..Stats::default()
        };
        let mut t = t0;
        system
            .admissible(t, &w.y)
            .map_err(|error| IntegrationError::Inadmissible { t, error })?;
        system.rhs(t, &w.y, &mut w.k[0]);
        stats.rhs_evaluations += 1;
        let mut next = 0;
        while next < outputs.len() && outputs[next] <= t {
            observe(outputs[next], &w.y);
            next += 1;
        }
        let mut h = initial_step(
            [self.rtol, self.atol, self.min_step, self.max_step],
            &w.y,
            &w.k[0],
        );
        let mut last_rejected = false;
        while next < outputs.len() {
            if stats.accepted + stats.rejected >= self.max_steps {
                return Err(IntegrationError::TooManySteps {
                    t,
                    max_steps: self.max_steps,
                });
            }
            if h < self.min_step {
                return Err(IntegrationError::StepUnderflow {
                    t,
                    step: h,
                    min_step: self.min_step,
                });
            }
            let target = match self.stepping {
                Stepping::Dense => outputs[outputs.len() - 1],
                Stepping::Exact => outputs[next],
            };
            let lands = t + h >= target;
            let step = if lands { target - t } else { h };
            let err = self.trial(system, t, step, &mut w);
            stats.rhs_evaluations += 6;
            if err.is_finite() && err <= 1.0 {
                let t_new = if lands { target } else { t + step };
                system
                    .admissible(t_new, &w.y_new)
                    .map_err(|error| IntegrationError::Inadmissible { t: t_new, error })?;
                stats.accepted += 1;
                stats.smallest_step = stats.smallest_step.min(step);
                stats.largest_step = stats.largest_step.max(step);
                next = emit(&mut w, [t, step, t_new], outputs, next, &mut observe);
                std::mem::swap(&mut w.y, &mut w.y_new);
                w.k.swap(0, 6);
                t = t_new;
                let grow = (0.9 * err.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
                // A step shortened to land on a time says little about the next one.
                let base = if lands && grow >= 1.0 {
                    h.max(step * grow)
                } else {
                    step * grow
                };
                h = if last_rejected { h.min(base) } else { base };
                h = h.min(self.max_step);
                last_rejected = false;
            } else {
                stats.rejected += 1;
                let shrink = if err.is_finite() {
                    (0.9 * err.powf(-0.2)).max(0.2)
                } else {
                    0.2
                };
                h = step * shrink;
                last_rejected = true;
            }
        }
        if stats.accepted == 0 {
            stats.smallest_step = 0.0;
        }
        Ok(stats)
    }

    /// One trial step of size `h` from `(t, w.y)` with `w.k[0] = f(t, y)`:
    /// fills `w.k[1..7]` and `w.y_new`, returns the scaled error norm.
    fn trial<S: System>(&self, system: &mut S, t: f64, h: f64, w: &mut Work) -> f64 {
        let rows: [&[f64]; 5] = [&A2, &A3, &A4, &A5, &A6];
        for (s, row) in rows.iter().enumerate() {
            combine(&mut w.stage, &w.y, h, row, &w.k);
            system.rhs(t + C[s + 1] * h, &w.stage, &mut w.k[s + 1]);
        }
        combine(&mut w.y_new, &w.y, h, &B, &w.k);
        system.rhs(t + h, &w.y_new, &mut w.k[6]);
        let n = w.y.len();
        let mut sum = 0.0;
        for i in 0..n {
            let e: f64 = (0..7).map(|j| E[j] * w.k[j][i]).sum::<f64>() * h;
            let sc = self.atol + self.rtol * w.y[i].abs().max(w.y_new[i].abs());
            sum += (e / sc).powi(2);
        }
        (sum / n.max(1) as f64).sqrt()
    }
}

/// A first step from the size of the state `y` and of its derivative `f`
/// (Hairer, Nørsett and Wanner, II.4), within `[min_step, max_step]`.
pub(crate) fn initial_step(
    [rtol, atol, min_step, max_step]: [f64; 4],
    y: &[f64],
    f: &[f64],
) -> f64 {
    let (mut d0, mut d1) = (0.0, 0.0);
    for (yi, fi) in y.iter().zip(f) {
        let sc = atol + rtol * yi.abs();
        d0 += (yi / sc).powi(2);
        d1 += (fi / sc).powi(2);
    }
    let h = if d0 < 1e-10 || d1 < 1e-10 {
        1e-6
    } else {
        0.01 * (d0 / d1).sqrt()
    };
    h.min(max_step).max(min_step)
}

/// Observes every output time in `(t, t_new]` of the step `[t, h, t_new]`
/// just accepted; returns the next output index.
fn emit(
    w: &mut Work,
    [t, h, t_new]: [f64; 3],
    outputs: &[f64],
    mut next: usize,
    observe: &mut impl FnMut(f64, &[f64]),
) -> usize {
    if next < outputs.len() && outputs[next] < t_new {
        dense_coefficients(w, h);
    }
    while next < outputs.len() && outputs[next] <= t_new {
        if outputs[next] == t_new {
            observe(t_new, &w.y_new);
        } else {
            interpolate(w, (outputs[next] - t) / h);
            observe(outputs[next], &w.out);
        }
        next += 1;
    }
    next
}

/// `out = y + h Σ_j a_j k_j`.
fn combine(out: &mut [f64], y: &[f64], h: f64, a: &[f64], k: &[Vec<f64>; 7]) {
    for (i, o) in out.iter_mut().enumerate() {
        let s: f64 = a.iter().zip(k).map(|(aj, kj)| aj * kj[i]).sum();
        *o = y[i] + h * s;
    }
}

/// The continuous extension of the step just accepted (Hairer's `rcont`).
fn dense_coefficients(w: &mut Work, h: f64) {
    for i in 0..w.y.len() {
        let diff = w.y_new[i] - w.y[i];
        let bspl = h * w.k[0][i] - diff;
        w.dense[0][i] = w.y[i];
        w.dense[1][i] = diff;
        w.dense[2][i] = bspl;
        w.dense[3][i] = diff - h * w.k[6][i] - bspl;
        w.dense[4][i] = h * (0..7).map(|j| D[j] * w.k[j][i]).sum::<f64>();
    }
}

/// The dense output at fraction `s` of the step, into `w.out`.
fn interpolate(w: &mut Work, s: f64) {
    let s1 = 1.0 - s;
    let d = &w.dense;
    for (i, o) in w.out.iter_mut().enumerate() {
        *o = d[0][i] + s * (d[1][i] + s1 * (d[2][i] + s * (d[3][i] + s1 * d[4][i])));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The harmonic oscillator `x'' = -x`, exact solution `(cos t, -sin t)`.
    struct Oscillator;

    impl System for Oscillator {
        type Error = String;
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
            dx[0] = x[1];
            dx[1] = -x[0];
        }
    }

    fn run(stepping: Stepping, rtol: f64) -> (f64, Stats) {
        let outputs: Vec<f64> = (0..=100).map(|k| 0.1 * k as f64).collect();
        let mut worst: f64 = 0.0;
        let solver = Dopri5 {
            rtol,
            atol: rtol * 1e-3,
            stepping,
            ..Dopri5::default()
        };
        let stats = solver
            .integrate(&mut Oscillator, 0.0, &[1.0, 0.0], &outputs, |t, x| {
                worst = worst
                    .max((x[0] - t.cos()).abs())
                    .max((x[1] + t.sin()).abs());
            })
            .unwrap_or_else(|e| panic!("{e}"));
        (worst, stats)
    }

    #[test]
    fn dense_output_is_accurate() {
        let (err, _) = run(Stepping::Dense, 1e-8);
        assert!(err < 1e-6, "error {err}");
        let (err, stats) = run(Stepping::Dense, 1e-5);
        assert!(err < 1e-3, "error {err}");
        assert!(
            stats.largest_step > 0.1,
            "dense steps across outputs: {stats:?}"
        );
        assert!(stats.accepted < 100, "fewer steps than outputs: {stats:?}");
    }

    #[test]
    fn exact_stepping_is_accurate() {
        let (err, stats) = run(Stepping::Exact, 1e-8);
        assert!(err < 1e-6, "error {err}");
        assert!(stats.largest_step <= 0.1 + 1e-12, "{stats:?}");
    }

    #[test]
    fn error_shrinks_with_tolerance() {
        let (coarse, _) = run(Stepping::Dense, 1e-4);
        let (fine, _) = run(Stepping::Dense, 1e-10);
        assert!(fine < coarse / 100.0, "{coarse} vs {fine}");
    }

    /// Output times closer than `min_step` must not shrink the steps after them.
    #[test]
    fn close_output_times_do_not_underflow() {
        let solver = Dopri5 {
            stepping: Stepping::Exact,
            min_step: 1e-12,
            ..Dopri5::default()
        };
        let outputs = [0.1, 0.1 + 1e-14, 1.0];
        let mut seen = Vec::new();
        let stats = solver
            .integrate(&mut Oscillator, 0.0, &[1.0, 0.0], &outputs, |t, _| {
                seen.push(t)
            })
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(seen, outputs);
        assert!(stats.accepted < 100, "{stats:?}");
    }

    /// `x' = x²` from 1 blows up at t = 1: the step size must underflow.
    struct BlowUp;

    impl System for BlowUp {
        type Error = String;
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
            dx[0] = x[0] * x[0];
        }
    }

    #[test]
    fn blow_up_is_a_step_underflow() {
        let solver = Dopri5 {
            min_step: 1e-10,
            ..Dopri5::default()
        };
        let r = solver.integrate(&mut BlowUp, 0.0, &[1.0], &[2.0], |_, _| {});
        match r {
            Err(IntegrationError::StepUnderflow { t, .. }) => {
                assert!((t - 1.0).abs() < 1e-3, "{t}")
            }
            other => panic!("expected underflow, got {other:?}"),
        }
    }

    /// A system that refuses states beyond 0.5.
    struct Bounded;

    impl System for Bounded {
        type Error = String;
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, _x: &[f64], dx: &mut [f64]) {
            dx[0] = 1.0;
        }
        fn admissible(&self, t: f64, x: &[f64]) -> Result<(), String> {
            if x[0] > 0.5 {
                Err(format!("too far at {t}"))
            } else {
                Ok(())
            }
        }
    }

    #[test]
    fn inadmissible_state_stops_the_run() {
        let solver = Dopri5 {
            max_step: 0.01,
            ..Dopri5::default()
        };
        let r = solver.integrate(&mut Bounded, 0.0, &[0.0], &[1.0], |_, _| {});
        match r {
            Err(IntegrationError::Inadmissible { t, .. }) => assert!((0.5..0.52).contains(&t)),
            other => panic!("expected inadmissible, got {other:?}"),
        }
    }
}
