//! Resolving a parsed file: defaults filled in, every value validated into core types; and
//! back, a resolved scenario written out with every value explicit.

use rotpend_core::model::{
    Damping, DryFriction, Link, ModelParams, PoleDrive, RampShape, RateProfile, State, TorqueLaw,
};
use rotpend_core::ode::{Method, SolverOptions};
use rotpend_core::simulate::RunSpec;

use crate::Scenario;
use crate::error::KeyError;
use crate::file::{
    DampingKind, DampingSection, InitialSection, IntegratorKind, LinkSection, ModelSection, Num, PoleKind, PoleSection,
    ScenarioFile, SimulateSection, TorqueKind, TorqueSection,
};
use crate::rate_expr::RateExpression;

/// Points of `[0, t_end]` at which an expression's Ω(t) and Ω̇(t) are checked to be finite.
const RATE_CHECKS: u32 = 1000;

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

/// `(pole_rate, drive)` from `model.pole_rate` or `[model.pole]` (not both).
fn resolve_pole(m: &ModelSection) -> Result<(f64, PoleDrive), KeyError> {
    let Some(section) = &m.pole else { return Ok((value(m.pole_rate, 0.0), PoleDrive::Constant)) };
    if m.pole_rate.is_some() {
        return Err(KeyError::new(
            "model.pole_rate",
            "give either model.pole_rate or [model.pole], not both (pole_rate is shorthand for kind = \"constant\")",
        ));
    }
    let pole = PoleKeys { section, kind: section.kind.unwrap_or_default() };
    match pole.kind {
        PoleKind::Constant => {
            pole.uses(&["rate"])?;
            Ok((pole.numeric_rate()?.unwrap_or(0.0), PoleDrive::Constant))
        }
        PoleKind::Ramp => ramp_pole(&pole),
        PoleKind::Harmonic => harmonic_pole(&pole),
        PoleKind::Expression => expression_pole(&pole),
        PoleKind::Free => free_pole(&pole),
    }
}

/// `[model.pole]` read for its kind: which keys it uses, which it requires.
struct PoleKeys<'a> {
    section: &'a PoleSection,
    kind: PoleKind,
}

impl PoleKeys<'_> {
    fn key(field: &str) -> String {
        format!("model.pole.{field}")
    }

    /// The number `field`, which this kind requires.
    fn required(&self, field: &str, n: Option<Num>) -> Result<f64, KeyError> {
        n.map(|n| n.0)
            .ok_or_else(|| KeyError::new(Self::key(field), format!("required when kind = \"{}\"", self.kind.name())))
    }

    /// Refuses every key of the table other than `fields` (and `kind`).
    fn uses(&self, fields: &[&str]) -> Result<(), KeyError> {
        let p = self.section;
        let all: [(&str, bool); 12] = [
            ("rate", p.rate.is_some() || p.rate_expression.is_some()),
            ("from", p.from.is_some()),
            ("to", p.to.is_some()),
            ("start", p.start.is_some()),
            ("end", p.end.is_some()),
            ("shape", p.shape.is_some()),
            ("mean", p.mean.is_some()),
            ("amplitude", p.amplitude.is_some()),
            ("frequency", p.frequency.is_some()),
            ("phase", p.phase.is_some()),
            ("inertia", p.inertia.is_some()),
            ("torque", p.torque.is_some()),
        ];
        let kind = self.kind.name();
        for (field, present) in all {
            if present && !fields.contains(&field) {
                return Err(if field == "torque" {
                    KeyError::new(
                        "model.pole.torque",
                        format!(
                            "a torque law drives a free pole (kind = \"free\"); a {kind} pole's torque is whatever it takes"
                        ),
                    )
                } else {
                    KeyError::new(Self::key(field), format!("not used by kind = \"{kind}\""))
                });
            }
        }
        Ok(())
    }

    /// `rate` as a number, if given; a text that is no number (an expression in t) is refused.
    fn numeric_rate(&self) -> Result<Option<f64>, KeyError> {
        match (&self.section.rate, &self.section.rate_expression) {
            (Some(n), _) => Ok(Some(n.0)),
            (None, Some(text)) => Err(KeyError::new(
                "model.pole.rate",
                match crate::expr::evaluate(text) {
                    Err(why) => format!(
                        "cannot evaluate \"{}\": {why} (an expression in t needs kind = \"expression\")",
                        crate::expr::quote(text)
                    ),
                    Ok(_) => "must be a number".to_string(),
                },
            )),
            (None, None) => Ok(None),
        }
    }
}

