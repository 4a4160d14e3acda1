//! The scenario file as written on disk (TOML). Every field is optional; defaults are filled in
//! when the file is resolved into a [`super::Scenario`].

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::expr;
use super::names::{self, Named, named_by_its_own_list};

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

named_by_its_own_list!(PoleKind, TorqueKind, DampingKind, IntegratorKind);

impl Named for rotpend_core::model::RampShape {
    const ALL: &'static [Self] = &[Self::Linear, Self::Smooth];
    fn name(self) -> &'static str {
        match self {
            Self::Linear => "linear",
            Self::Smooth => "smooth",
        }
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
    /// Ω, rad/s: shorthand for `[model.pole] kind = "constant"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pole_rate: Option<Num>,
    /// m: hinge 1's distance from the pole axis.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hub_offset: Option<Num>,
    /// How the pole turns (docs/physics.md §10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pole: Option<PoleSection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link1: Option<LinkSection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link2: Option<LinkSection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<DampingSection>,
    /// Coulomb friction in the hinges (docs/physics.md §11).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dry_friction: Option<DryFrictionSection>,
}

/// `[model.dry_friction]`: Coulomb friction torque magnitudes, N·m.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DryFrictionSection {
    /// Pole–link 1 hinge, N·m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hinge1: Option<Num>,
    /// Link 1–link 2 hinge, N·m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hinge2: Option<Num>,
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

/// The pole's motion, as `model.pole.kind` names it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PoleKind {
    /// Ω = `rate`.
    #[default]
    Constant,
    /// From `from` to `to` between `start` and `end`.
    Ramp,
    /// `mean + amplitude·sin(2π·frequency·t + phase)`.
    Harmonic,
    /// `rate` as an expression in t.
    Expression,
    /// A free pole of inertia `inertia` under `[model.pole.torque]`.
    Free,
}

impl PoleKind {
    /// Every kind, by name.
    pub const ALL: [PoleKind; 5] =
        [PoleKind::Constant, PoleKind::Ramp, PoleKind::Harmonic, PoleKind::Expression, PoleKind::Free];

    /// The keys of `[model.pole]` this kind uses (besides `kind`).
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            PoleKind::Constant | PoleKind::Expression => &["rate"],
            PoleKind::Ramp => &["from", "to", "start", "end", "shape"],
            PoleKind::Harmonic => &["mean", "amplitude", "frequency", "phase"],
            PoleKind::Free => &["rate", "inertia", "torque"],
        }
    }

    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            PoleKind::Constant => "constant",
            PoleKind::Ramp => "ramp",
            PoleKind::Harmonic => "harmonic",
            PoleKind::Expression => "expression",
            PoleKind::Free => "free",
        }
    }
}

/// A free pole's torque law, as `model.pole.torque.kind` names it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TorqueKind {
    /// No torque.
    #[default]
    None,
    /// `torque`.
    Constant,
    /// `gain·(target − Ω)`.
    SpeedControl,
    /// `stall_torque·(1 − Ω/free_speed)`.
    DcMotor,
}

impl TorqueKind {
    /// Every kind, by name.
    pub const ALL: [TorqueKind; 4] =
        [TorqueKind::None, TorqueKind::Constant, TorqueKind::SpeedControl, TorqueKind::DcMotor];

    /// The keys of `[model.pole.torque]` this kind uses (besides `kind`).
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            TorqueKind::None => &[],
            TorqueKind::Constant => &["torque"],
            TorqueKind::SpeedControl => &["gain", "target"],
            TorqueKind::DcMotor => &["stall_torque", "free_speed"],
        }
    }

    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            TorqueKind::None => "none",
            TorqueKind::Constant => "constant",
            TorqueKind::SpeedControl => "speed_control",
            TorqueKind::DcMotor => "dc_motor",
        }
    }
}

