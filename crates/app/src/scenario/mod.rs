//! Scenarios: a model, a start and how to simulate it, read from a TOML file or a preset,
//! with `--set` overrides, validated into core types with errors that name the key.

pub mod expr;
pub mod file;
pub mod keys;
pub mod presets;

use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use rotpend_core::model::{Damping, Link, ModelParams, State};
use rotpend_core::ode::{Method, SolverOptions};
use rotpend_core::simulate::RunSpec;

use file::{DampingSection, LinkSection, Num, ScenarioFile};
pub use presets::{PRESETS, Preset};

/// Default RK4 step when none is given, s.
pub const DEFAULT_RK4_STEP: f64 = 1e-3;

/// A fully resolved scenario: every default filled in, every value validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name of the run (a plain file name: no path separators).
    pub name: String,
    /// The model's parameters.
    pub params: ModelParams,
    /// The start.
    pub initial: State,
    /// Sampling and integrator.
    pub spec: RunSpec,
}

/// Where a scenario comes from.
#[derive(Debug, Clone)]
pub enum Source<'a> {
    /// A TOML file.
    File(&'a Path),
    /// One of the report's presets.
    Preset(&'static Preset),
}

impl Source<'_> {
    fn label(&self) -> String {
        match self {
            Source::File(p) => p.display().to_string(),
            Source::Preset(p) => format!("preset {}", p.number),
        }
    }
}

/// Reads, overrides, checks and resolves a scenario. `overrides` are `(dotted.key, value)` pairs
/// applied in order on top of the source.
pub fn load(source: &Source, overrides: &[(String, String)]) -> Result<Scenario> {
    let label = source.label();
    let (text, default_name) = match source {
        Source::File(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("{}: cannot read the scenario file", path.display()))?;
            let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scenario".into());
            (text, stem)
        }
        Source::Preset(p) => (p.to_toml(), p.name()),
    };
    let mut table: toml::Table =
        text.parse().map_err(|e: toml::de::Error| anyhow!("{label}: {}", describe_toml_error(&text, &e)))?;
    for (key, value) in overrides {
        apply_override(&mut table, key, value).map_err(|e| anyhow!("--set {key}={value}: {e}"))?;
    }
    keys::check(&table, "").map_err(|e| anyhow!("{label}: {e}"))?;
    let file: ScenarioFile = serde_path_to_error::deserialize(toml::Value::Table(table))
        .map_err(|e| anyhow!("{label}: {}: {}", e.path(), e.inner().message()))?;
    resolve(file, &default_name).map_err(|e| anyhow!("{label}: {e}"))
}

/// "line L, column C: message" for a TOML syntax error.
fn describe_toml_error(text: &str, e: &toml::de::Error) -> String {
    let message = e.message().trim().replace('\n', " ");
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("malformed TOML at line {line}, column {column}: {message}")
        }
        None => format!("malformed TOML: {message}"),
    }
}

/// Sets `key` (a dotted path to a known value) to `raw`, read as a TOML value when it is one
/// (`0.5`, `true`, `[[1, 0], [0, 1]]`) and as a string otherwise (`2*pi`, `joint`).
pub fn apply_override(table: &mut toml::Table, key: &str, raw: &str) -> Result<(), String> {
    if !keys::VALUES.contains(&key) {
        return Err(keys::unknown_key_message(key));
    }
    let value = format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.trim().to_string()));
    let mut parts: Vec<&str> = key.split('.').collect();
    let leaf = parts.pop().unwrap_or(key);
    let mut node = table;
    for part in parts {
        let entry = node.entry(part.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        node = match entry {
            toml::Value::Table(t) => t,
            _ => return Err(format!("{part} is not a table")),
        };
    }
    node.insert(leaf.to_string(), value);
    Ok(())
}

fn value(n: Option<Num>, default: f64) -> f64 {
    n.map_or(default, |n| n.0)
}

fn resolve_link(section: Option<LinkSection>, name: &str) -> Result<Link> {
    let s = section.unwrap_or_default();
    let rod = Link::uniform_rod(value(s.m, 1.0), value(s.l, 1.0));
    let link = Link { a: value(s.a, rod.a), j: value(s.j, rod.j), axial: value(s.axial, rod.axial), ..rod };
    link.validate(name).map_err(|e| anyhow!("model.{e}"))?;
    Ok(link)
}

