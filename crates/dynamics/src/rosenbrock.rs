//! A linearly implicit integrator for stiff systems: the Rosenbrock–W method
//! ROS34PW2 of Rang and Angermann (BIT 45, 2005): four stages, order 3 with an
//! embedded order-2 solution for step-size control, L-stable and stiffly
//! accurate. It is written in the transformed variables of Hairer and Wanner,
//! *Solving ODEs II*, Sec. IV.7, (7.25):
//!
//! `(1/(hγ) I − J) u_i = f(t + α_i h, y + Σ_{j<i} a_ij u_j) + Σ_{j<i} (c_ij/h) u_j + γ_i h ∂f/∂t`,
//! `y₁ = y + Σ m_j u_j`,
//!
//! so each stage costs one evaluation of `f` and one solve with the same
//! matrix. Being a W-method it keeps its order with any matrix `J`, so the
//! Jacobian is re-evaluated only every [`Rosenbrock::jacobian_reuse`]
//! accepted steps and after a rejection, and the factorisation is kept while
//! the step size does not change (growth by less than 20% keeps the step).
//! `∂f/∂t` is one forward difference per Jacobian.
//!
//! The system supplies the linear algebra ([`Linearised`]), so a structured
//! Jacobian (for example a [`crate::block_tree::BlockTree`]) is factorised in
//! `O(N)`. As in [`crate::Dopri5`], a step is rejected when a stage value or
//! the new solution makes `f` non-finite (a controller outside its domain):
//! no accepted step leaves that domain. Dense output is the cubic Hermite
//! interpolant of the step's end points and slopes. The error estimate is
//! filtered through `(I − hγJ)⁻¹` (one more solve per step), which keeps
//! the embedded solution's error in the stiff components from shrinking the
//! steps.

use crate::dopri5::{initial_step, IntegrationError, Stats, Stepping};
use crate::system::System;

/// A [`System`] that can also linearise itself and solve with `s·I − J`.
pub trait Linearised: System {
    /// Evaluates and keeps `J = ∂f/∂x` at `(t, x)`.
    fn linearise(&mut self, t: f64, x: &[f64]);

    /// Factorises `shift·I − J` for the kept `J`; `false` when it is
    /// singular (the integrator then tries a smaller step).
    fn factor(&mut self, shift: f64) -> bool;

    /// Overwrites `b` with `(shift·I − J)⁻¹ b` for the last factorisation.
    fn solve(&mut self, b: &mut [f64]);
}

/// Integrator settings. [`Rosenbrock::default`] gives `rtol = 1e-6`,
/// `atol = 1e-9` and a new Jacobian every 4 accepted steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rosenbrock {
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
    /// Accepted steps between Jacobian evaluations (at least 1).
    pub jacobian_reuse: u32,
}

impl Default for Rosenbrock {
    fn default() -> Rosenbrock {
        Rosenbrock {
            rtol: 1e-6,
            atol: 1e-9,
            min_step: 1e-12,
            max_step: f64::INFINITY,
            max_steps: 100_000_000,
            stepping: Stepping::Dense,
            jacobian_reuse: 4,
        }
    }
}

const STAGES: usize = 4;
const GAMMA: f64 = 0.435_866_521_508_459;