/// `[model.pole]`. Its `rate` is a number (a constant or a free pole's initial rate) or, for
/// `kind = "expression"`, text in `t`; the two are kept apart here.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(from = "PoleTable", into = "PoleTable")]
pub struct PoleSection {
    pub kind: Option<PoleKind>,
    /// rad/s, when `rate` is a number (a set number wins over a text one).
    pub rate: Option<Num>,
    /// `rate` when it is text that is not a constant (an expression in t).
    pub rate_expression: Option<String>,
    pub from: Option<Num>,
    pub to: Option<Num>,
    pub start: Option<Num>,
    pub end: Option<Num>,
    pub shape: Option<rotpend_core::model::RampShape>,
    pub mean: Option<Num>,
    pub amplitude: Option<Num>,
    pub frequency: Option<Num>,
    pub phase: Option<Num>,
    pub inertia: Option<Num>,
    pub torque: Option<TorqueSection>,
}

/// `rate` as written: a number (or constant expression) or text in t.
#[derive(Debug, Clone, PartialEq)]
enum RateValue {
    Number(Num),
    Text(String),
}

impl Serialize for RateValue {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            RateValue::Number(n) => n.serialize(s),
            RateValue::Text(t) => s.serialize_str(t),
        }
    }
}

impl<'de> Deserialize<'de> for RateValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = RateValue;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number, or an expression such as \"2*pi\" or, in t, \"pi*min(t/5, 1)\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<RateValue, E> {
                Ok(RateValue::Number(Num(v)))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<RateValue, E> {
                Ok(RateValue::Number(Num(v as f64)))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<RateValue, E> {
                Ok(RateValue::Number(Num(v as f64)))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<RateValue, E> {
                // A constant expression is a number; anything else is checked as an expression in
                // t when the scenario is resolved.
                Ok(expr::evaluate(v).map_or_else(|_| RateValue::Text(v.to_string()), |x| RateValue::Number(Num(x))))
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// `[model.pole]` as it is on disk.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PoleTable {
    #[serde(skip_serializing_if = "Option::is_none")]
    kind: Option<PoleKind>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rate: Option<RateValue>,
    #[serde(skip_serializing_if = "Option::is_none")]
    from: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    to: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    start: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    end: Option<Num>,
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "names::deserialize_option")]
    shape: Option<rotpend_core::model::RampShape>,
    #[serde(skip_serializing_if = "Option::is_none")]
    mean: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    amplitude: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    frequency: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    phase: Option<Num>,
    #[serde(skip_serializing_if = "Option::is_none")]
    inertia: Option<Num>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    torque: Option<TorqueSection>,
}

impl From<PoleTable> for PoleSection {
    fn from(t: PoleTable) -> Self {
        let (rate, rate_expression) = match t.rate {
            Some(RateValue::Number(n)) => (Some(n), None),
            Some(RateValue::Text(text)) => (None, Some(text)),
            None => (None, None),
        };
        Self {
            kind: t.kind,
            rate,
            rate_expression,
            from: t.from,
            to: t.to,
            start: t.start,
            end: t.end,
            shape: t.shape,
            mean: t.mean,
            amplitude: t.amplitude,
            frequency: t.frequency,
            phase: t.phase,
            inertia: t.inertia,
            torque: t.torque,
        }
    }
}

impl From<PoleSection> for PoleTable {
    fn from(s: PoleSection) -> Self {
        let rate = match (s.rate, s.rate_expression) {
            (Some(n), _) => Some(RateValue::Number(n)),
            (None, Some(text)) => Some(RateValue::Text(text)),
            (None, None) => None,
        };
        Self {
            kind: s.kind,
            rate,
            from: s.from,
            to: s.to,
            start: s.start,
            end: s.end,
            shape: s.shape,
            mean: s.mean,
            amplitude: s.amplitude,
            frequency: s.frequency,
            phase: s.phase,
            inertia: s.inertia,
            torque: s.torque,
        }
    }
}

/// `[model.pole.torque]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueSection {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kind: Option<TorqueKind>,
    /// N·m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque: Option<Num>,
    /// N·m·s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gain: Option<Num>,
    /// rad/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<Num>,
    /// N·m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stall_torque: Option<Num>,
    /// rad/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub free_speed: Option<Num>,
}

