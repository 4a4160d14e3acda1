//! Step-size control for the embedded pairs, written once.
//!
//! With the scaled error norm `err` of a step (≤ 1 means accept), the new step is `h · fac` with
//!
//! ```text
//! fac = clamp(safety · err^(−(α − 0.75 β)) · err_prev^β,  fac_min, fac_max)      (accepted step)
//! fac = max(fac_min, safety · err^(−α))                                          (rejected step)
//! ```
//!
//! where `α = 1/(q + 1)` for the order `q` of the error estimator and `β` the PI
//! ("Lund") stabilization of Gustafsson. After a rejection the next step may not grow.
//! Source: Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4 (eq. 4.13) and §IV.2; the constants
//! are those of Hairer's `dopri5.f` and `dop853.f`.

use super::powers;

/// Parameters of the step-size controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepController {
    /// `α = 1/(q + 1)`, with `q` the order of the error estimator.
    pub alpha: f64,
    /// PI stabilization `β` (0 gives the classical I controller).
    pub beta: f64,
    /// Safety factor applied to every proposal.
    pub safety: f64,
    /// Smallest step-size ratio allowed.
    pub fac_min: f64,
    /// Largest step-size ratio allowed.
    pub fac_max: f64,
    /// How the powers `err^−a`, `err_prev^b` are taken.
    pub powers: Powers,
}

/// How a controller takes its powers: the two give the same ratios to ~1e-15, not the same bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Powers {
    /// libm's `pow`, as Hairer's codes: DOPRI5 and DOP853 keep it, so that their outputs (the
    /// report's presets among them) stay the bits they were.
    Libm,
    /// `exp2(−a log2 err + b log2 err_prev)` from the series of `ode/powers.rs` (Vern7, Vern9):
    /// faster than libm's `pow`, and ratios within 2e-15 of libm's, from plain
    /// additions, multiplications and bit operations, so that the ensemble's lanes repeat them
    /// exactly, all lanes in one register (`ode/ensemble/controller.rs`).
    Series,
}

impl StepController {
    /// `dopri5.f`: α = 1/5, β = 0.04, safety 0.9, ratio in [0.2, 10].
    pub const DOPRI5: Self =
        Self { alpha: 0.2, beta: 0.04, safety: 0.9, fac_min: 0.2, fac_max: 10.0, powers: Powers::Libm };
    /// DOP853 with Gustafsson's PI gains, β = 0.4 α = 0.05 (see [`StepController::VERN9`]), and
    /// otherwise `dop853.f`'s constants: α = 1/8, safety 0.9, ratio in [0.333, 6]. Hairer's code
    /// has β = 0 (an I controller, [`StepController::DOP853_HAIRER`]); on the chaotic presets the
    /// PI gains remove most of its rejected steps and take less time at equal error
    /// (`cargo bench --bench integrators`, lines `controller_*`; docs/performance.md).
    pub const DOP853: Self =
        Self { alpha: 0.125, beta: 0.05, safety: 0.9, fac_min: 0.333, fac_max: 6.0, powers: Powers::Libm };
    /// `dop853.f` as Hairer wrote it: α = 1/8, β = 0 (I control), safety 0.9, ratio in
    /// [0.333, 6].
    pub const DOP853_HAIRER: Self = Self { beta: 0.0, ..Self::DOP853 };
    /// Vern7 (estimator of order 6): α = 1/7 and Gustafsson's PI gains β = 0.4 α (see below),
    /// safety 0.9, ratio in [0.2, 10] (SciML's bounds).
    pub const VERN7: Self =
        Self { alpha: 1.0 / 7.0, beta: 0.4 / 7.0, safety: 0.9, fac_min: 0.2, fac_max: 10.0, powers: Powers::Series };
    /// Vern9 (estimator of order 8): α = 1/9, β = 0.4 α, safety 0.9, ratio in [0.2, 10].
    ///
    /// In this form the error's exponent is `α − 0.75 β` and the previous error's `β`, so
    /// Gustafsson's PI controller (`k_I = 0.3 α`, `k_P = 0.4 α`; Gustafsson 1991, ACM TOMS 17;
    /// Söderlind 2002, Numer. Algorithms 31) is β = 0.4 α. β must stay below α/1.75, or a run of
    /// tiny errors shrinks the step. On the chaotic presets 3 and 7 (at 1e-8 and 1e-10) it removes
    /// nearly all rejections of the I controller (β = 0) and takes less time at equal error
    /// (`cargo bench --bench integrators`, lines `controller_*`; docs/performance.md). DOP853 uses
    /// the same gains.
    pub const VERN9: Self =
        Self { alpha: 1.0 / 9.0, beta: 0.4 / 9.0, safety: 0.9, fac_min: 0.2, fac_max: 10.0, powers: Powers::Series };

    /// Step-size ratio after an accepted step with error `err`, the previous accepted step
    /// having had `err_prev` (at least [`ERR_PREV_FLOOR`]).
    pub fn accepted(&self, err: f64, err_prev: f64) -> f64 {
        let prev = Previous { err: err_prev, log2: powers::log2(err_prev) };
        self.accept(err, &prev).0
    }

