//! Changes to the pole's drive, the hub offset and other numeric keys (the hinges' dry friction),
//! made through the scenario's keys (so that a bad value is refused with the key's name, as a
//! file's would be), and the time shift that makes a saved segment reproducible from t = 0.

use std::f64::consts::TAU;

use rotpend_core::model::{ModelParams, RampShape};
use rotpend_core::simulate::Start;
use rotpend_scenario::file::{Num, PoleKind, PoleSection, ScenarioFile, TorqueKind, TorqueSection};
use rotpend_scenario::rate_expr::shift_time;
use rotpend_scenario::{KeyError, Scenario, resolve};

/// Length of the ramp a switch to `ramp` sets up, s.
pub const DEFAULT_RAMP_SECS: f64 = 5.0;
/// Inertia of a pole switched to `free`, kg·m² (the examples' pole and hub).
pub const DEFAULT_POLE_INERTIA: f64 = 0.5;
/// Amplitude of a switched-to harmonic drive, rad/s.
pub const DEFAULT_AMPLITUDE: f64 = 1.0;
/// Frequency of a switched-to harmonic drive, Hz.
pub const DEFAULT_FREQUENCY: f64 = 0.5;
/// Torque of a switched-to constant torque law, N·m.
pub const DEFAULT_TORQUE: f64 = 1.0;
/// Gain of a switched-to speed control, N·m·s.
pub const DEFAULT_GAIN: f64 = 2.0;
/// Stall torque of a switched-to DC motor, N·m (the `motor` example's).
pub const DEFAULT_STALL_TORQUE: f64 = 4.0;
/// Below this |Ω|, rad/s, "twice the current rate" would be no change: 2π rad/s is used instead.
const AT_REST_RATE: f64 = 1e-6;

