//! The NMPC solver as an object: the DFHOCP (4.17) of an expression model
//! (`ẋ = f(x, u)`, the syntax of a tube-nmpc scenario's `[model] f`), built
//! by the tube-nmpc kind's own builder ([`marmot::scenario::tube_nmpc::dfhocp`]),
//! solved by `control`'s engine ([`control::nmpc::solve`]) with the settings
//! the kind uses ([`control::nmpc::SolverSettings::default`]; some may be changed,
//! [`settings`]) and a [`Cache`] kept between solves, as every agent keeps
//! its own. A solve may be given neighbours ([`neighbour`]): the distance
//! constraints (4.16) on the position components.

pub mod neighbour;
pub mod settings;

use control::nmpc::{solve, Bounds, Cache, Dfhocp, Horizon, SolveStatus, WarmStart};
use dynamics::expr::ExprModel;
use dynamics::models::Plant;
use dynamics::Model;
use marmot::scenario::tube_nmpc::{dfhocp, OcpSpec};
use nalgebra::{DMatrix, DVector};

use self::neighbour::NeighbourSpec;
use crate::Error;

/// The most RK4 steps per horizon (`horizon × substeps`), as a scenario's
/// `simulation.max_horizon` default.
pub const MAX_HORIZON: usize = 10_000;

/// A weight as given: a number times `I`, a diagonal, or a matrix by rows.
#[derive(Clone, Debug, PartialEq)]
pub enum Weight {
    /// `s I`.
    Scalar(f64),
    /// `diag(d)`.
    Diagonal(Vec<f64>),
    /// Rows of equal length.
    Matrix(Vec<Vec<f64>>),
}

/// Everything an [`Nmpc`] is built from.
#[derive(Clone, Debug)]
pub struct Spec {
    /// `ẋ = f(x, u)`: one expression per state, over `x1…`, `u1…`, `t`, the parameters.
    pub f: Vec<String>,
    /// Named constants the expressions use.
    pub params: Vec<(String, f64)>,
    /// `N`.
    pub horizon: usize,
    /// `h` (s).
    pub dt: f64,
    /// RK4 substeps per step.
    pub substeps: usize,
    /// `Q`, `R`, `P` (default `P = Q`), times `h` for `Q` and `R` when `integral`.
    pub q: Weight,
    /// The stage input weight.
    pub r: Weight,
    /// The terminal weight.
    pub p: Option<Weight>,
    /// `weights.integral`: the rectangle rule for the integral of (4.17a).
    pub integral: bool,
    /// The input box.
    pub u_min: Vec<f64>,
    /// The input box.
    pub u_max: Vec<f64>,
    /// The state box, if any (infinite entries allowed).
    pub x_bounds: Option<(Vec<f64>, Vec<f64>)>,
    /// `x_d` (default 0).
    pub target: Option<Vec<f64>>,
    /// The input the cost is centred on (default: the equilibrium at the target).
    pub input_reference: Option<Vec<f64>>,
    /// Quasi-infinite terminal ingredients with this scaling, if asked.
    pub terminal_scaling: Option<f64>,
    /// The state components of the position, which the distances to
    /// neighbours (4.16) measure (default: every state).
    pub position: Option<Vec<usize>>,
    /// The most neighbours a solve may be given.
    pub neighbours: usize,
    /// Solver settings changed by name ([`settings::settings`]).
    pub solver: Vec<(String, f64)>,
}

/// One solve's outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// `u_0 … u_{N−1}`, row after row (`N m`).
    pub inputs: Vec<f64>,
    /// The predicted `x_0 … x_N`, row after row (`(N + 1) n`).
    pub states: Vec<f64>,
    /// `converged`, `max_iterations`, `infeasible` or `not_finite`.
    pub status: &'static str,
    /// Inner iterations over all outer ones.
    pub iterations: usize,
    /// Augmented-Lagrangian iterations.
    pub outer_iterations: usize,
    /// Wall-clock seconds of the solve.
    pub solve_time: f64,
    /// The cost (4.17a) of `inputs`.
    pub cost: f64,
    /// The largest constraint violation of `inputs`.
    pub violation: f64,
}

/// A DFHOCP with its plant and solver cache.
pub struct Nmpc {
    plant: Plant,
    ocp: Dfhocp,
    cache: Cache,
    /// [`Spec::neighbours`].
    capacity: usize,
}

