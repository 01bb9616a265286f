//! Models and the independent closed-loop check shared by the tube tests
//! (included by them with `#[path]`; compiled alone, it tests its models
//! against their closed-form Jacobians).
//!
//! The check integrates the nominal and the real system side by side with
//! Dopri5, applies `u = ū + κ` with `κ` written here from the gain alone
//! (not the library's feedback), a disturbance of its own choosing, and
//! records the largest deviation `‖x − x̄‖` and input excess it sees.
#![allow(dead_code)]

use dynamics::{Dopri5, IntegrationError, Model, Scalar, SplitMix64, System};

/// The agent of Section 4.4.
pub struct Section44;
impl Model for Section44 {
    fn state_dim(&self) -> usize {
        2
    }
    fn input_dim(&self) -> usize {
        2
    }
    fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        let ex = (-x[1]).exp();
        let q = x[0] * x[0] * 0.25;
        dx[0] = (-ex * 0.1 + 0.1) / (ex + 1.0) + q + u[0] * 2.0;
        dx[1] = q + u[1] + u[1] * u[1] * u[1] * 0.1;
    }
}

/// `‖∂f/∂x‖₂` of the Section 4.4 agent in closed form: `∂f/∂x =
/// [[x₁/2, a], [x₁/2, 0]]` with `a = 0.05 sech²(x₂/2)`.
pub fn section44_state_norm(x1: f64, x2: f64) -> f64 {
    let (p, a) = (0.5 * x1, 0.05 / (0.5 * x2).cosh().powi(2));
    // σ_max² is the largest eigenvalue of AᵀA = [[2p², pa], [pa, a²]].
    let (t, d) = (2.0 * p * p + a * a, p * p * a * a);
    (0.5 * (t + (t * t - 4.0 * d).sqrt())).sqrt()
}

/// `ẋ = u` in `R^n`: `L = 0`, `J = 1`, and under `w = δ̃ e/‖e‖` the
/// deviation grows to exactly `δ̃/k`.
pub struct Integrator(pub usize);
impl Model for Integrator {
    fn state_dim(&self) -> usize {
        self.0
    }
    fn input_dim(&self) -> usize {
        self.0
    }
    fn rhs<S: Scalar>(&self, _t: f64, _x: &[S], u: &[S], dx: &mut [S]) {
        dx.copy_from_slice(u);
    }
}

/// An App. D robot with `n = 2`: `ẋ = v`, `v̇ = f(x, v) + G u`, with
/// `f₁ = −0.5 sin x₁ − 0.4 v₁ + 0.1 v₂²`, `f₂ = −0.3 x₂ + 0.2 sin(x₁) v₂ − 0.2 v₂`
/// and the non-symmetric `G = [[2, 0.5], [−0.5, 1.5]]` (`λ_min` of its
/// symmetric part: 1.5).
pub struct Robot2;
impl Model for Robot2 {
    fn state_dim(&self) -> usize {
        4
    }
    fn input_dim(&self) -> usize {
        2
    }
    fn rhs<S: Scalar>(&self, _t: f64, s: &[S], u: &[S], dx: &mut [S]) {
        let (x1, x2, v1, v2) = (s[0], s[1], s[2], s[3]);
        dx[0] = v1;
        dx[1] = v2;
        dx[2] = x1.sin() * (-0.5) - v1 * 0.4 + v2 * v2 * 0.1 + u[0] * 2.0 + u[1] * 0.5;
        dx[3] = x2 * (-0.3) + x1.sin() * v2 * 0.2 - v2 * 0.2 - u[0] * 0.5 + u[1] * 1.5;
    }
}

/// The vehicle of App. E in error coordinates `[e_d, e_z, e_o]`, (E.2)
/// exactly as printed: `ė = 𝐉(e) u`, `c = √(1 − e_o²)`.
pub struct Vehicle;
impl Model for Vehicle {
    fn state_dim(&self) -> usize {
        3
    }
    fn input_dim(&self) -> usize {
        3
    }
    fn rhs<S: Scalar>(&self, _t: f64, e: &[S], u: &[S], dx: &mut [S]) {
        let (d, o) = (e[0], e[2]);
        let c = (-(o * o) + 1.0).sqrt();
        dx[0] = c * u[0];
        dx[1] = u[1];
        dx[2] = -(o * c * u[0]) / d - c * u[2];
    }
}

