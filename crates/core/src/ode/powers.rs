//! `log2` and `exp2` for the step-size controller, from IEEE additions, multiplications, one
//! division and bit operations: the same bits on every CPU, and faster than libm's `pow`.
//!
//! The controller takes two powers per step (`err^−a · err_prev^b`); with libm's `pow` they were
//! a noticeable part of a step, of the ensemble's lanes and of a scalar Vern7 step alike (see
//! docs/performance.md, Measurement notes). Both kernels reduce the argument exactly and sum a
//! short series; each agrees with libm to 3 units in the last place (tests below), far below what
//! step control needs. Being plain arithmetic, they are also computed on the ensemble's lanes
//! with the same bits (`ode/ensemble/controller.rs`, all lanes in one register). The only
//! branches are on special arguments (NaN, 0, ∞, subnormals, the range of `exp2`), never on
//! ordinary values.

use std::f64::consts::{FRAC_1_SQRT_2, LN_2, LOG2_E};

/// `log2(x)`; NaN for a negative or NaN `x`, −∞ at 0, +∞ at +∞.
pub fn log2(x: f64) -> f64 {
    if !(x > 0.0) {
        return if x == 0.0 { f64::NEG_INFINITY } else { f64::NAN };
    }
    if x == f64::INFINITY {
        return x;
    }
    // x = m · 2^e with m in [√½, √2), so that |s| ≤ 0.1716 below (subnormals scaled up first).
    // Without a branch on m (it would be mispredicted half the time): the bits of x less those
    // of √½ carry e in their exponent field, and the rest put back on √½'s bits are m's (musl's
    // reduction).
    let (x, shift) = if x < f64::MIN_POSITIVE { (x * 2f64.powi(54), -54) } else { (x, 0) };
    let offset = FRAC_1_SQRT_2.to_bits();
    let below = x.to_bits().wrapping_sub(offset);
    let e = ((below as i64) >> 52) + shift;
    let m = f64::from_bits(x.to_bits().wrapping_sub(below & (0xFFF << 52)));
    // ln m = 2 atanh s = 2 s (1 + s²/3 + s⁴/5 + … + s¹⁸/19), s = (m − 1)/(m + 1); the first
    // omitted term is 3e-17 of the sum at most. Estrin's scheme: a short dependency chain.
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let s4 = s2 * s2;
    let odd = |k: f64| 1.0 / k;
    let low = (1.0 + s2 * odd(3.0)) + s4 * (odd(5.0) + s2 * odd(7.0));
    let high = (odd(9.0) + s2 * odd(11.0)) + s4 * (odd(13.0) + s2 * odd(15.0));
    let top = odd(17.0) + s2 * odd(19.0);
    let s8 = s4 * s4;
    let series = low + s8 * (high + s8 * top);
    e as f64 + 2.0 * s * series * LOG2_E
}

/// `1/k!` for k = 0 … 13 (also the lanes' `exp2`, `ode/ensemble/controller.rs`).
pub(crate) const C: [f64; 14] = {
    let mut c = [1.0; 14];
    let mut k = 1;
    while k < 14 {
        c[k] = c[k - 1] / k as f64;
        k += 1;
    }
    c
};

/// `2^y`; +∞ above 1024, 0 below −1022 (no subnormal results), NaN for NaN.
pub fn exp2(y: f64) -> f64 {
    if y.is_nan() {
        return y;
    }
    if y >= 1024.0 {
        return f64::INFINITY;
    }
    if y < -1022.0 {
        return 0.0;
    }
    // y = n + f with n the nearest integer and |f| ≤ ½ (f exact), 2^f = e^r with r = f ln 2.
    // Adding 1.5 · 2^52 rounds y to an integer in the low bits, without a branch.
    const ROUNDER: f64 = 6_755_399_441_055_744.0;
    let shifted = y + ROUNDER;
    let n = shifted.to_bits() as i64 - ROUNDER.to_bits() as i64;
    let r = (y - (shifted - ROUNDER)) * LN_2;
    // Taylor series to r¹³/13! by Estrin's scheme: |r| ≤ 0.347, the first omitted term is below
    // 6e-18 of the sum.
    let r2 = r * r;
    let r4 = r2 * r2;
    let pair = |k: usize| C[k] + C[k + 1] * r;
    let low = (pair(0) + pair(2) * r2) + (pair(4) + pair(6) * r2) * r4;
    let high = (pair(8) + pair(10) * r2) + pair(12) * r4;
    let series = low + high * (r4 * r4);
    // 2^n as a float (n in [−1022, 1024]; 2^1024 as 2 · 2^1023).
    let (n, twice) = if n == 1024 { (1023, 2.0) } else { (n, 1.0) };
    f64::from_bits(((n + 1023) as u64) << 52) * series * twice
}