impl Nmpc {
    /// Builds the model and the DFHOCP of `spec`.
    ///
    /// # Errors
    /// A message naming the argument: an expression's error (`f[i], column
    /// c`), a weight or bound of the wrong size, or the DFHOCP's own checks
    /// (finite values, `R ≻ 0`, non-empty boxes, ...).
    pub fn new(spec: &Spec) -> Result<Nmpc, Error> {
        let n = spec.f.len();
        let strings: Vec<&str> = spec.f.iter().map(String::as_str).collect();
        // The inputs are those the input box bounds.
        let model = ExprModel::new(n, spec.u_min.len(), &strings, &spec.params)
            .map_err(|e| Error(format!("f: {e}")))?;
        let plant = Plant::FirstOrder(model);
        let m = plant.input_dim();
        let steps = spec.horizon.saturating_mul(spec.substeps);
        if spec.horizon == 0 || spec.substeps == 0 || steps > MAX_HORIZON {
            return Err(Error(format!(
                "horizon {} x substeps {}: need at least 1 each and at most {MAX_HORIZON} RK4 steps",
                spec.horizon, spec.substeps
            )));
        }
        let scale = if spec.integral { spec.dt } else { 1.0 };
        let q = matrix(&spec.q, n, "Q")?;
        let p = spec
            .p
            .as_ref()
            .map_or(Ok(q.clone()), |p| matrix(p, n, "P"))?;
        let (q, r) = (q * scale, matrix(&spec.r, m, "R")? * scale);
        let input_bounds = bounds(&spec.u_min, &spec.u_max, m, "u")?;
        let state_bounds = match &spec.x_bounds {
            Some((lo, hi)) => Some(bounds(lo, hi, n, "x")?),
            None => None,
        };
        let target = spec.target.clone().unwrap_or_else(|| vec![0.0; n]);
        length("target", &target, n)?;
        if let Some(u) = &spec.input_reference {
            length("input_reference", u, m)?;
        }
        let ocp_spec = OcpSpec {
            horizon: Horizon {
                steps: spec.horizon,
                step: spec.dt,
                substeps: spec.substeps,
            },
            target: &target,
            input_reference: spec.input_reference.as_deref(),
            q: &q,
            r: &r,
            p: &p,
            input_bounds: &input_bounds,
            state_bounds: state_bounds.as_ref(),
            terminal_scaling: spec.terminal_scaling,
            position: position(spec.position.as_deref(), n)?,
        };
        let ocp = dfhocp(&plant, &ocp_spec).map_err(|(msg, component)| match component {
            Some(c) => Error(format!("{msg} (f[{c}] = `{}`)", spec.f[c])),
            None => Error(msg),
        })?;
        let settings = settings::settings(&spec.solver)?;
        if spec.neighbours > MAX_NEIGHBOURS {
            return Err(Error(format!(
                "neighbours {}: at most {MAX_NEIGHBOURS}",
                spec.neighbours
            )));
        }
        let cache = Cache::new(&ocp, spec.neighbours, settings);
        Ok(Nmpc {
            plant,
            ocp,
            cache,
            capacity: spec.neighbours,
        })
    }

    /// `(n, m, N)`.
    pub fn dims(&self) -> (usize, usize, usize) {
        let data = self.ocp.data();
        (
            self.ocp.state_dim(),
            self.ocp.input_dim(),
            data.horizon.steps,
        )
    }

    /// Solves from `x0` at time `t0`, cold (from the input reference) or from
    /// the `N m` inputs `warm_start`, keeping the distances to `neighbours`.
    ///
    /// # Errors
    /// `x0` or `warm_start` of the wrong length or not finite; neighbours
    /// as [`neighbour::checked`] refuses them.
    pub fn solve(
        &mut self,
        x0: &[f64],
        warm_start: Option<&[f64]>,
        t0: f64,
        neighbours: &[NeighbourSpec],
    ) -> Result<Solution, Error> {
        let (n, m, steps) = self.dims();
        length("x0", x0, n)?;
        finite("x0", x0)?;
        finite("t0", &[t0])?;
        let warm = match warm_start {
            Some(u) => {
                length("warm_start", u, steps * m)?;
                finite("warm_start", u)?;
                WarmStart::Inputs(u)
            }
            None => WarmStart::Cold,
        };
        let dim = self.ocp.data().position.len();
        let neighbours = neighbour::checked(neighbours, steps, dim, self.capacity)?;
        let problem = control::nmpc::Problem {
            neighbours: &neighbours,
            ..alone(&self.plant, &self.ocp, x0, t0)
        };
        let report = solve(&mut self.cache, &problem, warm);
        Ok(Solution {
            inputs: self.cache.inputs().to_vec(),
            states: self.cache.states().to_vec(),
            status: status_name(&report.status),
            iterations: report.inner_iterations,
            outer_iterations: report.outer_iterations,
            solve_time: report.time.as_secs_f64(),
            cost: report.cost,
            violation: report.violation.max,
        })
    }

