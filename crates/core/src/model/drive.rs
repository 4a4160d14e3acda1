//! How the pole turns (docs/physics.md §10): at a constant rate, along a prescribed profile Ω(t), or
//! freely under a motor's torque law.

use std::fmt;
use std::sync::Arc;

use super::error::{ParamError, finite};

/// The pole's motion. The default is the report's: a constant rate (`ModelParams::pole_rate`).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum PoleDrive {
    /// Ω = `pole_rate` at all times; the Jacobi integral is conserved without friction.
    #[default]
    Constant,
    /// Ω(t) prescribed: the drive supplies whatever torque that takes.
    Profile(RateProfile),
    /// The pole turns freely: φ and Ω are state variables, `pole_rate` is the initial Ω, and the
    /// motor applies `torque` to a pole of inertia `inertia` about its axis.
    Free {
        /// Inertia of the pole and hub about the axis, kg·m² (> 0).
        inertia: f64,
        /// The motor's torque law.
        torque: TorqueLaw,
    },
}

/// A prescribed pole rate Ω(t), rad/s.
#[derive(Debug, Clone, PartialEq)]
pub enum RateProfile {
    /// `Ω = from + (to − from)·w(s)`, `s = clamp((t − start)/(end − start), 0, 1)`.
    Ramp {
        /// Rate before the ramp, rad/s.
        from: f64,
        /// Rate after the ramp, rad/s.
        to: f64,
        /// Start of the ramp, s.
        start: f64,
        /// End of the ramp, s (> start).
        end: f64,
        /// The shape `w(s)`.
        shape: RampShape,
    },
    /// `Ω = mean + amplitude·sin(2π·frequency·t + phase)`.
    Harmonic {
        /// Mean rate, rad/s.
        mean: f64,
        /// Amplitude, rad/s.
        amplitude: f64,
        /// Frequency, Hz (≥ 0).
        frequency: f64,
        /// Phase, rad.
        phase: f64,
    },
    /// Any function of time with an exact derivative (an expression evaluated on dual numbers).
    Function(RateFunction),
}

/// The shape of a ramp, `w: [0, 1] → [0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "snake_case"))]
pub enum RampShape {
    /// `w(s) = s`: constant angular acceleration, a jump in Ω̇ at both ends.
    Linear,
    /// `w(s) = (1 − cos πs)/2`: Ω̇ starts and ends at zero.
    Smooth,
}

/// The motor's torque on a free pole, N·m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum TorqueLaw {
    /// No torque: L_z and E are conserved without friction.
    #[default]
    None,
    /// A constant torque, N·m.
    Constant {
        /// N·m.
        torque: f64,
    },
    /// `τ = gain·(target − Ω)`.
    SpeedControl {
        /// N·m·s.
        gain: f64,
        /// rad/s.
        target: f64,
    },
    /// A DC motor's straight line, `τ = stall_torque·(1 − Ω/free_speed)`.
    DcMotor {
        /// Torque at Ω = 0, N·m.
        stall_torque: f64,
        /// Rate at which the torque vanishes, rad/s (≠ 0).
        free_speed: f64,
    },
}

/// A rate profile given as code: `Ω(t)` and its exact derivative `Ω̇(t)`.
pub trait RateCurve: Send + Sync {
    /// `(Ω(t), Ω̇(t))`, rad/s and rad/s².
    fn rate(&self, t: f64) -> (f64, f64);
    /// What the curve is, for messages and files (the expression's text).
    fn describe(&self) -> &str;
}

/// A shared [`RateCurve`]; two are equal when they describe the same text.
#[derive(Clone)]
pub struct RateFunction(pub Arc<dyn RateCurve>);

impl fmt::Debug for RateFunction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "RateFunction({:?})", self.0.describe())
    }
}

impl PartialEq for RateFunction {
    fn eq(&self, other: &Self) -> bool {
        self.0.describe() == other.0.describe()
    }
}

impl RampShape {
    /// `w(s)`.
    fn weight(self, s: f64) -> f64 {
        match self {
            RampShape::Linear => s,
            RampShape::Smooth => 0.5 * (1.0 - (std::f64::consts::PI * s).cos()),
        }
    }

    /// `dw/ds`.
    fn slope(self, s: f64) -> f64 {
        match self {
            RampShape::Linear => 1.0,
            RampShape::Smooth => 0.5 * std::f64::consts::PI * (std::f64::consts::PI * s).sin(),
        }
    }