    /// [`StepController::accepted`] with what the last accepted step left, and what this one
    /// leaves for the next: with the series powers the logarithm of this step's error is
    /// the next step's `log2 err_prev` (taken once, not twice), the same bits as taking it again.
    pub(crate) fn accept(&self, err: f64, prev: &Previous) -> (f64, Previous) {
        let err = err.max(1e-10);
        let exponent = -(self.alpha - 0.75 * self.beta);
        let (fac, log2_err) = match self.powers {
            Powers::Libm => (self.safety * err.powf(exponent) * prev.err.powf(self.beta), f64::NAN),
            Powers::Series => {
                let log2_err = powers::log2(err);
                (self.safety * powers::exp2(exponent * log2_err + self.beta * prev.log2), log2_err)
            }
        };
        (fac.clamp(self.fac_min, self.fac_max), Previous::after(err, log2_err))
    }

    /// Step-size ratio after a rejected step with error `err > 1` (always < 1).
    pub fn rejected(&self, err: f64) -> f64 {
        let power = match self.powers {
            Powers::Libm => err.powf(-self.alpha),
            Powers::Series => powers::pow(err, -self.alpha),
        };
        (self.safety * power).clamp(self.fac_min, self.safety)
    }
}

/// Floor of the previous error in the PI term (`facold` of `dopri5.f`).
pub const ERR_PREV_FLOOR: f64 = 1e-4;

/// What the PI term keeps of the last accepted step: its error, at least [`ERR_PREV_FLOOR`],
/// and that error's `powers::log2` (used by the series powers only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Previous {
    pub(crate) err: f64,
    pub(crate) log2: f64,
}

impl Previous {
    /// Before the first step (and after a restart): the floor.
    pub(crate) const START: Self = Self { err: ERR_PREV_FLOOR, log2: LOG2_ERR_PREV_FLOOR };

    /// After an accepted step with error `err` whose `log2 max(err, 1e-10)` is `log2_err`:
    /// err_prev = max(err, floor), so above the floor its logarithm is this one (the same
    /// argument), below it the floor's.
    pub(crate) fn after(err: f64, log2_err: f64) -> Self {
        if err >= ERR_PREV_FLOOR { Self { err, log2: log2_err } } else { Self::START }
    }
}

/// `powers::log2(ERR_PREV_FLOOR)`, bit for bit (a test checks it).
const LOG2_ERR_PREV_FLOOR: f64 = -13.287712379549449;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepted_ratio_is_bounded_and_monotone() {
        let c = StepController::DOP853;
        assert_eq!(c.accepted(0.0, 1.0), c.fac_max);
        assert_eq!(c.accepted(1e30, 1.0), c.fac_min);
        assert!(c.accepted(0.1, 1.0) > c.accepted(0.5, 1.0));
        // err = 1 gives the safety factor.
        assert!((c.accepted(1.0, 1.0) - c.safety).abs() < 1e-15);
    }

    #[test]
    fn series_powers_give_libms_ratios() {
        for c in [StepController::DOPRI5, StepController::DOP853, StepController::VERN7, StepController::VERN9] {
            let libm = StepController { powers: Powers::Libm, ..c };
            let series = StepController { powers: Powers::Series, ..c };
            for i in 0..=400 {
                let err = 10f64.powf(-12.0 + 14.0 * i as f64 / 400.0);
                for err_prev in [1e-4, 3e-3, 0.2, 1.0] {
                    let (a, b) = (series.accepted(err, err_prev), libm.accepted(err, err_prev));
                    assert!((a - b).abs() <= 2e-15 * b, "accepted({err:e}, {err_prev}): {a} against {b}");
                }
                if err > 1.0 {
                    let (a, b) = (series.rejected(err), libm.rejected(err));
                    assert!((a - b).abs() <= 2e-15 * b, "rejected({err:e}): {a} against {b}");
                }
            }
        }
    }

    #[test]
    fn the_floors_logarithm_is_the_series_own() {
        assert_eq!(LOG2_ERR_PREV_FLOOR.to_bits(), powers::log2(ERR_PREV_FLOOR).to_bits());
    }

    #[test]
    fn a_remembered_logarithm_gives_the_ratios_of_taking_it_again() {
        // A run of accepted errors, some below the floor: `accept` carrying `Previous` along
        // gives, step after step, the bits of `accepted(err, max(err_prev, floor))`.
        for c in [StepController::VERN7, StepController::VERN9, StepController::DOP853] {
            let (mut prev, mut err_prev) = (Previous::START, ERR_PREV_FLOOR);
            for i in 0..2000 {
                let err = 10f64.powf(-12.0 + 12.0 * ((i as f64 * 0.618_033_988_75).fract()));
                let (ratio, next) = c.accept(err, &prev);
                assert_eq!(ratio.to_bits(), c.accepted(err, err_prev).to_bits(), "{c:?}, step {i}, err {err:e}");
                (prev, err_prev) = (next, err.max(ERR_PREV_FLOOR));
                assert_eq!(prev.err, err_prev);
            }
        }
    }

    #[test]
    fn rejected_ratio_always_shrinks() {
        for c in [StepController::DOPRI5, StepController::DOP853, StepController::VERN7, StepController::VERN9] {
            for err in [1.0 + 1e-12, 2.0, 1e3, 1e300, f64::INFINITY] {
                let f = c.rejected(err);
                assert!(f < 1.0 && f >= c.fac_min, "err {err}: {f}");
            }
        }
    }
}
