//! Double-double arithmetic: a number as an unevaluated sum `hi + lo` of two `f64`s, about 32
//! significant digits, so that a constant rounded once at the end (`"pi/3"`) is correctly rounded.
//! Built on Knuth's error-free sum and the exact error of a fused product (Dekker's double-length
//! arithmetic, as in Hida, Li and Bailey's QD library).

/// π as `hi + lo` (hi = f64 π, lo = its rounding error).
pub(super) const PI: Dd = Dd { hi: std::f64::consts::PI, lo: 1.2246467991473532e-16 };

/// A double-double number `hi + lo` with `|lo| ≤ ulp(hi)/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Dd {
    pub(super) hi: f64,
    pub(super) lo: f64,
}

impl Dd {
    pub(super) fn from(x: f64) -> Self {
        Self { hi: x, lo: 0.0 }
    }
    /// Knuth's error-free sum.
    fn two_sum(a: f64, b: f64) -> Self {
        let s = a + b;
        let bb = s - a;
        Self { hi: s, lo: (a - (s - bb)) + (b - bb) }
    }
    fn quick(hi: f64, lo: f64) -> Self {
        let s = hi + lo;
        Self { hi: s, lo: lo - (s - hi) }
    }
    pub(super) fn add(self, o: Self) -> Self {
        let s = Self::two_sum(self.hi, o.hi);
        Self::quick(s.hi, s.lo + self.lo + o.lo)
    }
    pub(super) fn neg(self) -> Self {
        Self { hi: -self.hi, lo: -self.lo }
    }
    pub(super) fn mul(self, o: Self) -> Self {
        let p = self.hi * o.hi;
        let err = self.hi.mul_add(o.hi, -p);
        Self::quick(p, err + self.hi * o.lo + self.lo * o.hi)
    }
    pub(super) fn div(self, o: Self) -> Self {
        let q1 = self.hi / o.hi;
        let r = self.add(o.mul(Self::from(q1)).neg());
        let q2 = r.hi / o.hi;
        let r = r.add(o.mul(Self::from(q2)).neg());
        let q3 = r.hi / o.hi;
        Self::quick(q1, q2).add(Self::from(q3))
    }
    /// Whether `self < o`.
    pub(super) fn lt(self, o: Self) -> bool {
        self.hi < o.hi || (self.hi == o.hi && self.lo < o.lo)
    }
    /// Rounded once to the nearest `f64`.
    pub(super) fn value(self) -> f64 {
        self.hi + self.lo
    }
}
