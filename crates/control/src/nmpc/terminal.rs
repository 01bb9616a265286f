//! Terminal ingredients of (4.17d) that make the nominal controller
//! stabilising: the quasi-infinite-horizon construction (Chen & Allgöwer,
//! the thesis's reference \[58\]) in discrete time, for the same discretisation as the
//! DFHOCP.
//!
//! 1. Linearise the period map at the target: `A = ∂F/∂x`, `B = ∂F/∂u` at
//!    `(x_d, u_d)`, exact by dual numbers; `(x_d, u_d)` must be an
//!    equilibrium of `F` (Assumption 4.1 in the error coordinates).
//! 2. The local LQR gain `K` of `(A, B, Q, R)` from the discrete Riccati
//!    equation (exists by Assumption 4.2).
//! 3. The terminal weight `P` from the Lyapunov equation
//!    `A_Kᵀ P A_K − P + κ (Q + Kᵀ R K) = 0`, `A_K = A + B K`, with a scaling
//!    `κ ≥ 1` that leaves room for the nonlinearity (`κ = 1` is the LQR
//!    cost-to-go).
//! 4. The level `α` of `F = {‖x − x_d‖²_P ≤ α}`: the largest for which the
//!    local law `u = u_d + K (x − x_d)` respects the input box and the
//!    state box on the whole ellipsoid (exact, by support functions) and the
//!    decrease `V(F(x, u)) − V(x) ≤ −‖x − x_d‖²_Q − ‖u − u_d‖²_R` of
//!    `V(x) = ‖x − x_d‖²_P` holds for the nonlinear map on a fixed set of
//!    sample points of the ellipsoid (a sampled check, not a proof; see
//!    `docs/nmpc.md`).
//!
//! The model is linearised at `t = 0`: the construction assumes a
//! time-invariant plant near the target.

use dynamics::Model;
use nalgebra::{DMatrix, DVector};
use num_dual::Dual64;

use super::discretisation::{PeriodJacobian, Rk4};
use super::error::NmpcError;
use super::problem::{Bounds, Horizon};

/// What the terminal construction needs besides the model and the target.
#[derive(Debug, Clone, Copy)]
pub struct TerminalDesign<'a> {
    /// The DFHOCP's horizon (its step and substeps define `F`).
    pub horizon: Horizon,
    /// Stage state weight.
    pub q: &'a DMatrix<f64>,
    /// Stage input weight.
    pub r: &'a DMatrix<f64>,
    /// The Lyapunov scaling `κ ≥ 1`.
    pub scaling: f64,
    /// The tightened input box.
    pub input_bounds: &'a Bounds,
    /// The tightened state box, if any.
    pub state_bounds: Option<&'a Bounds>,
}

/// The result of [`terminal_ingredients`].
#[derive(Debug, Clone, PartialEq)]
pub struct TerminalIngredients {
    /// Discrete linearisation `A` at the target.
    pub a: DMatrix<f64>,
    /// Discrete linearisation `B` at the target.
    pub b: DMatrix<f64>,
    /// The local gain `K` (`u = u_d + K (x − x_d)`), `m × n`.
    pub gain: DMatrix<f64>,
    /// The terminal weight `P`.
    pub p: DMatrix<f64>,
    /// The terminal-set level `α`.
    pub level: f64,
}

/// `A = ∂F/∂x`, `B = ∂F/∂u` of the period map at `(x, u)` and `F(x, u)`.
pub fn linearise<M: Model>(
    model: &M,
    horizon: Horizon,
    x: &[f64],
    u: &[f64],
) -> (DMatrix<f64>, DMatrix<f64>, Vec<f64>) {
    let (n, m) = (x.len(), u.len());
    let (mut next, mut a, mut b) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n * m]);
    PeriodJacobian::new(n, m).eval(
        model,
        0.0,
        horizon.step,
        horizon.substeps,
        x,
        u,
        &mut next,
        &mut a,
        &mut b,
    );
    (
        DMatrix::from_row_slice(n, n, &a),
        DMatrix::from_row_slice(n, m, &b),
        next,
    )
}

/// An input `u` with `f(0, x_d, u) = 0`, by Gauss–Newton from `guess` with
/// `∂f/∂u` from dual numbers; errors if the residual stays above `1e-10`.
pub fn equilibrium_input<M: Model>(
    model: &M,
    target: &[f64],
    guess: &[f64],
) -> Result<Vec<f64>, NmpcError> {
    let (n, m) = (target.len(), guess.len());
    let mut u = guess.to_vec();
    let x: Vec<Dual64> = target.iter().map(|&v| Dual64::from(v)).collect();
    let mut residual = f64::INFINITY;
    for _ in 0..100 {
        let mut jac = DMatrix::zeros(n, m);
        let mut f = DVector::zeros(n);
        for j in 0..m {
            let ud: Vec<Dual64> = u
                .iter()
                .enumerate()
                .map(|(i, &v)| Dual64::new(v, if i == j { 1.0 } else { 0.0 }))
                .collect();
            let mut dx = vec![Dual64::from(0.0); n];
            model.rhs(0.0, &x, &ud, &mut dx);
            for i in 0..n {
                jac[(i, j)] = dx[i].eps;
                f[i] = dx[i].re;
            }
        }
        finite("f(x, u)", f.as_slice(), n, target, &u)?;
        finite("the Jacobian df/du", jac.as_slice(), n, target, &u)?;
        residual = f.norm();
        if residual <= 1e-12 {
            break;
        }
        let step = jac
            .svd(true, true)
            .solve(&f, 1e-14)
            .map_err(|_| NmpcError::NotAnEquilibrium { residual })?;
        u.iter_mut().zip(step.iter()).for_each(|(ui, si)| *ui -= si);
    }
    if residual <= 1e-10 && u.iter().all(|v| v.is_finite()) {
        Ok(u)
    } else {
        Err(NmpcError::NotAnEquilibrium { residual })
    }
}

