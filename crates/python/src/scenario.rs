//! `rotpend.Scenario`: a resolved scenario, immutable, with the CLI's keys and expressions.

use std::path::Path;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rotpend_scenario::keys::{self, KeyKind};
use rotpend_scenario::{Source, load};

use crate::errors::bad_input;

/// Where a scenario's text came from, so that overrides can be applied to it again.
#[derive(Debug, Clone)]
enum Origin {
    /// A report scenario or a named example.
    Preset(Source<'static>),
    Text {
        label: String,
        text: String,
        name: String,
    },
}

/// A scenario of the rotating double pendulum: a model, a start and how to simulate it.
/// Immutable: `with_` returns a changed copy. Keys and values are those of scenario files and
/// of `rotpend run --set` (dotted paths such as `model.pole_rate`, numbers or expressions such as
/// `"2*pi"`). SI units and radians throughout.
#[pyclass(module = "rotpend", frozen, eq)]
#[derive(Debug, Clone)]
pub struct Scenario {
    origin: Origin,
    overrides: Vec<(String, String)>,
    pub resolved: rotpend_scenario::Scenario,
}

impl PartialEq for Scenario {
    fn eq(&self, other: &Self) -> bool {
        self.resolved == other.resolved
    }
}

impl Scenario {
    fn load(origin: Origin, overrides: Vec<(String, String)>) -> PyResult<Self> {
        let text_source;
        let source = match &origin {
            Origin::Preset(source) => source,
            Origin::Text { label, text, name } => {
                text_source = Source::Text { label, text, name };
                &text_source
            }
        };
        let resolved = load(source, &overrides).map_err(|mut e| {
            // The command line names a bad override by its flag (`--set KEY=VALUE: …`); Python
            // has no flags, so the message names the scenario the keys were set on instead, as
            // it does for every other fault (`preset 3: model.pole_rte: unknown key; …`).
            if e.is_in_an_override() {
                e.origin = source.label();
            }
            bad_input(e)
        })?;
        Ok(Self { origin, overrides, resolved })
    }

    /// This scenario with more `--set` overrides applied (after the existing ones).
    pub fn with_overrides(&self, more: Vec<(String, String)>) -> PyResult<Self> {
        let mut overrides = self.overrides.clone();
        overrides.extend(more);
        Self::load(self.origin.clone(), overrides)
    }
}

/// A number as TOML text, exactly (`nan` and `inf` as TOML spells them, so that the key's own
/// check says what is wrong with them).
fn number_text(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        (if v > 0.0 { "inf" } else { "-inf" }).into()
    } else {
        format!("{v:?}")
    }
}

/// The Python value at `key` as `--set` text: numbers round-trip exactly, strings stay
/// expressions.
fn set_text(key: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(b) = value.extract::<bool>() {
        return Ok(b.to_string());
    }
    if let Ok(i) = value.extract::<i64>() {
        return Ok(i.to_string());
    }
    if let Ok(v) = value.extract::<f64>() {
        return Ok(number_text(v));
    }
    if let Ok(s) = value.extract::<String>() {
        return Ok(s);
    }
    if let Ok(rows) = value.extract::<Vec<Vec<f64>>>() {
        let rows: Vec<String> = rows
            .iter()
            .map(|r| format!("[{}]", r.iter().map(|v| number_text(*v)).collect::<Vec<_>>().join(", ")))
            .collect();
        return Ok(format!("[{}]", rows.join(", ")));
    }
    let what = if value.is_none() {
        "None".to_string()
    } else if value.is_instance_of::<pyo3::types::PyInt>() {
        "an integer too large for a double".to_string()
    } else {
        format!("a {}", value.get_type().name()?)
    };
    Err(crate::errors::ScenarioError::new_err(format!(
        "{key}: cannot use {what} as a scenario value (give a number, a string or a 2×2 list)"
    )))
}

/// `{"model.pole_rate": …}` or nested `{"model": {"pole_rate": …}}`, as `(dotted key, text)`.
fn flatten(prefix: &str, values: &Bound<'_, PyDict>, out: &mut Vec<(String, String)>) -> PyResult<()> {
    for (k, v) in values.iter() {
        let k: String = k.extract()?;
        let path = if prefix.is_empty() { k } else { format!("{prefix}.{k}") };
        match v.cast::<PyDict>() {
            Ok(inner) => flatten(&path, inner, out)?,
            Err(_) => {
                let text = set_text(&path, &v)?;
                out.push((path, text));
            }
        }
    }
    Ok(())
}

#[pymethods]
impl Scenario {
    /// A scenario from keys: `Scenario(**{"model.pole_rate": "pi"})` or
    /// `Scenario(model={"pole_rate": "pi"}, initial={"theta1": "pi/3"})`; every key left out
    /// takes its default (the report's rods, at rest hanging down, no spin).
    #[new]
    #[pyo3(signature = (**values))]
    fn new(values: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut overrides = Vec::new();
        if let Some(values) = values {
            flatten("", values, &mut overrides)?;
        }
        let origin = Origin::Text { label: "Scenario(...)".into(), text: String::new(), name: "scenario".into() };
        Self::load(origin, overrides)
    }

