//! The PyO3 bindings: the module `marmot._marmot`, re-exported by the
//! package `marmot` (python/marmot/__init__.py, stubs in `__init__.pyi`).
//!
//! Python objects cross as JSON values ([`to_value`], [`to_py`]), so a word
//! or a scenario table is read exactly as the command line reads its files.
//! Long runs release the interpreter.

use std::path::PathBuf;

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value;

use crate::agents::{self, Agent};
use crate::monitor::{Checker, MAX_WORDS};
use crate::scenario::{self, Scenario, Trace};
use crate::{formula, signals, word, wts, Error};
use marmot::input::log::DEFAULT_MAX_SAMPLES;
use marmot::scenario::RunOptions;

mod automaton;
mod nmpc;

create_exception!(
    marmot,
    MarmotError,
    PyValueError,
    "Bad input: the message is the one `marmot` prints after `error: `, located where it can be."
);

fn raise(e: Error) -> PyErr {
    MarmotError::new_err(e.0)
}

/// A Python object as JSON: dicts (string keys), lists, tuples, strings,
/// numbers, booleans and None are converted directly; anything else goes
/// through Python's `json.dumps`, so what it accepts is accepted.
fn to_value(obj: &Bound<'_, PyAny>) -> PyResult<Value> {
    if obj.is_none() {
        Ok(Value::Null)
    } else if let Ok(b) = obj.cast::<PyBool>() {
        Ok(Value::Bool(b.is_true()))
    } else if let Ok(s) = obj.cast::<PyString>() {
        Ok(Value::String(s.to_str()?.to_string()))
    } else if obj.is_instance_of::<PyInt>() {
        int_value(obj)
    } else if let Ok(x) = obj.cast::<PyFloat>() {
        serde_json::Number::from_f64(x.value())
            .map(Value::Number)
            .ok_or_else(|| {
                MarmotError::new_err(format!("not JSON: {} has no JSON form", x.value()))
            })
    } else if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            map.insert(key, to_value(&v)?);
        }
        Ok(Value::Object(map))
    } else if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let items = obj.try_iter()?.map(|item| to_value(&item?));
        Ok(Value::Array(items.collect::<PyResult<_>>()?))
    } else {
        by_json(obj)
    }
}

/// A Python int as a JSON number (past 64 bits, through `json.dumps`).
fn int_value(obj: &Bound<'_, PyAny>) -> PyResult<Value> {
    if let Ok(i) = obj.extract::<i64>() {
        Ok(Value::from(i))
    } else if let Ok(u) = obj.extract::<u64>() {
        Ok(Value::from(u))
    } else {
        by_json(obj)
    }
}

/// `obj` through Python's `json.dumps` and `serde_json`.
fn by_json(obj: &Bound<'_, PyAny>) -> PyResult<Value> {
    let json = obj.py().import("json")?;
    let text: String = json.call_method1("dumps", (obj,))?.extract()?;
    serde_json::from_str(&text).map_err(|e| MarmotError::new_err(format!("not JSON: {e}")))
}

/// JSON as a Python object.
fn to_py(py: Python<'_>, value: &Value) -> PyResult<Py<PyAny>> {
    let json = py.import("json")?;
    Ok(json.call_method1("loads", (value.to_string(),))?.unbind())
}

/// An MITL formula (Section 2.6), parsed from text as `marmot formula` does.
#[pyclass(name = "Formula", module = "marmot", frozen)]
struct PyFormula {
    inner: mitl::Formula,
}

#[pymethods]
impl PyFormula {
    /// Parses `text`; raises `MarmotError` with a caret under the problem.
    #[new]
    fn new(text: &str) -> PyResult<PyFormula> {
        let inner = formula::parse(text).map_err(raise)?;
        Ok(PyFormula { inner })
    }

    fn __str__(&self) -> String {
        self.inner.to_string()
    }

    fn __repr__(&self) -> String {
        format!("Formula({:?})", self.inner.to_string())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .extract::<PyRef<'_, PyFormula>>()
            .is_ok_and(|o| o.inner == self.inner)
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.inner.hash(&mut h);
        h.finish()
    }

    /// The negation normal form, negations on atoms only, at most
    /// `max_nodes` nodes (`marmot formula --nnf --max-nnf-nodes`).
    #[pyo3(signature = (max_nodes = formula::MAX_NNF_NODES))]
    fn nnf(&self, max_nodes: u64) -> PyResult<PyFormula> {
        let inner = formula::nnf(&self.inner, max_nodes).map_err(raise)?;
        Ok(PyFormula { inner })
    }