/// A bounded input set for the nominal controller: a box `[-b, b]` per
/// component, or a Euclidean ball.
#[derive(Clone, Copy, Debug)]
pub enum InputBound {
    /// `|u_j| ≤ bound_j`.
    Box(&'static [f64]),
    /// `‖u‖ ≤ radius`.
    Ball(f64),
}

/// The closed loop under test.
pub struct Loop<'a, M> {
    /// The plant (nominal and real).
    pub model: &'a M,
    /// `k` and the diagonal `S` of `κ = −k S (x − x̄)`; `None` for (D.8).
    pub gain: f64,
    /// `Some(S)`: first order; `None`: second order `[x; v]`.
    pub directions: Option<Vec<f64>>,
    /// Where the nominal state must stay (stop when it leaves).
    pub nominal_box: (Vec<f64>, Vec<f64>),
    /// A ball the nominal state's components `range` must also stay in
    /// (the velocity set `V̄` of App. D).
    pub nominal_ball: Option<(std::ops::Range<usize>, f64)>,
    /// The bound `ū` is saturated to.
    pub nominal_input: InputBound,
    /// Random waypoints and sinusoids of the nominal controller.
    pub plan: Plan,
    /// `δ̃` and the kind of disturbance.
    pub disturbance: (f64, Push),
    /// Which state components are disturbed (the `v̇` rows in App. D).
    pub disturbed: std::ops::Range<usize>,
}

/// How the disturbance is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Push {
    /// `w = δ̃ d/‖d‖` with `d` the deviation (or `ζ₂ = e + v` in App. D):
    /// the worst case of the Lyapunov bound.
    Outward,
    /// Random smooth directions of norm ≤ δ̃ (sums of sinusoids).
    Random,
    /// Random piecewise-constant vectors of norm ≤ δ̃, switching every 0.3 s.
    Switching,
    /// `w = ±δ̃ a` along a fixed random axis `a`, the sign switching after
    /// random dwell times in `[0.02, 1]` s (bang-bang).
    BangBang,
    /// `w = σ δ̃ e/‖e‖` with the sign `σ` switching at the worst time: `+`
    /// while the push makes `‖e‖` grow, `−` from the instant it cannot (the
    /// peak of `‖e‖`; App. D: `σ = sign(e·(v − v̄))`, which pumps the
    /// oscillation of `e`), smoothed over a thin layer.
    Peak,
}

/// Every kind, in the order of the tallies.
pub const PUSHES: [Push; 5] = [
    Push::Outward,
    Push::Peak,
    Push::BangBang,
    Push::Switching,
    Push::Random,
];

/// The nominal controller and disturbance parameters of one run.
#[derive(Clone, Debug)]
pub struct Plan {
    waypoint: Vec<f64>,
    freq: Vec<f64>,
    phase: Vec<f64>,
    start_direction: Vec<f64>,
    /// The switching instants of [`Push::BangBang`], ascending.
    switches: Vec<f64>,
    seed: u64,
}

/// The bang-bang switching instants of a plan cover this many seconds.
const SWITCHES_SPAN: f64 = 60.0;

impl Plan {
    /// Random parameters for states of dimension `n` (controlled part `m`).
    pub fn random(n: usize, centre: &[f64], spread: &[f64], rng: &mut SplitMix64) -> Plan {
        let waypoint = (0..centre.len())
            .map(|j| centre[j] + rng.uniform(-1.0, 1.0) * spread[j])
            .collect();
        let freq = (0..2 * n).map(|_| rng.uniform(0.3, 3.0)).collect();
        let phase = (0..2 * n).map(|_| rng.uniform(0.0, 6.3)).collect();
        let mut d: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let norm = d.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-9);
        d.iter_mut().for_each(|v| *v /= norm);
        let mut switches = vec![rng.uniform(0.0, 1.0)];
        while switches[switches.len() - 1] < SWITCHES_SPAN {
            let last = switches[switches.len() - 1];
            switches.push(last + rng.uniform(0.02, 1.0));
        }
        Plan {
            waypoint,
            freq,
            phase,
            start_direction: d,
            switches,
            seed: rng.next_u64(),
        }
    }
}

