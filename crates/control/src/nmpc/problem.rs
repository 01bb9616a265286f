//! The data of the DFHOCP (4.17): what is fixed for an agent ([`Dfhocp`]),
//! what changes every sampling period ([`Problem`]: time, measured nominal
//! state, neighbours' predicted trajectories).
//!
//! Discretisation (4.17b): piecewise-constant inputs `u_0, …, u_{N-1}` held
//! over steps of length `h`, each step integrated by `substeps` classical RK4
//! steps. Cost (4.17a) as the sum
//! `Σ_{k<N} ‖x_k − x_d‖²_Q + ‖u_k − u_ref‖²_R + ‖x_N − x_d‖²_P`;
//! to approximate the integral of (4.17a) by the rectangle rule pass `h·Q`
//! and `h·R` (see `docs/nmpc.md`). Constraints (4.17c)-(4.17d), imposed at
//! the instants `k = 1, …, N` (the state at `k = 0` is measured): the input
//! box at every `k < N`, the state box, distance constraints to every
//! neighbour's predicted position at the same instant, and the terminal set
//! `‖x_N − x_d‖²_P ≤ level`.

use nalgebra::DMatrix;

use super::error::NmpcError;

/// Horizon `N`, step `h` and RK4 substeps per step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Horizon {
    /// Number of steps `N` (prediction horizon `T = N h`).
    pub steps: usize,
    /// Sampling period `h` (the input is constant over each step).
    pub step: f64,
    /// RK4 substeps per sampling period (at least 1).
    pub substeps: usize,
}

/// A box `lower ≤ z ≤ upper`, componentwise; state bounds may be infinite.
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    /// Lower bounds.
    pub lower: Vec<f64>,
    /// Upper bounds.
    pub upper: Vec<f64>,
}

impl Bounds {
    /// The box `lower ≤ z ≤ upper`.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Self {
        Self { lower, upper }
    }

    /// The symmetric box `|z_i| ≤ bound` in `dim` components.
    pub fn symmetric(dim: usize, bound: f64) -> Self {
        Self::new(vec![-bound; dim], vec![bound; dim])
    }

    /// Projects `z` onto the box.
    pub(crate) fn project(&self, z: &mut [f64]) {
        for (i, zi) in z.iter_mut().enumerate() {
            *zi = zi.clamp(self.lower[i], self.upper[i]);
        }
    }

    fn validate(
        &self,
        what: &'static str,
        dim: usize,
        allow_infinite: bool,
    ) -> Result<(), NmpcError> {
        for (len, expected) in [(self.lower.len(), dim), (self.upper.len(), dim)] {
            if len != expected {
                return Err(NmpcError::Dimension {
                    what,
                    found: len,
                    expected,
                });
            }
        }
        for (component, (&lower, &upper)) in self.lower.iter().zip(&self.upper).enumerate() {
            let bad = |v: f64| v.is_nan() || (!allow_infinite && v.is_infinite());
            if bad(lower) || bad(upper) {
                let value = if bad(lower) { lower } else { upper };
                return Err(NmpcError::BadValue {
                    what,
                    requirement: "finite",
                    value,
                });
            }
            if lower > upper {
                return Err(NmpcError::EmptyBox {
                    what,
                    component,
                    lower,
                    upper,
                });
            }
        }
        Ok(())
    }
}

/// Everything a user states about one agent's DFHOCP (4.17); validated into a
/// [`Dfhocp`] by [`Dfhocp::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct DfhocpData {
    /// Horizon, step and substeps.
    pub horizon: Horizon,
    /// The desired state `x_d` (Section 4.2.2).
    pub target: Vec<f64>,
    /// The input the stage cost is centred on (`0` in (4.17a); the
    /// equilibrium input at `x_d` when `f(x_d, 0) ≠ 0`, see `docs/nmpc.md`).
    pub input_reference: Vec<f64>,
    /// Stage state weight `Q` (symmetric positive semidefinite).
    pub q: DMatrix<f64>,
    /// Stage input weight `R` (symmetric positive definite).
    pub r: DMatrix<f64>,
    /// Terminal weight `P` (symmetric positive semidefinite).
    pub p: DMatrix<f64>,
    /// The tightened input set `Ū` (4.18b), a box.
    pub input_bounds: Bounds,
    /// The tightened state box of `Ē` (4.18a), if any (bounds may be infinite).
    pub state_bounds: Option<Bounds>,
    /// The terminal set `F = {‖x − x_d‖²_P ≤ level}` of (4.17d), if any.
    pub terminal_level: Option<f64>,
    /// The state components that form the position used by the distance
    /// constraints to neighbours (all of them for the agents of Ch. 4).
    pub position: Vec<usize>,
}

/// A validated DFHOCP (4.17) for a model with `n` states and `m` inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Dfhocp {
    pub(crate) data: DfhocpData,
    pub(crate) n: usize,
    pub(crate) m: usize,
}