    /// The number of nodes of the syntax tree.
    fn size(&self) -> usize {
        self.inner.size()
    }

    /// The nesting depth of the syntax tree.
    fn depth(&self) -> usize {
        self.inner.depth()
    }

    /// The atomic propositions, sorted.
    fn atoms(&self) -> Vec<String> {
        self.inner.atoms().into_iter().map(str::to_string).collect()
    }
}

/// A `Formula`, or a text parsed into one.
fn formula_of(obj: &Bound<'_, PyAny>) -> PyResult<mitl::Formula> {
    if let Ok(f) = obj.extract::<PyRef<'_, PyFormula>>() {
        return Ok(f.inner.clone());
    }
    let text: String = obj.extract()?;
    formula::parse(&text).map_err(raise)
}

/// A formula's monitor under one semantics, built once for many words.
#[pyclass(name = "Monitor", module = "marmot", frozen)]
struct PyMonitor {
    checker: Checker,
}

#[pymethods]
impl PyMonitor {
    /// The monitor of `formula` (a `Formula` or its text) under `semantics`.
    #[new]
    #[pyo3(signature = (formula, semantics = "weak"))]
    fn new(formula: &Bound<'_, PyAny>, semantics: &str) -> PyResult<PyMonitor> {
        let f = formula_of(formula)?;
        let s = formula::semantics(semantics).map_err(raise)?;
        Ok(PyMonitor {
            checker: Checker::new(&f, s),
        })
    }

    /// The verdict on one word: "satisfied", "violated" or "inconclusive".
    fn check(&self, word: &Bound<'_, PyAny>) -> PyResult<&'static str> {
        let value = to_value(word)?;
        let verdict = self.checker.check_json(value).map_err(raise)?;
        Ok(verdict.name())
    }

    /// The verdicts on every word of `words`, at most `max_words` of them.
    #[pyo3(signature = (words, max_words = MAX_WORDS))]
    fn check_batch(
        &self,
        words: &Bound<'_, PyAny>,
        max_words: usize,
    ) -> PyResult<Vec<&'static str>> {
        let values = words.try_iter()?.map(|w| {
            w.and_then(|w| to_value(&w))
                .map_err(|e| Error(e.to_string()))
        });
        let verdicts = self.checker.check_all(values, max_words).map_err(raise)?;
        Ok(verdicts.into_iter().map(mitl::Verdict::name).collect())
    }

    /// The semantics, "weak" or "strict".
    #[getter]
    fn semantics(&self) -> &'static str {
        self.checker.semantics().name()
    }
}

/// The verdict of `formula` under `semantics` on `word` (the JSON word
/// format, or a list of letters for a finite word), on the word of
/// `signals` under `predicates` (as `word_from_signals`), or on the run
/// `run` of the WTS `wts` (the WTS file format as a dict; `--wts --run`).
#[pyfunction]
#[pyo3(signature = (formula, word = None, semantics = "weak", *, signals = None,
    predicates = None, time = "t", max_samples = DEFAULT_MAX_SAMPLES, wts = None, run = None))]
#[allow(clippy::too_many_arguments)]
fn check(
    formula: &Bound<'_, PyAny>,
    word: Option<&Bound<'_, PyAny>>,
    semantics: &str,
    signals: Option<&Bound<'_, PyAny>>,
    predicates: Option<&Bound<'_, PyAny>>,
    time: &str,
    max_samples: usize,
    wts: Option<&Bound<'_, PyAny>>,
    run: Option<&str>,
) -> PyResult<&'static str> {
    let monitor = PyMonitor::new(formula, semantics)?;
    let w = match (word, signals, wts) {
        (Some(w), None, None) => return monitor.check(w),
        (None, Some(s), None) => signal_word(s, predicates, time, max_samples)?,
        (None, None, Some(wts)) => {
            let run = run.ok_or_else(|| MarmotError::new_err("check: wts needs a run"))?;
            wts::run_word(to_value(wts)?, run).map_err(raise)?
        }
        _ => {
            return Err(MarmotError::new_err(
                "check: give one of a word, signals (with predicates), or wts (with run)",
            ))
        }
    };
    Ok(monitor.checker.check(&w).map_err(raise)?.name())
}

