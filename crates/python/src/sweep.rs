//! `sweep` and `merge`: grids of runs on all cores, the interpreter released, shards for
//! distributed engines (Dask, Slurm) joined back into the single-process result.

use clap::ValueEnum;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;
use rotpend_app::metric::Metric;
use rotpend_scenario::keys::{self, Key};

use crate::errors::{ScenarioError, bad_input, failed};
use crate::interrupt::interruptible;
use crate::scenario::Scenario;

/// Most grid points one sweep may have (as `rotpend sweep`).
const MAX_POINTS: usize = 100_000_000;

/// Part `k` of `n` of a sweep (or all of it): the values of the grid points it ran.
#[pyclass(module = "rotpend", frozen)]
#[derive(Debug, Clone)]
pub struct SweepPart {
    /// The metric's name.
    #[pyo3(get)]
    metric: String,
    /// The grid's keys, in axis order.
    #[pyo3(get)]
    keys: Vec<String>,
    /// The grid's shape, `(n0, n1, …)`.
    #[pyo3(get)]
    shape: Vec<usize>,
    /// `(k, n)`, or `None` for a whole sweep.
    #[pyo3(get)]
    shard: Option<(usize, usize)>,
    /// The axis values, to check that parts belong together.
    axes: Vec<Vec<f64>>,
    /// The scenario's TOML, likewise.
    scenario: String,
    /// Flat grid indices (the first axis fastest), ascending.
    indices: Vec<u64>,
    /// Their values: a number, or the outcome label for `final-state`.
    values: Vec<Value>,
}

#[derive(Debug, Clone, PartialEq)]
enum Value {
    Number(f64),
    Label(String),
}

impl SweepPart {
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("metric", &self.metric)?;
        d.set_item("keys", &self.keys)?;
        d.set_item("shape", &self.shape)?;
        d.set_item("shard", self.shard)?;
        d.set_item("axes", &self.axes)?;
        d.set_item("scenario", &self.scenario)?;
        d.set_item("indices", &self.indices)?;
        d.set_item("values", values_list(py, &self.values)?)?;
        Ok(d)
    }

    fn same_sweep(&self, other: &SweepPart) -> bool {
        (&self.metric, &self.keys, &self.shape, &self.axes, &self.scenario)
            == (&other.metric, &other.keys, &other.shape, &other.axes, &other.scenario)
    }
}

#[pymethods]
impl SweepPart {
    /// Flat grid indices (first axis fastest) of the points in this part.
    #[getter]
    fn indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        PyArray1::from_slice(py, &self.indices)
    }

    /// The values, in the order of `indices`: floats, or outcome labels for `final-state`.
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        values_list(py, &self.values)
    }

    fn __repr__(&self) -> String {
        let shard = self.shard.map_or("whole".to_string(), |(k, n)| format!("shard {k}/{n}"));
        format!(
            "SweepPart({}, {} over {:?}, {} of {} points)",
            shard,
            self.metric,
            self.keys,
            self.values.len(),
            self.shape.iter().product::<usize>()
        )
    }

    /// Pickling, so that parts travel between processes (Dask, multiprocessing).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyDict>,))> {
        let rebuild = py.import("rotpend._rotpend")?.getattr("_part_from_state")?;
        Ok((rebuild, (self.state(py)?,)))
    }
}

fn values_list<'py>(py: Python<'py>, values: &[Value]) -> PyResult<Bound<'py, PyAny>> {
    if values.iter().all(|v| matches!(v, Value::Number(_))) {
        let numbers: Vec<f64> = values.iter().map(|v| if let Value::Number(x) = v { *x } else { f64::NAN }).collect();
        return Ok(PyArray1::from_vec(py, numbers).into_any());
    }
    let labels: Vec<String> = values
        .iter()
        .map(|v| match v {
            Value::Label(s) => s.clone(),
            Value::Number(x) => x.to_string(),
        })
        .collect();
    Ok(PyList::new(py, labels)?.into_any())
}

/// The metric's value at one point: the last CSV column, as a number or a label.
fn value_of(metric: Metric, columns: &str) -> Value {
    let last = columns.rsplit(',').next().unwrap_or("");
    if metric.is_categorical() {
        Value::Label(last.to_string())
    } else {
        Value::Number(last.parse().unwrap_or(f64::NAN))
    }
}

/// The grid's axes: `(key, values)` in the dict's order.
fn axes(grid: &Bound<'_, PyDict>) -> PyResult<Vec<(&'static Key, Vec<f64>)>> {
    let mut out = Vec::new();
    for (k, v) in grid.iter() {
        let key: String = k.extract()?;
        let found = keys::find_number(&key).map_err(|e| bad_input(anyhow::anyhow!("grid: {e}")))?;
        let values: Vec<f64> =
            v.extract().map_err(|_| ScenarioError::new_err(format!("grid: {key}: give a sequence of numbers")))?;
        if values.is_empty() || values.iter().any(|x| !x.is_finite()) {
            return Err(ScenarioError::new_err(format!("grid: {key}: give at least one value, all finite")));
        }
        out.push((found, values));
    }
    if out.is_empty() || out.len() > 3 {
        return Err(ScenarioError::new_err(format!("grid: give one to three keys (got {})", out.len())));
    }
    Ok(out)
}

