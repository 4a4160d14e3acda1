//! The scenario file as written on disk (TOML). Every field is optional; defaults are filled in
//! when the file is resolved into a [`super::Scenario`].

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::expr;

/// A number that may be written as a number or as a short expression (`"pi/3"`, `"60 deg"`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(self.0)
    }
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Num;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number or an expression such as \"pi/3\" or \"60 deg\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Num, E> {
                Ok(Num(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Num, E> {
                Ok(Num(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Num, E> {
                Ok(Num(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Num, E> {
                expr::evaluate(v)
                    .map(Num)
                    .map_err(|why| E::custom(format!("cannot evaluate \"{}\": {why}", expr::quote(v))))
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// The whole file.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Name of the run; also the default output folder `out/<name>`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(default)]
    pub model: ModelSection,
    #[serde(default)]
    pub initial: InitialSection,
    #[serde(default)]
    pub simulate: SimulateSection,
}

/// `[model]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSection {
    /// m/s².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub g: Option<Num>,
    /// Ω, rad/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pole_rate: Option<Num>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link1: Option<LinkSection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link2: Option<LinkSection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<DampingSection>,
}

/// `[model.link1]`, `[model.link2]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSection {
    /// kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub m: Option<Num>,
    /// m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub l: Option<Num>,
    /// m (default l/2).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub a: Option<Num>,
    /// kg·m² (default m l²/12).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub j: Option<Num>,
    /// kg·m² (default 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axial: Option<Num>,
}

/// The form of the viscous damping (PHYSICS §5), as `model.damping.kind` names it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DampingKind {
    /// Torques against the absolute rates (c1, c2, c12).
    #[default]
    Absolute,
    /// Torques against the hinge rates (c1, c2).
    Joint,
    /// A full 2×2 matrix.
    Matrix,
}

impl DampingKind {
    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            DampingKind::Absolute => "absolute",
            DampingKind::Joint => "joint",
            DampingKind::Matrix => "matrix",
        }
    }
}

/// The integrator, as `simulate.integrator` names it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorKind {
    /// Classical fixed-step RK4 (step `simulate.dt`).
    Rk4,
    /// Dormand–Prince 5(4).
    Dopri5,
    /// Hairer's DOP853.
    #[default]
    Dop853,
    /// Verner's "most efficient" 7(6) pair.
    Vern7,
    /// Verner's "most efficient" 9(8) pair.
    Vern9,
    /// The fastest method for the tolerance: vern9 up to rtol 1e-6, vern7 up to 1e-4, dop853
    /// above (`Method::resolve`).
    Auto,
}

impl IntegratorKind {
    /// Every integrator, in the order the help lists them.
    pub const ALL: [IntegratorKind; 6] = [
        IntegratorKind::Rk4,
        IntegratorKind::Dopri5,
        IntegratorKind::Dop853,
        IntegratorKind::Vern7,
        IntegratorKind::Vern9,
        IntegratorKind::Auto,
    ];

    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            IntegratorKind::Rk4 => "rk4",
            IntegratorKind::Dopri5 => "dopri5",
            IntegratorKind::Dop853 => "dop853",
            IntegratorKind::Vern7 => "vern7",
            IntegratorKind::Vern9 => "vern9",
            IntegratorKind::Auto => "auto",
        }
    }
}

/// `[model.damping]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingSection {
    /// `absolute` (default), `joint` or `matrix`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kind: Option<DampingKind>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub c1: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub c2: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub c12: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub matrix: Option<[[Num; 2]; 2]>,
}

/// `[initial]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSection {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theta1: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theta2: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theta1_dot: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theta2_dot: Option<Num>,
}

/// `[simulate]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulateSection {
    /// s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_end: Option<Num>,
    /// s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt_out: Option<Num>,
    /// `rk4`, `dopri5`, `dop853`, `vern7`, `vern9` or `auto`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub integrator: Option<IntegratorKind>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rtol: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub atol: Option<Num>,
    /// RK4 step, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt: Option<Num>,
    /// Step budget (accepted plus rejected).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_steps: Option<u64>,
}