    /// `∫₀ˢ w`.
    fn area(self, s: f64) -> f64 {
        match self {
            RampShape::Linear => 0.5 * s * s,
            RampShape::Smooth => 0.5 * (s - (std::f64::consts::PI * s).sin() / std::f64::consts::PI),
        }
    }

    /// The lowercase name used in files.
    pub fn name(self) -> &'static str {
        match self {
            RampShape::Linear => "linear",
            RampShape::Smooth => "smooth",
        }
    }
}

impl RateProfile {
    /// `(Ω(t), Ω̇(t))`, rad/s and rad/s². At a ramp's corners Ω̇ is the one-sided value after
    /// the corner (the ramp's at `start`, 0 at `end`), the value a solver restarted there needs.
    pub fn rate(&self, t: f64) -> (f64, f64) {
        match self {
            RateProfile::Ramp { from, to, start, end, shape } => {
                let span = end - start;
                let s = ((t - start) / span).clamp(0.0, 1.0);
                let inside = t >= *start && t < *end;
                let rate_of_change = if inside { (to - from) * shape.slope(s) / span } else { 0.0 };
                (from + (to - from) * shape.weight(s), rate_of_change)
            }
            RateProfile::Harmonic { mean, amplitude, frequency, phase } => {
                let w = 2.0 * std::f64::consts::PI * frequency;
                let (sin, cos) = (w * t + phase).sin_cos();
                (mean + amplitude * sin, amplitude * w * cos)
            }
            RateProfile::Function(f) => f.0.rate(t),
        }
    }

    /// The pole angle `φ(t) = ∫₀ᵗ Ω`, rad, in closed form; `None` for a [`RateProfile::Function`].
    pub fn angle(&self, t: f64) -> Option<f64> {
        match self {
            RateProfile::Ramp { from, to, start, end, shape } => {
                // W(τ) = ∫ w(s(τ)) dτ, taken as 0 before the ramp: span·area(s) inside it, and the
                // whole ramp's area plus the time since its end after it.
                let span = end - start;
                let w = |tau: f64| {
                    if tau <= *start {
                        0.0
                    } else if tau >= *end {
                        span * shape.area(1.0) + (tau - end)
                    } else {
                        span * shape.area((tau - start) / span)
                    }
                };
                Some(from * t + (to - from) * (w(t) - w(0.0)))
            }
            RateProfile::Harmonic { mean, amplitude, frequency, phase } => {
                let w = 2.0 * std::f64::consts::PI * frequency;
                if w == 0.0 {
                    Some((mean + amplitude * phase.sin()) * t)
                } else {
                    Some(mean * t - amplitude / w * ((w * t + phase).cos() - phase.cos()))
                }
            }
            RateProfile::Function(_) => None,
        }
    }

    /// The times where Ω̇ or Ω̈ jumps (a ramp's start and end): an integration should stop and
    /// restart there rather than step across.
    pub fn corners(&self) -> Vec<f64> {
        match self {
            RateProfile::Ramp { start, end, .. } => vec![*start, *end],
            RateProfile::Harmonic { .. } | RateProfile::Function(_) => Vec::new(),
        }
    }

    /// The kind's name used in files: `ramp`, `harmonic` or `expression`.
    pub fn kind(&self) -> &'static str {
        match self {
            RateProfile::Ramp { .. } => "ramp",
            RateProfile::Harmonic { .. } => "harmonic",
            RateProfile::Function(_) => "expression",
        }
    }

    fn validate(&self) -> Result<(), ParamError> {
        match self {
            RateProfile::Ramp { from, to, start, end, .. } => {
                for (field, v) in [("from", from), ("to", to), ("start", start), ("end", end)] {
                    finite(&format!("pole.{field}"), *v)?;
                }
                if end <= start {
                    return Err(ParamError::value(
                        "pole.end",
                        *end,
                        format!("the ramp must end after it starts (start = {start} s)"),
                    ));
                }
                if !((to - from) / (end - start)).is_finite() {
                    return Err(ParamError::value(
                        "pole.end",
                        *end,
                        "the ramp is too steep: (to − from)/(end − start) overflows",
                    ));
                }
                Ok(())
            }
            RateProfile::Harmonic { mean, amplitude, frequency, phase } => {
                for (field, v) in [("mean", mean), ("amplitude", amplitude), ("frequency", frequency), ("phase", phase)]
                {
                    finite(&format!("pole.{field}"), *v)?;
                }
                if *frequency < 0.0 {
                    return Err(ParamError::value("pole.frequency", *frequency, "must be ≥ 0 Hz"));
                }
                if !(amplitude * 2.0 * std::f64::consts::PI * frequency).is_finite() {
                    return Err(ParamError::value(
                        "pole.frequency",
                        *frequency,
                        "is too high for this amplitude: Ω̇ = 2π·frequency·amplitude overflows",
                    ));
                }
                Ok(())
            }
            RateProfile::Function(f) => {
                let (rate, slope) = f.0.rate(0.0);
                if !(rate.is_finite() && slope.is_finite()) {
                    return Err(ParamError::new(
                        "pole.rate",
                        format!("\"{}\" is not finite at t = 0 s (Ω = {rate:e}, Ω̇ = {slope:e})", f.0.describe()),
                    ));
                }
                Ok(())
            }
        }
    }
}