/// The form of the viscous damping (docs/physics.md §5), as `model.damping.kind` names it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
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
    /// Every kind, by name.
    pub const ALL: [DampingKind; 3] = [DampingKind::Absolute, DampingKind::Joint, DampingKind::Matrix];

    /// The keys of `[model.damping]` this kind uses (besides `kind`).
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            DampingKind::Absolute => &["c1", "c2", "c12"],
            DampingKind::Joint => &["c1", "c2"],
            DampingKind::Matrix => &["matrix"],
        }
    }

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
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorKind {
    /// Classical fixed-step RK4 (step `simulate.dt`).
    Rk4,
    /// Dormand–Prince 5(4).
    Dopri5,
    /// Hairer's DOP853 (what the report's presets name).
    Dop853,
    /// Verner's "most efficient" 7(6) pair.
    Vern7,
    /// Verner's "most efficient" 9(8) pair.
    Vern9,
    /// The fastest method for the tolerance: vern9 up to rtol 1e-6, vern7 up to 1e-4, dop853
    /// above (`Method::resolve`); the default when a file names none.
    #[default]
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

#[cfg(test)]
mod tests {
    use super::*;

    /// What serde writes for a choice: its name in files.
    fn written<T: Serialize>(choice: T) -> String {
        #[derive(Serialize)]
        struct One<T> {
            v: T,
        }
        let text = toml::to_string(&One { v: choice }).unwrap_or_default();
        text.trim().trim_start_matches("v = ").trim_matches('"').to_string()
    }

    fn names_are_what_serde_writes<T: Named + Serialize>() {
        for &choice in T::ALL {
            assert_eq!(written(choice), choice.name());
        }
    }

    /// Each choice's position in its `ALL`, by a match that names every variant, and how many
    /// variants there are: a new variant does not compile until it has a position here (and the
    /// count is raised), and the test then fails until `ALL` lists it there; `ALL` is what files
    /// can name.
    fn positions() -> [(usize, usize); 5] {
        let pole = |k: PoleKind| match k {
            PoleKind::Constant => 0,
            PoleKind::Ramp => 1,
            PoleKind::Harmonic => 2,
            PoleKind::Expression => 3,
            PoleKind::Free => 4,
        };
        let torque = |k: TorqueKind| match k {
            TorqueKind::None => 0,
            TorqueKind::Constant => 1,
            TorqueKind::SpeedControl => 2,
            TorqueKind::DcMotor => 3,
        };
        let damping = |k: DampingKind| match k {
            DampingKind::Absolute => 0,
            DampingKind::Joint => 1,
            DampingKind::Matrix => 2,
        };
        let integrator = |k: IntegratorKind| match k {
            IntegratorKind::Rk4 => 0,
            IntegratorKind::Dopri5 => 1,
            IntegratorKind::Dop853 => 2,
            IntegratorKind::Vern7 => 3,
            IntegratorKind::Vern9 => 4,
            IntegratorKind::Auto => 5,
        };
        let shape = |k: rotpend_core::model::RampShape| match k {
            rotpend_core::model::RampShape::Linear => 0,
            rotpend_core::model::RampShape::Smooth => 1,
        };
        fn check<T: Named>(position: impl Fn(T) -> usize, count: usize) -> (usize, usize) {
            for (i, &choice) in T::ALL.iter().enumerate() {
                assert_eq!(position(choice), i, "{}", choice.name());
            }
            (T::ALL.len(), count)
        }
        [check(pole, 5), check(torque, 4), check(damping, 3), check(integrator, 6), check(shape, 2)]
    }

    #[test]
    fn every_variant_is_in_its_list_of_choices() {
        for (listed, variants) in positions() {
            assert_eq!(listed, variants);
        }
    }

    #[test]
    fn every_choice_reads_the_name_it_is_written_with() {
        names_are_what_serde_writes::<PoleKind>();
        names_are_what_serde_writes::<TorqueKind>();
        names_are_what_serde_writes::<DampingKind>();
        names_are_what_serde_writes::<IntegratorKind>();
        names_are_what_serde_writes::<rotpend_core::model::RampShape>();
    }
}