impl Dfhocp {
    /// Validates `data` for a model with `state_dim` states and `input_dim`
    /// inputs: dimensions, finiteness, non-empty boxes, `Q, P ⪰ 0`, `R ≻ 0`,
    /// `N ≥ 1`, `h > 0`, `substeps ≥ 1`, terminal level `≥ 0`.
    pub fn new(state_dim: usize, input_dim: usize, data: DfhocpData) -> Result<Self, NmpcError> {
        let (n, m) = (state_dim, input_dim);
        let horizon = data.horizon;
        if horizon.steps == 0 || horizon.substeps == 0 {
            return Err(NmpcError::BadValue {
                what: "horizon steps and substeps",
                requirement: "at least 1",
                value: horizon.steps.min(horizon.substeps) as f64,
            });
        }
        if !(horizon.step.is_finite() && horizon.step > 0.0) {
            return Err(NmpcError::BadValue {
                what: "step h",
                requirement: "positive",
                value: horizon.step,
            });
        }
        check_vector("target", &data.target, n)?;
        check_vector("input reference", &data.input_reference, m)?;
        check_weight("Q", &data.q, n, false)?;
        check_weight("R", &data.r, m, true)?;
        check_weight("P", &data.p, n, false)?;
        data.input_bounds.validate("input bounds", m, false)?;
        if let Some(b) = &data.state_bounds {
            b.validate("state bounds", n, true)?;
        }
        if let Some(level) = data.terminal_level {
            if !(level.is_finite() && level >= 0.0) {
                return Err(NmpcError::BadValue {
                    what: "terminal level",
                    requirement: "finite and non-negative",
                    value: level,
                });
            }
        }
        if let Some(&bad) = data.position.iter().find(|&&i| i >= n) {
            return Err(NmpcError::Dimension {
                what: "position index",
                found: bad,
                expected: n,
            });
        }
        Ok(Self { data, n, m })
    }

    /// The validated data.
    pub fn data(&self) -> &DfhocpData {
        &self.data
    }

    /// State dimension `n`.
    pub fn state_dim(&self) -> usize {
        self.n
    }

    /// Input dimension `m`.
    pub fn input_dim(&self) -> usize {
        self.m
    }

    /// Number of decision variables `N m`.
    pub fn decision_dim(&self) -> usize {
        self.data.horizon.steps * self.m
    }
}

fn check_vector(what: &'static str, v: &[f64], dim: usize) -> Result<(), NmpcError> {
    if v.len() != dim {
        return Err(NmpcError::Dimension {
            what,
            found: v.len(),
            expected: dim,
        });
    }
    match v.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(NmpcError::BadValue {
            what,
            requirement: "finite",
            value,
        }),
        None => Ok(()),
    }
}

fn check_weight(
    what: &'static str,
    w: &DMatrix<f64>,
    dim: usize,
    definite: bool,
) -> Result<(), NmpcError> {
    if w.nrows() != dim || w.ncols() != dim {
        let found = if w.nrows() != dim {
            w.nrows()
        } else {
            w.ncols()
        };
        return Err(NmpcError::Dimension {
            what,
            found,
            expected: dim,
        });
    }
    if let Some(&value) = w.iter().find(|x| !x.is_finite()) {
        return Err(NmpcError::BadValue {
            what,
            requirement: "finite",
            value,
        });
    }
    let scale = w.amax().max(1.0);
    let symmetric = (w - w.transpose()).amax() <= 1e-12 * scale;
    let min_eig = w.clone().symmetric_eigenvalues().min();
    let ok = symmetric
        && if definite {
            min_eig > 1e-12 * scale
        } else {
            min_eig >= -1e-12 * scale
        };
    if ok {
        Ok(())
    } else {
        Err(NmpcError::NotDefinite {
            what,
            definiteness: if definite { "definite" } else { "semidefinite" },
        })
    }
}

/// A neighbour's latest predicted trajectory and the distance constraints
/// against it (4.16): collision `‖p − q_k‖ ≥ min_distance` and connectivity
/// `‖p − q_k‖ ≤ max_distance`, imposed at the instants `k = 1, …, K` that
/// the trajectory covers (`K = N` for a whole prediction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbour<'a> {
    /// Predicted positions at `k = 0, …, K`, `1 ≤ K ≤ N`, row after row
    /// (`(K + 1) × position.len()` numbers).
    pub positions: &'a [f64],
    /// Collision radius (sum of the two radii plus the tubes), if constrained.
    pub min_distance: Option<f64>,
    /// Connectivity range (tightened sensing radius), if constrained.
    pub max_distance: Option<f64>,
}

/// One instance of the DFHOCP: the fixed data, the model, and what changed
/// since the last sampling time. Cheap to build every period; borrows all.
pub struct Problem<'a, M> {
    /// The nominal model `f` of (4.17b).
    pub model: &'a M,
    /// The agent's DFHOCP.
    pub ocp: &'a Dfhocp,
    /// The sampling time `t_k` (the model may depend on time).
    pub t0: f64,
    /// The nominal state at `t_k`.
    pub x0: &'a [f64],
    /// The neighbours' predicted trajectories (Remark 4.3).
    pub neighbours: &'a [Neighbour<'a>],
}
