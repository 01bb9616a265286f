//! The automaton of a formula (Def. 2.15) from Python: its texts, and its
//! locations, edges and constraints as objects read off the JSON of
//! `marmot translate --to json`.

use pyo3::prelude::*;
use serde_json::Value;

use super::{formula_of, raise, to_py, to_value};
use crate::automaton::Automaton;
use crate::formula;

/// The timed Büchi automaton of a formula (Def. 2.15).
#[pyclass(name = "Automaton", module = "marmot", frozen)]
pub(super) struct PyAutomaton {
    inner: Automaton,
    /// `inner.json()`, which the Python objects are read from.
    json: Value,
}

#[pymethods]
impl PyAutomaton {
    /// An automaton read back from `json()`'s dict (or its JSON text).
    #[staticmethod]
    fn from_json(json: &Bound<'_, PyAny>) -> PyResult<PyAutomaton> {
        let value = match json.extract::<String>() {
            Ok(text) => serde_json::from_str(&text)
                .map_err(|e| raise(crate::Error(format!("automaton: {e}"))))?,
            Err(_) => to_value(json)?,
        };
        let inner = Automaton::from_json(value).map_err(raise)?;
        let json = inner.json().map_err(raise)?;
        Ok(PyAutomaton { inner, json })
    }

    /// Graphviz DOT text (`marmot translate --to dot`).
    fn dot(&self) -> String {
        self.inner.dot()
    }

    /// TChecker input, the system named `name` (`marmot translate --to tck`).
    #[pyo3(signature = (name = "mitl"))]
    fn tchecker(&self, name: &str) -> PyResult<String> {
        self.inner.tchecker(name).map_err(raise)
    }

    /// The automaton as a dict (`marmot translate --to json`).
    fn json(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_py(py, &self.json)
    }

    /// Counts: locations, edges, clocks, largest_constant, acceptance_sets.
    fn stats(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_py(py, &self.inner.stats())
    }

    /// The atomic propositions the letters speak of, sorted.
    #[getter]
    fn atoms(&self) -> Vec<String> {
        strings(&self.json["atoms"])
    }

    /// The clocks, by name.
    #[getter]
    fn clocks(&self) -> Vec<String> {
        strings(&self.json["clocks"])
    }

    /// The locations, by id.
    #[getter]
    fn locations(&self) -> Vec<Location> {
        items(&self.json["locations"])
            .map(|l| Location {
                id: index(&l["id"]),
                name: l["name"].as_str().unwrap_or_default().to_string(),
                initial: l["initial"].as_bool().unwrap_or(false),
                invariant: constraints(&l["invariant"]),
            })
            .collect()
    }

    /// The ids of the initial locations.
    #[getter]
    fn initial(&self) -> Vec<usize> {
        self.locations()
            .iter()
            .filter(|l| l.initial)
            .map(|l| l.id)
            .collect()
    }

    /// The edges, in order (an edge's position is its id in `acceptance`).
    #[getter]
    fn edges(&self) -> Vec<Edge> {
        items(&self.json["edges"])
            .map(|e| Edge {
                source: index(&e["source"]),
                target: index(&e["target"]),
                present: strings(&e["letter"]["present"]),
                absent: strings(&e["letter"]["absent"]),
                guard: constraints(&e["guard"]),
                resets: strings(&e["resets"]),
            })
            .collect()
    }

    /// The generalized Büchi acceptance (Def. 2.15): per set, its kind
    /// (`"edges"` or `"locations"`) and the ids of its members; a run is
    /// accepting when it meets every set infinitely often.
    #[getter]
    fn acceptance(&self) -> Vec<(String, Vec<usize>)> {
        items(&self.json["acceptance"])
            .map(|a| {
                let members = items(&a["members"]).map(index).collect();
                (a["kind"].as_str().unwrap_or_default().to_string(), members)
            })
            .collect()
    }
}

/// A location of an [`PyAutomaton`]: `marmot translate --to json`'s entry.
#[pyclass(name = "Location", module = "marmot", frozen, get_all)]
#[derive(Clone)]
pub(super) struct Location {
    /// Its index in `locations`.
    id: usize,
    /// What it remembers of the formula, as a text.
    name: String,
    /// Whether runs may start here.
    initial: bool,
    /// The clock constraints that must hold while in it.
    invariant: Vec<Constraint>,
}

#[pymethods]
impl Location {
    fn __repr__(&self) -> String {
        format!(
            "Location(id={}, name={:?}, initial={})",
            self.id, self.name, self.initial
        )
    }
}

/// An edge: on a letter with every `present` and no `absent` proposition,
/// when every `guard` constraint holds, resetting `resets`.
#[pyclass(name = "Edge", module = "marmot", frozen, get_all)]
#[derive(Clone)]
pub(super) struct Edge {
    source: usize,
    target: usize,
    present: Vec<String>,
    absent: Vec<String>,
    guard: Vec<Constraint>,
    resets: Vec<String>,
}

#[pymethods]
impl Edge {
    fn __repr__(&self) -> String {
        let guard: Vec<String> = self.guard.iter().map(Constraint::__str__).collect();
        format!(
            "Edge({} -> {}, present={:?}, absent={:?}, guard=[{}], resets={:?})",
            self.source,
            self.target,
            self.present,
            self.absent,
            guard.join(", "),
            self.resets
        )
    }
}

/// A clock constraint `clock op bound`, the bound an exact rational as text.
#[pyclass(name = "Constraint", module = "marmot", frozen, get_all)]
#[derive(Clone)]
pub(super) struct Constraint {
    clock: String,
    op: String,
    bound: String,
}

#[pymethods]
impl Constraint {
    fn __str__(&self) -> String {
        format!("{} {} {}", self.clock, self.op, self.bound)
    }

    fn __repr__(&self) -> String {
        format!("Constraint({:?})", self.__str__())
    }
}

fn items(v: &Value) -> impl Iterator<Item = &Value> {
    v.as_array().into_iter().flatten()
}

fn strings(v: &Value) -> Vec<String> {
    items(v)
        .filter_map(Value::as_str)
        .map(str::to_string)
        .collect()
}

fn index(v: &Value) -> usize {
    v.as_u64()
        .and_then(|i| usize::try_from(i).ok())
        .unwrap_or_default()
}

fn constraints(v: &Value) -> Vec<Constraint> {
    items(v)
        .map(|c| Constraint {
            clock: c["clock"].as_str().unwrap_or_default().to_string(),
            op: c["op"].as_str().unwrap_or_default().to_string(),
            bound: match &c["bound"] {
                Value::String(s) => s.clone(),
                other => other.to_string(),
            },
        })
        .collect()
}

/// Translates `formula` under `semantics` into its automaton.
#[pyfunction]
#[pyo3(signature = (formula, semantics = "weak"))]
pub(super) fn translate(formula: &Bound<'_, PyAny>, semantics: &str) -> PyResult<PyAutomaton> {
    let f = formula_of(formula)?;
    let s = formula::semantics(semantics).map_err(raise)?;
    let inner = Automaton::new(&f, s).map_err(raise)?;
    let json = inner.json().map_err(raise)?;
    Ok(PyAutomaton { inner, json })
}
