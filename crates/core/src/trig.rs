//! A fast `sin_cos` for the right-hand side, the one hot spot of the integrator.
//!
//! The pendulum's right-hand side needs sin and cos of both angles; a call of glibc's `sincos` is
//! most of the evaluation's cost. This version inlines: Cody–Waite reduction by π/2
//! with π/2 in three parts (two of 33 bits, so that their multiples are exact for |x| < 2²⁰·π/2,
//! and the tail), then the minimax polynomials of fdlibm's `__kernel_sin` / `__kernel_cos` on
//! [−π/4, π/4] (Sun Microsystems' fdlibm, as in FreeBSD's msun and musl). Unlike fdlibm's
//! `__rem_pio2`, the reduced argument is one double, rounded once, with no tail carried into the
//! polynomials: that tail is at most half an ulp of the argument, so the results stay within
//! 1.05 ulp of the standard library's (fdlibm's with the tail: 1.0) and are as exact as its at the
//! multiples of π/2, both checked in the tests. Without the tail the ensemble executes fewer
//! instructions and runs faster (see docs/performance.md, Measurement notes). Arguments beyond
//! the inline range, and non-finite ones, go to the standard library.
#![allow(clippy::excessive_precision)]

use crate::arith::{Arithmetic, Constants, Fused, InRounding, Rounding, Wrap};
use crate::ode::ensemble::{Lanes, REGISTERS, Splat};

/// Largest |x| handled inline (2²⁰·π/2); beyond, `f64::sin_cos`.
const INLINE_LIMIT: f64 = 1.647e6;

const ROUNDER: f64 = 6755399441055744.0;
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// π/2 split into two 33-bit parts and the tail (fdlibm `__rem_pio2`'s first two rounds).
const PIO2_1: f64 = 1.57079632673412561417e+00;
const PIO2_2: f64 = 6.07710050630396597660e-11;
const PIO2_2T: f64 = 2.02226624879595063154e-21;

const S1: f64 = -1.66666666666666324348e-01;
const S2: f64 = 8.33333333332248946124e-03;
const S3: f64 = -1.98412698298579493134e-04;
const S4: f64 = 2.75573137070700676789e-06;
const S5: f64 = -2.50507602534068634195e-08;
const S6: f64 = 1.58969099521155010221e-10;

const C1: f64 = 4.16666666666666019037e-02;
const C2: f64 = -1.38888888888741095749e-03;
const C3: f64 = 2.48015872894767294178e-05;
const C4: f64 = -2.75573143513906633035e-07;
const C5: f64 = 2.08757232129817482790e-09;
const C6: f64 = -1.13596475577881948265e-11;

/// `(sin x, cos x)` (fused rounding, in the caller's instruction set).
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ((s, c), _) = sin_cos2(x, x);
    (s, c)
}

/// `(sin x, cos x)` of two angles at once, with fused multiply–adds, in the caller's
/// instruction set (where that lacks FMA, each is a call into the runtime's software `fma`:
/// [`sin_cos2_dispatched`] is the fast form for callers outside the solver).
#[inline(always)]
pub fn sin_cos2(a: f64, b: f64) -> ((f64, f64), (f64, f64)) {
    sin_cos2_in::<Fused>(a, b)
}

/// [`sin_cos2`] in the rounding `R`: the same arithmetic in the two lanes of one SSE2 register
/// (`wide::f64x2`; written out rather than left to the compiler's vectorizer, which once dropped
/// the kernel back to scalar code after an unrelated edit).
#[inline(always)]
pub(crate) fn sin_cos2_in<R: Rounding>(a: f64, b: f64) -> ((f64, f64), (f64, f64)) {
    if !(a.abs() < INLINE_LIMIT && b.abs() < INLINE_LIMIT) {
        return (a.sin_cos(), b.sin_cos());
    }
    let ([sa, sb], [ca, cb]) = kernel_pair::<R>([a, b]);
    ((sa, ca), (sb, cb))
}

/// [`sin_cos2`] for callers outside the solver: in this process's rounding, compiled for the
/// CPU (`crate::arith::run`), as the solver's right-hand sides compute it.
#[inline]
pub fn sin_cos2_dispatched(a: f64, b: f64) -> ((f64, f64), (f64, f64)) {
    crate::arith::run(SinCos2(a, b))
}

/// [`sin_cos2_in`] as a computation of `arith::run`.
struct SinCos2(f64, f64);