/// A prescribed drive and its Ω(0), the initial pole rate.
fn prescribed(profile: RateProfile) -> (f64, PoleDrive) {
    (profile.rate(0.0).0, PoleDrive::Profile(profile))
}

fn ramp_pole(pole: &PoleKeys) -> Result<(f64, PoleDrive), KeyError> {
    pole.uses(&["from", "to", "start", "end", "shape"])?;
    let p = pole.section;
    Ok(prescribed(RateProfile::Ramp {
        from: value(p.from, 0.0),
        to: pole.required("to", p.to)?,
        start: value(p.start, 0.0),
        end: pole.required("end", p.end)?,
        shape: p.shape.unwrap_or(RampShape::Linear),
    }))
}

fn harmonic_pole(pole: &PoleKeys) -> Result<(f64, PoleDrive), KeyError> {
    pole.uses(&["mean", "amplitude", "frequency", "phase"])?;
    let p = pole.section;
    Ok(prescribed(RateProfile::Harmonic {
        mean: value(p.mean, 0.0),
        amplitude: value(p.amplitude, 0.0),
        frequency: pole.required("frequency", p.frequency)?,
        phase: value(p.phase, 0.0),
    }))
}

fn expression_pole(pole: &PoleKeys) -> Result<(f64, PoleDrive), KeyError> {
    pole.uses(&["rate"])?;
    let text = match (&pole.section.rate, &pole.section.rate_expression) {
        (Some(n), _) => format!("{:?}", n.0),
        (None, Some(text)) => text.clone(),
        (None, None) => {
            return Err(KeyError::new(
                "model.pole.rate",
                "required when kind = \"expression\" (an expression in t, e.g. \"pi*min(t/5, 1)\")",
            ));
        }
    };
    let compiled = RateExpression::parse(&text).map_err(|why| KeyError::new("model.pole.rate", why))?;
    Ok(prescribed(RateProfile::Function(compiled.into_function())))
}

fn free_pole(pole: &PoleKeys) -> Result<(f64, PoleDrive), KeyError> {
    pole.uses(&["rate", "inertia", "torque"])?;
    let inertia = pole.required("inertia", pole.section.inertia)?;
    let torque = resolve_torque(pole.section.torque.as_ref())?;
    Ok((pole.numeric_rate()?.unwrap_or(0.0), PoleDrive::Free { inertia, torque }))
}

fn resolve_torque(section: Option<&TorqueSection>) -> Result<TorqueLaw, KeyError> {
    let s = section.cloned().unwrap_or_default();
    let kind = s.kind.unwrap_or_default();
    let key = |field: &str| format!("model.pole.torque.{field}");
    let all = [
        ("torque", s.torque),
        ("gain", s.gain),
        ("target", s.target),
        ("stall_torque", s.stall_torque),
        ("free_speed", s.free_speed),
    ];
    let uses = |fields: &[&str]| -> Result<(), KeyError> {
        for (field, v) in all {
            if v.is_some() && !fields.contains(&field) {
                return Err(KeyError::new(key(field), format!("not used by torque kind = \"{}\"", kind.name())));
            }
        }
        Ok(())
    };
    let required = |field: &str, n: Option<Num>| {
        n.map(|n| n.0)
            .ok_or_else(|| KeyError::new(key(field), format!("required when torque kind = \"{}\"", kind.name())))
    };
    Ok(match kind {
        TorqueKind::None => {
            uses(&[])?;
            TorqueLaw::None
        }
        TorqueKind::Constant => {
            uses(&["torque"])?;
            TorqueLaw::Constant { torque: required("torque", s.torque)? }
        }
        TorqueKind::SpeedControl => {
            uses(&["gain", "target"])?;
            TorqueLaw::SpeedControl { gain: required("gain", s.gain)?, target: required("target", s.target)? }
        }
        TorqueKind::DcMotor => {
            uses(&["stall_torque", "free_speed"])?;
            TorqueLaw::DcMotor {
                stall_torque: required("stall_torque", s.stall_torque)?,
                free_speed: required("free_speed", s.free_speed)?,
            }
        }
    })
}

/// A number for a one-line message: plain when moderate, `1.234e56` otherwise.
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-3..1e6).contains(&x.abs()) {
        let text = format!("{x:.6}");
        let trimmed = if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.') } else { &text };
        trimmed.to_string()
    } else {
        format!("{x:.3e}")
    }
}