/// The timed word of `signals` (a dict of name to a 1-D array of samples,
/// among them the time `time` in seconds, strictly increasing) under
/// `predicates` (a dict of proposition name to a predicate over the
/// signals' names, as `--prop NAME=PREDICATE`), one letter per sample, as
/// `marmot check --log` reads the same numbers in a CSV file; in the JSON
/// word format, times as exact strings.
#[pyfunction]
#[pyo3(signature = (signals, predicates = None, time = "t", max_samples = DEFAULT_MAX_SAMPLES))]
fn word_from_signals(
    py: Python<'_>,
    signals: &Bound<'_, PyAny>,
    predicates: Option<&Bound<'_, PyAny>>,
    time: &str,
    max_samples: usize,
) -> PyResult<Py<PyAny>> {
    let w = signal_word(signals, predicates, time, max_samples)?;
    to_py(py, &word::to_json(&w))
}

/// The timed word of the log file `path` under `predicates` (a dict of
/// proposition name to predicate over its columns), as `marmot check --log
/// PATH --prop NAME=PREDICATE [--topic TOPIC] [--time COLUMN]` reads it: a
/// CSV file timed by its column `time` (default `t`), or the topic `topic`
/// of an MCAP file timed by its log times. In the JSON word format.
#[pyfunction]
#[pyo3(signature = (path, predicates = None, *, topic = None, time = None, max_samples = DEFAULT_MAX_SAMPLES))]
fn word_from_log(
    py: Python<'_>,
    path: std::path::PathBuf,
    predicates: Option<&Bound<'_, PyAny>>,
    topic: Option<&str>,
    time: Option<&str>,
    max_samples: usize,
) -> PyResult<Py<PyAny>> {
    let predicates = predicate_pairs(predicates)?;
    let w = signals::log_word(&path, topic, time, &predicates, max_samples).map_err(raise)?;
    to_py(py, &word::to_json(&w))
}

/// The log file `path` (as `word_from_log` reads it) as a dict of column
/// name to a NumPy array of its samples, with `log_time`, the samples'
/// times in seconds, for an MCAP topic.
#[pyfunction]
#[pyo3(signature = (path, *, topic = None, time = None, max_samples = DEFAULT_MAX_SAMPLES))]
fn read_log<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    topic: Option<&str>,
    time: Option<&str>,
    max_samples: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let log = signals::read_log(&path, topic, time, max_samples).map_err(raise)?;
    let numpy = py.import("numpy")?;
    let dict = PyDict::new(py);
    if log.time_column.is_none() {
        let seconds = log.times.iter().map(mitl::Time::to_f64);
        dict.set_item("log_time", array(&numpy, seconds, None)?)?;
    }
    for (j, name) in log.columns.iter().enumerate() {
        dict.set_item(name, array(&numpy, log.rows.iter().map(|r| r[j]), None)?)?;
    }
    Ok(dict)
}

