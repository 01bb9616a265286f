//! The solver of the DFHOCP (4.17): an augmented-Lagrangian loop (as in
//! OpEn's ALM) around an inner box-constrained solver ([`InnerSolver`]:
//! projected Gauss–Newton with a Riccati step by default, or PANOC), with
//! gradients from the adjoint sweep, warm starts from the shifted previous
//! solution, and the independent [`super::violation`] check after every
//! solve. The choice and the parameters are measured in `docs/nmpc.md`.
//!
//! Outer iteration `ν`: solve `min_u J(u) + (ρ/2) Σ max(0, g(u) + y/ρ)²` over
//! the input box to tolerance `ε_ν` (from `initial_tolerance` down to
//! `tolerance` by factors of 10, and at most the last violation, so that a
//! nearly feasible point is not solved loosely), update `y ← max(0, y + ρ g)`, stop when
//! `‖max(g, −y/ρ)‖_∞ ≤ constraint_tolerance` at `ε_ν = tolerance`,
//! otherwise multiply `ρ` by `penalty_growth` if the violation did not shrink
//! by `sufficient_decrease`. A penalty at `max_penalty` that still leaves a
//! violation means no feasible point was found.

use std::time::{Duration, Instant};

use dynamics::Model;

use super::adjoint::{Evaluator, Penalty};
use super::constraint::{self, ConstraintId, DistanceForm};
use super::inner::{Objective, StageBox};
use super::panoc::Panoc;
use super::problem::{Dfhocp, Problem};
use super::projected_newton::ProjectedNewton;
use super::riccati::RiccatiStep;
use super::violation::{self, Violation};

/// Which method solves the inner (box-constrained) problems.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InnerSolver {
    /// PANOC with L-BFGS (`nmpc/panoc.rs`): cheap iterations, gradient only.
    Panoc,
    /// Projected Gauss–Newton with a Riccati step over the free inputs
    /// (`nmpc/projected_newton.rs`, `nmpc/riccati.rs`): few, costlier iterations.
    ProjectedGaussNewton,
}

/// Parameters of the solver; the defaults are those measured in `docs/nmpc.md`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// The inner solver.
    pub inner_solver: InnerSolver,
    /// Final tolerance on the fixed-point residual `‖r‖_∞` (projected gradient).
    pub tolerance: f64,
    /// Inner tolerance of the first outer iteration.
    pub initial_tolerance: f64,
    /// Tolerance on the constraint violation (smooth forms and the independent check).
    pub constraint_tolerance: f64,
    /// Inner iterations allowed per outer iteration.
    pub max_inner_iterations: usize,
    /// Outer (multiplier) iterations allowed.
    pub max_outer_iterations: usize,
    /// L-BFGS memory.
    pub lbfgs_memory: usize,
    /// Passes of the Gauss–Newton solver's Riccati step on the penalty
    /// terms' active set (1: the plain Gauss–Newton step; see
    /// `nmpc/riccati.rs`). Gauss–Newton only.
    pub model_passes: usize,
    /// Armijo backtracking trials per Gauss–Newton line search (each one
    /// plain simulation; default 40). With `model_passes`, it bounds the
    /// work of one inner iteration: one simulation with Jacobians, at most
    /// `model_passes + 1` Riccati recursions and `max_backtracks` plain
    /// simulations. A search that runs out ends the inner solve
    /// unconverged. Gauss–Newton only.
    pub max_backtracks: usize,
    /// Penalty `ρ` of the first outer iteration.
    pub initial_penalty: f64,
    /// Factor applied to `ρ` when the violation does not shrink enough.
    pub penalty_growth: f64,
    /// How the distance constraints (4.16) enter the augmented Lagrangian.
    pub distance_form: DistanceForm,
    /// Required shrink factor of the violation between outer iterations.
    pub sufficient_decrease: f64,
    /// Largest penalty; reaching it with a violation left means infeasible.
    pub max_penalty: f64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            inner_solver: InnerSolver::ProjectedGaussNewton,
            tolerance: 1e-6,
            initial_tolerance: 1e-2,
            constraint_tolerance: 1e-6,
            max_inner_iterations: 500,
            max_outer_iterations: 30,
            lbfgs_memory: 10,
            model_passes: 12,
            max_backtracks: 40,
            initial_penalty: 1000.0,
            penalty_growth: 10.0,
            distance_form: DistanceForm::Length,
            sufficient_decrease: 0.25,
            max_penalty: 1e9,
        }
    }
}

