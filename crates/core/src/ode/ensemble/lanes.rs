//! Doubles in the lanes of a few SIMD registers: the number type the ensemble integrator
//! computes with.

use std::ops::{Add, Div, Mul, Neg, Sub};

use pulp::Simd;

/// How many SIMD registers one [`Lanes`] spans by default (the ensemble's lanes). Every
/// operation is issued for all of them before the next, so that their independent chains of
/// dependent operations overlap in the CPU: a right-hand side is one long such chain, and one
/// register's operations alone leave the arithmetic units idle much of the time. Two registers
/// are faster than one for the same lanes' work with AVX-512, with AVX2 and in plain scalar code;
/// three gain nothing over two, and four are slower, much slower with AVX2, whose sixteen 256-bit
/// registers do not hold the kernel's values four registers each (`cargo bench --bench
/// ensemble`'s problem; see docs/performance.md, Measurement notes).
pub const REGISTERS: usize = 2;

/// The most lanes any instruction set gives (AVX-512: eight doubles in a register, in
/// [`REGISTERS`] registers); buffers that hold the lanes as plain numbers have this length.
pub const MAX_LANES: usize = 8 * REGISTERS;

/// `R` registers of `S::F64_LANES` independent `f64` values each ([`REGISTERS`] by default:
/// sixteen lanes with AVX-512, eight with AVX2, two with `pulp::Scalar`), operated on lane by
/// lane with the instruction set `S`: every operation is the IEEE operation of each lane, in the
/// same order as the scalar code, its multiply–adds in the scalar solver's rounding
/// ([`Lanes::mul_add`]) and no sums across lanes, so lane `j` of a result is bit for bit the
/// scalar computation on lane `j`'s inputs. It carries the
/// instruction set's (zero-sized) token, which proves that the CPU has it.
///
/// Each operation is a loop over the `R` registers, which the compiler unrolls; there is no
/// closure anywhere on this type's paths (see ARCHITECTURE.md, "Code on SIMD lanes").
#[derive(Debug, Clone, Copy)]
pub struct Lanes<S: Simd, const R: usize = REGISTERS> {
    simd: S,
    v: [S::f64s; R],
}

/// Constants on lanes: `k.of(x)` is every lane `x` (`Lanes::splat`). Code on lanes makes its
/// constants with this method rather than with a closure, which LLVM does not always inline
/// (see ARCHITECTURE.md, "Code on SIMD lanes").
#[derive(Debug, Clone, Copy)]
pub struct Splat<S>(pub S);

impl<S: Simd> Splat<S> {
    /// Every lane `x`.
    #[inline(always)]
    pub fn of<const R: usize>(self, x: f64) -> Lanes<S, R> {
        Lanes::splat(self.0, x)
    }
}

/// `$x` with each register `r` replaced by `$e` (which may read `r`): the loop every lane-by-lane
/// operation is, unrolled by the compiler (`R` is the impl's register count).
macro_rules! per_register {
    ($x:expr, |$r:ident| $e:expr) => {{
        let mut out = $x;
        for $r in 0..R {
            out.v[$r] = $e;
        }
        out
    }};
}

impl<S: Simd, const R: usize> Lanes<S, R> {
    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(simd: S, x: f64) -> Self {
        Self { simd, v: [simd.splat_f64s(x); R] }
    }

    /// The instruction set's token.
    #[inline(always)]
    pub fn simd(self) -> S {
        self.simd
    }

    /// The registers (lanes `r · S::F64_LANES …` in register `r`).
    #[inline(always)]
    pub fn vectors(self) -> [S::f64s; R] {
        self.v
    }

    /// Lanes from registers.
    #[inline(always)]
    pub fn from_vectors(simd: S, v: [S::f64s; R]) -> Self {
        Self { simd, v }
    }

    /// Lane by lane `|x|`.
    #[inline(always)]
    pub fn abs(self) -> Self {
        per_register!(self, |r| self.simd.abs_f64s(self.v[r]))
    }

    /// Lane by lane the larger of the two, for numbers that are not NaN (`f64::max` there).
    #[inline(always)]
    pub fn max(self, other: Self) -> Self {
        per_register!(self, |r| self.simd.max_f64s(self.v[r], other.v[r]))
    }

    /// Lane by lane the smaller of the two, for numbers that are not NaN (`f64::min` there).
    #[inline(always)]
    pub fn min(self, other: Self) -> Self {
        per_register!(self, |r| self.simd.min_f64s(self.v[r], other.v[r]))
    }

    /// Lane by lane `self · a + b` in the rounding of the scalar solver that runs beside these
    /// lanes (`crate::arith`): rounded once in the instruction sets with FMA (pulp's
    /// `mul_add_f64s`, not its `_e` forms, which may round twice), rounded twice in pulp's
    /// baseline `Scalar` on x86-64, which the ensemble runs on exactly where the solver adds
    /// unfused. Each lane then has the scalar solver's bits.
    #[inline(always)]
    pub fn mul_add(self, a: Self, b: Self) -> Self {
        if unfused::<S>() {
            per_register!(self, |r| self.simd.add_f64s(self.simd.mul_f64s(self.v[r], a.v[r]), b.v[r]))
        } else {
            per_register!(self, |r| self.simd.mul_add_f64s(self.v[r], a.v[r], b.v[r]))
        }
    }

