//! Pole rates written as expressions in time: `model.pole.rate = "pi*min(t/5, 1)"`.
//!
//! The text is compiled once and evaluated on dual numbers `(v, dv/dt)`, so Ω̇ is exact
//! (docs/physics.md §10 needs it for the drive's torque), never a finite difference. The grammar
//! is that of every number in a scenario ([`crate::expr`]), with `t` (s) allowed: `+ - * / ^`,
//! `pi`, `tau`, `sin cos tan exp ln sqrt abs tanh` of one argument, `min max` of two or more, a
//! unit at the end. Nesting is limited to [`crate::expr::MAX_DEPTH`] levels, as for numbers.

use std::sync::Arc;

use rotpend_core::model::{RateCurve, RateFunction};

use crate::expr::{self, Compiled};

/// A pole rate Ω(t) compiled from its text.
#[derive(Debug, Clone, PartialEq)]
pub struct RateExpression {
    text: String,
    compiled: Compiled,
}

impl RateExpression {
    /// Compiles `text`; the error says what was expected where. Without `t`, it succeeds
    /// exactly when [`expr::evaluate`] does, and its rate is that number at every t.
    pub fn parse(text: &str) -> Result<Self, String> {
        Ok(Self { text: text.to_string(), compiled: expr::compile(text)? })
    }

    /// `(Ω(t), Ω̇(t))`.
    pub fn rate(&self, t: f64) -> (f64, f64) {
        self.compiled.eval(t)
    }

    /// The expression's text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// As the core's rate profile.
    pub fn into_function(self) -> RateFunction {
        RateFunction(Arc::new(self))
    }
}

/// The text of the same Ω(t) with its time origin moved to `t0`: every `t` replaced by
/// `(t + t0)` (as `*(t + t0)` after a number: `2t`), so that its rate at t is `text`'s at t + t0.
pub fn shift_time(text: &str, t0: f64) -> String {
    expr::replace_time(text, &format!("(t + {t0:?})"))
}