/// `predicates`' (name, predicate) pairs.
fn predicate_pairs(predicates: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<(String, String)>> {
    match predicates {
        Some(p) => p
            .call_method0("items")?
            .try_iter()?
            .map(|item| item?.extract())
            .collect(),
        None => Ok(Vec::new()),
    }
}

/// [`signals::word_of`] on Python's signals and predicates.
fn signal_word(
    signals: &Bound<'_, PyAny>,
    predicates: Option<&Bound<'_, PyAny>>,
    time: &str,
    max_samples: usize,
) -> PyResult<mitl::TimedWord> {
    let numpy = signals.py().import("numpy")?;
    let mut columns = Vec::new();
    for item in signals.call_method0("items")?.try_iter()? {
        let (name, values): (String, Bound<'_, PyAny>) = item?.extract()?;
        columns.push((name.clone(), samples(&numpy, &name, &values)?));
    }
    let predicates = predicate_pairs(predicates)?;
    signals::word_of(&columns, &predicates, time, max_samples).map_err(raise)
}

/// One signal's samples: a 1-D array of numbers.
fn samples(
    numpy: &Bound<'_, PyModule>,
    name: &str,
    values: &Bound<'_, PyAny>,
) -> PyResult<Vec<f64>> {
    let (shape, flat) = float_array(numpy, &format!("signals: `{name}`"), values)?;
    if shape.len() != 1 {
        return Err(MarmotError::new_err(format!(
            "signals: `{name}` has shape {}, not one sample per entry (1-D)",
            python_shape(&shape)
        )));
    }
    Ok(flat)
}

/// A shape as Python prints it: `(1, 2)`, `(3,)`, `()`.
fn python_shape(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The verdicts of `formula` on every word of `words`; the formula is parsed
/// and its monitor built once.
#[pyfunction]
#[pyo3(signature = (formula, words, semantics = "weak", max_words = MAX_WORDS))]
fn check_batch(
    formula: &Bound<'_, PyAny>,
    words: &Bound<'_, PyAny>,
    semantics: &str,
    max_words: usize,
) -> PyResult<Vec<&'static str>> {
    PyMonitor::new(formula, semantics)?.check_batch(words, max_words)
}

/// Plans a timed-plan problem given as the scenario file's fields (a dict;
/// `kind` may be left out) and returns its `summary.json` as a dict.
#[pyfunction]
#[pyo3(signature = (problem, *, semantics = None, max_states = None, max_memory = None))]
fn plan(
    py: Python<'_>,
    problem: &Bound<'_, PyAny>,
    semantics: Option<&str>,
    max_states: Option<usize>,
    max_memory: Option<usize>,
) -> PyResult<Py<PyAny>> {
    let value = to_value(problem)?;
    let options = run_options(semantics, max_states, max_memory)?;
    let summary = py
        .detach(|| scenario::plan(value, options))
        .map_err(raise)?;
    to_py(py, &summary)
}

/// `marmot run`'s `--semantics`, `--max-states` and `--max-memory` (MiB).
fn run_options(
    semantics: Option<&str>,
    max_states: Option<usize>,
    max_memory: Option<usize>,
) -> PyResult<RunOptions> {
    Ok(RunOptions {
        semantics: semantics
            .map(formula::semantics)
            .transpose()
            .map_err(raise)?,
        max_states,
        max_memory,
        ..RunOptions::default()
    })
}

/// Runs a scenario of any kind, a file path or a dict of its fields, as
/// `marmot run` does; with `out`, writes its files there. Returns the
/// `summary.json` content. `semantics`, `max_states` and `max_memory` are
/// `marmot run`'s options of those names.
#[pyfunction]
#[pyo3(signature = (scenario, out = None, *, semantics = None, max_states = None, max_memory = None))]
fn run(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    out: Option<PathBuf>,
    semantics: Option<&str>,
    max_states: Option<usize>,
    max_memory: Option<usize>,
) -> PyResult<Py<PyAny>> {
    let source = scenario_of(scenario)?;
    let options = run_options(semantics, max_states, max_memory)?;
    let summary = py
        .detach(|| scenario::run(&source, out.as_deref(), options))
        .map_err(raise)?;
    to_py(py, &summary)
}

/// Runs a scenario as `run` does and returns `(summary, traces)`: each trace
/// (a CSV file of `--out` timed by its `t` column, keyed by its path without
/// `.csv`) as a dict of column name to a NumPy `float64` array.
#[pyfunction]
#[pyo3(signature = (scenario, out = None, *, semantics = None, max_states = None, max_memory = None))]
fn run_traces(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    out: Option<PathBuf>,
    semantics: Option<&str>,
    max_states: Option<usize>,
    max_memory: Option<usize>,
) -> PyResult<(Py<PyAny>, Py<PyDict>)> {
    let source = scenario_of(scenario)?;
    let options = run_options(semantics, max_states, max_memory)?;
    let (summary, traces) = py
        .detach(|| scenario::run_with_traces(&source, out.as_deref(), options))
        .map_err(raise)?;
    let numpy = py.import("numpy")?;
    let all = PyDict::new(py);
    for trace in &traces {
        all.set_item(&trace.name, columns(&numpy, trace)?)?;
    }
    Ok((to_py(py, &summary)?, all.unbind()))
}

/// A trace's columns as NumPy arrays.
fn columns<'py>(numpy: &Bound<'py, PyModule>, trace: &Trace) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(numpy.py());
    for (j, name) in trace.columns.iter().enumerate() {
        let column = trace.rows.iter().map(|r| r[j]);
        dict.set_item(name, array(numpy, column, None)?)?;
    }
    Ok(dict)
}

/// `values` as a writable NumPy `float64` array, 1-D or of `shape` (rows,
/// columns), copied out of little-endian bytes.
fn array<'py>(
    numpy: &Bound<'py, PyModule>,
    values: impl Iterator<Item = f64>,
    shape: Option<(usize, usize)>,
) -> PyResult<Bound<'py, PyAny>> {
    let py = numpy.py();
    let bytes: Vec<u8> = values.flat_map(f64::to_le_bytes).collect();
    let flat = numpy
        .call_method1("frombuffer", (PyBytes::new(py, &bytes), "<f8"))?
        .call_method0("copy")?;
    match shape {
        None => Ok(flat),
        Some(shape) => flat.call_method1("reshape", (shape,)),
    }
}