/// The keys and values of flat index `index` (the first axis fastest).
fn point(axes: &[(&'static Key, Vec<f64>)], index: u64) -> Vec<(&'static Key, f64)> {
    let mut rest = index as usize;
    axes.iter()
        .map(|(k, values)| {
            let i = rest % values.len();
            rest /= values.len();
            (*k, values[i])
        })
        .collect()
}

/// Runs `scenario` at every point of `grid` (a dict of key → values, e.g. two `np.linspace`)
/// and records `metric` (`final-state`, `flip-time`, `lyapunov`, `jacobi-drift`, as `rotpend
/// sweep`). `t_end` overrides the run length; `threads` defaults to all cores; `shard=(k, n)`
/// runs every n-th point from the k-th (1-based) for `merge`. Returns a `SweepPart`.
#[pyfunction]
#[pyo3(signature = (scenario, grid, metric, t_end=None, threads=None, shard=None))]
pub fn sweep(
    py: Python<'_>,
    scenario: &Scenario,
    grid: &Bound<'_, PyDict>,
    metric: &str,
    t_end: Option<f64>,
    threads: Option<usize>,
    shard: Option<(usize, usize)>,
) -> PyResult<SweepPart> {
    let metric = Metric::from_str(metric, true).map_err(|_| {
        ScenarioError::new_err(format!(
            "metric: unknown metric \"{metric}\" (use final-state, flip-time, lyapunov or jacobi-drift)"
        ))
    })?;
    let axes = axes(grid)?;
    let base = match t_end {
        Some(t) => scenario.with_overrides(vec![("simulate.t_end".into(), format!("{t:?}"))])?.resolved,
        None => scenario.resolved.clone(),
    };
    let total =
        axes.iter().map(|(_, v)| v.len()).try_fold(1usize, |a, n| a.checked_mul(n)).filter(|t| *t <= MAX_POINTS);
    let total = total.ok_or_else(|| ScenarioError::new_err(format!("grid: more than {MAX_POINTS} points")))?;
    if let Some((k, n)) = shard
        && (n == 0 || k == 0 || k > n)
    {
        return Err(ScenarioError::new_err(format!("shard: need 1 ≤ k ≤ n (got ({k}, {n}))")));
    }
    if threads == Some(0) {
        return Err(ScenarioError::new_err("threads: must be at least 1"));
    }
    for corner in [0, total as u64 - 1] {
        base.with_numbers(&point(&axes, corner)).map_err(|e| bad_input(anyhow::anyhow!("grid: {e}")))?;
    }
    // The CLI's refusal (dry friction, a varying drive), naming the argument, at every value of
    // every axis (a Python axis need not be monotonic, so its ends do not bound it).
    for (key, values) in &axes {
        for &v in values {
            let s = base.with_numbers(&[(*key, v)]).map_err(|e| bad_input(anyhow::anyhow!("grid: {e}")))?;
            metric
                .check_applies(&s)
                .map_err(|e| bad_input(anyhow::anyhow!("{}", e.to_string().replacen("--metric ", "metric=", 1))))?;
        }
    }
    // A sweep that would run on SIMD lanes but for its integrator (the report's presets name
    // dop853) says so, as `rotpend sweep` does: a `UserWarning` at the caller's line.
    let keys: Vec<String> = axes.iter().map(|(k, _)| k.path.to_string()).collect();
    let how = "scenario.with_({\"simulate.integrator\": \"auto\"})";
    if let Some(note) = metric.lanes_hint(&base, &keys, how) {
        let note = std::ffi::CString::new(note).map_err(failed)?;
        PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyUserWarning>(), &note, 2)?;
    }
    let indices: Vec<u64> =
        (0..total as u64).filter(|i| shard.is_none_or(|(k, n)| (*i as usize) % n == k - 1)).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads.unwrap_or(0)).build().map_err(failed)?;
    // Points in batches on SIMD lanes where the metric and the scenario allow it (the same
    // values, bit for bit), one by one otherwise; a batch checks for Ctrl-C before it starts.
    let batch = metric.batch_size(&base);
    let scenario_at = |i: u64| base.with_numbers(&point(&axes, i)).map_err(|e| Some(format!("grid point {i}: {e}")));
    let value = |i: u64, columns: anyhow::Result<String>| -> Result<Value, Option<String>> {
        let columns = columns.map_err(|e| Some(format!("grid point {i}: {e:#}")))?;
        Ok(value_of(metric, &columns))
    };
    let values: Result<Vec<Value>, Option<String>> = interruptible(py, |cancel| {
        pool.install(|| {
            if batch == 1 {
                // Point by point, without a batch's vectors (as `rotpend sweep` does).
                return indices
                    .par_iter()
                    .map(|&i| {
                        if cancel.requested() {
                            return Err(None);
                        }
                        value(i, metric.evaluate(&scenario_at(i)?))
                    })
                    .collect();
            }
            let batches: Result<Vec<Vec<Value>>, Option<String>> = indices
                .par_chunks(batch)
                .map(|batch| {
                    if cancel.requested() {
                        return Err(None);
                    }
                    let scenarios = batch.iter().map(|&i| scenario_at(i)).collect::<Result<Vec<_>, _>>()?;
                    batch.iter().zip(metric.evaluate_batch(&base, &scenarios)).map(|(&i, c)| value(i, c)).collect()
                })
                .collect();
            batches.map(|v| v.into_iter().flatten().collect())
        })
    })?;
    let values = match values {
        Ok(v) => v,
        Err(None) => return Err(failed(anyhow::anyhow!("interrupted"))),
        Err(Some(message)) => return Err(crate::errors::IntegrationError::new_err(message)),
    };
    Ok(SweepPart {
        metric: metric.name().into(),
        keys: axes.iter().map(|(k, _)| k.path.to_string()).collect(),
        shape: axes.iter().map(|(_, v)| v.len()).collect(),
        shard,
        axes: axes.into_iter().map(|(_, v)| v).collect(),
        scenario: base.to_toml().map_err(failed)?,
        indices,
        values,
    })
}

