//! The pole angle φ(t) = ∫₀ᵗ Ω of a prescribed drive: in closed form where there is one, by
//! adaptive Gauss–Legendre quadrature of Ω(t) between output times otherwise.

use crate::model::RateProfile;

/// Relative accuracy of the quadrature of an expression's Ω(t), per output interval.
const QUADRATURE_TOLERANCE: f64 = 1e-13;
/// Deepest bisection of one output interval (2⁻³⁰ of it: beyond any kink worth resolving).
const MAX_DEPTH: u32 = 30;

/// φ(t) along a run, sampled at increasing times: `φ0 + ∫ Ω` from the run's start `(t0, φ0)`.
#[derive(Debug, Clone)]
pub(crate) struct AngleIntegral {
    constant_rate: f64,
    profile: Option<RateProfile>,
    /// A start other than `(0, 0)`: its time, φ there and the closed form's angle there.
    offset: Option<(f64, f64, f64)>,
    /// The last time and angle reached by quadrature.
    last: (f64, f64),
}

impl AngleIntegral {
    /// For a constant rate (`profile` `None`) or a profile, from φ = `phi0` at `t0`. From
    /// `(0, 0)` the angles are exactly `Ω t` and the profile's closed form.
    pub(crate) fn new(constant_rate: f64, profile: Option<RateProfile>, t0: f64, phi0: f64) -> Self {
        let offset =
            (t0 != 0.0 || phi0 != 0.0).then(|| (t0, phi0, profile.as_ref().and_then(|p| p.angle(t0)).unwrap_or(0.0)));
        Self { constant_rate, profile, offset, last: (t0, phi0) }
    }

    /// φ(t), rad; `t` must not decrease between calls when the profile has no closed form.
    pub(crate) fn at(&mut self, t: f64) -> f64 {
        let Some(profile) = &self.profile else {
            return match self.offset {
                Some((t0, phi0, _)) => phi0 + self.constant_rate * (t - t0),
                None => self.constant_rate * t,
            };
        };
        if let Some(angle) = profile.angle(t) {
            return match self.offset {
                Some((_, phi0, at_start)) => phi0 + (angle - at_start),
                None => angle,
            };
        }
        let (t0, phi0) = self.last;
        let rate = |tau: f64| profile.rate(tau).0;
        let whole = gauss_legendre(&rate, t0, t);
        let phi = phi0 + adaptive(&rate, t0, t, whole, 0);
        self.last = (t, phi);
        phi
    }
}

/// Five-point Gauss–Legendre on `[a, b]` (exact for polynomials of degree 9).
fn gauss_legendre(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    const NODES: [f64; 5] =
        [0.0, 0.538_469_310_105_683_1, -0.538_469_310_105_683_1, 0.906_179_845_938_664, -0.906_179_845_938_664];
    const WEIGHTS: [f64; 5] = [
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_47,
        0.478_628_670_499_366_47,
        0.236_926_885_056_189_08,
        0.236_926_885_056_189_08,
    ];
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    half * NODES.iter().zip(WEIGHTS).map(|(x, w)| w * f(mid + half * x)).sum::<f64>()
}

/// Bisects until the two halves agree with the whole to the tolerance.
fn adaptive(f: &impl Fn(f64) -> f64, a: f64, b: f64, whole: f64, depth: u32) -> f64 {
    let mid = 0.5 * (a + b);
    let (left, right) = (gauss_legendre(f, a, mid), gauss_legendre(f, mid, b));
    let halves = left + right;
    if depth >= MAX_DEPTH || (halves - whole).abs() <= QUADRATURE_TOLERANCE * halves.abs().max(b - a) {
        return halves;
    }
    adaptive(f, a, mid, left, depth + 1) + adaptive(f, mid, b, right, depth + 1)
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::model::{RampShape, RateCurve, RateFunction};

    /// `π·min(t/5, 1)` written as code: a ramp with a kink the quadrature must find.
    struct KinkedRamp;
    impl RateCurve for KinkedRamp {
        fn rate(&self, t: f64) -> (f64, f64) {
            let pi = std::f64::consts::PI;
            if t < 5.0 { (pi * t / 5.0, pi / 5.0) } else { (pi, 0.0) }
        }
        fn describe(&self) -> &str {
            "pi*min(t/5, 1)"
        }
    }

    #[test]
    fn quadrature_of_a_kinked_rate_matches_the_closed_form_ramp() {
        let pi = std::f64::consts::PI;
        let code = RateProfile::Function(RateFunction(Arc::new(KinkedRamp)));
        let ramp = RateProfile::Ramp { from: 0.0, to: pi, start: 0.0, end: 5.0, shape: RampShape::Linear };
        let mut numeric = AngleIntegral::new(0.0, Some(code.clone()), 0.0, 0.0);
        for k in 1..=2000 {
            let t = 0.0137 * k as f64;
            let exact = ramp.angle(t).unwrap_or_default();
            assert!((numeric.at(t) - exact).abs() < 1e-11, "t = {t}");
        }
    }

    #[test]
    fn a_constant_rate_turns_the_pole_uniformly() {
        assert_eq!(AngleIntegral::new(2.0, None, 0.0, 0.0).at(3.5), 7.0);
        assert_eq!(AngleIntegral::new(2.0, None, 1.0, 0.5).at(3.5), 5.5);
    }
}