impl InRounding for SinCos2 {
    type Output = ((f64, f64), (f64, f64));
    #[inline(always)]
    fn run<R: Rounding>(self) -> Self::Output {
        sin_cos2_in::<R>(self.0, self.1)
    }
}

/// [`sin_cos2`] of a [`Lanes`] of pairs of angles at once, lane `j` bit for bit
/// `sin_cos2(a[j], b[j])`: `(sin a, cos a, sin b, cos b)`. The kernel runs branch-free on all
/// lanes in the instruction set `S`, the registers of both angles interleaved; a lane with an
/// angle outside the inline range (rare: a trajectory gone non-finite or spun up a million
/// turns) is then redone by the scalar pair, which sends both of its angles to the standard
/// library.
#[inline(always)]
pub(crate) fn sin_cos2_simd<S: pulp::Simd>(a: Lanes<S>, b: Lanes<S>) -> [Lanes<S>; 4] {
    let simd = a.simd();
    let (a, b) = (a.vectors(), b.vectors());
    let mut both = [a[0]; 2 * REGISTERS];
    both[..REGISTERS].copy_from_slice(&a);
    both[REGISTERS..].copy_from_slice(&b);
    let (sin, cos) = kernel_simd(Lanes::from_vectors(simd, both));
    let (sin, cos) = (sin.vectors(), cos.vectors());
    let mut out = [[a[0]; REGISTERS]; 4];
    out[0].copy_from_slice(&sin[..REGISTERS]);
    out[1].copy_from_slice(&cos[..REGISTERS]);
    out[2].copy_from_slice(&sin[REGISTERS..]);
    out[3].copy_from_slice(&cos[REGISTERS..]);
    let limit = simd.splat_f64s(INLINE_LIMIT);
    for r in 0..REGISTERS {
        let inline = simd
            .and_m64s(simd.less_than_f64s(simd.abs_f64s(a[r]), limit), simd.less_than_f64s(simd.abs_f64s(b[r]), limit));
        if simd.first_true_m64s(simd.not_m64s(inline)) < S::F64_LANES {
            let [s_a, c_a, s_b, c_b] = redo_outside(simd, [out[0][r], out[1][r], out[2][r], out[3][r]], a[r], b[r]);
            (out[0][r], out[1][r], out[2][r], out[3][r]) = (s_a, c_a, s_b, c_b);
        }
    }
    let [s_a, c_a, s_b, c_b] = out;
    let lanes = Lanes::from_vectors;
    [lanes(simd, s_a), lanes(simd, c_a), lanes(simd, s_b), lanes(simd, c_b)]
}

/// The kernel's `(sin a, cos a, sin b, cos b)` in one register, with the lanes whose angles lie
/// outside the inline range recomputed by the scalar pair.
#[inline(always)]
fn redo_outside<S: pulp::Simd>(simd: S, kernel: [S::f64s; 4], a: S::f64s, b: S::f64s) -> [S::f64s; 4] {
    let lanes = S::F64_LANES;
    let mut out = [[0.0; MAX_LANES]; 6];
    for (slot, v) in out.iter_mut().zip([kernel[0], kernel[1], kernel[2], kernel[3], a, b]) {
        simd.partial_store_f64s(&mut slot[..lanes], v);
    }
    for j in 0..lanes {
        let (x, y) = (out[4][j], out[5][j]);
        if !(x.abs() < INLINE_LIMIT && y.abs() < INLINE_LIMIT) {
            ((out[0][j], out[1][j]), (out[2][j], out[3][j])) = sin_cos2(x, y);
        }
    }
    let mut v = kernel;
    for (v, x) in v.iter_mut().zip(&out) {
        *v = simd.partial_load_f64s(&x[..lanes]);
    }
    v
}

/// The most lanes of a register.
const MAX_LANES: usize = 8;