fn resolve_damping(section: Option<DampingSection>) -> Result<Damping> {
    let s = section.unwrap_or_default();
    let kind = s.kind.as_deref().unwrap_or("absolute");
    let unused = |field: &str, present: bool| -> Result<()> {
        if present {
            bail!("model.damping.{field}: not used by kind = \"{kind}\"");
        }
        Ok(())
    };
    let damping = match kind {
        "absolute" => {
            unused("matrix", s.matrix.is_some())?;
            Damping::Absolute { c1: value(s.c1, 0.0), c2: value(s.c2, 0.0), c12: value(s.c12, 0.0) }
        }
        "joint" => {
            unused("matrix", s.matrix.is_some())?;
            unused("c12", s.c12.is_some())?;
            Damping::Joint { c1: value(s.c1, 0.0), c2: value(s.c2, 0.0) }
        }
        "matrix" => {
            for (field, present) in [("c1", s.c1.is_some()), ("c2", s.c2.is_some()), ("c12", s.c12.is_some())] {
                unused(field, present)?;
            }
            let m = s.matrix.ok_or_else(|| anyhow!("model.damping.matrix: required when kind = \"matrix\""))?;
            Damping::Matrix(m.map(|row| row.map(|n| n.0)))
        }
        other => {
            bail!("model.damping.kind: unknown damping form \"{other}\" (use \"absolute\", \"joint\" or \"matrix\")")
        }
    };
    Ok(damping)
}

/// Resolves a parsed file (defaults filled in, everything validated).
pub fn resolve(file: ScenarioFile, default_name: &str) -> Result<Scenario> {
    let name = file.name.unwrap_or_else(|| default_name.to_string());
    if name.is_empty() || name == "." || name == ".." || name.contains(['/', '\\']) {
        bail!("name: must be a plain file name without path separators (got \"{name}\")");
    }
    let m = file.model;
    let params = ModelParams {
        link1: resolve_link(m.link1, "link1")?,
        link2: resolve_link(m.link2, "link2")?,
        g: value(m.g, 9.81),
        pole_rate: value(m.pole_rate, 0.0),
        damping: resolve_damping(m.damping)?,
    };
    params.validate().map_err(|e| anyhow!("model.{e}"))?;
    let i = file.initial;
    let initial = State {
        theta1: value(i.theta1, 0.0),
        theta2: value(i.theta2, 0.0),
        theta1_dot: value(i.theta1_dot, 0.0),
        theta2_dot: value(i.theta2_dot, 0.0),
    };
    for (field, v) in [
        ("theta1", initial.theta1),
        ("theta2", initial.theta2),
        ("theta1_dot", initial.theta1_dot),
        ("theta2_dot", initial.theta2_dot),
    ] {
        if !v.is_finite() {
            bail!("initial.{field}: must be a finite number (got {v})");
        }
    }
    let s = file.simulate;
    let defaults = RunSpec::default();
    let method = match s.integrator.as_deref().unwrap_or("dop853") {
        "rk4" => Method::Rk4 { dt: value(s.dt, DEFAULT_RK4_STEP) },
        "dopri5" => Method::Dopri5,
        "dop853" => Method::Dop853,
        other => bail!("simulate.integrator: unknown integrator \"{other}\" (use \"rk4\", \"dopri5\" or \"dop853\")"),
    };
    if s.dt.is_some() && !matches!(method, Method::Rk4 { .. }) {
        bail!("simulate.dt: the fixed step is only used by integrator = \"rk4\"");
    }
    let solver = SolverOptions {
        method,
        rtol: value(s.rtol, defaults.solver.rtol),
        atol: value(s.atol, defaults.solver.atol),
        max_steps: s.max_steps.unwrap_or(defaults.solver.max_steps),
        ..defaults.solver
    };
    let spec = RunSpec { t_end: value(s.t_end, defaults.t_end), dt_out: value(s.dt_out, defaults.dt_out), solver };
    spec.validate().map_err(|e| anyhow!("simulate.{e}"))?;
    Ok(Scenario { name, params, initial, spec })
}

