//! The step-size controller on lanes: [`StepController::accepted`] and
//! [`StepController::rejected`] for all lanes of a [`Lanes`] at once, bit for bit the scalar
//! ratios.
//!
//! The scalar controller (with [`Powers::Series`]) takes its powers as
//! `exp2(a · log2 err + b · log2 err_prev)` from the plain arithmetic of `ode/powers.rs`; here
//! the same operations run on lanes. Two things differ, neither in the result:
//! - `log2`'s exponent `e = (bits(x) − bits(√½)) >> 52` (an arithmetic shift of 64-bit lanes,
//!   which pulp's portable instruction set lacks) is taken lane by lane through memory; the
//!   arguments here are normal and positive (errors are floored at 1e-10), so the scalar code's
//!   special branches never apply.
//! - `exp2`'s argument is first clamped to `[y_lo, y_hi]`, a range just wider than the one in
//!   which the controller's own clamp `[fac_min, fac_max]` does not bind; outside it both the
//!   scalar and the lane ratio are that bound. Inside, `2^n` for the integer part is built as
//!   `(n + 1023) · 2^52` (a 64-bit multiplication instead of the scalar shift: the same bits).
//!
//! A controller for which that range is not within ±1000 (absurd `fac_min`, `fac_max` or
//! `safety`), or which takes libm's powers, gets no lane version ([`LaneController::new`] says
//! `None`): the lanes then call the scalar controller lane by lane.

use std::f64::consts::{FRAC_1_SQRT_2, LN_2, LOG2_E};

use pulp::Simd;

use super::{Lanes, MAX_LANES, REGISTERS, Splat};
use crate::ode::controller::{Powers, StepController};
use crate::ode::powers;

/// A step-size controller that can run on lanes (see the module's documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct LaneController {
    controller: StepController,
    /// `exp2`'s arguments are clamped to `[y_lo, y_hi]`: beyond, the ratio is clamped anyway.
    y_lo: f64,
    y_hi: f64,
}

/// Step-size ratios of every lane: after acceptance, and after rejection (meaningful where the
/// lane's error is finite and above 1); and `log2 max(err, 1e-10)`, the next step's
/// `log2 err_prev` where the error is at least the floor (as `StepController::accept`).
pub(super) struct Ratios<S: Simd> {
    pub(super) accepted: Lanes<S>,
    pub(super) rejected: Lanes<S>,
    pub(super) log2_err: Lanes<S>,
}

impl LaneController {
    /// The lane version of `controller`, if it has one.
    pub(super) fn new(controller: StepController) -> Option<Self> {
        if controller.powers != Powers::Series {
            return None;
        }
        let StepController { safety, fac_min, fac_max, .. } = controller;
        // safety · 2^y ≥ fac_max (and > safety, the rejected ratio's ceiling) above y_hi,
        // ≤ fac_min below y_lo: one octave of margin on either side.
        let y_hi = (fac_max / safety).max(1.0).log2() + 1.0;
        let y_lo = (fac_min / safety).log2() - 1.0;
        let sane = |y: f64| y.is_finite() && y.abs() <= 1000.0;
        (sane(y_hi) && sane(y_lo) && safety > 0.0 && fac_min > 0.0).then_some(Self { controller, y_lo, y_hi })
    }

    /// The controller it runs.
    pub(super) fn controller(&self) -> StepController {
        self.controller
    }

    /// Lane by lane `controller.accept(err, prev)` and, where `err` is finite and above 1,
    /// `controller.rejected(err)`, given each lane's `prev.log2` (`log2 err_prev`, `err_prev`
    /// at least the controller's floor). Lanes whose `err` is not finite get meaningless but
    /// finite ratios.
    #[inline(always)]
    pub(super) fn ratios<S: Simd>(&self, err: Lanes<S>, log2_err_prev: Lanes<S>) -> Ratios<S> {
        let simd = err.simd();
        let c = &self.controller;
        let k = Splat(simd);
        // `err.max(1e-10)` (a non-finite error replaced by 1 first: its ratio is not used).
        let mut v = err.vectors();
        for r in 0..REGISTERS {
            let finite = simd.less_than_or_equal_f64s(v[r], simd.splat_f64s(f64::MAX));
            v[r] = simd.select_f64s(finite, v[r], simd.splat_f64s(1.0));
        }
        let err = Lanes::from_vectors(simd, v).max(k.of(1e-10));
        let log_err = log2(err);
        let exponent = -(c.alpha - 0.75 * c.beta);
        let accepted = k.of(c.safety) * self.exp2(k.of(exponent) * log_err + k.of(c.beta) * log2_err_prev);
        // `powers::pow(err, −α)`: exp2(−α · log2 err).
        let rejected = k.of(c.safety) * self.exp2(k.of(-c.alpha) * log_err);
        Ratios {
            accepted: clamp(accepted, c.fac_min, c.fac_max),
            rejected: clamp(rejected, c.fac_min, c.safety),
            log2_err: log_err,
        }
    }