/// Where the solver starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WarmStart<'a> {
    /// From `u_k = u_ref` (projected on the box) with zero multipliers.
    Cold,
    /// From the inputs and multipliers left in the cache (after [`Cache::shift`]).
    Previous,
    /// From the given inputs (`N m` numbers) with zero multipliers.
    Inputs(&'a [f64]),
}

/// How a solve ended. A value, not an error: infeasibility is an expected outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SolveStatus {
    /// Stationary to `tolerance` and the independent check found every
    /// constraint satisfied to `constraint_tolerance`.
    Converged,
    /// The iteration budget ran out; see the report's violation.
    MaxIterations,
    /// No feasible point was found (the penalty reached its maximum, or the
    /// solver's point fails the independent check): the worst constraint at
    /// the returned inputs and by how much. A local method cannot prove
    /// infeasibility; this says the solver's point is infeasible.
    Infeasible {
        /// The constraint violated most.
        worst: ConstraintId,
        /// By how much, in its natural units.
        violation: f64,
    },
    /// The model produced non-finite values at the starting point.
    NotFinite,
}

/// The outcome of one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveReport {
    /// How the solve ended.
    pub status: SolveStatus,
    /// The cost (4.17a) of the returned inputs, from the independent re-simulation.
    pub cost: f64,
    /// The independent constraint check of the returned inputs.
    pub violation: Violation,
    /// Fixed-point residual of the last inner solve.
    pub residual: f64,
    /// PANOC iterations over all outer iterations.
    pub inner_iterations: usize,
    /// Augmented-Lagrangian iterations.
    pub outer_iterations: usize,
    /// The final penalty `ρ`.
    pub penalty: f64,
    /// Wall-clock time of the solve, the check included.
    pub time: Duration,
    /// The work done, load-independent (the time is not).
    pub work: SolveWork,
}

/// The work of one solve, in the units its cost is made of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SolveWork {
    /// Plain simulations of the horizon (line-search trials, multiplier
    /// updates).
    pub simulations: usize,
    /// Simulations with Jacobians (one per gradient evaluation).
    pub jacobian_simulations: usize,
    /// Riccati recursions (Gauss–Newton only: up to `model_passes` per
    /// inner iteration).
    pub riccati_recursions: usize,
}

/// Everything a solve needs, allocated once per agent and reused every
/// sampling period: the solution (inputs, multipliers, predicted states) is
/// kept for the next warm start.
#[derive(Debug, Clone)]
pub struct Cache {
    settings: SolverSettings,
    capacity: usize,
    steps: usize,
    solved: bool,
    m: usize,
    inputs: Vec<f64>,
    multipliers: Vec<f64>,
    states: Vec<f64>,
    evaluator: Evaluator,
    riccati: RiccatiStep,
    panoc: Panoc,
    newton: ProjectedNewton,
    constraint_values: Vec<f64>,
}