/// The kernel on lanes of `R` registers: [`reduce_and_expand`], as in [`kernel_pair`], then the
/// quadrant on vectors (valid for |x| < [`INLINE_LIMIT`]). Each operation is issued for all
/// registers before the next, so that their independent chains interleave in the instruction
/// stream and the CPU overlaps their latencies.
#[inline(always)]
fn kernel_simd<S: pulp::Simd, const R: usize>(x: Lanes<S, R>) -> (Lanes<S, R>, Lanes<S, R>) {
    let simd = x.simd();
    let (shifted, sin, cos) = reduce_and_expand(Splat(simd), x);

    // Quadrant q = n mod 4: (sin, cos) → (s, c), (c, −s), (−s, −c), (−c, s): a select on bit 0,
    // the sign bit flipped on bit 1 of q (sin) and of q + 1 (cos).
    let (shifted, sin, cos) = (shifted.vectors(), sin.vectors(), cos.vectors());
    let (minus, plus) = (simd.splat_f64s(-0.0), simd.splat_f64s(0.0));
    let (one, two) = (simd.splat_u64s(1), simd.splat_u64s(2));
    let mut s = sin;
    let mut c = cos;
    for i in 0..R {
        let q = simd.transmute_u64s_f64s(shifted[i]);
        let swap = simd.equal_u64s(simd.and_u64s(q, one), one);
        let a = simd.select_f64s(swap, cos[i], sin[i]);
        let b = simd.select_f64s(swap, sin[i], cos[i]);
        let sin_negative = simd.equal_u64s(simd.and_u64s(q, two), two);
        let cos_negative = simd.equal_u64s(simd.and_u64s(simd.add_u64s(q, one), two), two);
        s[i] = simd.xor_f64s(a, simd.select_f64s(sin_negative, minus, plus));
        c[i] = simd.xor_f64s(b, simd.select_f64s(cos_negative, minus, plus));
    }
    (Lanes::from_vectors(simd, s), Lanes::from_vectors(simd, c))
}

/// The kernel's arithmetic before the quadrant, in any lane type (the scalar pair's
/// `wide::f64x2`, the ensemble's `Lanes`), so that both compute the same operations in the same
/// order: `(shifted, sin y, cos y)` for the reduced angle `y`, the low mantissa bits of `shifted`
/// holding the quadrant `n mod 4` (1.5·2⁵² ≡ 0 mod 4). Valid for |x| < [`INLINE_LIMIT`].
#[inline(always)]
fn reduce_and_expand<T: Arithmetic>(k: impl Constants<T>, x: T) -> (T, T, T) {
    // Round to nearest by adding and removing 1.5·2⁵² (`f64::round` is a libm call on
    // baseline x86-64); ties go to even, which is as good. Fused, x·2/π is rounded only once,
    // to the integer.
    let shifted = x.mul_add(k.of(INV_PIO2), k.of(ROUNDER));
    let n = shifted - k.of(ROUNDER);
    // Cody–Waite: π/2 = P1 + P2 + P2T with 33-bit P1, P2, so n·P1 and n·P2 are exact for
    // |n| < 2²⁰, and so is x − n·P1 (the two are within a factor of two). Subtracting n·P2
    // rounds once, to at most half an ulp of y; n·P2T, the 2e-21 that P1 + P2 lacks of π/2
    // per multiple, keeps the absolute accuracy near the zeros of sin and cos, where y is
    // as small as 1e-16·n. Each product and its difference are rounded once (`mul_add`).
    let r = n.neg_mul_add(k.of(PIO2_1), x);
    let y = n.neg_mul_add(k.of(PIO2_2T), n.neg_mul_add(k.of(PIO2_2), r));

    let z = y * y;
    let zz = z * z;
    // sin y, fdlibm __kernel_sin without a tail, its Horner steps fused.
    let rs = (z * zz).mul_add(z.mul_add(k.of(S6), k.of(S5)), z.mul_add(z.mul_add(k.of(S4), k.of(S3)), k.of(S2)));
    let sin = (z * y).mul_add(z.mul_add(rs, k.of(S1)), y);
    // cos y, fdlibm __kernel_cos without a tail.
    let low = z * z.mul_add(z.mul_add(k.of(C3), k.of(C2)), k.of(C1));
    let rc = (zz * zz).mul_add(z.mul_add(z.mul_add(k.of(C6), k.of(C5)), k.of(C4)), low);
    let hz = k.of(0.5) * z;
    let one_minus = k.of(1.0) - hz;
    let cos = one_minus + z.mul_add(rc, (k.of(1.0) - one_minus) - hz);
    (shifted, sin, cos)
}

/// The scalar pair's fused multiply–add, lane by lane `f64::mul_add` (`wide`'s own rounds twice
/// where it was not compiled with FMA).
impl Arithmetic for wide::f64x2 {
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        let (x, a, b) = (self.to_array(), a.to_array(), b.to_array());
        wide::f64x2::from([x[0].mul_add(a[0], b[0]), x[1].mul_add(a[1], b[1])])
    }
}