/// An expression's Ω(t) must be finite over the whole run, not only at its start.
fn check_rate_is_finite(drive: &PoleDrive, t_end: f64) -> Result<(), KeyError> {
    let PoleDrive::Profile(RateProfile::Function(f)) = drive else { return Ok(()) };
    for k in 0..=RATE_CHECKS {
        let t = t_end * f64::from(k) / f64::from(RATE_CHECKS);
        let (rate, slope) = f.0.rate(t);
        if !(rate.is_finite() && slope.is_finite()) {
            return Err(KeyError::new(
                "model.pole.rate",
                format!(
                    "\"{}\" is not finite at t = {} s (Ω = {}, Ω̇ = {}), one of {RATE_CHECKS} points checked across [0, t_end]",
                    crate::expr::quote(f.0.describe()),
                    short(t),
                    short(rate),
                    short(slope)
                ),
            ));
        }
    }
    Ok(())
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
    let (pole_rate, drive) = resolve_pole(m)?;
    let params = ModelParams {
        link1: resolve_link(m.link1.as_ref(), "link1")?,
        link2: resolve_link(m.link2.as_ref(), "link2")?,
        g: value(m.g, 9.81),
        pole_rate,
        drive,
        hub_offset: value(m.hub_offset, 0.0),
        damping: resolve_damping(m.damping.as_ref())?,
        dry_friction: m.dry_friction.as_ref().map_or_else(DryFriction::default, |d| DryFriction {
            hinge1: value(d.hinge1, 0.0),
            hinge2: value(d.hinge2, 0.0),
        }),
    };
    params.validate().map_err(|e| KeyError::from(e).under("model"))?;
    let initial = resolve_initial(&file.initial)?;
    let spec = resolve_spec(&file.simulate)?;
    check_rate_is_finite(&params.drive, spec.t_end)?;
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

fn pole_section(p: &ModelParams) -> Option<PoleSection> {
    let n = |x: f64| Some(Num(x));
    match &p.drive {
        PoleDrive::Constant => None,
        PoleDrive::Profile(RateProfile::Ramp { from, to, start, end, shape }) => Some(PoleSection {
            kind: Some(PoleKind::Ramp),
            from: n(*from),
            to: n(*to),
            start: n(*start),
            end: n(*end),
            shape: Some(*shape),
            ..Default::default()
        }),
        PoleDrive::Profile(RateProfile::Harmonic { mean, amplitude, frequency, phase }) => Some(PoleSection {
            kind: Some(PoleKind::Harmonic),
            mean: n(*mean),
            amplitude: n(*amplitude),
            frequency: n(*frequency),
            phase: n(*phase),
            ..Default::default()
        }),
        PoleDrive::Profile(RateProfile::Function(f)) => Some(PoleSection {
            kind: Some(PoleKind::Expression),
            rate_expression: Some(f.0.describe().to_string()),
            ..Default::default()
        }),
        PoleDrive::Free { inertia, torque } => Some(PoleSection {
            kind: Some(PoleKind::Free),
            rate: n(p.pole_rate),
            inertia: n(*inertia),
            torque: Some(torque_section(torque)),
            ..Default::default()
        }),
    }
}

fn torque_section(t: &TorqueLaw) -> TorqueSection {
    let n = |x: f64| Some(Num(x));
    match *t {
        TorqueLaw::None => TorqueSection { kind: Some(TorqueKind::None), ..Default::default() },
        TorqueLaw::Constant { torque } => {
            TorqueSection { kind: Some(TorqueKind::Constant), torque: n(torque), ..Default::default() }
        }
        TorqueLaw::SpeedControl { gain, target } => TorqueSection {
            kind: Some(TorqueKind::SpeedControl),
            gain: n(gain),
            target: n(target),
            ..Default::default()
        },
        TorqueLaw::DcMotor { stall_torque, free_speed } => TorqueSection {
            kind: Some(TorqueKind::DcMotor),
            stall_torque: n(stall_torque),
            free_speed: n(free_speed),
            ..Default::default()
        },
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
                pole_rate: matches!(p.drive, PoleDrive::Constant).then_some(Num(p.pole_rate)),
                hub_offset: (p.hub_offset != 0.0).then_some(Num(p.hub_offset)),
                pole: pole_section(p),
                link1: Some(link_section(&p.link1)),
                link2: Some(link_section(&p.link2)),
                damping: Some(damping_section(&p.damping)),
                dry_friction: (p.dry_friction != DryFriction::default()).then_some(crate::file::DryFrictionSection {
                    hinge1: Some(Num(p.dry_friction.hinge1)),
                    hinge2: Some(Num(p.dry_friction.hinge2)),
                }),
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