/// What a run saw.
#[derive(Clone, Debug, Default)]
pub struct Run {
    /// `max ‖x − x̄‖` over the outputs (position part in App. D).
    pub max_deviation: f64,
    /// `max ‖v − v̄‖` (App. D).
    pub max_velocity_deviation: f64,
    /// `max ‖ζ‖`, `ζ = [e; e + v]` (App. D).
    pub max_zeta: f64,
    /// `max ‖ū + κ − ū‖ / (k·‖dev‖)` sanity and the applied inputs' largest
    /// excess over the real input bound.
    pub max_input_excess: f64,
    /// How long the nominal stayed in its box.
    pub duration: f64,
    /// A bound on `‖e(t)‖` between the outputs: over `[t_k, t_k+1]`,
    /// `‖e‖` is Lipschitz with constant `D = max_k ‖ė(t_k)‖ + 2δ̃` (the
    /// sampled rate plus one switch of `w`), so it stays below
    /// `(‖e_k‖ + ‖e_k+1‖ + D (t_k+1 − t_k)) / 2`; the largest such value.
    pub between_samples: f64,
}

/// The Lipschitz bound of [`Run::between_samples`] from the samples
/// `(t, ‖e‖)` and the largest sampled rate `D` (`2δ̃` already added).
pub fn between_samples(samples: &[(f64, f64)], rate: f64) -> f64 {
    let first = samples.first().map_or(0.0, |s| s.1);
    samples.windows(2).fold(first, |worst, w| {
        let ((t0, a), (t1, b)) = (w[0], w[1]);
        worst.max(0.5 * (a + b + rate * (t1 - t0)))
    })
}

struct Joint<'a, 'b, M> {
    lp: &'b Loop<'a, M>,
    n: usize,
}

/// The nominal state left its box.
#[derive(Debug)]
pub struct Left;

impl<M: Model> Joint<'_, '_, M> {
    /// `ū(t, x̄)`: saturated pull towards the waypoint plus sinusoids.
    fn nominal_input(&self, t: f64, nominal: &[f64]) -> Vec<f64> {
        let m = self.lp.model.input_dim();
        let p = &self.lp.plan;
        let mut u: Vec<f64> = (0..m)
            .map(|j| {
                // First order: a proportional pull; second order: a gentler
                // pull with damping, which keeps `v̄` inside `V̄`.
                let (pull, damp) = match self.lp.directions {
                    Some(_) => (-1.5 * (nominal[j] - p.waypoint[j]), 0.0),
                    None => (-0.5 * (nominal[j] - p.waypoint[j]), -1.5 * nominal[m + j]),
                };
                pull + damp + 0.6 * (p.freq[j] * t + p.phase[j]).sin()
            })
            .collect();
        if let Some(s) = &self.lp.directions {
            u.iter_mut().zip(s).for_each(|(u, s)| *u *= s);
        }
        saturate(&mut u, self.lp.nominal_input, 0.98);
        u
    }

    fn kappa(&self, real: &[f64], nominal: &[f64]) -> Vec<f64> {
        let m = self.lp.model.input_dim();
        let k = self.lp.gain;
        match &self.lp.directions {
            Some(s) => (0..m).map(|j| -k * s[j] * (real[j] - nominal[j])).collect(),
            None => (0..m)
                .map(|j| -k * ((real[j] - nominal[j]) + (real[m + j] - nominal[m + j])))
                .collect(),
        }
    }

    /// The deviation the push acts along: `e` (App. D: `ζ₂ = e + (v − v̄)`
    /// for [`Push::Outward`], `e` for [`Push::Peak`]).
    fn push_direction(&self, push: Push, real: &[f64], nominal: &[f64]) -> Vec<f64> {
        let r = self.lp.disturbed.clone();
        r.clone()
            .map(|i| {
                let j = i - r.start;
                let dev = real[j] - nominal[j];
                if self.lp.directions.is_none() && push == Push::Outward {
                    dev + (real[i] - nominal[i])
                } else {
                    dev
                }
            })
            .collect()
    }