    /// The cost (4.17a) of the `N m` inputs `inputs` from `x0` at `t0`,
    /// without any constraint term.
    ///
    /// # Errors
    /// Arguments of the wrong length or not finite.
    pub fn cost(&mut self, x0: &[f64], inputs: &[f64], t0: f64) -> Result<f64, Error> {
        let (n, m, steps) = self.dims();
        length("x0", x0, n)?;
        length("inputs", inputs, steps * m)?;
        for (what, v) in [("x0", x0), ("inputs", inputs), ("t0", &[t0][..])] {
            finite(what, v)?;
        }
        let problem = alone(&self.plant, &self.ocp, x0, t0);
        let mut grad = vec![0.0; inputs.len()];
        Ok(self.cache.objective(&problem, inputs, 0.0, &mut grad))
    }
}

/// The status as `summary.json`'s `solver.statuses` names it.
fn status_name(status: &SolveStatus) -> &'static str {
    match status {
        SolveStatus::Converged => "converged",
        SolveStatus::MaxIterations => "max_iterations",
        SolveStatus::Infeasible { .. } => "infeasible",
        SolveStatus::NotFinite => "not_finite",
    }
}

fn length(what: &str, v: &[f64], expected: usize) -> Result<(), Error> {
    if v.len() == expected {
        Ok(())
    } else {
        Err(Error(format!(
            "{what} has {} entries, need {expected}",
            v.len()
        )))
    }
}

fn finite(what: &str, v: &[f64]) -> Result<(), Error> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(Error(format!("{what}[{i}] is {}, not finite", v[i]))),
        None => Ok(()),
    }
}

/// The most neighbours an [`Nmpc`] may be built for.
pub const MAX_NEIGHBOURS: usize = 1000;

/// The position components: `given`, distinct states of `0..n`, or all.
fn position(given: Option<&[usize]>, n: usize) -> Result<Vec<usize>, Error> {
    let Some(given) = given else {
        return Ok((0..n).collect());
    };
    if given.is_empty() {
        return Err(Error("position: give at least one state component".into()));
    }
    for (i, &c) in given.iter().enumerate() {
        if c >= n {
            return Err(Error(format!(
                "position[{i}] = {c}: not a state component (0 to {})",
                n - 1
            )));
        }
        if given[..i].contains(&c) {
            return Err(Error(format!("position[{i}] = {c}: given twice")));
        }
    }
    Ok(given.to_vec())
}

/// The box `lo ≤ z ≤ hi` of `dim` components.
fn bounds(lo: &[f64], hi: &[f64], dim: usize, what: &str) -> Result<Bounds, Error> {
    length(&format!("{what}_min"), lo, dim)?;
    length(&format!("{what}_max"), hi, dim)?;
    Ok(Bounds::new(lo.to_vec(), hi.to_vec()))
}

/// A weight as a `dim × dim` matrix.
fn matrix(w: &Weight, dim: usize, what: &str) -> Result<DMatrix<f64>, Error> {
    match w {
        Weight::Scalar(s) => Ok(DMatrix::identity(dim, dim) * *s),
        Weight::Diagonal(d) if d.len() == dim => {
            Ok(DMatrix::from_diagonal(&DVector::from_vec(d.clone())))
        }
        Weight::Matrix(rows) if rows.len() == dim && rows.iter().all(|r| r.len() == dim) => Ok(
            DMatrix::from_row_iterator(dim, dim, rows.iter().flatten().copied()),
        ),
        _ => Err(Error(format!(
            "{what}: need a number, {dim} diagonal entries or a {dim} x {dim} matrix"
        ))),
    }
}