impl TorqueLaw {
    /// The torque at pole rate `omega`, N·m, in any number type (dual numbers for the Jacobian).
    #[inline(always)]
    pub(crate) fn formula<T: crate::arith::Scalar>(&self, omega: T) -> T {
        let k = T::constant;
        match *self {
            TorqueLaw::None => k(0.0),
            TorqueLaw::Constant { torque } => k(torque),
            TorqueLaw::SpeedControl { gain, target } => k(gain) * (k(target) - omega),
            TorqueLaw::DcMotor { stall_torque, free_speed } => k(stall_torque) * (k(1.0) - omega * k(1.0 / free_speed)),
        }
    }

    /// The torque at pole rate `omega`, N·m.
    pub fn torque(&self, omega: f64) -> f64 {
        self.formula(omega)
    }

    /// `dτ/dΩ`, N·m·s (every law here is affine in Ω).
    pub fn slope(&self) -> f64 {
        match *self {
            TorqueLaw::None | TorqueLaw::Constant { .. } => 0.0,
            TorqueLaw::SpeedControl { gain, .. } => -gain,
            TorqueLaw::DcMotor { stall_torque, free_speed } => -stall_torque / free_speed,
        }
    }

    /// The kind's name used in files.
    pub fn kind(&self) -> &'static str {
        match self {
            TorqueLaw::None => "none",
            TorqueLaw::Constant { .. } => "constant",
            TorqueLaw::SpeedControl { .. } => "speed_control",
            TorqueLaw::DcMotor { .. } => "dc_motor",
        }
    }

    fn validate(&self) -> Result<(), ParamError> {
        let numbers: &[(&str, f64)] = match self {
            TorqueLaw::None => &[],
            TorqueLaw::Constant { torque } => &[("torque", *torque)],
            TorqueLaw::SpeedControl { gain, target } => &[("gain", *gain), ("target", *target)],
            TorqueLaw::DcMotor { stall_torque, free_speed } => {
                &[("stall_torque", *stall_torque), ("free_speed", *free_speed)]
            }
        };
        for (field, v) in numbers {
            finite(&format!("pole.torque.{field}"), *v)?;
        }
        if let TorqueLaw::DcMotor { free_speed, .. } = self
            && *free_speed == 0.0
        {
            return Err(ParamError::value("pole.torque.free_speed", 0.0, "must not be 0 rad/s"));
        }
        Ok(())
    }
}

