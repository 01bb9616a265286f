//! `marmot.Nmpc`: the NMPC solver object ([`crate::nmpc`]) with NumPy
//! weights, bounds and results.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::{array, float_array, float_vector, python_shape, MarmotError};
use crate::nmpc::neighbour::NeighbourSpec;
use crate::nmpc::{Nmpc, Spec, Weight};

/// The NMPC solver of one DFHOCP (4.17), built once from an expression
/// model and NumPy weights and bounds; every solve runs in Rust.
#[pyclass(name = "Nmpc", module = "marmot")]
pub(super) struct PyNmpc {
    inner: Nmpc,
}

#[pymethods]
impl PyNmpc {
    /// The DFHOCP of `ẋ = f(x, u)` (one expression per state, as a
    /// tube-nmpc scenario's `[model] f`), built as the tube-nmpc kind builds
    /// an agent's; the inputs `u1…` are as many as `u_min` has bounds.
    /// Weights are a number (times I), a 1-D diagonal or a 2-D
    /// matrix; `Q` and `R` are multiplied by `dt` when `integral`
    /// (`weights.integral`), `P` defaults to `Q`.
    #[new]
    #[pyo3(signature = (model, *, horizon, dt, Q, R, u_min, u_max, P = None, x_min = None,
        x_max = None, target = None, input_reference = None, params = None,
        substeps = 1, integral = true, terminal_scaling = None, position = None, neighbours = 0,
        solver = None))]
    #[allow(clippy::too_many_arguments, non_snake_case)]
    fn new(
        model: Vec<String>,
        horizon: usize,
        dt: f64,
        Q: &Bound<'_, PyAny>,
        R: &Bound<'_, PyAny>,
        u_min: &Bound<'_, PyAny>,
        u_max: &Bound<'_, PyAny>,
        P: Option<&Bound<'_, PyAny>>,
        x_min: Option<&Bound<'_, PyAny>>,
        x_max: Option<&Bound<'_, PyAny>>,
        target: Option<&Bound<'_, PyAny>>,
        input_reference: Option<&Bound<'_, PyAny>>,
        params: Option<std::collections::BTreeMap<String, f64>>,
        substeps: usize,
        integral: bool,
        terminal_scaling: Option<f64>,
        position: Option<Vec<usize>>,
        neighbours: usize,
        solver: Option<std::collections::BTreeMap<String, f64>>,
    ) -> PyResult<PyNmpc> {
        let vector = |name: &str, v: &Bound<'_, PyAny>| float_vector(name, v);
        let optional =
            |name: &str, v: Option<&Bound<'_, PyAny>>| v.map(|v| vector(name, v)).transpose();
        let x_bounds = match (optional("x_min", x_min)?, optional("x_max", x_max)?) {
            (Some(lo), Some(hi)) => Some((lo, hi)),
            (None, None) => None,
            _ => {
                return Err(MarmotError::new_err(
                    "Nmpc: give both x_min and x_max, or neither",
                ))
            }
        };
        let spec = Spec {
            f: model,
            params: params.unwrap_or_default().into_iter().collect(),
            horizon,
            dt,
            substeps,
            q: weight("Q", Q)?,
            r: weight("R", R)?,
            p: P.map(|p| weight("P", p)).transpose()?,
            integral,
            u_min: vector("u_min", u_min)?,
            u_max: vector("u_max", u_max)?,
            x_bounds,
            target: optional("target", target)?,
            input_reference: optional("input_reference", input_reference)?,
            terminal_scaling,
            position,
            neighbours,
            solver: solver.unwrap_or_default().into_iter().collect(),
        };
        let inner = Nmpc::new(&spec).map_err(|e| MarmotError::new_err(format!("Nmpc: {e}")))?;
        Ok(PyNmpc { inner })
    }

    /// Solves from `x0` at `t0`, cold (from the input reference) or from the
    /// `N x m` inputs `warm_start`, keeping the distances (4.16) to
    /// `neighbours`: dicts of `positions` ((K+1) x p, 1 <= K <= N, their
    /// predicted positions), `min_distance` and `max_distance` (either may be
    /// None). Returns a dict: `inputs` (N x m), `states` ((N+1) x n,
    /// predicted), `status`, `iterations` (inner), `outer_iterations`,
    /// `solve_time` (s), `cost` (4.17a), `violation`.
    #[pyo3(signature = (x0, warm_start = None, t0 = 0.0, *, neighbours = None))]
    fn solve<'py>(
        &mut self,
        py: Python<'py>,
        x0: &Bound<'py, PyAny>,
        warm_start: Option<&Bound<'py, PyAny>>,
        t0: f64,
        neighbours: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let x0 = float_vector("x0", x0)?;
        let warm = warm_start
            .map(|w| float_vector("warm_start", w))
            .transpose()?;
        let neighbours = match neighbours {
            Some(given) => given
                .try_iter()?
                .enumerate()
                .map(|(j, nb)| neighbour(j, &nb?))
                .collect::<PyResult<Vec<_>>>()?,
            None => Vec::new(),
        };
        let inner = &mut self.inner;
        let s = py
            .detach(|| inner.solve(&x0, warm.as_deref(), t0, &neighbours))
            .map_err(|e| MarmotError::new_err(format!("solve: {e}")))?;
        let (n, m, steps) = self.inner.dims();
        let numpy = py.import("numpy")?;
        let d = PyDict::new(py);
        d.set_item(
            "inputs",
            array(&numpy, s.inputs.into_iter(), Some((steps, m)))?,
        )?;
        d.set_item(
            "states",
            array(&numpy, s.states.into_iter(), Some((steps + 1, n)))?,
        )?;
        d.set_item("status", s.status)?;
        d.set_item("iterations", s.iterations)?;
        d.set_item("outer_iterations", s.outer_iterations)?;
        d.set_item("solve_time", s.solve_time)?;
        d.set_item("cost", s.cost)?;
        d.set_item("violation", s.violation)?;
        Ok(d)
    }

    /// The cost (4.17a) of the `N x m` inputs `inputs` from `x0` at `t0`.
    #[pyo3(signature = (x0, inputs, t0 = 0.0))]
    fn cost(&mut self, x0: &Bound<'_, PyAny>, inputs: &Bound<'_, PyAny>, t0: f64) -> PyResult<f64> {
        let (x0, u) = (float_vector("x0", x0)?, float_vector("inputs", inputs)?);
        self.inner
            .cost(&x0, &u, t0)
            .map_err(|e| MarmotError::new_err(format!("cost: {e}")))
    }

    /// `(n, m, N)`: states, inputs, horizon steps.
    #[getter]
    fn dims(&self) -> (usize, usize, usize) {
        self.inner.dims()
    }
}

