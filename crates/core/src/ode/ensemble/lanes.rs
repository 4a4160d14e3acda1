//! `L` doubles in lanes: the number type the ensemble integrator computes with.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// `L` independent `f64` values operated on lane by lane: every operation is the IEEE operation
/// of each lane, in the same order as the scalar code (no fused multiply–add, no sums across
/// lanes), so lane `j` of a result is bit for bit the scalar computation on lane `j`'s inputs.
/// Fixed-size loops that the compiler maps onto SIMD registers (two lanes per SSE2 register,
/// four per AVX2, eight per AVX-512 register).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lanes<const L: usize>(pub [f64; L]);

impl<const L: usize> Lanes<L> {
    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        Self([x; L])
    }

    /// Lane by lane `f(self_j, other_j)`.
    #[inline(always)]
    pub fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut out = [0.0; L];
        for j in 0..L {
            out[j] = f(self.0[j], other.0[j]);
        }
        Self(out)
    }

    /// Lane by lane `f(self_j)`.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut out = [0.0; L];
        for j in 0..L {
            out[j] = f(self.0[j]);
        }
        Self(out)
    }
}

macro_rules! lane_op {
    ($trait:ident, $fn:ident, $op:tt) => {
        impl<const L: usize> $trait for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn $fn(self, other: Self) -> Self {
                self.zip(other, |a, b| a $op b)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const L: usize> Neg for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|a| -a)
    }
}