    /// `σ` of [`Push::Peak`] from the rate of `‖e‖` under the outward push:
    /// `+1` while it is positive, `−1` when negative, smoothed over
    /// `|rate| < 0.05 δ̃` (at the peak the rate slides along zero, where a
    /// pure sign chatters the integrator); `+1` at `e = 0`.
    fn peak_sign(&self, t: f64, real: &[f64], nominal: &[f64], e: &[f64]) -> f64 {
        let size = norm(e);
        if size < 1e-9 {
            return 1.0;
        }
        let delta = self.lp.disturbance.0;
        let rate = match &self.lp.directions {
            // App. D: d‖e‖/dt = e·(v − v̄)/‖e‖.
            None => {
                let m = e.len();
                (0..m)
                    .map(|j| e[j] * (real[m + j] - nominal[m + j]))
                    .sum::<f64>()
                    / size
            }
            // First order: e·(f(x,u) − f(x̄,ū))/‖e‖ + δ̃.
            Some(_) => {
                let n = self.n;
                let ubar = self.nominal_input(t, nominal);
                let u: Vec<f64> = ubar
                    .iter()
                    .zip(self.kappa(real, nominal))
                    .map(|(a, b)| a + b)
                    .collect();
                let (mut fr, mut fnom) = (vec![0.0; n], vec![0.0; n]);
                self.lp.model.rhs(t, real, &u, &mut fr);
                self.lp.model.rhs(t, nominal, &ubar, &mut fnom);
                (0..n).map(|j| e[j] * (fr[j] - fnom[j])).sum::<f64>() / size + delta
            }
        };
        (rate / (0.05 * delta)).clamp(-1.0, 1.0)
    }

    fn disturbance(&self, t: f64, real: &[f64], nominal: &[f64]) -> Vec<f64> {
        let (bound, push) = self.lp.disturbance;
        let r = self.lp.disturbed.clone();
        let p = &self.lp.plan;
        let mut sign = 1.0;
        let mut d: Vec<f64> = match push {
            Push::Outward => self.push_direction(push, real, nominal),
            Push::Peak => {
                let e = self.push_direction(push, real, nominal);
                sign = self.peak_sign(t, real, nominal, &e);
                e
            }
            Push::BangBang => {
                let flips = p.switches.partition_point(|s| *s <= t);
                sign = if flips.is_multiple_of(2) { 1.0 } else { -1.0 };
                p.start_direction[..r.len()].to_vec()
            }
            Push::Random => (0..r.len())
                .map(|j| (p.freq[self.n + j] * t + p.phase[self.n + j]).sin())
                .collect(),
            Push::Switching => {
                let mut g = SplitMix64::new(p.seed ^ (t / 0.3).floor() as u64);
                (0..r.len()).map(|_| g.uniform(-1.0, 1.0)).collect()
            }
        };
        let norm = d.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm < 1e-12 {
            d = p.start_direction[..r.len()].to_vec();
        } else if matches!(push, Push::Outward | Push::Peak | Push::BangBang) || norm > 1.0 {
            d.iter_mut().for_each(|v| *v /= norm);
        }
        d.iter_mut().for_each(|v| *v *= sign * bound);
        d
    }
}

impl<M: Model> System for Joint<'_, '_, M> {
    type Error = Left;
    fn dim(&self) -> usize {
        2 * self.n
    }
    fn rhs(&mut self, t: f64, z: &[f64], dz: &mut [f64]) {
        let n = self.n;
        let (nominal, real) = z.split_at(n);
        let ubar = self.nominal_input(t, nominal);
        let u: Vec<f64> = ubar
            .iter()
            .zip(self.kappa(real, nominal))
            .map(|(a, b)| a + b)
            .collect();
        let (dn, dr) = dz.split_at_mut(n);
        self.lp.model.rhs(t, nominal, &ubar, dn);
        self.lp.model.rhs(t, real, &u, dr);
        let w = self.disturbance(t, real, nominal);
        for (i, wi) in self.lp.disturbed.clone().zip(w) {
            dr[i] += wi;
        }
    }
    fn admissible(&self, _t: f64, z: &[f64]) -> Result<(), Left> {
        let (lo, hi) = &self.lp.nominal_box;
        let inside = (0..lo.len()).all(|j| lo[j] <= z[j] && z[j] <= hi[j]);
        let in_ball = self
            .lp
            .nominal_ball
            .as_ref()
            .is_none_or(|(range, radius)| norm(&z[range.clone()]) <= *radius);
        if inside && in_ball {
            Ok(())
        } else {
            Err(Left)
        }
    }
}

/// Scales or clamps `u` into `factor` times the bound.
pub fn saturate(u: &mut [f64], bound: InputBound, factor: f64) {
    match bound {
        InputBound::Box(b) => u
            .iter_mut()
            .zip(b)
            .for_each(|(u, b)| *u = u.clamp(-factor * b, factor * b)),
        InputBound::Ball(r) => {
            let norm = u.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm > factor * r {
                u.iter_mut().for_each(|v| *v *= factor * r / norm);
            }
        }
    }
}