/// `Err(NonFinite)` naming the first entry of `values` that is NaN or
/// infinite; `values` is a vector of `rows` components or a column-major
/// matrix of `rows` rows (the component is the row, the state equation).
fn finite(
    what: &'static str,
    values: &[f64],
    rows: usize,
    state: &[f64],
    input: &[f64],
) -> Result<(), NmpcError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(at) => Err(NmpcError::NonFinite {
            what,
            component: at % rows.max(1),
            value: values[at],
            state: state.to_vec(),
            input: input.to_vec(),
        }),
    }
}

/// The quasi-infinite-horizon terminal ingredients at `(x_d, u_d)` (steps 1-4 above).
pub fn terminal_ingredients<M: Model>(
    model: &M,
    design: &TerminalDesign<'_>,
    target: &[f64],
    input: &[f64],
) -> Result<TerminalIngredients, NmpcError> {
    if !(design.scaling.is_finite() && design.scaling >= 1.0) {
        return Err(NmpcError::BadValue {
            what: "Lyapunov scaling",
            requirement: "at least 1",
            value: design.scaling,
        });
    }
    let (a, b, next) = linearise(model, design.horizon, target, input);
    let n = target.len();
    finite("the period map F(x, u)", &next, n, target, input)?;
    finite("the Jacobian dF/dx", a.as_slice(), n, target, input)?;
    finite("the Jacobian dF/du", b.as_slice(), n, target, input)?;
    let residual = next
        .iter()
        .zip(target)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt();
    let tolerance = 1e-9 * (1.0 + target.iter().fold(0.0, |m: f64, v| m.max(v.abs())));
    if residual.is_nan() || residual > tolerance {
        return Err(NmpcError::NotAnEquilibrium { residual });
    }
    let gain = lqr_gain(&a, &b, design.q, design.r)?;
    let closed = &a + &b * &gain;
    let weight = (design.q + gain.transpose() * design.r * &gain) * design.scaling;
    let p = lyapunov(&closed, &weight)?;
    let level = terminal_level(model, design, target, input, &p, &gain)?;
    Ok(TerminalIngredients {
        a,
        b,
        gain,
        p,
        level,
    })
}