    /// `powers::exp2(y)` for `y` in `[y_lo, y_hi]`, and the value at the nearer end outside.
    #[inline(always)]
    fn exp2<S: Simd>(&self, y: Lanes<S>) -> Lanes<S> {
        let k = Splat(y.simd());
        exp2_in_range(y.max(k.of(self.y_lo)).min(k.of(self.y_hi)))
    }
}

/// `f64::clamp(x, lo, hi)` for numbers that are not NaN, `lo ≤ hi`.
#[inline(always)]
fn clamp<S: Simd>(x: Lanes<S>, lo: f64, hi: f64) -> Lanes<S> {
    let k = Splat(x.simd());
    x.min(k.of(hi)).max(k.of(lo))
}

/// `powers::log2(x)` for normal positive finite `x`, operation for operation.
#[inline(always)]
fn log2<S: Simd>(x: Lanes<S>) -> Lanes<S> {
    let simd = x.simd();
    let k = Splat(simd);
    // m = x with its exponent moved to [√½, √2); e = (bits(x) − bits(√½)) >> 52, lane by lane
    // through memory (pulp's portable instruction set has no 64-bit arithmetic shift; once a
    // step, this costs nothing that shows).
    let sqrt_half = simd.splat_u64s(FRAC_1_SQRT_2.to_bits());
    let mut m = x.vectors();
    let mut below_lanes = [0u64; MAX_LANES];
    for (r, chunk) in below_lanes[..Lanes::<S>::COUNT].chunks_exact_mut(S::F64_LANES).enumerate() {
        let bits = simd.transmute_u64s_f64s(m[r]);
        let below = simd.sub_u64s(bits, sqrt_half);
        simd.partial_store_u64s(chunk, below);
        m[r] = simd.transmute_f64s_u64s(simd.sub_u64s(bits, simd.and_u64s(below, simd.splat_u64s(0xFFF << 52))));
    }
    let m = Lanes::from_vectors(simd, m);
    let mut e_lanes = [0.0; MAX_LANES];
    for j in 0..MAX_LANES {
        e_lanes[j] = ((below_lanes[j] as i64) >> 52) as f64;
    }
    let e = Lanes::load(simd, &e_lanes);

    let s = (m - k.of(1.0)) / (m + k.of(1.0));
    let s2 = s * s;
    let s4 = s2 * s2;
    let low = (k.of(1.0) + s2 * k.of(1.0 / 3.0)) + s4 * (k.of(1.0 / 5.0) + s2 * k.of(1.0 / 7.0));
    let high = (k.of(1.0 / 9.0) + s2 * k.of(1.0 / 11.0)) + s4 * (k.of(1.0 / 13.0) + s2 * k.of(1.0 / 15.0));
    let top = k.of(1.0 / 17.0) + s2 * k.of(1.0 / 19.0);
    let s8 = s4 * s4;
    let series = low + s8 * (high + s8 * top);
    e + k.of(2.0) * s * series * k.of(LOG2_E)
}

/// `powers::exp2(y)` for `|y| ≤ 1000`, operation for operation.
#[inline(always)]
fn exp2_in_range<S: Simd>(y: Lanes<S>) -> Lanes<S> {
    let simd = y.simd();
    let k = Splat(simd);
    const ROUNDER: f64 = 6_755_399_441_055_744.0;
    let shifted = y + k.of(ROUNDER);
    let r = (y - (shifted - k.of(ROUNDER))) * k.of(LN_2);
    let r2 = r * r;
    let r4 = r2 * r2;
    let low = (pair(r, 0) + pair(r, 2) * r2) + (pair(r, 4) + pair(r, 6) * r2) * r4;
    let high = (pair(r, 8) + pair(r, 10) * r2) + pair(r, 12) * r4;
    let series = low + high * (r4 * r4);
    // 2^n = from_bits((n + 1023) << 52), n = bits(shifted) − bits(ROUNDER) in [−1000, 1000].
    let mut pow2 = shifted.vectors();
    for v in &mut pow2 {
        let n_biased = simd.add_u64s(
            simd.sub_u64s(simd.transmute_u64s_f64s(*v), simd.splat_u64s(ROUNDER.to_bits())),
            simd.splat_u64s(1023),
        );
        *v = simd.transmute_f64s_u64s(simd.mul_u64s(n_biased, simd.splat_u64s(1 << 52)));
    }
    // The scalar code's `· twice` is `· 1.0` in this range: exact, left out.
    Lanes::from_vectors(simd, pow2) * series
}