/// Runs a scenario as `run` does and returns `(summary, agents)`: for every
/// robot or agent of the run's CSV traces, keyed by its name, a dict of `t`
/// (1-D), `states`, `inputs`, `errors` and the kind's own groups (2-D, one
/// row per sample), and `columns`, each group's CSV column names.
#[pyfunction]
#[pyo3(signature = (scenario, out = None, *, semantics = None, max_states = None, max_memory = None))]
fn run_agents(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    out: Option<PathBuf>,
    semantics: Option<&str>,
    max_states: Option<usize>,
    max_memory: Option<usize>,
) -> PyResult<(Py<PyAny>, Py<PyDict>)> {
    let source = scenario_of(scenario)?;
    let options = run_options(semantics, max_states, max_memory)?;
    let (summary, agents) = py
        .detach(|| {
            let (summary, traces) = scenario::run_with_traces(&source, out.as_deref(), options)?;
            let kind = summary["kind"].as_str().unwrap_or_default().to_string();
            Ok::<_, Error>((summary, agents::agents(&kind, &traces)?))
        })
        .map_err(raise)?;
    let numpy = py.import("numpy")?;
    let all = PyDict::new(py);
    for agent in &agents {
        all.set_item(&agent.name, agent_dict(&numpy, agent)?)?;
    }
    Ok((to_py(py, &summary)?, all.unbind()))
}

/// One agent's groups as NumPy arrays, and their column names.
fn agent_dict<'py>(numpy: &Bound<'py, PyModule>, agent: &Agent) -> PyResult<Bound<'py, PyDict>> {
    let py = numpy.py();
    let dict = PyDict::new(py);
    let names = PyDict::new(py);
    dict.set_item("t", array(numpy, agent.t.iter().copied(), None)?)?;
    for g in &agent.groups {
        let values = g.rows.iter().flatten().copied();
        let shape = (g.rows.len(), g.columns.len());
        dict.set_item(&g.name, array(numpy, values, Some(shape))?)?;
        names.set_item(&g.name, &g.columns)?;
    }
    dict.set_item("columns", names)?;
    Ok(dict)
}

/// A path (str or path-like) is a file; anything else is the file's fields.
fn scenario_of(scenario: &Bound<'_, PyAny>) -> PyResult<Scenario> {
    match scenario.extract::<PathBuf>() {
        Ok(path) => Ok(Scenario::File(path)),
        Err(_) => Ok(Scenario::Table(to_value(scenario)?)),
    }
}

/// The timed word in the JSON word format, times as exact strings: how
/// Marmot reads `word` (validated).
#[pyfunction]
fn read_word(py: Python<'_>, word: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
    let parsed = word::word(to_value(word)?).map_err(raise)?;
    to_py(py, &word::to_json(&parsed))
}

/// Any array-like of numbers as a flat `f64` vector (NumPy's C order).
fn float_vector(name: &str, values: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let numpy = values.py().import("numpy")?;
    let (_, flat) = float_array(&numpy, name, values)?;
    Ok(flat)
}

/// An array-like of numbers: its shape and its entries in C order.
fn float_array(
    numpy: &Bound<'_, PyModule>,
    name: &str,
    values: &Bound<'_, PyAny>,
) -> PyResult<(Vec<usize>, Vec<f64>)> {
    // `array`, not `ascontiguousarray`: a number stays 0-D.
    let kwargs = PyDict::new(numpy.py());
    kwargs.set_item("dtype", "<f8")?;
    kwargs.set_item("order", "C")?;
    let array = numpy
        .call_method("array", (values,), Some(&kwargs))
        .map_err(|e| MarmotError::new_err(format!("{name}: not numbers: {e}")))?;
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    let bytes: Vec<u8> = array.call_method0("tobytes")?.extract()?;
    let flat = bytes
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap_or_default()))
        .collect();
    Ok((shape, flat))
}

#[pymodule]
#[pyo3(name = "_marmot")]
fn marmot_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("MarmotError", m.py().get_type::<MarmotError>())?;
    m.add_class::<PyFormula>()?;
    m.add_class::<PyMonitor>()?;
    m.add_class::<automaton::PyAutomaton>()?;
    m.add_class::<nmpc::PyNmpc>()?;
    m.add_class::<automaton::Location>()?;
    m.add_class::<automaton::Edge>()?;
    m.add_class::<automaton::Constraint>()?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(check_batch, m)?)?;
    m.add_function(wrap_pyfunction!(automaton::translate, m)?)?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(run_traces, m)?)?;
    m.add_function(wrap_pyfunction!(run_agents, m)?)?;
    m.add_function(wrap_pyfunction!(read_word, m)?)?;
    m.add_function(wrap_pyfunction!(word_from_signals, m)?)?;
    m.add_function(wrap_pyfunction!(word_from_log, m)?)?;
    m.add_function(wrap_pyfunction!(read_log, m)?)?;
    Ok(())
}