/// The DFHOCP (4.17) of `plant` from `x0` at `t0`, with no neighbour.
fn alone<'a>(
    plant: &'a Plant,
    ocp: &'a Dfhocp,
    x0: &'a [f64],
    t0: f64,
) -> control::nmpc::Problem<'a, Plant> {
    control::nmpc::Problem {
        model: plant,
        ocp,
        t0,
        x0,
        neighbours: &[],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Section 4.4 agent of the tube-nmpc template, without the tube.
    fn section_4_4() -> Spec {
        Spec {
            f: vec![
                "(0.1 - 0.1*exp(-x2))/(1 + exp(-x2)) + 0.25*x1^2 + 2*u1".into(),
                "0.25*x1^2 + u2 + 0.1*u2^3".into(),
            ],
            params: Vec::new(),
            horizon: 10,
            dt: 0.1,
            substeps: 1,
            q: Weight::Scalar(0.5),
            r: Weight::Scalar(0.5),
            p: None,
            integral: true,
            u_min: vec![-1.075; 2],
            u_max: vec![1.075; 2],
            x_bounds: Some((vec![-4.7; 2], vec![4.7; 2])),
            target: Some(vec![0.9, -2.8]),
            input_reference: None,
            terminal_scaling: None,
            position: None,
            neighbours: 0,
            solver: Vec::new(),
        }
    }

    #[test]
    fn the_solution_keeps_the_bounds_and_beats_the_reference_input() {
        let mut nmpc = Nmpc::new(&section_4_4()).expect("valid");
        let x0 = [-2.9, -4.0];
        let s = nmpc.solve(&x0, None, 0.0, &[]).expect("solves");
        assert_eq!(s.status, "converged");
        assert!(s.inputs.iter().all(|u| u.abs() <= 1.075 + 1e-9));
        assert_eq!(&s.states[..2], &x0);
        let zero = nmpc.cost(&x0, &[0.0; 20], 0.0).expect("a cost");
        assert!(s.cost < zero, "{} vs {zero}", s.cost);
        let again = nmpc.cost(&x0, &s.inputs, 0.0).expect("a cost");
        assert!(
            (again - s.cost).abs() <= 1e-9 * s.cost.abs().max(1.0),
            "{again} vs {}",
            s.cost
        );
    }

    #[test]
    fn bad_arguments_are_named() {
        let mut spec = section_4_4();
        spec.f[1] = "x1 + v".into();
        let e = Nmpc::new(&spec).err().expect("bad expression").0;
        assert!(e.starts_with("f: "), "{e}");
        let mut spec = section_4_4();
        spec.q = Weight::Diagonal(vec![1.0; 3]);
        let e = Nmpc::new(&spec).err().expect("bad Q").0;
        assert_eq!(e, "Q: need a number, 2 diagonal entries or a 2 x 2 matrix");
        let mut nmpc = Nmpc::new(&section_4_4()).expect("valid");
        let e = nmpc.solve(&[0.0], None, 0.0, &[]).expect_err("short x0").0;
        assert_eq!(e, "x0 has 1 entries, need 2");
        let e = nmpc
            .solve(&[0.0, f64::NAN], None, 0.0, &[])
            .expect_err("NaN")
            .0;
        assert_eq!(e, "x0[1] is NaN, not finite");
        let e = nmpc
            .solve(&[0.0; 2], Some(&[0.0; 3]), 0.0, &[])
            .expect_err("warm")
            .0;
        assert_eq!(e, "warm_start has 3 entries, need 20");
    }

    /// `ẋ = u` in the plane, from the origin to `(2, 0)` in `T = 1 s`.
    fn integrator(neighbours: usize) -> Spec {
        Spec {
            f: vec!["u1".into(), "u2".into()],
            params: Vec::new(),
            horizon: 10,
            dt: 0.1,
            substeps: 1,
            q: Weight::Scalar(1.0),
            r: Weight::Scalar(0.1),
            p: Some(Weight::Scalar(10.0)),
            integral: true,
            u_min: vec![-4.0; 2],
            u_max: vec![4.0; 2],
            x_bounds: None,
            target: Some(vec![2.0, 0.0]),
            input_reference: None,
            terminal_scaling: None,
            position: None,
            neighbours,
            solver: Vec::new(),
        }
    }

    /// The least and the largest distance of the predicted positions
    /// `x_1 … x_N` to `point`.
    fn distances(s: &Solution, point: [f64; 2]) -> (f64, f64) {
        s.states[2..]
            .chunks(2)
            .map(|x| (x[0] - point[0]).hypot(x[1] - point[1]))
            .fold((f64::INFINITY, 0.0), |(lo, hi), d| (lo.min(d), hi.max(d)))
    }

    fn standing(at: [f64; 2], rows: usize) -> Vec<f64> {
        at.iter().copied().cycle().take(2 * rows).collect()
    }

    #[test]
    fn a_neighbour_is_kept_at_its_distances() {
        let obstacle = [1.0, -0.1];
        let mut free = Nmpc::new(&integrator(0)).expect("valid");
        let s = free.solve(&[0.0, 0.0], None, 0.0, &[]).expect("solves");
        assert!(distances(&s, obstacle).0 < 0.5, "the free path passes it");
        let mut nmpc = Nmpc::new(&integrator(2)).expect("valid");
        let avoid = NeighbourSpec {
            positions: standing(obstacle, 11),
            min_distance: Some(0.5),
            max_distance: None,
        };
        let s = nmpc
            .solve(&[0.0, 0.0], None, 0.0, std::slice::from_ref(&avoid))
            .expect("solves");
        assert_eq!(s.status, "converged");
        let (closest, _) = distances(&s, obstacle);
        assert!(closest >= 0.5 - 1e-5, "{closest}");
        // A neighbour staying at the start: the agent stays within 1.2 of it.
        let tether = NeighbourSpec {
            positions: standing([0.0, 0.0], 11),
            min_distance: None,
            max_distance: Some(1.2),
        };
        let s = nmpc
            .solve(&[0.0, 0.0], None, 0.0, &[avoid, tether])
            .expect("solves");
        assert_eq!(s.status, "converged");
        let (_, farthest) = distances(&s, [0.0, 0.0]);
        assert!(farthest <= 1.2 + 1e-5, "{farthest}");
        assert!(distances(&s, obstacle).0 >= 0.5 - 1e-5);
    }

    #[test]
    fn bad_neighbours_and_settings_are_named() {
        let mut nmpc = Nmpc::new(&integrator(1)).expect("valid");
        let nb = |positions: Vec<f64>, min_distance| NeighbourSpec {
            positions,
            min_distance,
            max_distance: Some(3.0),
        };
        let e = |n: &mut Nmpc, given: &[NeighbourSpec]| {
            n.solve(&[0.0; 2], None, 0.0, given).expect_err("refused").0
        };
        let two = [
            nb(standing([1.0, 1.0], 11), None),
            nb(standing([1.0, 1.0], 11), None),
        ];
        assert!(e(&mut nmpc, &two).contains("2 given, the Nmpc was built for at most 1"));
        let short = [nb(vec![1.0, 1.0], None)];
        assert!(e(&mut nmpc, &short).starts_with("neighbours[0]: positions has 2 numbers"));
        let close = [nb(standing([1.0, 1.0], 11), Some(3.0))];
        assert!(e(&mut nmpc, &close).contains("min_distance 3 is not below max_distance 3"));
        let negative = [nb(standing([1.0, 1.0], 11), Some(-1.0))];
        assert!(e(&mut nmpc, &negative).contains("min_distance is -1"));
        let mut spec = integrator(0);
        spec.position = Some(vec![0, 2]);
        let e = Nmpc::new(&spec).err().expect("bad position").0;
        assert_eq!(e, "position[1] = 2: not a state component (0 to 1)");
        spec.position = None;
        spec.solver = vec![("max_inner_iterations".into(), 2.5)];
        let e = Nmpc::new(&spec).err().expect("bad count").0;
        assert!(e.starts_with("solver.max_inner_iterations: 2.5"), "{e}");
        spec.solver = vec![("tol".into(), 1.0)];
        let e = Nmpc::new(&spec).err().expect("unknown").0;
        assert!(e.starts_with("solver: unknown setting `tol`"), "{e}");
    }

    #[test]
    fn solver_settings_change_the_solve() {
        let mut spec = section_4_4();
        let x0 = [-2.9, -4.0];
        let full = Nmpc::new(&spec)
            .expect("valid")
            .solve(&x0, None, 0.0, &[])
            .expect("solves");
        spec.solver = vec![
            ("max_inner_iterations".into(), 1.0),
            ("max_outer_iterations".into(), 1.0),
        ];
        let one = Nmpc::new(&spec)
            .expect("valid")
            .solve(&x0, None, 0.0, &[])
            .expect("solves");
        assert_eq!(full.status, "converged");
        assert_eq!(one.status, "max_iterations");
        assert!(
            one.iterations <= 1 && one.iterations < full.iterations,
            "{} vs {}",
            one.iterations,
            full.iterations
        );
    }
}