/// The discrete LQR gain `K = −(R + BᵀPB)⁻¹ BᵀPA` with `P` from the Riccati iteration.
pub fn lqr_gain(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>, NmpcError> {
    let mut p = q.clone();
    for _ in 0..100_000 {
        let s = r + b.transpose() * &p * b;
        let k = -s
            .cholesky()
            .ok_or(NmpcError::NotStabilisable)?
            .solve(&(b.transpose() * &p * a));
        let next = q + a.transpose() * &p * a + a.transpose() * &p * b * &k;
        let change = (&next - &p).amax();
        if !next.amax().is_finite() || next.amax() > 1e14 {
            return Err(NmpcError::NotStabilisable);
        }
        p = next;
        if change <= 1e-13 * p.amax().max(1.0) {
            return Ok(k);
        }
    }
    Err(NmpcError::NotStabilisable)
}

/// The solution `P` of `A_Kᵀ P A_K − P + W = 0` (requires `A_K` Schur stable).
pub fn lyapunov(closed: &DMatrix<f64>, weight: &DMatrix<f64>) -> Result<DMatrix<f64>, NmpcError> {
    let n = closed.nrows();
    let t = closed.transpose();
    let system = DMatrix::identity(n * n, n * n) - t.kronecker(&t);
    let rhs = DVector::from_iterator(n * n, weight.iter().copied());
    let vec = system.lu().solve(&rhs).ok_or(NmpcError::NotStabilisable)?;
    let p = DMatrix::from_iterator(n, n, vec.iter().copied());
    Ok((&p + p.transpose()) * 0.5)
}

/// The largest level `α` of `{‖x − x_d‖²_P ≤ α}` that passes the checks of
/// step 4 for the given `P` and local gain `K` (usable with a `P` chosen by
/// hand, e.g. the thesis's `0.5 I`).
pub fn terminal_level<M: Model>(
    model: &M,
    design: &TerminalDesign<'_>,
    target: &[f64],
    input: &[f64],
    p: &DMatrix<f64>,
    gain: &DMatrix<f64>,
) -> Result<f64, NmpcError> {
    let n = target.len();
    let chol = p.clone().cholesky().ok_or(NmpcError::NotDefinite {
        what: "P",
        definiteness: "definite",
    })?;
    let p_inv = chol.inverse();
    let mut alpha = box_level(design, target, input, gain, &p_inv)?;
    let samples = sample_directions(n);
    let l_inv_t = chol
        .l()
        .transpose()
        .try_inverse()
        .ok_or(NmpcError::NotDefinite {
            what: "P",
            definiteness: "definite",
        })?;
    let passes = |alpha: f64| {
        decrease_holds(
            model, design, target, input, p, gain, &l_inv_t, &samples, alpha,
        )
    };
    if passes(alpha) {
        return Ok(alpha);
    }
    let top = alpha;
    while !passes(alpha) {
        alpha /= 2.0;
        if alpha < 1e-12 * top {
            return Err(NmpcError::NoTerminalSet {
                reason: "the decrease condition fails near the target (raise the scaling)",
            });
        }
    }
    let (mut lo, mut hi) = (alpha, (2.0 * alpha).min(top));
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if passes(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(lo)
}

/// The largest level for which the local law meets the input box and the
/// ellipsoid lies in the state box: `max_{δᵀPδ ≤ α} cᵀδ = √(α cᵀP⁻¹c)`.
fn box_level(
    design: &TerminalDesign<'_>,
    target: &[f64],
    input: &[f64],
    gain: &DMatrix<f64>,
    p_inv: &DMatrix<f64>,
) -> Result<f64, NmpcError> {
    let mut alpha = 1e6_f64;
    let mut limit = |centre: f64, lower: f64, upper: f64, spread: f64| {
        let margin = (upper - centre).min(centre - lower);
        if margin <= 0.0 {
            return Err(NmpcError::NoTerminalSet {
                reason: "the target or its equilibrium input is not strictly inside its box",
            });
        }
        if margin.is_finite() && spread > 0.0 {
            alpha = alpha.min(margin * margin / spread);
        }
        Ok(())
    };
    for j in 0..input.len() {
        let row = gain.row(j);
        let spread = (row * p_inv * row.transpose())[(0, 0)];
        limit(
            input[j],
            design.input_bounds.lower[j],
            design.input_bounds.upper[j],
            spread,
        )?;
    }
    if let Some(b) = design.state_bounds {
        for i in 0..target.len() {
            limit(target[i], b.lower[i], b.upper[i], p_inv[(i, i)])?;
        }
    }
    Ok(alpha)
}

/// Unit directions: the axes, their pairwise diagonals, and 64 fixed
/// pseudo-random ones.
fn sample_directions(n: usize) -> Vec<DVector<f64>> {
    let mut out = Vec::new();
    for i in 0..n {
        for sign in [1.0, -1.0] {
            out.push(DVector::from_fn(n, |k, _| if k == i { sign } else { 0.0 }));
        }
        for j in i + 1..n {
            for (si, sj) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                let v = DVector::from_fn(n, |k, _| {
                    if k == i {
                        si
                    } else if k == j {
                        sj
                    } else {
                        0.0
                    }
                });
                out.push(v.normalize());
            }
        }
    }
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    for _ in 0..64 {
        let v = DVector::from_fn(n, |_, _| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        });
        if v.norm() > 1e-3 {
            out.push(v.normalize());
        }
    }
    out
}

/// The sampled decrease condition on the shells `s α`, `s ∈ {1, ½, ⅒, 1/100}`.
#[allow(clippy::too_many_arguments)]
fn decrease_holds<M: Model>(
    model: &M,
    design: &TerminalDesign<'_>,
    target: &[f64],
    input: &[f64],
    p: &DMatrix<f64>,
    gain: &DMatrix<f64>,
    l_inv_t: &DMatrix<f64>,
    samples: &[DVector<f64>],
    alpha: f64,
) -> bool {
    let (n, m) = (target.len(), input.len());
    let mut rk4 = Rk4::<f64>::new(n);
    let (mut x, mut u) = (vec![0.0; n], vec![0.0; m]);
    for shell in [1.0, 0.5, 0.1, 0.01] {
        for z in samples {
            let delta = l_inv_t * z * (alpha * shell).sqrt();
            let du = gain * &delta;
            for i in 0..n {
                x[i] = target[i] + delta[i];
            }
            for j in 0..m {
                u[j] = input[j] + du[j];
            }
            rk4.period(
                model,
                0.0,
                design.horizon.step,
                design.horizon.substeps,
                &mut x,
                &u,
            );
            let after = DVector::from_fn(n, |i, _| x[i] - target[i]);
            let v_after = (after.transpose() * p * &after)[(0, 0)];
            let v_before = (delta.transpose() * p * &delta)[(0, 0)];
            let stage = (delta.transpose() * design.q * &delta)[(0, 0)]
                + (du.transpose() * design.r * &du)[(0, 0)];
            let excess = v_after - v_before + stage;
            if excess.is_nan() || excess > 0.0 {
                return false;
            }
        }
    }
    true
}