/// `x^e` as `2^(e · log2 x)`, for `x > 0`: relative error below `7e-16 + 4e-16 |e log2 x|`
/// where the result is at least 2^−1022 (`exp2` gives 0 below that).
pub fn pow(x: f64, e: f64) -> f64 {
    exp2(e * log2(x))
}

#[cfg(test)]
mod tests {
    use std::f64::consts::SQRT_2;

    use super::*;

    /// Relative difference from libm's value.
    fn rel(got: f64, want: f64) -> f64 {
        ((got - want) / want).abs()
    }

    /// Points spread over [lo, hi] on a log scale, with a deterministic jitter.
    fn samples(lo: f64, hi: f64, count: usize) -> impl Iterator<Item = f64> {
        (0..count).map(move |i| {
            let u = (i as f64 + 0.5 * (i as f64 * 0.618_033_988_75).fract()) / count as f64;
            (lo.ln() + (hi.ln() - lo.ln()) * u).exp()
        })
    }

    #[test]
    fn log2_agrees_with_libm() {
        for x in samples(1e-300, 1e300, 200_000).chain([1.0, 2.0, 0.5, SQRT_2, 1.0 + 1e-15, 1e-310]) {
            let (got, want) = (log2(x), x.log2());
            let err = if want.abs() > 1.0 { rel(got, want) } else { (got - want).abs() };
            assert!(err < 5e-16, "log2({x:e}) = {got:e}, libm {want:e}");
        }
        assert_eq!(log2(1.0), 0.0);
        assert_eq!(log2(1024.0), 10.0);
        assert_eq!(log2(0.0), f64::NEG_INFINITY);
        assert_eq!(log2(f64::INFINITY), f64::INFINITY);
        assert!(log2(-1.0).is_nan() && log2(f64::NAN).is_nan());
    }

    #[test]
    fn exp2_agrees_with_libm() {
        for i in 0..200_001 {
            let y = -1000.0 + 2000.0 * i as f64 / 200_000.0 + 1e-3 * (i as f64 * 0.618).fract();
            let (got, want) = (exp2(y), y.exp2());
            assert!(rel(got, want) < 7e-16, "exp2({y}) = {got:e}, libm {want:e}");
        }
        for y in [0.0, 1.0, -1.0, 10.0, 0.5, -0.5, 1023.9, -1021.9] {
            assert!(rel(exp2(y), y.exp2()) < 7e-16, "exp2({y})");
        }
        assert_eq!(exp2(0.0), 1.0);
        assert_eq!(exp2(3.0), 8.0);
        assert_eq!(exp2(-3.0), 0.125);
        assert_eq!(exp2(1024.0), f64::INFINITY);
        assert_eq!(exp2(f64::NEG_INFINITY), 0.0);
        assert!(exp2(f64::NAN).is_nan());
    }

    #[test]
    fn pow_agrees_with_libm_over_the_controllers_range() {
        // Errors from 1e-10 (the controller's floor) to 1e10, the exponents of the methods'
        // controllers and beyond.
        for x in samples(1e-10, 1e10, 20_000) {
            for e in [-0.2, -0.125, -1.0 / 9.0, -0.1, 0.04, 0.4 / 9.0, 1.0 / 7.0, 0.5, 2.0] {
                let (got, want) = (pow(x, e), x.powf(e));
                // 2^(e log2 x) carries log2's rounding, scaled by e log2 x.
                let bound = 7e-16 + 4e-16 * (e * x.log2()).abs();
                assert!(rel(got, want) < bound, "pow({x:e}, {e}) = {got:e}, libm {want:e}");
            }
        }
    }

    #[test]
    fn log2_is_monotone_across_the_reduction_boundary() {
        // m = √2 switches the reduction: the values on either side must stay ordered.
        let mut x = SQRT_2;
        for _ in 0..20 {
            x = f64::from_bits(x.to_bits() - 1);
        }
        let mut prev = log2(x);
        for _ in 0..40 {
            x = f64::from_bits(x.to_bits() + 1);
            let v = log2(x);
            assert!(v >= prev, "log2 decreased at {x:e}");
            prev = v;
        }
    }
}