/// The excess of `u` over a bound (0 inside).
fn excess(u: &[f64], bound: InputBound) -> f64 {
    match bound {
        InputBound::Box(b) => u
            .iter()
            .zip(b)
            .map(|(u, b)| u.abs() - b)
            .fold(0.0, f64::max),
        InputBound::Ball(r) => (u.iter().map(|v| v * v).sum::<f64>().sqrt() - r).max(0.0),
    }
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

impl<M: Model> Loop<'_, M> {
    /// Runs from `x0` (nominal = real) for `horizon` seconds, observing every
    /// 0.01 s, until the nominal leaves its box; `real_input` is the real
    /// input bound `U` the applied inputs are checked against.
    pub fn run(&self, x0: &[f64], horizon: f64, real_input: InputBound) -> Run {
        let n = self.model.state_dim();
        let mut joint = Joint { lp: self, n };
        let z0: Vec<f64> = x0.iter().chain(x0).copied().collect();
        let outputs: Vec<f64> = (0..=(horizon * 100.0).round() as usize)
            .map(|i| i as f64 * 0.01)
            .collect();
        let solver = Dopri5 {
            rtol: 1e-10,
            atol: 1e-12,
            max_step: 0.01,
            ..Dopri5::default()
        };
        let mut run = Run::default();
        let m = self.model.input_dim();
        let mut observer = Joint { lp: self, n };
        let (mut samples, mut rate) = (Vec::with_capacity(outputs.len()), 0.0_f64);
        let mut dz = vec![0.0; 2 * n];
        let result = solver.integrate(&mut joint, 0.0, &z0, &outputs, |t, z| {
            let (nominal, real) = z.split_at(n);
            let dev: Vec<f64> = (0..n).map(|i| real[i] - nominal[i]).collect();
            let (e, v) = if self.directions.is_some() {
                (norm(&dev), 0.0)
            } else {
                (norm(&dev[..m]), norm(&dev[m..]))
            };
            run.max_deviation = run.max_deviation.max(e);
            run.max_velocity_deviation = run.max_velocity_deviation.max(v);
            if self.directions.is_none() {
                let zeta2: Vec<f64> = (0..m).map(|j| dev[j] + dev[m + j]).collect();
                let zeta = (e * e + norm(&zeta2).powi(2)).sqrt();
                run.max_zeta = run.max_zeta.max(zeta);
            }
            let ubar = observer.nominal_input(t, nominal);
            let u: Vec<f64> = ubar
                .iter()
                .zip(observer.kappa(real, nominal))
                .map(|(a, b)| a + b)
                .collect();
            run.max_input_excess = run.max_input_excess.max(excess(&u, real_input));
            run.duration = t;
            observer.rhs(t, z, &mut dz);
            let de: Vec<f64> = (0..n).map(|i| dz[n + i] - dz[i]).collect();
            rate = rate.max(if self.directions.is_some() {
                norm(&de)
            } else {
                norm(&de[..m])
            });
            samples.push((t, e));
        });
        run.between_samples = between_samples(&samples, rate + 2.0 * self.disturbance.0);
        match result {
            Ok(_) | Err(IntegrationError::Inadmissible { .. }) => run,
            Err(e) => panic!("integration failed: {e:?}"),
        }
    }
}

#[test]
fn models_match_their_closed_forms() {
    use dynamics::jacobians;
    let (a, b) = jacobians(&Section44, 0.0, &[4.0, -0.5], &[0.3, 1.2]);
    let sech2 = 1.0 / (0.25f64).cosh().powi(2);
    assert!((a[(0, 0)] - 2.0).abs() < 1e-14 && (a[(0, 1)] - 0.05 * sech2).abs() < 1e-14);
    assert!((b[(1, 1)] - (1.0 + 0.3 * 1.44)).abs() < 1e-14 && b[(0, 1)] == 0.0);
    let exact = section44_state_norm(4.0, -0.5);
    let svd = a.singular_values().max();
    assert!((exact - svd).abs() < 1e-12, "{exact} vs {svd}");
    let (_, b) = jacobians(&Vehicle, 0.0, &[2.0, 0.0, 0.6], &[0.0; 3]);
    assert!((b[(2, 2)] + 0.8).abs() < 1e-14 && (b[(2, 0)] + 0.6 * 0.8 / 2.0).abs() < 1e-14);
}