impl Cache {
    /// A cache for `ocp` with room for `max_neighbours` neighbour trajectories.
    pub fn new(ocp: &Dfhocp, max_neighbours: usize, settings: SolverSettings) -> Self {
        let (n, m, steps) = (ocp.n, ocp.m, ocp.data.horizon.steps);
        let slots = steps * constraint::slots_per_stage(n, max_neighbours);
        let mut inputs = ocp.data.input_reference.repeat(steps);
        for chunk in inputs.chunks_mut(m) {
            ocp.data.input_bounds.project(chunk);
        }
        Self {
            settings,
            capacity: max_neighbours,
            solved: false,
            steps,
            m,
            inputs,
            multipliers: vec![0.0; slots],
            states: vec![0.0; (steps + 1) * n],
            evaluator: Evaluator::new(n, m, steps, max_neighbours, settings.distance_form),
            riccati: RiccatiStep::new(n, m, steps, max_neighbours),
            panoc: Panoc::new(steps * m, settings.lbfgs_memory.max(1)),
            newton: ProjectedNewton::new(
                steps * m,
                settings.model_passes,
                settings.max_backtracks.max(1),
            ),
            constraint_values: vec![0.0; slots],
        }
    }

    /// The solver's parameters.
    pub fn settings(&self) -> &SolverSettings {
        &self.settings
    }

    /// The inputs `u_0, …, u_{N-1}` of the last solve (row after row); `u_0`
    /// is the nominal input `ū(t_k)` to apply.
    pub fn inputs(&self) -> &[f64] {
        &self.inputs
    }

    /// The predicted states `x_0, …, x_N` of the last solve, from the
    /// independent re-simulation: the trajectory to send to the neighbours.
    pub fn states(&self) -> &[f64] {
        &self.states
    }

    /// Writes the predicted positions (the state components
    /// `ocp.data().position`) at `k = 0, …, N` into `out`, row after row: the
    /// data a neighbour's [`super::Neighbour::positions`] expects.
    ///
    /// Panics if `out` does not hold `(N + 1) × position.len()` numbers.
    pub fn predicted_positions(&self, ocp: &Dfhocp, out: &mut [f64]) {
        let position = &ocp.data.position;
        let n = ocp.n;
        assert_eq!(
            out.len(),
            (self.steps + 1) * position.len(),
            "nmpc: position buffer of the wrong length"
        );
        for (k, row) in out.chunks_mut(position.len().max(1)).enumerate() {
            for (o, &i) in row.iter_mut().zip(position) {
                *o = self.states[k * n + i];
            }
        }
    }

    /// Shifts the stored solution one period ahead for the next warm start:
    /// `u_k ← u_{k+1}`, the last input repeated, multipliers shifted likewise.
    pub fn shift(&mut self) {
        let m = self.m;
        // With one step (N = 1) the only input is also the last one: it stays.
        if self.steps > 1 {
            self.inputs.copy_within(m.., 0);
            let len = self.inputs.len();
            self.inputs.copy_within(len - 2 * m..len - m, len - m);
        }
        let per_stage = self.multipliers.len() / self.steps;
        self.multipliers.copy_within(per_stage.., 0);
        let len = self.multipliers.len();
        self.multipliers[len - per_stage..].fill(0.0);
    }

    /// `J(u) + (ρ/2) Σ max(0, g(u))²` at `inputs`, with its gradient by the
    /// adjoint sweep written into `grad` (exposed so that tests can compare it
    /// with finite differences; `penalty = 0` gives the cost (4.17a)).
    pub fn objective<M: Model>(
        &mut self,
        problem: &Problem<'_, M>,
        inputs: &[f64],
        penalty: f64,
        grad: &mut [f64],
    ) -> f64 {
        self.assert_fits(problem);
        self.evaluator.invalidate();
        self.evaluator.value_and_gradient(
            problem,
            inputs,
            Penalty {
                y: None,
                rho: penalty,
            },
            grad,
        )
    }

    fn assert_fits<M: Model>(&self, problem: &Problem<'_, M>) {
        let ocp = problem.ocp;
        assert_eq!(problem.x0.len(), ocp.n, "nmpc: x0 has the wrong length");
        assert!(
            problem.neighbours.len() <= self.capacity,
            "nmpc: more neighbours than the cache holds"
        );
        assert_eq!(
            ocp.data.horizon.steps * ocp.m,
            self.inputs.len(),
            "nmpc: cache built for another DFHOCP"
        );
        let dim = ocp.data.position.len();
        let rows = 2..=ocp.data.horizon.steps + 1;
        for nb in problem.neighbours {
            assert!(
                nb.positions.len() % dim.max(1) == 0
                    && rows.contains(&(nb.positions.len() / dim.max(1))),
                "nmpc: neighbour trajectory of the wrong length"
            );
        }
    }
}

