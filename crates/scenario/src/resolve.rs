//! Resolving a parsed file: defaults filled in, every value validated into core types; and
//! back, a resolved scenario written out with every value explicit.

use rotpend_core::model::{Damping, Link, ModelParams, State};
use rotpend_core::ode::{Method, SolverOptions};
use rotpend_core::simulate::RunSpec;

use crate::Scenario;
use crate::error::KeyError;
use crate::file::{
    DampingKind, DampingSection, InitialSection, IntegratorKind, LinkSection, ModelSection, Num, ScenarioFile,
    SimulateSection,
};

/// Default RK4 step when none is given, s.
pub const DEFAULT_RK4_STEP: f64 = 1e-3;

fn value(n: Option<Num>, default: f64) -> f64 {
    n.map_or(default, |n| n.0)
}

fn resolve_link(section: Option<&LinkSection>, name: &str) -> Result<Link, KeyError> {
    let s = section.cloned().unwrap_or_default();
    let rod = Link::uniform_rod(value(s.m, 1.0), value(s.l, 1.0));
    let link = Link { a: value(s.a, rod.a), j: value(s.j, rod.j), axial: value(s.axial, rod.axial), ..rod };
    link.validate(name).map_err(|e| KeyError::from(e).under("model"))?;
    Ok(link)
}

fn resolve_damping(section: Option<&DampingSection>) -> Result<Damping, KeyError> {
    let s = section.cloned().unwrap_or_default();
    let kind = s.kind.unwrap_or_default();
    let unused = |field: &str, present: bool| -> Result<(), KeyError> {
        if present {
            return Err(KeyError::new(
                format!("model.damping.{field}"),
                format!("not used by kind = \"{}\"", kind.name()),
            ));
        }
        Ok(())
    };
    Ok(match kind {
        DampingKind::Absolute => {
            unused("matrix", s.matrix.is_some())?;
            Damping::Absolute { c1: value(s.c1, 0.0), c2: value(s.c2, 0.0), c12: value(s.c12, 0.0) }
        }
        DampingKind::Joint => {
            unused("matrix", s.matrix.is_some())?;
            unused("c12", s.c12.is_some())?;
            Damping::Joint { c1: value(s.c1, 0.0), c2: value(s.c2, 0.0) }
        }
        DampingKind::Matrix => {
            for (field, present) in [("c1", s.c1.is_some()), ("c2", s.c2.is_some()), ("c12", s.c12.is_some())] {
                unused(field, present)?;
            }
            let m = s.matrix.ok_or_else(|| KeyError::new("model.damping.matrix", "required when kind = \"matrix\""))?;
            Damping::Matrix(m.map(|row| row.map(|n| n.0)))
        }
    })
}

fn resolve_initial(i: &InitialSection) -> Result<State, KeyError> {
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
            return Err(KeyError {
                key: format!("initial.{field}"),
                value: Some(v),
                reason: "must be a finite number".into(),
            });
        }
    }
    Ok(initial)
}

fn resolve_spec(s: &SimulateSection) -> Result<RunSpec, KeyError> {
    let defaults = RunSpec::default();
    let method = match s.integrator.unwrap_or_default() {
        IntegratorKind::Rk4 => Method::Rk4 { dt: value(s.dt, DEFAULT_RK4_STEP) },
        IntegratorKind::Dopri5 => Method::Dopri5,
        IntegratorKind::Dop853 => Method::Dop853,
        IntegratorKind::Vern7 => Method::Vern7,
        IntegratorKind::Vern9 => Method::Vern9,
        IntegratorKind::Auto => Method::Auto,
    };
    if s.dt.is_some() && !matches!(method, Method::Rk4 { .. }) {
        return Err(KeyError::new("simulate.dt", "the fixed step is only used by integrator = \"rk4\""));
    }
    let solver = SolverOptions {
        method,
        rtol: value(s.rtol, defaults.solver.rtol),
        atol: value(s.atol, defaults.solver.atol),
        max_steps: s.max_steps.unwrap_or(defaults.solver.max_steps),
        ..defaults.solver
    };
    let spec = RunSpec { t_end: value(s.t_end, defaults.t_end), dt_out: value(s.dt_out, defaults.dt_out), solver };
    spec.validate().map_err(|e| KeyError::from(e).under("simulate"))?;
    Ok(spec)
}