impl Scenario {
    /// The resolved scenario as a file (every value explicit), which loads back to `self`.
    pub fn to_file(&self) -> ScenarioFile {
        let link = |l: &Link| LinkSection {
            m: Some(Num(l.m)),
            l: Some(Num(l.l)),
            a: Some(Num(l.a)),
            j: Some(Num(l.j)),
            axial: Some(Num(l.axial)),
        };
        let p = &self.params;
        let damping = match p.damping {
            Damping::Absolute { c1, c2, c12 } => DampingSection {
                kind: Some("absolute".into()),
                c1: Some(Num(c1)),
                c2: Some(Num(c2)),
                c12: Some(Num(c12)),
                matrix: None,
            },
            Damping::Joint { c1, c2 } => DampingSection {
                kind: Some("joint".into()),
                c1: Some(Num(c1)),
                c2: Some(Num(c2)),
                ..Default::default()
            },
            Damping::Matrix(m) => DampingSection {
                kind: Some("matrix".into()),
                matrix: Some(m.map(|r| r.map(Num))),
                ..Default::default()
            },
        };
        let solver = &self.spec.solver;
        let dt = match solver.method {
            Method::Rk4 { dt } => Some(Num(dt)),
            _ => None,
        };
        ScenarioFile {
            name: Some(self.name.clone()),
            model: file::ModelSection {
                g: Some(Num(p.g)),
                pole_rate: Some(Num(p.pole_rate)),
                link1: Some(link(&p.link1)),
                link2: Some(link(&p.link2)),
                damping: Some(damping),
            },
            initial: file::InitialSection {
                theta1: Some(Num(self.initial.theta1)),
                theta2: Some(Num(self.initial.theta2)),
                theta1_dot: Some(Num(self.initial.theta1_dot)),
                theta2_dot: Some(Num(self.initial.theta2_dot)),
            },
            simulate: file::SimulateSection {
                t_end: Some(Num(self.spec.t_end)),
                dt_out: Some(Num(self.spec.dt_out)),
                integrator: Some(solver.method.name().into()),
                rtol: Some(Num(solver.rtol)),
                atol: Some(Num(solver.atol)),
                dt,
                max_steps: Some(solver.max_steps),
            },
        }
    }

    /// The resolved scenario as TOML text.
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string(&self.to_file()).context("cannot write the scenario as TOML")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn preset(n: u8) -> Scenario {
        load(&Source::Preset(Preset::get(n).unwrap()), &[]).unwrap()
    }

    #[test]
    fn presets_resolve_to_the_report_values() {
        let s = preset(4);
        assert_eq!(s.name, "report-04");
        assert_eq!(s.params.pole_rate, std::f64::consts::PI);
        assert_eq!(s.initial.theta1, std::f64::consts::FRAC_PI_3);
        assert_eq!(s.params.damping, Damping::Absolute { c1: 2.0, c2: 2.0, c12: 0.0 });
        assert_eq!(s.params.link1, Link::uniform_rod(1.0, 1.0));
        assert_eq!(preset(9).params.pole_rate, std::f64::consts::TAU);
    }

    #[test]
    fn resolved_toml_loads_back_identically() {
        for p in &PRESETS {
            let s = preset(p.number);
            let dir = std::env::temp_dir().join(format!("rotpend-roundtrip-{}-{}", std::process::id(), p.number));
            std::fs::create_dir_all(&dir).unwrap();
            let path = dir.join("s.toml");
            std::fs::write(&path, s.to_toml().unwrap()).unwrap();
            assert_eq!(load(&Source::File(&path), &[]).unwrap(), s);
            std::fs::remove_dir_all(&dir).unwrap();
        }
    }

    #[test]
    fn overrides_take_expressions_and_create_tables() {
        let p = Source::Preset(Preset::get(1).unwrap());
        let s = load(&p, &[("model.pole_rate".into(), "2*pi".into()), ("model.link2.m".into(), "0.5".into())]).unwrap();
        assert_eq!(s.params.pole_rate, std::f64::consts::TAU);
        assert_eq!(s.params.link2.m, 0.5);
        assert_eq!(s.params.link2.j, 0.5 / 12.0, "j follows the new mass");
        let err = load(&p, &[("model.pole_rat".into(), "1".into())]).unwrap_err().to_string();
        assert!(err.contains("did you mean `model.pole_rate`"), "{err}");
    }
}