impl PoleDrive {
    /// The kind's name used in files: `constant`, `ramp`, `harmonic`, `expression` or `free`.
    pub fn kind(&self) -> &'static str {
        match self {
            PoleDrive::Constant => "constant",
            PoleDrive::Profile(p) => p.kind(),
            PoleDrive::Free { .. } => "free",
        }
    }

    /// Checks every number of the drive, naming it (`pole.end`, `pole.inertia`, …).
    pub(crate) fn validate(&self) -> Result<(), ParamError> {
        match self {
            PoleDrive::Constant => Ok(()),
            PoleDrive::Profile(p) => p.validate(),
            PoleDrive::Free { inertia, torque } => {
                finite("pole.inertia", *inertia)?;
                if *inertia <= 0.0 {
                    return Err(ParamError::value(
                        "pole.inertia",
                        *inertia,
                        "a free pole needs an inertia about its axis > 0 kg·m²",
                    ));
                }
                torque.validate()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp(shape: RampShape) -> RateProfile {
        RateProfile::Ramp { from: 0.5, to: 2.0 * std::f64::consts::PI, start: 1.0, end: 6.0, shape }
    }

    /// Simpson's rule on a fine grid over `[a, b]`.
    fn simpson(p: &RateProfile, a: f64, b: f64) -> f64 {
        let n = 20_000;
        let h = (b - a) / n as f64;
        let f = |k: usize| p.rate(a + k as f64 * h).0;
        let inner: f64 = (1..n).map(|k| if k % 2 == 1 { 4.0 * f(k) } else { 2.0 * f(k) }).sum();
        h / 3.0 * (f(0) + inner + f(n))
    }

    /// An independent φ(t) = ∫₀ᵗ Ω: Simpson's rule on the smooth pieces between a ramp's corners.
    fn quadrature(p: &RateProfile, t: f64) -> f64 {
        let mut cuts = vec![0.0];
        if let RateProfile::Ramp { start, end, .. } = p {
            cuts.extend([*start, *end].into_iter().filter(|&c| c > 0.0 && c < t));
        }
        cuts.push(t);
        cuts.windows(2).map(|w| simpson(p, w[0], w[1])).sum()
    }

    #[test]
    fn closed_form_angles_are_the_integral_of_the_rate() {
        let profiles = [
            ramp(RampShape::Linear),
            ramp(RampShape::Smooth),
            RateProfile::Ramp { from: 1.0, to: 3.0, start: -2.0, end: 2.0, shape: RampShape::Smooth },
            RateProfile::Harmonic { mean: 3.0, amplitude: 0.7, frequency: 0.4, phase: 0.3 },
            RateProfile::Harmonic { mean: 3.0, amplitude: 0.7, frequency: 0.0, phase: 0.3 },
        ];
        for p in &profiles {
            for t in [0.5, 1.0, 3.7, 6.0, 9.25] {
                let exact = p.angle(t).unwrap_or_else(|| panic!("{p:?} has a closed form"));
                let numeric = quadrature(p, t);
                assert!((exact - numeric).abs() < 1e-8, "{p:?} at t = {t}: {exact} vs {numeric}");
            }
        }
    }

    #[test]
    fn rate_derivatives_match_central_differences() {
        let profiles = [
            ramp(RampShape::Linear),
            ramp(RampShape::Smooth),
            RateProfile::Harmonic { mean: 3.0, amplitude: 0.7, frequency: 0.4, phase: 0.3 },
        ];
        for p in &profiles {
            for t in [0.3, 1.5, 3.7, 5.9, 8.0] {
                let h = 1e-6;
                let fd = (p.rate(t + h).0 - p.rate(t - h).0) / (2.0 * h);
                assert!((p.rate(t).1 - fd).abs() < 1e-7, "{p:?} at {t}: {} vs {fd}", p.rate(t).1);
            }
        }
    }

    #[test]
    fn ramps_start_and_end_where_they_say() {
        for shape in [RampShape::Linear, RampShape::Smooth] {
            let p = ramp(shape);
            assert_eq!(p.rate(0.0), (0.5, 0.0));
            assert_eq!(p.rate(6.0).0, 2.0 * std::f64::consts::PI);
            assert_eq!(p.rate(100.0), (2.0 * std::f64::consts::PI, 0.0));
        }
        // The smooth ramp's acceleration vanishes at both ends; the linear one's does not.
        assert!(ramp(RampShape::Smooth).rate(1.0 + 1e-9).1.abs() < 1e-6);
        assert!(ramp(RampShape::Linear).rate(1.0 + 1e-9).1 > 1.0);
    }

    #[test]
    fn bad_drives_name_their_field() {
        let bad_ramp = PoleDrive::Profile(RateProfile::Ramp {
            from: 0.0,
            to: 1.0,
            start: 5.0,
            end: 5.0,
            shape: RampShape::Linear,
        });
        assert_eq!(bad_ramp.validate().unwrap_err().field, "pole.end");
        let no_inertia = PoleDrive::Free { inertia: 0.0, torque: TorqueLaw::None };
        assert_eq!(no_inertia.validate().unwrap_err().field, "pole.inertia");
        let nan_torque = PoleDrive::Free { inertia: 1.0, torque: TorqueLaw::Constant { torque: f64::NAN } };
        assert_eq!(nan_torque.validate().unwrap_err().field, "pole.torque.torque");
        let dc = PoleDrive::Free { inertia: 1.0, torque: TorqueLaw::DcMotor { stall_torque: 1.0, free_speed: 0.0 } };
        assert_eq!(dc.validate().unwrap_err().field, "pole.torque.free_speed");
        let negative_f = RateProfile::Harmonic { mean: 1.0, amplitude: 1.0, frequency: -1.0, phase: 0.0 };
        assert_eq!(PoleDrive::Profile(negative_f).validate().unwrap_err().field, "pole.frequency");
    }
}