/// `neighbours[j]`: a dict of `positions` (a 2-D array, or its rows
/// flattened), `min_distance` and `max_distance` (optional).
fn neighbour(j: usize, nb: &Bound<'_, PyAny>) -> PyResult<NeighbourSpec> {
    let at = format!("solve: neighbours[{j}]");
    let dict = nb.cast::<PyDict>().map_err(|_| {
        MarmotError::new_err(format!(
            "{at}: a dict of positions, min_distance, max_distance"
        ))
    })?;
    if let Some(key) = dict
        .keys()
        .iter()
        .filter_map(|k| k.extract::<String>().ok())
        .find(|k| !["positions", "min_distance", "max_distance"].contains(&k.as_str()))
    {
        return Err(MarmotError::new_err(format!(
            "{at}: unknown key `{key}` (positions, min_distance, max_distance)"
        )));
    }
    let positions = dict
        .get_item("positions")?
        .ok_or_else(|| MarmotError::new_err(format!("{at}: no positions")))?;
    let numpy = nb.py().import("numpy")?;
    let (_, positions) = float_array(&numpy, &format!("{at}.positions"), &positions)?;
    let distance = |key: &str| -> PyResult<Option<f64>> {
        match dict.get_item(key)? {
            Some(v) if !v.is_none() => Ok(Some(v.extract()?)),
            _ => Ok(None),
        }
    };
    Ok(NeighbourSpec {
        positions,
        min_distance: distance("min_distance")?,
        max_distance: distance("max_distance")?,
    })
}

/// A weight: a number, a 1-D diagonal, or a 2-D matrix.
fn weight(name: &str, values: &Bound<'_, PyAny>) -> PyResult<Weight> {
    let numpy = values.py().import("numpy")?;
    let (shape, flat) = float_array(&numpy, name, values)?;
    match shape.as_slice() {
        [] => Ok(Weight::Scalar(flat[0])),
        [_] => Ok(Weight::Diagonal(flat)),
        [_, cols] => Ok(Weight::Matrix(
            flat.chunks((*cols).max(1)).map(<[f64]>::to_vec).collect(),
        )),
        _ => Err(MarmotError::new_err(format!(
            "Nmpc: {name} has shape {}: give a number, a diagonal (1-D) or a matrix (2-D)",
            python_shape(&shape)
        ))),
    }
}
