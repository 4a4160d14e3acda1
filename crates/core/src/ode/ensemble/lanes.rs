//! Doubles in the lanes of one SIMD register: the number type the ensemble integrator computes
//! with.

use std::ops::{Add, Div, Mul, Neg, Sub};

use pulp::Simd;

/// The most lanes any instruction set gives (AVX-512: eight doubles in a register); buffers that
/// hold one register's lanes as plain numbers have this length.
pub const MAX_LANES: usize = 8;

/// One register of `S::F64_LANES` independent `f64` values (eight with AVX-512, four with AVX2,
/// one with `pulp::Scalar`), operated on lane by lane with the instruction set `S`: every
/// operation is the IEEE operation of each lane, in the same order as the scalar code (no fused
/// multiply–add, no sums across lanes), so lane `j` of a result is bit for bit the scalar
/// computation on lane `j`'s inputs. It carries the instruction set's (zero-sized) token, which
/// proves that the CPU has it.
#[derive(Debug, Clone, Copy)]
pub struct Lanes<S: Simd> {
    simd: S,
    v: S::f64s,
}

impl<S: Simd> Lanes<S> {
    /// How many lanes a register holds.
    pub const COUNT: usize = {
        assert!(S::F64_LANES <= MAX_LANES);
        S::F64_LANES
    };

    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(simd: S, x: f64) -> Self {
        Self { simd, v: simd.splat_f64s(x) }
    }

    /// Lanes `0 … COUNT − 1` from `x` (which holds at least [`Lanes::COUNT`] numbers).
    #[inline(always)]
    pub fn load(simd: S, x: &[f64; MAX_LANES]) -> Self {
        Self { simd, v: S::as_simd_f64s(&x[..Self::COUNT]).0[0] }
    }

    /// The lanes as plain numbers (the entries past [`Lanes::COUNT`] are zero).
    #[inline(always)]
    pub fn to_array(self) -> [f64; MAX_LANES] {
        let mut out = [0.0; MAX_LANES];
        S::as_mut_simd_f64s(&mut out[..Self::COUNT]).0[0] = self.v;
        out
    }

    /// The instruction set's token.
    #[inline(always)]
    pub fn simd(self) -> S {
        self.simd
    }

    /// The register.
    #[inline(always)]
    pub fn vector(self) -> S::f64s {
        self.v
    }

    /// Lanes from a register.
    #[inline(always)]
    pub fn from_vector(simd: S, v: S::f64s) -> Self {
        Self { simd, v }
    }

    /// Lane by lane `|x|`.
    #[inline(always)]
    pub fn abs(self) -> Self {
        Self { v: self.simd.abs_f64s(self.v), ..self }
    }

    /// Lane by lane the larger of the two, for numbers that are not NaN (`f64::max` there).
    #[inline(always)]
    pub fn max(self, other: Self) -> Self {
        Self { v: self.simd.max_f64s(self.v, other.v), ..self }
    }

    /// Lane by lane `√x` (correctly rounded, as `f64::sqrt`).
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        Self { v: self.simd.sqrt_f64s(self.v), ..self }
    }

    /// Whether each lane of every one of `values` is finite (neither infinite nor NaN).
    #[inline(always)]
    pub fn finite_in_all<const N: usize>(values: &[Self; N]) -> [bool; MAX_LANES] {
        let simd = values[0].simd;
        let infinity = simd.splat_f64s(f64::INFINITY);
        let mut all = simd.less_than_f64s(simd.abs_f64s(values[0].v), infinity);
        for x in &values[1..] {
            all = simd.and_m64s(all, simd.less_than_f64s(simd.abs_f64s(x.v), infinity));
        }
        let ones = Self { simd, v: simd.select_f64s(all, simd.splat_f64s(1.0), simd.splat_f64s(0.0)) };
        ones.to_array().map(|x| x == 1.0)
    }

    /// Lane by lane `if mask { a } else { b }`, the mask given as numbers: 1.0 takes `a`.
    #[inline(always)]
    pub fn select(pick_a: &[f64; MAX_LANES], a: Self, b: Self) -> Self {
        let simd = a.simd;
        let mask = simd.equal_f64s(Self::load(simd, pick_a).v, simd.splat_f64s(1.0));
        Self { simd, v: simd.select_f64s(mask, a.v, b.v) }
    }
}

macro_rules! lane_op {
    ($trait:ident, $fn:ident, $simd_fn:ident) => {
        impl<S: Simd> $trait for Lanes<S> {
            type Output = Self;
            #[inline(always)]
            fn $fn(self, other: Self) -> Self {
                Self { v: self.simd.$simd_fn(self.v, other.v), ..self }
            }
        }
    };
}
lane_op!(Add, add, add_f64s);
lane_op!(Sub, sub, sub_f64s);
lane_op!(Mul, mul, mul_f64s);
lane_op!(Div, div, div_f64s);

impl<S: Simd> Neg for Lanes<S> {
    type Output = Self;
    /// The sign bit flipped, as the scalar `-x`.
    #[inline(always)]
    fn neg(self) -> Self {
        let simd = self.simd;
        Self { v: simd.xor_f64s(self.v, simd.splat_f64s(-0.0)), ..self }
    }
}