/// `C[i] + C[i + 1] · r`, a pair of `exp2`'s series terms.
#[inline(always)]
fn pair<S: Simd>(r: Lanes<S>, i: usize) -> Lanes<S> {
    let k = Splat(r.simd());
    k.of(powers::C[i]) + k.of(powers::C[i + 1]) * r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::controller::ERR_PREV_FLOOR;

    /// Errors over the controller's whole range, a `Lanes` at a time, with the lane
    /// ratios compared bit for bit to the scalar controller's.
    fn agrees<S: Simd>(simd: S, c: StepController) {
        let lc = LaneController::new(c).expect("a series controller has lanes");
        let mut errs: Vec<f64> = (0..=3000).map(|i| 10f64.powf(-14.0 + 30.0 * i as f64 / 3000.0)).collect();
        errs.extend([0.0, 1e-10, 1.0, 1.0 + f64::EPSILON, 1e300, f64::MAX, f64::MIN_POSITIVE, 5e-324]);
        let prevs = [ERR_PREV_FLOOR, 2e-3, 0.37, 1.0];
        let lanes = Lanes::<S>::COUNT;
        for (chunk_index, chunk) in errs.chunks(lanes).enumerate() {
            let mut e = [1.0; MAX_LANES];
            let mut p = [1.0; MAX_LANES];
            for (j, &x) in chunk.iter().enumerate() {
                e[j] = x;
                p[j] = prevs[(chunk_index + j) % prevs.len()];
            }
            let r = lc.ratios(Lanes::load(simd, &e), Lanes::load(simd, &p.map(powers::log2)));
            let (acc, rej, logs) = (r.accepted.to_array(), r.rejected.to_array(), r.log2_err.to_array());
            for j in 0..chunk.len() {
                let want = c.accepted(e[j], p[j]);
                assert_eq!(
                    acc[j].to_bits(),
                    want.to_bits(),
                    "accepted({:e}, {}) = {} against {want}",
                    e[j],
                    p[j],
                    acc[j]
                );
                let log2 = powers::log2(e[j].max(1e-10));
                assert_eq!(logs[j].to_bits(), log2.to_bits(), "log2({:e}) = {} against {log2}", e[j], logs[j]);
                if e[j] > 1.0 {
                    let want = c.rejected(e[j]);
                    assert_eq!(rej[j].to_bits(), want.to_bits(), "rejected({:e}) = {} against {want}", e[j], rej[j]);
                }
            }
        }
    }

    struct Agrees(StepController);
    impl pulp::WithSimd for Agrees {
        type Output = ();
        #[inline(always)]
        fn with_simd<S: Simd>(self, simd: S) {
            agrees(simd, self.0)
        }
    }

    /// `agrees` in AVX2's 128-bit registers (four lanes in two).
    #[cfg(target_arch = "x86_64")]
    struct In128(pulp::x86::V3, StepController);
    #[cfg(target_arch = "x86_64")]
    impl pulp::WithSimd for In128 {
        type Output = ();
        #[inline(always)]
        fn with_simd<S: Simd>(self, _simd: S) {
            agrees(pulp::x86::V3_128b(self.0), self.1)
        }
    }

    #[test]
    fn lane_ratios_are_the_scalar_controllers_bits() {
        let controllers = [
            StepController::VERN7,
            StepController::VERN9,
            StepController { beta: 0.0, ..StepController::VERN9 },
            StepController { powers: Powers::Series, ..StepController::DOP853 },
            StepController { powers: Powers::Series, ..StepController::DOPRI5 },
            StepController { safety: 0.5, fac_min: 1e-3, fac_max: 1e4, ..StepController::VERN9 },
        ];
        for c in controllers {
            Simd::vectorize(pulp::Scalar::new(), Agrees(c));
            pulp::Arch::new().dispatch(Agrees(c));
            #[cfg(target_arch = "x86_64")]
            if let Some(v3) = pulp::x86::V3::try_new() {
                Simd::vectorize(v3, Agrees(c));
                Simd::vectorize(v3, In128(v3, c));
            }
        }
    }

    #[test]
    fn only_series_controllers_with_sane_bounds_have_lanes() {
        assert!(LaneController::new(StepController::DOP853).is_none(), "libm's pow cannot run on lanes");
        assert!(LaneController::new(StepController::VERN9).is_some());
        let absurd = StepController { fac_min: 1e-320, ..StepController::VERN9 };
        assert!(LaneController::new(absurd).is_none());
        let zero = StepController { fac_min: 0.0, ..StepController::VERN9 };
        assert!(LaneController::new(zero).is_none());
    }
}