/// Constants of the scalar pair in the rounding `R`: both lanes `x`.
#[derive(Clone, Copy)]
struct Pair<R>(std::marker::PhantomData<R>);

impl<R: Rounding> Constants<R::Pair> for Pair<R> {
    #[inline(always)]
    fn of(self, x: f64) -> R::Pair {
        R::Pair::wrap(wide::f64x2::splat(x))
    }
}

/// The inline kernel on two lanes in the rounding `R`, with no range check: valid for
/// |x| < [`INLINE_LIMIT`].
#[inline(always)]
fn kernel_pair<R: Rounding>(x: [f64; 2]) -> ([f64; 2], [f64; 2]) {
    let (shifted, sin, cos) =
        reduce_and_expand(Pair::<R>(std::marker::PhantomData), R::Pair::wrap(wide::f64x2::from(x)));
    let (shifted, sin, cos) = (shifted.unwrap().to_array(), sin.unwrap().to_array(), cos.unwrap().to_array());
    let mut s = [0.0; 2];
    let mut c = [0.0; 2];
    for i in 0..2 {
        (s[i], c[i]) = to_quadrant(shifted[i].to_bits(), sin[i], cos[i]);
    }
    (s, c)
}

/// Quadrant q = n mod 4: (sin, cos) → (s, c), (c, −s), (−s, −c), (−c, s), by bit operations.
#[inline(always)]
fn to_quadrant(q: u64, sin: f64, cos: f64) -> (f64, f64) {
    let swap = (q & 1).wrapping_neg();
    let (sin, cos) = (sin.to_bits(), cos.to_bits());
    let a = (cos & swap) | (sin & !swap);
    let b = (sin & swap) | (cos & !swap);
    (f64::from_bits(a ^ ((q & 2) << 62)), f64::from_bits(b ^ (((q + 1) & 2) << 62)))
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    /// Distance in units in the last place between two finite doubles of the same sign region.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let scale = a.abs().max(b.abs());
        (a - b).abs() / (scale * f64::EPSILON)
    }

    /// The most ulps between a result and the standard library's (which is within half an ulp of
    /// the true value): fdlibm's kernel with its tail, rounded to nearest, stays within 1.0; the
    /// kernel without the tail measured 1.043.
    const MAX_ULPS: f64 = 1.1;

    #[test]
    fn agrees_with_the_standard_library() {
        let mut state = 0x2545F4914F6CDD1Du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for range in [1e-8, 0.7, 4.0, 30.0, 1e3, 1e5, 1.6e6, 1e9] {
            for _ in 0..200_000 {
                let x = (2.0 * next() - 1.0) * range;
                let (s, c) = sin_cos(x);
                let (rs, rc) = x.sin_cos();
                // Near a zero of sin or cos compare absolutely (the value itself is tiny).
                let ds = if rs.abs() < 1e-3 { (s - rs).abs() / f64::EPSILON } else { ulps(s, rs) };
                let dc = if rc.abs() < 1e-3 { (c - rc).abs() / f64::EPSILON } else { ulps(c, rc) };
                assert!(
                    ds <= MAX_ULPS && dc <= MAX_ULPS,
                    "x = {x:e}: sin {s:e} vs {rs:e} ({ds} ulp), cos {c:e} vs {rc:e} ({dc} ulp)"
                );
            }
        }
    }

    /// At the multiples of π/2, where sin or cos is as small as 1e-16·k (the rounding of kπ/2),
    /// the value is the standard library's to 1e-24: the reduction keeps π/2's third part. With
    /// only its first two, the error is 2e-21·k (4e-16 at k = 2·10⁵).
    #[test]
    fn exact_near_the_zeros() {
        for k in (1..1_000_000i64).step_by(7).chain([1 << 19, (1 << 20) - 1]) {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            let (s, c) = sin_cos(x);
            let (rs, rc) = x.sin_cos();
            assert!((s - rs).abs() <= 1e-24 && (c - rc).abs() <= 1e-24, "x = {k}·π/2: {s:e} {c:e} vs {rs:e} {rc:e}");
        }
    }

    /// The pair's and `f64`'s `Arithmetic::mul_add` round once: `a · b + c` is exactly −2⁻⁶⁰
    /// fused and 0 when the product is rounded first.
    #[test]
    fn the_formulas_multiply_adds_round_once() {
        use crate::arith::Arithmetic;
        let (a, b, c) = (1.0 + 2f64.powi(-30), 1.0 - 2f64.powi(-30), -1.0);
        let fused = -(2f64.powi(-60));
        assert_eq!(std::hint::black_box(a) * b + c, 0.0);
        assert_eq!(Arithmetic::mul_add(a, b, c), fused);
        assert_eq!(Arithmetic::neg_mul_add(-a, b, c), fused);
        // The trait's method, as the generic kernel calls it (`wide`'s own `mul_add` rounds
        // twice where it was not compiled with FMA).
        let k = wide::f64x2::splat;
        assert_eq!(Arithmetic::mul_add(k(a), k(b), k(c)).to_array(), [fused; 2]);
        assert_eq!(Arithmetic::neg_mul_add(k(-a), k(b), k(c)).to_array(), [fused; 2]);
    }

    #[test]
    fn two_lanes_equal_one() {
        for (a, b) in [(0.3, -2.0), (1e5, 3.0), (1e9, 0.1), (f64::NAN, 1.0)] {
            let ((sa, ca), (sb, cb)) = super::sin_cos2(a, b);
            let (ra, rb) = (sin_cos(a), sin_cos(b));
            assert!(sa.to_bits() == ra.0.to_bits() && ca.to_bits() == ra.1.to_bits());
            assert!(sb.to_bits() == rb.0.to_bits() && cb.to_bits() == rb.1.to_bits());
        }
    }

    /// `sin_cos2_simd` in `simd`'s registers, over `a` and `b` a `Lanes` at a time.
    fn on_registers<S: pulp::Simd>(simd: S, a: &[f64; 16], b: &[f64; 16]) -> [[f64; 16]; 4] {
        use crate::ode::ensemble::{Lanes, MAX_LANES};
        let count = Lanes::<S>::COUNT;
        let mut out = [[0.0; 16]; 4];
        for start in (0..16).step_by(count) {
            let load = |x: &[f64; 16]| {
                let mut lanes = [0.0; MAX_LANES];
                lanes[..count].copy_from_slice(&x[start..start + count]);
                Lanes::load(simd, &lanes)
            };
            let got = super::sin_cos2_simd(load(a), load(b));
            for (o, v) in out.iter_mut().zip(got) {
                o[start..start + count].copy_from_slice(&v.to_array()[..count]);
            }
        }
        out
    }

    #[test]
    fn many_pairs_equal_one_pair_bit_for_bit() {
        // Out-of-range and non-finite angles in some lanes only (in the first register of a
        // pair, in the second, in both): each lane as the scalar pair.
        let a = [0.3, 1e5, 1e9, f64::NAN, -2.5, 7.0, 1.6e6, -1e-300, 0.1, 0.2, 0.3, 0.4, 0.5, -3.0, 2e6, 1.0];
        let b = [-2.0, 3.0, 0.1, 1.0, 1e7, f64::INFINITY, 0.5, 4.0, 1.5, -1.5, 2.5, -2.5, 9.0, -1e8, 0.0, -0.0];
        let mut runs = vec![on_registers(pulp::Scalar::new(), &a, &b)];
        #[cfg(target_arch = "x86_64")]
        {
            runs.extend(pulp::x86::V3::try_new().map(|v3| on_registers(pulp::x86::V3_128b(v3), &a, &b)));
            runs.extend(pulp::x86::V3::try_new().map(|v3| on_registers(v3, &a, &b)));
            runs.extend(pulp::x86::V4::try_new().map(|v4| on_registers(v4, &a, &b)));
        }
        for [sa, ca, sb, cb] in runs {
            for j in 0..16 {
                let ((ra, rca), (rb, rcb)) = super::sin_cos2(a[j], b[j]);
                let got = [sa[j], ca[j], sb[j], cb[j]].map(f64::to_bits);
                assert_eq!(got, [ra, rca, rb, rcb].map(f64::to_bits), "lane {j}");
            }
        }
    }

    #[test]
    fn special_values() {
        for x in [0.0, -0.0, std::f64::consts::PI, std::f64::consts::FRAC_PI_2, -std::f64::consts::PI, 1e300, -1e300] {
            let (s, c) = sin_cos(x);
            let (rs, rc) = x.sin_cos();
            assert!((s - rs).abs() <= 2.0 * f64::EPSILON && (c - rc).abs() <= 2.0 * f64::EPSILON, "x = {x}");
        }
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
        // sin(π) in floating point is the π rounding error, 1.2246e-16: the reduction keeps it.
        assert_eq!(sin_cos(std::f64::consts::PI).0, std::f64::consts::PI.sin());
    }
}