/// ROS34PW2 as published: `α_ij`, `γ_ij` (`j < i`), `b`, `b̂`.
const ALPHA: [[f64; STAGES]; STAGES] = [
    [0.0; 4],
    [0.871_733_043_016_918, 0.0, 0.0, 0.0],
    [0.844_570_600_153_694_2, -0.112_990_642_364_841_85, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
];
const GAMMA_LOWER: [[f64; STAGES]; STAGES] = [
    [0.0; 4],
    [-0.871_733_043_016_918, 0.0, 0.0, 0.0],
    [
        -0.903_380_570_130_440_8,
        0.054_180_672_388_095_326,
        0.0,
        0.0,
    ],
    [
        0.242_123_807_060_953_46,
        -1.223_250_583_904_514_7,
        0.545_260_255_335_102_1,
        0.0,
    ],
];
const B: [f64; STAGES] = [
    0.242_123_807_060_953_46,
    -1.223_250_583_904_514_7,
    1.545_260_255_335_102,
    GAMMA,
];
const B_HAT: [f64; STAGES] = [
    0.378_109_031_458_193_7,
    -0.096_042_292_212_423_18,
    0.5,
    0.217_933_260_754_229_5,
];

/// The coefficients in transformed variables (7.25): `a = α Γ⁻¹`,
/// `c = diag(1/γ) − Γ⁻¹`, `m = b Γ⁻¹`, `m̂ = b̂ Γ⁻¹`, and the row sums
/// `α_i = Σ_j α_ij`, `γ_i = Σ_{j≤i} γ_ij`.
#[derive(Clone, Copy, Debug)]
struct Tableau {
    a: [[f64; STAGES]; STAGES],
    c: [[f64; STAGES]; STAGES],
    m: [f64; STAGES],
    m_hat: [f64; STAGES],
    alpha: [f64; STAGES],
    gamma: [f64; STAGES],
}

impl Tableau {
    fn ros34pw2() -> Tableau {
        let mut g = GAMMA_LOWER;
        for (i, row) in g.iter_mut().enumerate() {
            row[i] = GAMMA;
        }
        // Γ⁻¹ by forward substitution, row by row.
        let mut inv = [[0.0; STAGES]; STAGES];
        for (i, row) in g.iter().enumerate() {
            let next: [f64; STAGES] = std::array::from_fn(|col| {
                let s: f64 = (col..i).map(|k| row[k] * inv[k][col]).sum();
                let e = if i == col { 1.0 } else { 0.0 };
                if col > i {
                    0.0
                } else {
                    (e - s) / row[i]
                }
            });
            inv[i] = next;
        }
        let times_inv = |row: &[f64; STAGES]| -> [f64; STAGES] {
            std::array::from_fn(|j| (0..STAGES).map(|k| row[k] * inv[k][j]).sum())
        };
        Tableau {
            a: ALPHA.map(|row| times_inv(&row)),
            c: std::array::from_fn(|i| {
                std::array::from_fn(|j| if i == j { 1.0 / GAMMA } else { 0.0 } - inv[i][j])
            }),
            m: times_inv(&B),
            m_hat: times_inv(&B_HAT),
            alpha: ALPHA.map(|row| row.iter().sum()),
            gamma: g.map(|row| row.iter().sum()),
        }
    }
}

/// Scratch vectors, allocated once per integration.
struct Work {
    y: Vec<f64>,
    f: Vec<f64>,
    f_t: Vec<f64>,
    u: [Vec<f64>; STAGES],
    stage: Vec<f64>,
    y_new: Vec<f64>,
    f_new: Vec<f64>,
    out: Vec<f64>,
}

impl Work {
    fn new(x0: &[f64]) -> Work {
        let z = || vec![0.0; x0.len()];
        Work {
            y: x0.to_vec(),
            f: z(),
            f_t: z(),
            u: [z(), z(), z(), z()],
            stage: z(),
            y_new: z(),
            f_new: z(),
            out: z(),
        }
    }
}

/// What happened to a trial step.
enum Trial {
    /// The error norm, `w.y_new` and `w.f_new` set.
    Done(f64),
    /// A stage or the solution made `f` non-finite, or the matrix was singular.
    Failed,
}

/// The integration's state between steps: time, step, Jacobian and factorisation age.
struct Cursor {
    t: f64,
    h: f64,
    /// Accepted steps since the Jacobian was evaluated; `None`: evaluate now.
    jacobian_age: Option<u32>,
    /// The `h` of the current factorisation.
    factored: Option<f64>,
}

impl Rosenbrock {
    /// Integrates `system` from `(t0, x0)` and calls `observe(t, x)` at each
    /// time of `outputs` (ascending, the first `>= t0`; the last is the end).
    ///
    /// Returns the step statistics, or why it stopped: step-size underflow,
    /// too many steps, or an accepted state the system rejects.
    ///
    /// # Panics
    /// When `x0.len() != system.dim()`, `outputs` is not ascending from `t0`
    /// or `jacobian_reuse` is 0.
    ///
    /// # Example
    /// The stiff `x' = −10⁶ (x − cos t) − sin t` (exact solution `cos t`) in a few dozen steps.
    /// ```
    /// use dynamics::rosenbrock::{Linearised, Rosenbrock};
    /// use dynamics::System;
    ///
    /// struct Stiff { shift: f64 }
    /// impl System for Stiff {
    ///     type Error = std::convert::Infallible;
    ///     fn dim(&self) -> usize { 1 }
    ///     fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
    ///         dx[0] = -1e6 * (x[0] - t.cos()) - t.sin();
    ///     }
    /// }
    /// impl Linearised for Stiff {
    ///     fn linearise(&mut self, _t: f64, _x: &[f64]) {}
    ///     fn factor(&mut self, shift: f64) -> bool { self.shift = shift + 1e6; true }
    ///     fn solve(&mut self, b: &mut [f64]) { b[0] /= self.shift; }
    /// }
    ///
    /// let mut end = 0.0;
    /// let stats = Rosenbrock::default()
    ///     .integrate(&mut Stiff { shift: 1.0 }, 0.0, &[1.0], &[2.0], |_, x| end = x[0])
    ///     .unwrap();
    /// assert!((end - 2.0f64.cos()).abs() < 1e-6);
    /// assert!(stats.accepted < 100, "{stats:?}");
    /// ```
    pub fn integrate<S: Linearised>(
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
        assert!(self.jacobian_reuse > 0, "jacobian_reuse must be at least 1");
        let tableau = Tableau::ros34pw2();
        let mut w = Work::new(x0);
        let mut stats = Stats {
            smallest_step: f64::INFINITY,
            ..Stats::default()
        };
        system
            .admissible(t0, &w.y)
            .map_err(|error| IntegrationError::Inadmissible { t: t0, error })?;
        system.rhs(t0, &w.y, &mut w.f);
        stats.rhs_evaluations += 1;
        let mut next = 0;
        while next < outputs.len() && outputs[next] <= t0 {
            observe(outputs[next], &w.y);
            next += 1;
        }
        let h0 = initial_step(
            [self.rtol, self.atol, self.min_step, self.max_step],
            &w.y,
            &w.f,
        );
        let mut at = Cursor {
            t: t0,
            h: h0,
            jacobian_age: None,
            factored: None,
        };
        while next < outputs.len() {
            if stats.accepted + stats.rejected >= self.max_steps {
                return Err(IntegrationError::TooManySteps {
                    t: at.t,
                    max_steps: self.max_steps,
                });
            }
            if at.h < self.min_step {
                return Err(IntegrationError::StepUnderflow {
                    t: at.t,
                    step: at.h,
                    min_step: self.min_step,
                });
            }
            let target = match self.stepping {
                Stepping::Dense => outputs[outputs.len() - 1],
                Stepping::Exact => outputs[next],
            };
            let lands = at.t + at.h >= target;
            let step = if lands { target - at.t } else { at.h };
            if at.jacobian_age.is_none() {
                self.linearise(system, at.t, &mut w, &mut stats);
                at.jacobian_age = Some(0);
                at.factored = None;
            }
            match self.trial(system, &tableau, &mut at, step, &mut w, &mut stats) {
                Trial::Done(err) if err <= 1.0 => {
                    let t_new = if lands { target } else { at.t + step };
                    system
                        .admissible(t_new, &w.y_new)
                        .map_err(|error| IntegrationError::Inadmissible { t: t_new, error })?;
                    stats.accepted += 1;
                    stats.smallest_step = stats.smallest_step.min(step);
                    stats.largest_step = stats.largest_step.max(step);
                    next = emit(&mut w, [at.t, step, t_new], outputs, next, &mut observe);
                    std::mem::swap(&mut w.y, &mut w.y_new);
                    std::mem::swap(&mut w.f, &mut w.f_new);
                    at.t = t_new;
                    let grow = (0.9 * err.max(1e-10).powf(-1.0 / 3.0)).clamp(0.2, 5.0);
                    let proposed = (step * grow).min(self.max_step);
                    // A step shortened to land on a time says little about the next one;
                    // a small change keeps the factorisation.
                    at.h = if lands && grow >= 1.0 {
                        at.h.max(proposed)
                    } else if (1.0..1.2).contains(&(proposed / at.h)) {
                        at.h
                    } else {
                        proposed
                    };
                    let age = at.jacobian_age.map_or(0, |a| a + 1);
                    at.jacobian_age = (age < self.jacobian_reuse).then_some(age);
                }
                outcome => {
                    stats.rejected += 1;
                    let shrink = match outcome {
                        Trial::Done(err) if err.is_finite() => {
                            (0.9 * err.powf(-1.0 / 3.0)).max(0.2)
                        }
                        _ => 0.2,
                    };
                    at.h = step * shrink;
                    if at.jacobian_age != Some(0) {
                        at.jacobian_age = None;
                    }
                }
            }
        }
        if stats.accepted == 0 {
            stats.smallest_step = 0.0;
        }
        Ok(stats)
    }

    /// A new Jacobian at `(t, w.y)` and `∂f/∂t` by a forward difference.
    fn linearise<S: Linearised>(&self, system: &mut S, t: f64, w: &mut Work, stats: &mut Stats) {
        system.linearise(t, &w.y);
        let dt = f64::EPSILON.sqrt() * t.abs().max(1.0);
        system.rhs(t + dt, &w.y, &mut w.f_t);
        for (ft, f) in w.f_t.iter_mut().zip(&w.f) {
            *ft = (*ft - f) / dt;
            if !ft.is_finite() {
                *ft = 0.0;
            }
        }
        stats.rhs_evaluations += 1;
        stats.jacobians += 1;
    }

    /// One trial step of size `h` from `(at.t, w.y)` with `w.f = f(t, y)`:
    /// the four stages, `w.y_new`, `w.f_new` and the scaled error norm.
    fn trial<S: Linearised>(
        &self,
        system: &mut S,
        tab: &Tableau,
        at: &mut Cursor,
        h: f64,
        w: &mut Work,
        stats: &mut Stats,
    ) -> Trial {
        if at.factored != Some(h) {
            stats.factorizations += 1;
            if !system.factor(1.0 / (h * GAMMA)) {
                at.factored = None;
                return Trial::Failed;
            }
            at.factored = Some(h);
        }
        let n = w.y.len();
        for i in 0..STAGES {
            let (done, rest) = w.u.split_at_mut(i);
            let u = &mut rest[0];
            if i == 0 {
                u.copy_from_slice(&w.f);
            } else {
                for (k, s) in w.stage.iter_mut().enumerate() {
                    *s = w.y[k] + (0..i).map(|j| tab.a[i][j] * done[j][k]).sum::<f64>();
                }
                system.rhs(at.t + tab.alpha[i] * h, &w.stage, u);
                stats.rhs_evaluations += 1;
                if !u.iter().all(|v| v.is_finite()) {
                    return Trial::Failed;
                }
            }
            for k in 0..n {
                let c: f64 = (0..i).map(|j| tab.c[i][j] * done[j][k]).sum();
                u[k] += c / h + tab.gamma[i] * h * w.f_t[k];
            }
            system.solve(u);
        }
        // The local error estimate, filtered through (I − hγJ)⁻¹ (Shampine's
        // filter, Hairer–Wanner IV.8 (8.19)): it damps the stiff components,
        // which the embedded solution overestimates, by 1/(1 − hγλ).
        for k in 0..n {
            let (mut y1, mut e) = (w.y[k], 0.0);
            for j in 0..STAGES {
                y1 += tab.m[j] * w.u[j][k];
                e += (tab.m[j] - tab.m_hat[j]) * w.u[j][k];
            }
            w.y_new[k] = y1;
            w.stage[k] = e / (h * GAMMA);
        }
        system.solve(&mut w.stage);
        let mut sum = 0.0;
        for k in 0..n {
            let sc = self.atol + self.rtol * w.y[k].abs().max(w.y_new[k].abs());
            sum += (w.stage[k] / sc).powi(2);
        }
        let err = (sum / n.max(1) as f64).sqrt();
        if err.is_nan() || err > 1.0 {
            return Trial::Done(err);
        }
        system.rhs(at.t + h, &w.y_new, &mut w.f_new);
        stats.rhs_evaluations += 1;
        if w.f_new.iter().all(|v| v.is_finite()) {
            Trial::Done(err)
        } else {
            Trial::Failed
        }
    }
}

/// Observes every output time in `(t, t_new]` of the step `[t, h, t_new]`
/// just accepted (cubic Hermite between the end points); returns the next
/// output index.
fn emit(
    w: &mut Work,
    [t, h, t_new]: [f64; 3],
    outputs: &[f64],
    mut next: usize,
    observe: &mut impl FnMut(f64, &[f64]),
) -> usize {
    while next < outputs.len() && outputs[next] <= t_new {
        if outputs[next] == t_new {
            observe(t_new, &w.y_new);
        } else {
            let s = (outputs[next] - t) / h;
            let (h00, h10) = ((1.0 + 2.0 * s) * (1.0 - s).powi(2), s * (1.0 - s).powi(2));
            let (h01, h11) = (s * s * (3.0 - 2.0 * s), s * s * (s - 1.0));
            for (k, o) in w.out.iter_mut().enumerate() {
                *o = h00 * w.y[k] + h10 * h * w.f[k] + h01 * w.y_new[k] + h11 * h * w.f_new[k];
            }
            observe(outputs[next], &w.out);
        }
        next += 1;
    }
    next
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The classical Rosenbrock order conditions (Hairer–Wanner IV.7,
    /// Table 7.1) with `β_ij = α_ij + γ_ij`: order 3 for `b`, 2 for `b̂`.
    #[test]
    fn order_conditions() {
        let beta = |i: usize, j: usize| ALPHA[i][j] + GAMMA_LOWER[i][j];
        let beta_row = |i: usize| (0..i).map(|j| beta(i, j)).sum::<f64>();
        let alpha_row = |i: usize| ALPHA[i].iter().sum::<f64>();
        for (b, order) in [(B, 3), (B_HAT, 2)] {
            let s = |f: &dyn Fn(usize) -> f64| (0..STAGES).map(|i| b[i] * f(i)).sum::<f64>();
            assert!((s(&|_| 1.0) - 1.0).abs() < 1e-15);
            assert!((s(&beta_row) - (0.5 - GAMMA)).abs() < 1e-15);
            let third = [
                s(&|i| alpha_row(i).powi(2)) - 1.0 / 3.0,
                s(&|i| (0..i).map(|k| beta(i, k) * beta_row(k)).sum())
                    - (1.0 / 6.0 - GAMMA + GAMMA * GAMMA),
            ];
            let holds = third.iter().all(|e| e.abs() < 1e-15);
            assert_eq!(holds, order == 3, "{third:?}");
        }
        // Stiffly accurate: b is the last row of α + Γ.
        for (j, b) in B.iter().enumerate() {
            let last = beta(3, j) + if j == 3 { GAMMA } else { 0.0 };
            assert!((b - last).abs() < 1e-15);
        }
    }

    /// `y' = A y + g(t)` in 2-D with exact Jacobian, eigenvalues `−1` and `−λ`,
    /// and the exact solution `y = (sin t + cos t, cos t)` forced through `g`.
    struct Linear {
        lambda: f64,
        lu: [[f64; 2]; 2],
    }

    impl Linear {
        fn a(&self) -> [[f64; 2]; 2] {
            [[-1.0, 1.0 - self.lambda], [0.0, -self.lambda]]
        }
        fn exact(t: f64) -> [f64; 2] {
            [t.sin() + t.cos(), t.cos()]
        }
    }

    impl System for Linear {
        type Error = String;
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
            let a = self.a();
            let e = Linear::exact(t);
            let de = [t.cos() - t.sin(), -t.sin()];
            for r in 0..2 {
                dx[r] = a[r][0] * (x[0] - e[0]) + a[r][1] * (x[1] - e[1]) + de[r];
            }
        }
    }

    impl Linearised for Linear {
        fn linearise(&mut self, _t: f64, _x: &[f64]) {}
        fn factor(&mut self, shift: f64) -> bool {
            let a = self.a();
            self.lu = [[shift - a[0][0], -a[0][1]], [-a[1][0], shift - a[1][1]]];
            true
        }
        fn solve(&mut self, b: &mut [f64]) {
            let m = self.lu;
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            let x0 = (m[1][1] * b[0] - m[0][1] * b[1]) / det;
            b[1] = (m[0][0] * b[1] - m[1][0] * b[0]) / det;
            b[0] = x0;
        }
    }

    fn run(lambda: f64, rtol: f64, stepping: Stepping) -> (f64, Stats) {
        let outputs: Vec<f64> = (0..=50).map(|k| 0.1 * k as f64).collect();
        let solver = Rosenbrock {
            rtol,
            atol: rtol,
            stepping,
            ..Rosenbrock::default()
        };
        let mut worst: f64 = 0.0;
        let mut system = Linear {
            lambda,
            lu: [[0.0; 2]; 2],
        };
        let stats = solver
            .integrate(&mut system, 0.0, &[1.0, 1.0], &outputs, |t, x| {
                let e = Linear::exact(t);
                worst = worst.max((x[0] - e[0]).abs()).max((x[1] - e[1]).abs());
            })
            .unwrap_or_else(|e| panic!("{e}"));
        (worst, stats)
    }

    /// Stiffness does not cost steps: λ = 10⁶ takes about as many as λ = 10.
    #[test]
    fn stiff_and_mild_alike() {
        let (err_mild, mild) = run(10.0, 1e-6, Stepping::Dense);
        let (err_stiff, stiff) = run(1e6, 1e-6, Stepping::Dense);
        assert!(
            err_mild < 1e-4 && err_stiff < 1e-4,
            "{err_mild} {err_stiff}"
        );
        assert!(
            stiff.accepted < 3 * mild.accepted + 20,
            "{mild:?} {stiff:?}"
        );
        assert!(stiff.accepted < 500, "{stiff:?}");
        assert!(stiff.jacobians > 0 && stiff.factorizations >= stiff.jacobians);
    }

    #[test]
    fn error_shrinks_with_tolerance() {
        for stepping in [Stepping::Dense, Stepping::Exact] {
            let (coarse, _) = run(1e3, 1e-3, stepping);
            let (fine, _) = run(1e3, 1e-8, stepping);
            assert!(fine < coarse / 100.0 && fine < 1e-6, "{coarse} vs {fine}");
        }
    }

    /// A system that is undefined beyond 0.5 (its rhs is NaN there):
    /// no accepted state passes it, and the run ends in a step underflow.
    struct Wall {
        shift: f64,
    }

    impl System for Wall {
        type Error = String;
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
            dx[0] = if x[0] < 0.5 { 1.0 } else { f64::NAN };
        }
    }

    impl Linearised for Wall {
        fn linearise(&mut self, _t: f64, _x: &[f64]) {}
        fn factor(&mut self, shift: f64) -> bool {
            self.shift = shift;
            true
        }
        fn solve(&mut self, b: &mut [f64]) {
            b[0] /= self.shift;
        }
    }

    #[test]
    fn never_steps_outside_the_domain() {
        let outputs: Vec<f64> = (0..=10).map(|k| 0.1 * k as f64).collect();
        let mut seen = Vec::new();
        let solver = Rosenbrock {
            min_step: 1e-9,
            ..Rosenbrock::default()
        };
        let r = solver.integrate(&mut Wall { shift: 1.0 }, 0.0, &[0.0], &outputs, |_, x| {
            seen.push(x[0])
        });
        assert!(
            matches!(r, Err(IntegrationError::StepUnderflow { t, .. }) if t < 0.5),
            "{r:?}"
        );
        assert!(
            !seen.is_empty() && seen.iter().all(|&x| x < 0.5),
            "{seen:?}"
        );
    }
}