    /// One of the report's ten scenarios, by number (1…10) or name (`"report-03"`), or a
    /// named example rig (`"spin-up"`, `"motor"`, `"free-pole"`, `"hub-offset"`).
    #[staticmethod]
    fn preset(which: &Bound<'_, PyAny>) -> PyResult<Self> {
        // A bool is an int to Python, but `preset(True)` is no way to say preset 1.
        let is_bool = which.is_instance_of::<pyo3::types::PyBool>();
        let name = match (which.extract::<i64>(), which.extract::<String>()) {
            (Ok(n), _) if !is_bool => n.to_string(),
            (_, Ok(name)) => name,
            _ => {
                let kind = which.get_type().name().map_or_else(|_| "?".to_string(), |n| n.to_string());
                return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                    "preset: expected a number 1…10 or a name such as \"report-03\" or \"spin-up\", not {kind}"
                )));
            }
        };
        let source = Source::preset(&name)
            .map_err(|e| crate::errors::ScenarioError::new_err(e.replacen("--preset: ", "preset: ", 1)))?;
        Self::load(Origin::Preset(source), Vec::new())
    }

    /// A scenario file's path, or TOML text itself.
    #[staticmethod]
    fn from_toml(path_or_text: &str) -> PyResult<Self> {
        let path = Path::new(path_or_text);
        // Blank text is an empty scenario file (every key at its default), as in the CLI.
        let looks_like_a_path = !path_or_text.contains(['\n', '=', '[']) && !path_or_text.trim().is_empty();
        if looks_like_a_path && !path.is_file() {
            let why = if path.is_dir() { "is a folder, not a file" } else { "no such file" };
            return Err(crate::errors::ScenarioError::new_err(format!(
                "{}: cannot read the scenario file: {why} (give a path or TOML text)",
                rotpend_scenario::expr::quote(path_or_text)
            )));
        }
        let origin = if looks_like_a_path {
            let text = std::fs::read_to_string(path)
                .map_err(|e| bad_input(anyhow::anyhow!("{}: cannot read the scenario file: {e}", path.display())))?;
            let name = path.file_stem().map_or("scenario".into(), |s| s.to_string_lossy().into_owned());
            Origin::Text { label: path.display().to_string(), text, name }
        } else {
            Origin::Text { label: "scenario".into(), text: path_or_text.into(), name: "scenario".into() }
        };
        Self::load(origin, Vec::new())
    }

    /// A copy with keys changed, exactly as `--set KEY=VALUE` would: `sc.with_({"model.pole_rate": "2*pi"})`.
    fn with_(&self, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut more = Vec::new();
        flatten("", values, &mut more)?;
        self.with_overrides(more)
    }

    /// The resolved value of a key: a float for numbers (SI units, radians), else text.
    fn get<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let found = keys::find(key).map_err(bad_input)?;
        if found.is_number() {
            return Ok(self.resolved.number(key).map_err(bad_input)?.into_pyobject(py)?.into_any());
        }
        let table: toml::Table = toml::from_str(&self.to_toml()?).map_err(bad_input)?;
        let mut node = toml::Value::Table(table);
        for part in key.split('.') {
            node = match node {
                toml::Value::Table(mut t) => t.remove(part).unwrap_or(toml::Value::String(String::new())),
                other => other,
            };
        }
        Ok(match (found.kind, node) {
            (KeyKind::Count(_), toml::Value::Integer(i)) => i.into_pyobject(py)?.into_any(),
            (KeyKind::Matrix, toml::Value::Array(rows)) => {
                let rows: Vec<Vec<f64>> = rows
                    .iter()
                    .map(|r| r.as_array().map_or(Vec::new(), |r| r.iter().filter_map(|v| v.as_float()).collect()))
                    .collect();
                PyList::new(py, rows)?.into_any()
            }
            (_, toml::Value::String(s)) if s.is_empty() => py.None().into_bound(py),
            (_, toml::Value::String(s)) => s.into_pyobject(py)?.into_any(),
            (_, other) => other.to_string().into_pyobject(py)?.into_any(),
        })
    }

    /// Every key a scenario may hold, by dotted path.
    #[staticmethod]
    fn keys() -> Vec<&'static str> {
        keys::KEYS.iter().map(|k| k.path).collect()
    }

    /// The resolved scenario as a dict of dotted key → value (every default filled in; keys the
    /// scenario does not use, such as the RK4 step of an adaptive run, left out).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for k in keys::KEYS {
            if k.is_number() && self.resolved.number(k.path).is_err() {
                continue;
            }
            let v = self.get(py, k.path)?;
            if !v.is_none() {
                d.set_item(k.path, v)?;
            }
        }
        Ok(d)
    }

    /// The resolved scenario as TOML text, which `Scenario.from_toml` (and `rotpend run`) reads back.
    fn to_toml(&self) -> PyResult<String> {
        self.resolved.to_toml().map_err(bad_input)
    }

    /// The run's name (also its default output folder).
    #[getter]
    fn name(&self) -> String {
        self.resolved.name.clone()
    }

    /// Pickling (Dask, multiprocessing): rebuilt from its TOML text, name included.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let rebuild = py.get_type::<Scenario>().getattr("from_toml")?;
        Ok((rebuild, (self.to_toml()?,)))
    }

    fn __repr__(&self) -> String {
        let s = &self.resolved;
        let pole = match s.params.drive {
            rotpend_core::model::PoleDrive::Constant => format!("pole_rate={} rad/s", s.params.pole_rate),
            ref drive => format!("pole={} (Ω(0) = {} rad/s)", drive.kind(), s.params.pole_rate),
        };
        format!(
            "Scenario(name={:?}, {pole}, start=({}, {}) rad, damping={}, t_end={} s)",
            s.name,
            s.initial.theta1,
            s.initial.theta2,
            s.params.damping.kind(),
            s.spec.t_end
        )
    }
}
