//! `equilibria`, `bifurcation`, `lyapunov`: the analysis commands' numbers, as Python objects.

use std::ops::ControlFlow;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rotpend_app::commands::{equilibria as eq_command, lyapunov as lyap_command};
use rotpend_core::analysis::continuation::continue_branches;

use crate::errors::{bad_input, failed};
use crate::interrupt::interruptible;
use crate::scenario::Scenario;

/// A value that serializes to JSON, as Python objects (dicts, lists, floats, strings).
fn to_python<'py>(py: Python<'py>, value: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(failed)?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Every relative equilibrium of the scenario's model: a list of dicts with `theta1`, `theta2`
/// (rad, in (−π, π]), `effective_potential` (J), `kind`, `eigenvalues` and `eigenvalues_damped`
/// ([re, im] pairs, 1/s) and `natural_frequencies` (rad/s), as `rotpend equilibria --json`.
#[pyfunction]
pub fn equilibria<'py>(py: Python<'py>, scenario: &Scenario) -> PyResult<Bound<'py, PyAny>> {
    rotpend_app::commands::common::require_constant_rate(&scenario.resolved, "equilibria").map_err(bad_input)?;
    let model = scenario.resolved.params.validate().map_err(|e| bad_input(anyhow::anyhow!("model.{e}")))?;
    let rows = interruptible(py, |_| eq_command::rows(&model))?;
    to_python(py, &rows)
}

/// Equilibrium branches against Ω from `pole_rate[0]` to `pole_rate[1]` rad/s in `steps` steps:
/// a dict with `branches` (a list of dicts of arrays `pole_rate`, `theta1`, `theta2`, and a list
/// `kind`) and `critical` (dicts `pole_rate`, `theta1`, `theta2`, `kind_below`, `kind_above`,
/// `type`: `"pitchfork"` or `"fold"`).
#[pyfunction]
#[pyo3(signature = (scenario, pole_rate=(0.0, 12.0), steps=400))]
pub fn bifurcation<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    pole_rate: (f64, f64),
    steps: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let (from, to) = pole_rate;
    if !(from.is_finite() && to.is_finite()) || from == to {
        return Err(bad_input(anyhow::anyhow!("pole_rate: give two different finite rates (got {from}, {to})")));
    }
    if steps == 0 || steps > 1_000_000 {
        return Err(bad_input(anyhow::anyhow!("steps: must be between 1 and 1000000 (got {steps})")));
    }
    rotpend_app::commands::common::require_constant_rate(&scenario.resolved, "bifurcation").map_err(bad_input)?;
    let params = scenario.resolved.params.clone();
    let bif = interruptible(py, |_| continue_branches(&params, from, to, steps))?
        .map_err(|e| bad_input(anyhow::anyhow!("model.{e}")))?;
    let branches = PyList::empty(py);
    for branch in &bif.branches {
        let d = PyDict::new(py);
        d.set_item("pole_rate", PyArray1::from_iter(py, branch.iter().map(|p| p.pole_rate)))?;
        d.set_item("theta1", PyArray1::from_iter(py, branch.iter().map(|p| p.equilibrium.theta1)))?;
        d.set_item("theta2", PyArray1::from_iter(py, branch.iter().map(|p| p.equilibrium.theta2)))?;
        d.set_item("kind", branch.iter().map(|p| p.equilibrium.kind.name()).collect::<Vec<_>>())?;
        branches.append(d)?;
    }
    let critical = PyList::empty(py);
    for c in &bif.critical {
        let d = PyDict::new(py);
        d.set_item("pole_rate", c.pole_rate)?;
        d.set_item("theta1", c.theta1)?;
        d.set_item("theta2", c.theta2)?;
        d.set_item("kind_below", c.kind_below.name())?;
        d.set_item("kind_above", c.kind_above.name())?;
        d.set_item("type", c.kind.name())?;
        critical.append(d)?;
    }
    let out = PyDict::new(py);
    out.set_item("branches", branches)?;
    out.set_item("critical", critical)?;
    Ok(out)
}

/// The four Lyapunov exponents over `t_end` s (QR every `every` s): a dict with `exponents`
/// (1/s, largest first), `sum`, `mean_minus_trace` (what the sum tends to), `t_end`, and
/// `history` (`t` and the running estimates, an array of shape (intervals, 4)).
#[pyfunction]
#[pyo3(signature = (scenario, t_end=1000.0, every=0.5))]
pub fn lyapunov<'py>(py: Python<'py>, scenario: &Scenario, t_end: f64, every: f64) -> PyResult<Bound<'py, PyDict>> {
    for (name, v) in [("t_end", t_end), ("every", every)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(bad_input(anyhow::anyhow!("{name}: must be > 0 (got {v})")));
        }
    }
    let s = scenario.resolved.clone();
    let result = interruptible(py, |cancel| {
        lyap_command::compute(&s, t_end, every, || {
            if cancel.requested() { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
        })
    })?;
    let (summary, spectrum) = result.map_err(failed)?;
    let out = to_python(py, &summary)?.cast_into::<PyDict>()?;
    let t: Vec<f64> = spectrum.history.iter().map(|h| h.0).collect();
    let estimates: Vec<Vec<f64>> = spectrum.history.iter().map(|h| h.1.to_vec()).collect();
    let history = PyDict::new(py);
    history.set_item("t", PyArray1::from_vec(py, t))?;
    history.set_item("exponents", PyArray2::from_vec2(py, &estimates)?)?;
    out.set_item("history", history)?;
    Ok(out)
}