    /// Lane by lane `b − self · a`, rounded as [`Lanes::mul_add`].
    #[inline(always)]
    pub fn neg_mul_add(self, a: Self, b: Self) -> Self {
        if unfused::<S>() {
            per_register!(self, |r| self.simd.sub_f64s(b.v[r], self.simd.mul_f64s(self.v[r], a.v[r])))
        } else {
            per_register!(self, |r| self.simd.negate_mul_add_f64s(self.v[r], a.v[r], b.v[r]))
        }
    }

    /// Lane by lane `√x` (correctly rounded, as `f64::sqrt`).
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        per_register!(self, |r| self.simd.sqrt_f64s(self.v[r]))
    }
}

impl<S: Simd> Lanes<S> {
    /// How many lanes it holds.
    pub const COUNT: usize = {
        assert!(REGISTERS * S::F64_LANES <= MAX_LANES);
        REGISTERS * S::F64_LANES
    };

    /// Lanes `0 … COUNT − 1` from `x` (which holds at least [`Lanes::COUNT`] numbers).
    #[inline(always)]
    pub fn load(simd: S, x: &[f64; MAX_LANES]) -> Self {
        let registers = S::as_simd_f64s(&x[..Self::COUNT]).0;
        let mut v = [simd.splat_f64s(0.0); REGISTERS];
        v.copy_from_slice(registers);
        Self { simd, v }
    }

    /// The lanes as plain numbers (the entries past [`Lanes::COUNT`] are zero).
    #[inline(always)]
    pub fn to_array(self) -> [f64; MAX_LANES] {
        let mut out = [0.0; MAX_LANES];
        S::as_mut_simd_f64s(&mut out[..Self::COUNT]).0.copy_from_slice(&self.v);
        out
    }

    /// Whether each lane of every one of `values` is finite (neither infinite nor NaN).
    #[inline(always)]
    pub fn finite_in_all<const N: usize>(values: &[Self; N]) -> [bool; MAX_LANES] {
        let simd = values[0].simd;
        let infinity = simd.splat_f64s(f64::INFINITY);
        let mut ones = Self::splat(simd, 0.0);
        for r in 0..REGISTERS {
            let mut all = simd.less_than_f64s(simd.abs_f64s(values[0].v[r]), infinity);
            for x in &values[1..] {
                all = simd.and_m64s(all, simd.less_than_f64s(simd.abs_f64s(x.v[r]), infinity));
            }
            ones.v[r] = simd.select_f64s(all, simd.splat_f64s(1.0), simd.splat_f64s(0.0));
        }
        let ones = ones.to_array();
        let mut finite = [false; MAX_LANES];
        for j in 0..MAX_LANES {
            finite[j] = ones[j] == 1.0;
        }
        finite
    }

    /// Lane by lane `if mask { a } else { b }`, the mask given as numbers: 1.0 takes `a`.
    #[inline(always)]
    pub fn select(pick_a: &[f64; MAX_LANES], a: Self, b: Self) -> Self {
        let simd = a.simd;
        let mask = Self::load(simd, pick_a);
        let one = simd.splat_f64s(1.0);
        let mut out = a;
        for r in 0..REGISTERS {
            out.v[r] = simd.select_f64s(simd.equal_f64s(mask.v[r], one), a.v[r], b.v[r]);
        }
        out
    }
}

macro_rules! lane_op {
    ($trait:ident, $fn:ident, $simd_fn:ident) => {
        impl<S: Simd, const R: usize> $trait for Lanes<S, R> {
            type Output = Self;
            #[inline(always)]
            fn $fn(self, other: Self) -> Self {
                per_register!(self, |r| self.simd.$simd_fn(self.v[r], other.v[r]))
            }
        }
    };
}
lane_op!(Add, add, add_f64s);
lane_op!(Sub, sub, sub_f64s);
lane_op!(Mul, mul, mul_f64s);
lane_op!(Div, div, div_f64s);

impl<S: Simd, const R: usize> Neg for Lanes<S, R> {
    type Output = Self;
    /// The sign bit flipped, as the scalar `-x`.
    #[inline(always)]
    fn neg(self) -> Self {
        let sign = self.simd.splat_f64s(-0.0);
        per_register!(self, |r| self.simd.xor_f64s(self.v[r], sign))
    }
}

/// Whether lanes in the instruction set `S` add products unfused: pulp's baseline `Scalar` on
/// x86-64, where the process runs unfused (`crate::arith`; elsewhere the baseline has FMA).
#[inline(always)]
pub(crate) const fn unfused<S: Simd>() -> bool {
    S::IS_SCALAR && cfg!(target_arch = "x86_64")
}