/// Solves the DFHOCP `problem` from `warm_start`, leaving the solution in
/// `cache`. Allocates nothing in the iteration loop (the final check does,
/// inside [`dynamics::rk4_step`]). Cost per inner iteration: one simulation
/// with Jacobians (vector duals, 8 columns per pass) and one adjoint sweep,
/// plus, for the Gauss–Newton solver, one Riccati recursion
/// `O(N (n³ + n² m + m³))` per pass on the penalty terms, and one plain
/// simulation per line-search trial.
///
/// Panics if the problem does not fit the cache (misuse).
pub fn solve<M: Model>(
    cache: &mut Cache,
    problem: &Problem<'_, M>,
    warm_start: WarmStart<'_>,
) -> SolveReport {
    let start = Instant::now();
    cache.assert_fits(problem);
    cache.evaluator.invalidate();
    let work_before = cache.work();
    let s = cache.settings;
    match warm_start {
        WarmStart::Cold => {
            for chunk in cache.inputs.chunks_mut(cache.m) {
                chunk.copy_from_slice(&problem.ocp.data.input_reference);
            }
            cache.multipliers.fill(0.0);
        }
        WarmStart::Previous => {}
        WarmStart::Inputs(u) => {
            cache.inputs.copy_from_slice(u);
            cache.multipliers.fill(0.0);
        }
    }
    let constrained = has_general_constraints(problem);
    // A warm start keeps the previous multipliers, which are already close:
    // it starts at the final inner tolerance (keeping the previous, possibly
    // large, penalty too was measured to hurt: docs/nmpc.md).
    let warm = matches!(warm_start, WarmStart::Previous) && cache.solved;
    let mut rho = if constrained { s.initial_penalty } else { 0.0 };
    let mut tolerance = if constrained && !warm {
        s.initial_tolerance.max(s.tolerance)
    } else {
        s.tolerance
    };
    let (mut inner, mut outer, mut residual) = (0, 0, f64::INFINITY);
    let mut previous_violation = f64::INFINITY;
    let mut outcome = Outcome::Budget;
    let bounds = StageBox(&problem.ocp.data.input_bounds);
    while outer < s.max_outer_iterations {
        outer += 1;
        let Cache {
            evaluator,
            riccati,
            panoc,
            newton,
            inputs,
            multipliers,
            ..
        } = cache;
        let mut objective = Objective {
            evaluator,
            riccati,
            problem,
            penalty: Penalty {
                y: Some(&multipliers[..]),
                rho,
            },
        };
        let budget = s.max_inner_iterations;
        let result = match s.inner_solver {
            InnerSolver::Panoc => panoc.solve(bounds, inputs, tolerance, budget, &mut objective),
            InnerSolver::ProjectedGaussNewton => {
                newton.solve(bounds, inputs, tolerance, budget, &mut objective)
            }
        };
        inner += result.iterations;
        residual = result.residual;
        if !result.finite {
            outcome = Outcome::NotFinite;
            break;
        }
        if !constrained {
            outcome = if result.converged {
                Outcome::Stationary
            } else {
                Outcome::Budget
            };
            break;
        }
        let violation = cache.update_multipliers(problem, rho);
        if violation <= s.constraint_tolerance && tolerance <= s.tolerance && result.converged {
            outcome = Outcome::Stationary;
            break;
        }
        if violation > s.constraint_tolerance && rho >= s.max_penalty && result.converged {
            outcome = Outcome::PenaltyExhausted;
            break;
        }
        if violation > s.sufficient_decrease * previous_violation {
            rho = (rho * s.penalty_growth).min(s.max_penalty);
        }
        previous_violation = violation;
        tolerance = (tolerance * 0.1).min(violation).max(s.tolerance);
    }
    cache.solved = true;
    let mut report = finish(cache, problem, outcome, residual, inner, outer, rho, start);
    let work = cache.work();
    report.work = SolveWork {
        simulations: work.simulations - work_before.simulations,
        jacobian_simulations: work.jacobian_simulations - work_before.jacobian_simulations,
        riccati_recursions: work.riccati_recursions - work_before.riccati_recursions,
    };
    report
}