/// A part as the user made it: `shard=(k, n)`, or the whole sweep.
fn shard_name(shard: Option<(usize, usize)>) -> String {
    match shard {
        Some((k, n)) => format!("shard=({k}, {n})"),
        None => "(the whole sweep)".into(),
    }
}

/// Joins the parts of one sweep (each shard once) into flat values over the whole grid (first
/// axis fastest): a float array, or a list of labels for `final-state`.
#[pyfunction]
pub fn merge<'py>(py: Python<'py>, parts: Vec<Bound<'py, SweepPart>>) -> PyResult<Bound<'py, PyAny>> {
    let parts: Vec<SweepPart> = parts.iter().map(|p| p.get().clone()).collect();
    let Some(first) = parts.first() else { return Err(ScenarioError::new_err("merge: no parts given")) };
    let total: usize = first.shape.iter().product();
    let mut slots: Vec<Option<Value>> = vec![None; total];
    let mut seen = Vec::new();
    for p in &parts {
        if !p.same_sweep(first) {
            return Err(ScenarioError::new_err("merge: the parts belong to different sweeps"));
        }
        let shard_ok = match (p.shard, first.shard) {
            (Some((k, n)), Some((_, n0))) => n == n0 && 1 <= k && k <= n,
            (None, None) => true,
            _ => false,
        };
        if !shard_ok || p.indices.len() != p.values.len() || p.indices.iter().any(|i| *i as usize >= total) {
            return Err(ScenarioError::new_err(format!(
                "merge: part {} is not a shard of this sweep",
                shard_name(p.shard)
            )));
        }
        if seen.contains(&p.shard) {
            return Err(ScenarioError::new_err(format!("merge: part {} given twice", shard_name(p.shard))));
        }
        seen.push(p.shard);
        for (i, v) in p.indices.iter().zip(&p.values) {
            slots[*i as usize] = Some(v.clone());
        }
    }
    if let Some(missing) = slots.iter().position(Option::is_none) {
        let which = first
            .shard
            .map_or(String::new(), |(_, n)| format!(" (point {missing} of shard {} of {n})", missing % n + 1));
        return Err(ScenarioError::new_err(format!("merge: a part is missing{which}")));
    }
    let values: Vec<Value> = slots.into_iter().flatten().collect();
    values_list(py, &values)
}

/// A part rebuilt from `SweepPart.__reduce__`'s state (for pickling).
#[pyfunction]
pub fn _part_from_state(state: &Bound<'_, PyDict>) -> PyResult<SweepPart> {
    let get = |k: &str| state.get_item(k)?.ok_or_else(|| ScenarioError::new_err(format!("SweepPart state: no {k}")));
    let metric: String = get("metric")?.extract()?;
    let categorical = Metric::from_str(&metric, true).is_ok_and(Metric::is_categorical);
    let values = if categorical {
        get("values")?.extract::<Vec<String>>()?.into_iter().map(Value::Label).collect()
    } else {
        get("values")?.extract::<Vec<f64>>()?.into_iter().map(Value::Number).collect()
    };
    Ok(SweepPart {
        metric,
        keys: get("keys")?.extract()?,
        shape: get("shape")?.extract()?,
        shard: get("shard")?.extract()?,
        axes: get("axes")?.extract()?,
        scenario: get("scenario")?.extract()?,
        indices: get("indices")?.extract()?,
        values,
    })
}