/// A change to the pole asked for by the controls.
#[derive(Debug, Clone, PartialEq)]
pub enum PoleChange {
    /// Switch to this kind of drive, with numbers that keep Ω continuous now (see [`apply`]).
    Kind(PoleKind),
    /// A free pole's torque law, with default numbers.
    Torque(TorqueKind),
    /// A ramp's shape.
    Shape(RampShape),
    /// An expression drive's Ω(t), as text in t.
    Expression(String),
    /// A numeric key (`model.pole.to`, `model.hub_offset`, …) set to a value in its unit.
    Number(&'static str, f64),
}

/// Twice `omega`, unless the pole is (nearly) at rest, where that is no change: then 2π rad/s.
fn doubled(omega: f64) -> f64 {
    if omega.abs() > AT_REST_RATE { 2.0 * omega } else { TAU }
}

/// The `[model.pole]` of a switch to `kind` at `now`: Ω(now) is the current rate, so nothing
/// jumps. A ramp runs from Ω to 2Ω over [`DEFAULT_RAMP_SECS`]; a harmonic drive swings about Ω
/// with its phase chosen so that sin = 0 now; an expression is Ω + 0.5 sin(t − now); a free pole
/// gets [`DEFAULT_POLE_INERTIA`], Ω as its initial rate and no torque.
fn kind_section(kind: PoleKind, now: &Start) -> Option<PoleSection> {
    let (t, w) = (now.t, now.pole_rate);
    let n = |x: f64| Some(Num(x));
    let section = match kind {
        PoleKind::Constant => return None,
        PoleKind::Ramp => PoleSection {
            from: n(w),
            to: n(doubled(w)),
            start: n(t),
            end: n(t + DEFAULT_RAMP_SECS),
            shape: Some(RampShape::Smooth),
            ..Default::default()
        },
        PoleKind::Harmonic => PoleSection {
            mean: n(w),
            amplitude: n(DEFAULT_AMPLITUDE),
            frequency: n(DEFAULT_FREQUENCY),
            phase: n((-TAU * DEFAULT_FREQUENCY * t).rem_euclid(TAU)),
            ..Default::default()
        },
        PoleKind::Expression => {
            PoleSection { rate_expression: Some(format!("{w:?} + 0.5*sin(t - {t:?})")), ..Default::default() }
        }
        PoleKind::Free => PoleSection {
            rate: n(w),
            inertia: n(DEFAULT_POLE_INERTIA),
            torque: Some(TorqueSection { kind: Some(TorqueKind::None), ..Default::default() }),
            ..Default::default()
        },
    };
    Some(PoleSection { kind: Some(kind), ..section })
}

/// `[model.pole.torque]` of a switch to `kind` with the pole at `omega` rad/s.
fn torque_section(kind: TorqueKind, omega: f64) -> TorqueSection {
    let n = |x: f64| Some(Num(x));
    let section = match kind {
        TorqueKind::None => TorqueSection::default(),
        TorqueKind::Constant => TorqueSection { torque: n(DEFAULT_TORQUE), ..Default::default() },
        TorqueKind::SpeedControl => {
            TorqueSection { gain: n(DEFAULT_GAIN), target: n(doubled(omega)), ..Default::default() }
        }
        TorqueKind::DcMotor => {
            TorqueSection { stall_torque: n(DEFAULT_STALL_TORQUE), free_speed: n(doubled(omega)), ..Default::default() }
        }
    };
    TorqueSection { kind: Some(kind), ..section }
}

/// The `[model.pole]` of `file`, or an error naming it when the drive is the constant shorthand.
fn pole(file: &mut ScenarioFile) -> Result<&mut PoleSection, KeyError> {
    file.model.pole.as_mut().ok_or_else(|| KeyError::new("model.pole", "this needs a [model.pole] drive"))
}

/// `base` with `params` as its model, as a file with every value explicit.
fn file_of(base: &Scenario, params: &ModelParams) -> ScenarioFile {
    let mut s = base.clone();
    s.params = params.clone();
    s.to_file()
}

/// The parameters after `change`, made at `now` to a rig with `params` (the rest of the
/// scenario, `base`, only has to resolve); errors name the key at fault.
pub fn apply(base: &Scenario, params: &ModelParams, now: &Start, change: &PoleChange) -> Result<ModelParams, KeyError> {
    let mut file = file_of(base, params);
    match change {
        PoleChange::Kind(kind) => {
            file.model.pole = kind_section(*kind, now);
            file.model.pole_rate = file.model.pole.is_none().then_some(Num(now.pole_rate));
        }
        PoleChange::Torque(kind) => pole(&mut file)?.torque = Some(torque_section(*kind, now.pole_rate)),
        PoleChange::Shape(shape) => pole(&mut file)?.shape = Some(*shape),
        PoleChange::Expression(text) => {
            let p = pole(&mut file)?;
            (p.rate, p.rate_expression) = (None, Some(text.clone()));
        }
        PoleChange::Number(path, value) => return set_number(base, params, path, *value),
    }
    Ok(resolve(file, &base.name)?.params)
}

/// The parameters with the numeric key `path` (`model.dry_friction.hinge1`, `model.pole.to`,
/// …) set to `value` in its unit, checked as a file's value would be: errors name the key.
pub fn set_number(base: &Scenario, params: &ModelParams, path: &str, value: f64) -> Result<ModelParams, KeyError> {
    let mut s = resolve(file_of(base, params), &base.name)?;
    s.set_number(path, value)?;
    Ok(s.params)
}

/// `s` (the setup at a segment's start) with its drive moved in time so that, run from t = 0,
/// it reproduces the segment begun at `t0`, s: a ramp's start and end and a harmonic drive's
/// phase shifted, an expression's `t` replaced by `t + t0`, a free pole started at the segment's
/// Ω, `pole_rate` (rad/s).
pub fn from_segment_start(s: &Scenario, t0: f64, pole_rate: f64) -> Result<Scenario, KeyError> {
    let mut file = s.to_file();
    if let Some(p) = file.model.pole.as_mut() {
        let shift = |n: &mut Option<Num>| {
            if let Some(v) = n.as_mut() {
                v.0 -= t0;
            }
        };
        match p.kind.unwrap_or_default() {
            PoleKind::Constant => {}
            PoleKind::Ramp => {
                shift(&mut p.start);
                shift(&mut p.end);
            }
            PoleKind::Harmonic => {
                let f = p.frequency.map_or(0.0, |n| n.0);
                if let Some(phase) = p.phase.as_mut() {
                    phase.0 = (phase.0 + TAU * f * t0).rem_euclid(TAU);
                }
            }
            PoleKind::Expression => {
                if t0 != 0.0 {
                    p.rate_expression = p.rate_expression.as_deref().map(|text| shift_time(text, t0));
                }
            }
            PoleKind::Free => p.rate = Some(Num(pole_rate)),
        }
    }
    resolve(file, &s.name)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use rotpend_core::model::{PoleDrive, State};
    use rotpend_scenario::{Preset, Source, load};

    /// Rates of two descriptions of one drive agree to rounding.
    const SAME_RATE: f64 = 1e-12;

    fn preset(n: u8) -> Scenario {
        load(&Source::Preset(Preset::get(n).unwrap()), &[]).unwrap()
    }

    fn now(t: f64, pole_rate: f64) -> Start {
        Start { t, state: State::default(), pole_angle: 0.0, pole_rate }
    }

    #[test]
    fn a_switched_drive_starts_at_the_current_rate() {
        let base = preset(3);
        let at = now(2.5, 1.7);
        for kind in [PoleKind::Constant, PoleKind::Ramp, PoleKind::Harmonic, PoleKind::Expression, PoleKind::Free] {
            let p = apply(&base, &base.params, &at, &PoleChange::Kind(kind)).unwrap();
            let model = p.validate().unwrap();
            assert_eq!(p.drive.kind(), kind.name());
            assert!((model.prescribed_rate(at.t).0 - at.pole_rate).abs() < SAME_RATE, "{kind:?}: {p:?}");
        }
        // The ramp doubles the rate over five seconds.
        let ramp = apply(&base, &base.params, &at, &PoleChange::Kind(PoleKind::Ramp)).unwrap().validate().unwrap();
        assert!((ramp.prescribed_rate(at.t + DEFAULT_RAMP_SECS).0 - 3.4).abs() < SAME_RATE);
    }

    #[test]
    fn a_bad_number_is_refused_with_its_key() {
        let base = preset(3);
        let ramp = apply(&base, &base.params, &now(0.0, 1.0), &PoleChange::Kind(PoleKind::Ramp)).unwrap();
        let e = apply(&base, &ramp, &now(0.0, 1.0), &PoleChange::Number("model.pole.end", -1.0)).unwrap_err();
        assert!(e.to_string().contains("model.pole.end"), "{e}");
        // A torque law needs a free pole.
        assert!(apply(&base, &ramp, &now(0.0, 1.0), &PoleChange::Torque(TorqueKind::Constant)).is_err());
        let offset = apply(&base, &ramp, &now(0.0, 1.0), &PoleChange::Number("model.hub_offset", 0.3)).unwrap();
        assert_eq!((offset.hub_offset, offset.drive.kind()), (0.3, "ramp"));
    }

    #[test]
    fn shifted_drives_run_the_same_rate_from_zero() {
        let base = preset(3);
        let t0 = 3.25;
        let kinds = [PoleKind::Ramp, PoleKind::Harmonic, PoleKind::Expression];
        for kind in kinds {
            let p = apply(&base, &base.params, &now(1.0, 2.0), &PoleChange::Kind(kind)).unwrap();
            let mut s = base.clone();
            s.params = p;
            let shifted = from_segment_start(&s, t0, 0.0).unwrap();
            let (a, b) = (s.params.validate().unwrap(), shifted.params.validate().unwrap());
            for tau in [0.0, 0.4, 1.9, 4.0, 7.5] {
                let (wa, wb) = (a.prescribed_rate(tau + t0), b.prescribed_rate(tau));
                assert!((wa.0 - wb.0).abs() < SAME_RATE && (wa.1 - wb.1).abs() < SAME_RATE, "{kind:?} at {tau}");
            }
        }
        assert!(matches!(from_segment_start(&base, t0, 0.0).unwrap().params.drive, PoleDrive::Constant));
    }

    #[test]
    fn a_segment_of_an_expression_with_an_implicit_product_in_t_saves() {
        // The viewer's own copy of the tokenizer shifted `2t` to `2(t + 1.5)`, which the
        // expression reader refuses; names are now read in any case, so `T` is shifted too.
        let base = preset(3);
        let mut file = base.to_file();
        file.model.pole_rate = None;
        file.model.pole = Some(PoleSection {
            kind: Some(PoleKind::Expression),
            rate_expression: Some("2t + sin(T)".into()),
            ..Default::default()
        });
        let s = resolve(file, &base.name).unwrap();
        let PoleDrive::Profile(shifted) = from_segment_start(&s, 1.5, 0.0).unwrap().params.drive else { panic!() };
        let PoleDrive::Profile(original) = &s.params.drive else { panic!() };
        assert_eq!(shifted.rate(0.5), original.rate(2.0));
    }
}