/// Why the outer loop stopped.
enum Outcome {
    Stationary,
    PenaltyExhausted,
    Budget,
    NotFinite,
}

impl Cache {
    /// The work counted since the cache was built.
    fn work(&self) -> SolveWork {
        SolveWork {
            simulations: self.evaluator.simulations[0],
            jacobian_simulations: self.evaluator.simulations[1],
            riccati_recursions: self.riccati.recursions,
        }
    }

    /// Evaluates the constraints at the current inputs, returns the ALM
    /// violation `‖max(g, −y/ρ)‖_∞` and updates `y ← max(0, y + ρ g)`.
    fn update_multipliers<M: Model>(&mut self, problem: &Problem<'_, M>, rho: f64) -> f64 {
        let ocp = problem.ocp;
        let n = ocp.n;
        self.evaluator.rollout(problem, &self.inputs, false);
        let per_stage = constraint::slots_per_stage(n, self.capacity);
        self.constraint_values.fill(f64::NEG_INFINITY);
        for k in 1..=self.steps {
            let values = &mut self.constraint_values[(k - 1) * per_stage..k * per_stage];
            let x = &self.evaluator.x[k * n..(k + 1) * n];
            constraint::for_each(
                ocp,
                problem.neighbours,
                self.capacity,
                self.settings.distance_form,
                k,
                x,
                |slot, _, g, _| values[slot] = g,
            );
        }
        let mut violation: f64 = 0.0;
        for (y, &g) in self.multipliers.iter_mut().zip(&self.constraint_values) {
            if g == f64::NEG_INFINITY {
                *y = 0.0;
                continue;
            }
            violation = violation.max(g.max(-*y / rho));
            *y = (*y + rho * g).max(0.0);
        }
        if violation.is_nan() {
            f64::INFINITY
        } else {
            violation
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn finish<M: Model>(
    cache: &mut Cache,
    problem: &Problem<'_, M>,
    outcome: Outcome,
    residual: f64,
    inner_iterations: usize,
    outer_iterations: usize,
    penalty: f64,
    start: Instant,
) -> SolveReport {
    let violation = violation::check(problem, &cache.inputs, &mut cache.states);
    let cost = violation::cost(problem, &cache.inputs, &cache.states);
    let feasible = violation.max <= cache.settings.constraint_tolerance;
    let infeasible = || SolveStatus::Infeasible {
        worst: violation.worst.unwrap_or(ConstraintId::Terminal),
        violation: violation.max,
    };
    let status = match outcome {
        Outcome::NotFinite => SolveStatus::NotFinite,
        Outcome::Stationary if feasible => SolveStatus::Converged,
        Outcome::Stationary | Outcome::PenaltyExhausted => infeasible(),
        Outcome::Budget => SolveStatus::MaxIterations,
    };
    SolveReport {
        status,
        cost,
        violation,
        residual,
        inner_iterations,
        outer_iterations,
        penalty,
        time: start.elapsed(),
        work: SolveWork::default(),
    }
}

/// Whether any smooth constraint (state box, neighbours, terminal set) is present.
fn has_general_constraints<M>(problem: &Problem<'_, M>) -> bool {
    let d = &problem.ocp.data;
    let boxed = d
        .state_bounds
        .as_ref()
        .is_some_and(|b| b.lower.iter().chain(&b.upper).any(|v| v.is_finite()));
    let coupled = problem
        .neighbours
        .iter()
        .any(|nb| nb.min_distance.is_some() || nb.max_distance.is_some());
    boxed || coupled || d.terminal_level.is_some()
}