/// Resolves a parsed file (defaults filled in, everything validated); `default_name` names the
/// run when the file does not.
pub fn resolve(file: ScenarioFile, default_name: &str) -> Result<Scenario, KeyError> {
    let name = file.name.clone().unwrap_or_else(|| default_name.to_string());
    if name.is_empty() || name == "." || name == ".." || name.contains(['/', '\\']) {
        return Err(KeyError::new(
            "name",
            format!("must be a plain file name without path separators (got \"{}\")", crate::expr::quote(&name)),
        ));
    }
    let m = &file.model;
    let params = ModelParams {
        link1: resolve_link(m.link1.as_ref(), "link1")?,
        link2: resolve_link(m.link2.as_ref(), "link2")?,
        g: value(m.g, 9.81),
        pole_rate: value(m.pole_rate, 0.0),
        damping: resolve_damping(m.damping.as_ref())?,
    };
    params.validate().map_err(|e| KeyError::from(e).under("model"))?;
    let initial = resolve_initial(&file.initial)?;
    let spec = resolve_spec(&file.simulate)?;
    Ok(Scenario { name, params, initial, spec, source: file })
}

fn link_section(l: &Link) -> LinkSection {
    LinkSection {
        m: Some(Num(l.m)),
        l: Some(Num(l.l)),
        a: Some(Num(l.a)),
        j: Some(Num(l.j)),
        axial: Some(Num(l.axial)),
    }
}

fn damping_section(d: &Damping) -> DampingSection {
    match *d {
        Damping::Absolute { c1, c2, c12 } => DampingSection {
            kind: Some(DampingKind::Absolute),
            c1: Some(Num(c1)),
            c2: Some(Num(c2)),
            c12: Some(Num(c12)),
            matrix: None,
        },
        Damping::Joint { c1, c2 } => DampingSection {
            kind: Some(DampingKind::Joint),
            c1: Some(Num(c1)),
            c2: Some(Num(c2)),
            ..Default::default()
        },
        Damping::Matrix(m) => DampingSection {
            kind: Some(DampingKind::Matrix),
            matrix: Some(m.map(|r| r.map(Num))),
            ..Default::default()
        },
    }
}

impl Scenario {
    /// The resolved scenario as a file (every value explicit), which loads back to `self`.
    pub fn to_file(&self) -> ScenarioFile {
        let p = &self.params;
        let solver = &self.spec.solver;
        let (integrator, dt) = match solver.method {
            Method::Rk4 { dt } => (IntegratorKind::Rk4, Some(Num(dt))),
            Method::Dopri5 => (IntegratorKind::Dopri5, None),
            Method::Dop853 => (IntegratorKind::Dop853, None),
            Method::Vern7 => (IntegratorKind::Vern7, None),
            Method::Vern9 => (IntegratorKind::Vern9, None),
            Method::Auto => (IntegratorKind::Auto, None),
        };
        ScenarioFile {
            name: Some(self.name.clone()),
            model: ModelSection {
                g: Some(Num(p.g)),
                pole_rate: Some(Num(p.pole_rate)),
                link1: Some(link_section(&p.link1)),
                link2: Some(link_section(&p.link2)),
                damping: Some(damping_section(&p.damping)),
            },
            initial: InitialSection {
                theta1: Some(Num(self.initial.theta1)),
                theta2: Some(Num(self.initial.theta2)),
                theta1_dot: Some(Num(self.initial.theta1_dot)),
                theta2_dot: Some(Num(self.initial.theta2_dot)),
            },
            simulate: SimulateSection {
                t_end: Some(Num(self.spec.t_end)),
                dt_out: Some(Num(self.spec.dt_out)),
                integrator: Some(integrator),
                rtol: Some(Num(solver.rtol)),
                atol: Some(Num(solver.atol)),
                dt,
                max_steps: Some(solver.max_steps),
            },
        }
    }

    /// The resolved scenario as TOML text.
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(&self.to_file())
    }
}
