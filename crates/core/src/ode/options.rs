//! What the user chooses about an integration.

use super::SolveError;
use super::controller::StepController;

/// The integration method. Choices are data: an enum, not a trait object; each variant's
/// tableau, error estimate, dense output and step-size controller live in its own file in
/// `ode/methods/`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Classical fixed-step fourth-order Runge–Kutta with step `dt` (s); cubic Hermite dense output.
    Rk4 {
        /// Step size, s.
        dt: f64,
    },
    /// Dormand–Prince 5(4) with error control and fourth-order dense output.
    Dopri5,
    /// Hairer's DOP853, 8(5,3), with error control and seventh-order dense output.
    Dop853,
    /// Verner's "most efficient" 7(6) pair with its seventh-order interpolant (SciML's `Vern7`).
    Vern7,
    /// Verner's "most efficient" 9(8) pair with its ninth-order interpolant (SciML's `Vern9`).
    Vern9,
    /// The fastest adaptive method for the tolerance, by [`Method::resolve`]'s rule (Vern9 up to
    /// rtol 1e-6, Vern7 up to 1e-4, DOP853 above; from `cargo bench --bench integrators`, see
    /// docs/performance.md).
    Auto,
}

impl Method {
    /// The method run for relative tolerance `rtol`: `Auto` becomes Vern9 for
    /// `rtol ≤` [`AUTO_VERN9_MAX_RTOL`], Vern7 up to [`AUTO_VERN7_MAX_RTOL`] and DOP853 above;
    /// every other method is itself.
    ///
    /// The rule is `cargo bench --bench integrators`'s measurement (lines `# grid`, the fastest
    /// method run at the requested tolerance whose final error is at most DOP853's there), on the
    /// chaotic preset 3 over 20 s: Vern9 from 1e-6 down, Vern7 (mostly, and with the smaller
    /// error) up to 1e-4, DOP853 above; DOPRI5 never wins (the margins: docs/performance.md,
    /// Measurement notes).
    pub fn resolve(self, rtol: f64) -> Method {
        match self {
            Method::Auto if rtol <= AUTO_VERN9_MAX_RTOL => Method::Vern9,
            Method::Auto if rtol <= AUTO_VERN7_MAX_RTOL => Method::Vern7,
            Method::Auto => Method::Dop853,
            m => m,
        }
    }

    /// The step of a fixed-step method, s.
    pub fn fixed_step(&self) -> Option<f64> {
        match self {
            Method::Rk4 { dt } => Some(*dt),
            _ => None,
        }
    }
}

/// `Method::Auto` runs Vern9 for relative tolerances up to this ([`Method::resolve`]).
pub const AUTO_VERN9_MAX_RTOL: f64 = 1e-6;
/// `Method::Auto` runs Vern7 for relative tolerances above [`AUTO_VERN9_MAX_RTOL`] up to this,
/// DOP853 above.
pub const AUTO_VERN7_MAX_RTOL: f64 = 1e-4;

/// Options of one integration, with defaults suited to the pendulum (DOP853 at 1e-10).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverOptions {
    /// The method.
    pub method: Method,
    /// Relative tolerance of the adaptive methods, in (0, 1).
    pub rtol: f64,
    /// Absolute tolerance of the adaptive methods, in (0, 1), in the units of each component.
    pub atol: f64,
    /// Largest step allowed, s (infinite by default).
    pub h_max: f64,
    /// First step, s; `None` picks one by Hairer's `hinit` heuristic.
    pub h_init: Option<f64>,
    /// Most steps (accepted plus rejected) one solver may take before it gives up.
    pub max_steps: u64,
    /// Replaces the method's own step-size controller (for controller studies); `None` keeps it.
    /// Ignored by the fixed-step RK4.
    pub controller: Option<StepController>,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            method: Method::Dop853,
            rtol: 1e-10,
            atol: 1e-10,
            h_max: f64::INFINITY,
            h_init: None,
            max_steps: 50_000_000,
            controller: None,
        }
    }
}

/// The tightest relative tolerance: a few units of round-off (2.2e-16) per step.
pub const MIN_RTOL: f64 = 1e-15;

impl SolverOptions {
    /// Checks every option, naming the field at fault.
    pub fn validate(&self) -> Result<(), SolveError> {
        let bad =
            |field, value, reason: &str| Err(SolveError::InvalidOptions { field, value, reason: reason.to_string() });
        if let Method::Rk4 { dt } = self.method
            && !(dt.is_finite() && dt > 0.0)
        {
            return bad("dt", Some(dt), "the RK4 step must be a finite number > 0 s");
        }
        for (field, tol) in [("rtol", self.rtol), ("atol", self.atol)] {
            if !(tol > 0.0 && tol < 1.0) {
                return bad(field, Some(tol), "a tolerance must lie in (0, 1)");
            }
        }
        if self.rtol < MIN_RTOL {
            return bad("rtol", Some(self.rtol), "below what double precision can deliver: at least 1e-15");
        }
        if !(self.h_max > 0.0) {
            return bad("h_max", Some(self.h_max), "must be > 0 s");
        }
        if let Some(h) = self.h_init
            && !(h.is_finite() && h > 0.0)
        {
            return bad("h_init", Some(h), "must be a finite number > 0 s");
        }
        if self.max_steps == 0 {
            return bad("max_steps", None, "must be at least 1");
        }
        Ok(())
    }
}

/// Work counters of a solver.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (always 0 for RK4).
    pub rejected: u64,
    /// Evaluations of the right-hand side.
    pub rhs_evals: u64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_resolves_by_tolerance_and_nothing_else_changes() {
        assert_eq!(Method::Auto.resolve(1e-10), Method::Vern9);
        assert_eq!(Method::Auto.resolve(AUTO_VERN9_MAX_RTOL), Method::Vern9);
        assert_eq!(Method::Auto.resolve(2.0 * AUTO_VERN9_MAX_RTOL), Method::Vern7);
        assert_eq!(Method::Auto.resolve(AUTO_VERN7_MAX_RTOL), Method::Vern7);
        assert_eq!(Method::Auto.resolve(2.0 * AUTO_VERN7_MAX_RTOL), Method::Dop853);
        for m in [Method::Rk4 { dt: 1e-3 }, Method::Dopri5, Method::Dop853, Method::Vern7, Method::Vern9] {
            assert_eq!(m.resolve(1e-10), m);
            assert_eq!(m.resolve(1e-3), m);
        }
        assert_eq!(Method::Auto.name(), "auto");
    }

    /// A tolerance double precision cannot meet is refused, naming the field; 1e-15 (the
    /// benchmarks' tight reference) is not.
    #[test]
    fn a_relative_tolerance_below_round_off_is_refused() {
        let with = |rtol: f64, atol: f64| SolverOptions { rtol, atol, ..SolverOptions::default() }.validate();
        assert!(with(1e-15, 1e-15).is_ok() && with(1e-10, 1e-30).is_ok(), "atol may be tiny");
        for rtol in [9.9e-16, 1e-20, f64::MIN_POSITIVE] {
            let err = with(rtol, 1e-10).expect_err("impossible tolerance").to_string();
            assert!(err.starts_with("rtol: below what double precision can deliver"), "{rtol:e}: {err}");
        }
        assert!(with(0.0, 1e-10).unwrap_err().to_string().contains("must lie in (0, 1)"));
    }
}