impl RateCurve for RateExpression {
    fn rate(&self, t: f64) -> (f64, f64) {
        RateExpression::rate(self, t)
    }
    fn describe(&self) -> &str {
        &self.text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotpend_core::model::{RampShape, RateProfile};
    use std::f64::consts::PI;

    fn rate(text: &str, t: f64) -> (f64, f64) {
        RateExpression::parse(text).unwrap_or_else(|e| panic!("{text}: {e}")).rate(t)
    }

    #[test]
    fn the_dual_derivative_of_a_ramp_expression_is_the_closed_form_ramps() {
        let ramp = RateProfile::Ramp { from: 0.0, to: PI, start: 0.0, end: 5.0, shape: RampShape::Linear };
        let smooth = RateProfile::Ramp { from: 1.0, to: 2.0 * PI, start: 0.0, end: 5.0, shape: RampShape::Smooth };
        for k in 0..200 {
            let t = 0.0371 + 0.05 * k as f64;
            let (v, d) = rate("pi*min(t/5, 1)", t);
            let (rv, rd) = ramp.rate(t);
            assert!((v - rv).abs() < 1e-15 && (d - rd).abs() < 1e-15, "t = {t}: ({v}, {d}) vs ({rv}, {rd})");
            let (v, d) = rate("1 + (2pi - 1)*(1 - cos(pi*min(t/5, 1)))/2", t);
            let (sv, sd) = smooth.rate(t);
            assert!((v - sv).abs() < 1e-14 && (d - sd).abs() < 1e-14, "t = {t}: ({v}, {d}) vs ({sv}, {sd})");
        }
    }

    #[test]
    fn derivatives_of_every_function_match_central_differences() {
        for text in [
            "sin(3t) + cos(t^2)",
            "exp(-t/2)*tanh(t)",
            "sqrt(1 + t) - ln(2 + t)",
            "abs(t - 1.5)^1.5",
            "max(t, 2, 3 - t)",
            "2^t / (1 + t)",
            "tan(t/4)",
        ] {
            for t in [0.3, 0.9, 1.7, 2.6] {
                let h = 1e-6;
                let fd = (rate(text, t + h).0 - rate(text, t - h).0) / (2.0 * h);
                let d = rate(text, t).1;
                assert!((d - fd).abs() < 1e-7 * d.abs().max(1.0), "{text} at {t}: {d} vs {fd}");
            }
        }
    }

    #[test]
    fn names_other_than_t_are_refused_with_the_list() {
        let err = RateExpression::parse("pi*min(x/5, 1)").unwrap_err();
        assert!(err.contains("unknown name `x`") && err.contains("t, pi"), "{err}");
        assert!(RateExpression::parse("sin(t, 2)").unwrap_err().contains("one argument"));
        assert!(RateExpression::parse("min(t)").unwrap_err().contains("two or more"));
        assert!(RateExpression::parse("sin t").unwrap_err().contains("parentheses"));
        assert!(RateExpression::parse("2*").is_err());
        assert!(RateExpression::parse("t)").unwrap_err().contains("unexpected"));
        let deep = format!("{}t{}", "sin(".repeat(200), ")".repeat(200));
        assert!(RateExpression::parse(&deep).unwrap_err().contains("nested deeper"));
    }

    #[test]
    fn a_rate_takes_units_and_refuses_a_division_by_a_constant_zero() {
        assert_eq!(rate("60 rpm", 3.0), (2.0 * PI, 0.0));
        let (v, d) = rate("t deg", 2.0);
        assert_eq!((v, d), (2.0 * PI / 180.0, PI / 180.0));
        assert_eq!(RateExpression::parse("t/(2 - 2)").unwrap_err(), "division by zero");
        assert_eq!(RateExpression::parse("t + 1/0").unwrap_err(), "division by zero");
    }

    #[test]
    fn the_leading_constants_of_a_product_are_rounded_once() {
        // (π/3)·t with π/3 correctly rounded, as the number "pi/3" is.
        assert_eq!(rate("pi/3*t", 1.0), (std::f64::consts::FRAC_PI_3, std::f64::consts::FRAC_PI_3));
        assert_eq!(rate("Sin(T)", 0.0), (0.0, 1.0), "names in any case, as in numbers");
    }

    #[test]
    fn a_shifted_text_is_the_same_rate_from_a_later_origin() {
        /// Both sides round differently (t + t0 is formed first on one side only).
        const SHIFT_AGREEMENT: f64 = 1e-12;
        for text in ["2t + sqrt(t)*1e-3 + tan(t/4)", "pi*min(2t/5, 1)", "3 T^2", "1e-3t", "sin(2t) deg", "tau", "t2t"] {
            for t0 in [1.5, -0.25, 7.0] {
                let shifted = shift_time(text, t0);
                let (Ok(a), Ok(b)) = (RateExpression::parse(text), RateExpression::parse(&shifted)) else {
                    assert!(RateExpression::parse(text).is_err() && RateExpression::parse(&shifted).is_err());
                    continue;
                };
                for t in [0.5, 1.1, 2.0] {
                    let ((v, d), (sv, sd)) = (a.rate(t + t0), b.rate(t));
                    assert!((v - sv).abs() <= SHIFT_AGREEMENT * v.abs().max(1.0), "{text} → {shifted} at {t}");
                    assert!((d - sd).abs() <= SHIFT_AGREEMENT * d.abs().max(1.0), "{text} → {shifted} at {t}");
                }
            }
        }
        assert_eq!(shift_time("2t + tan(t)", 1.5), "(2*(t + 1.5)) + tan((t + 1.5))");
        assert_eq!(shift_time("exp( T ) - 1e-3", 2.0), "exp( (t + 2.0) ) - 1e-3", "spaces and the rest as written");
    }

    #[test]
    fn numbers_constants_and_implicit_products() {
        assert_eq!(rate("2pi", 0.0), (2.0 * PI, 0.0));
        assert_eq!(rate("3t", 2.0), (6.0, 3.0));
        assert_eq!(rate("-t^2", 3.0), (-9.0, -6.0));
        assert_eq!(rate("1e-3*t", 1.0), (1e-3, 1e-3));
    }
}
