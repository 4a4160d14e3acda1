//! The arithmetic the formulas are written in, and how products are added: fused (rounded once,
//! IEEE 754's fusedMultiplyAdd) on CPUs with FMA, plain (rounded twice) on CPUs without.
//!
//! The equations of motion, the sine kernel and the solver's stage sums are written once,
//! generic over a number type ([`Arithmetic`]): `f64`, the dual numbers of the exact Jacobian,
//! the SIMD lanes of the ensembles, the scalar sine pair. How such a number adds a product is
//! its [`Rounding`]: [`Fused`] computes `x · a + b` with one rounding, one instruction where the
//! code is compiled with FMA; [`Unfused`] rounds the product, then the sum, which is what a CPU
//! without FMA does fast (a fused operation there is a call into the runtime's software `fma`,
//! ~8× slower in the solver).
//!
//! `run` runs a computation once, in the rounding this process uses: fused, compiled with
//! AVX2 and FMA, where the CPU has them; otherwise (or with the environment variable
//! `ROTPEND_NO_FMA` set to anything but `0`, read once) unfused, compiled for the baseline
//! instruction set. The ensemble's lanes follow the same choice ([`crate::ode::ensemble`]), so
//! that on one CPU the lanes and the scalar solver give the same bits; between a CPU with FMA
//! and one without, the last bits of a trajectory differ (both are correctly rounded
//! arithmetic; chaotic runs then part after some seconds, as any two correct programs do).

/// A number of the formulas: `f64`, dual numbers, SIMD lanes, the scalar sine pair.
pub trait Arithmetic:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
{
    /// `self · a + b`, rounded once where the number's rounding is fused (`f64`, lanes with FMA),
    /// twice where it is not ([`Unfused`], lanes without FMA).
    fn mul_add(self, a: Self, b: Self) -> Self;

    /// `b − self · a`, rounded as [`Arithmetic::mul_add`] (the negation is exact).
    #[inline(always)]
    fn neg_mul_add(self, a: Self, b: Self) -> Self {
        (-self).mul_add(a, b)
    }
}

impl Arithmetic for f64 {
    #[inline(always)]
    fn mul_add(self, a: f64, b: f64) -> f64 {
        f64::mul_add(self, a, b)
    }
}

/// A number type whose constants need nothing but their value (`f64`, dual numbers); lanes
/// make theirs with the instruction set's token, through the formulas' `_in` forms.
pub trait Scalar: Arithmetic {
    /// A constant (a parameter of the model).
    fn constant(x: f64) -> Self;
}

impl Scalar for f64 {
    #[inline(always)]
    fn constant(x: f64) -> Self {
        x
    }
}

/// Makes the formulas' constants (the model's parameters) in their number type: [`ByValue`]
/// for the types that need nothing but the value ([`Scalar`]), `ode::ensemble::Splat` for
/// lanes, which need the instruction set's token. A trait's method where a closure would do:
/// code on lanes does not rely on a closure being inlined (ARCHITECTURE.md, "Code on SIMD
/// lanes").
pub trait Constants<T>: Copy {
    /// The constant `x`.
    fn of(self, x: f64) -> T;
}

/// Constants of a [`Scalar`] type.
#[derive(Debug, Clone, Copy)]
pub struct ByValue;

impl<T: Scalar> Constants<T> for ByValue {
    #[inline(always)]
    fn of(self, x: f64) -> T {
        T::constant(x)
    }
}

/// `T` with its products added unfused: `x · a + b` rounded twice, as a CPU without FMA
/// computes it in hardware.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plain<T>(pub T);

macro_rules! plain_operator {
    ($op:ident, $f:ident) => {
        impl<T: std::ops::$op<Output = T>> std::ops::$op for Plain<T> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                Plain(std::ops::$op::$f(self.0, o.0))
            }
        }
    };
}
plain_operator!(Add, add);
plain_operator!(Sub, sub);
plain_operator!(Mul, mul);
plain_operator!(Div, div);

impl<T: std::ops::Neg<Output = T>> std::ops::Neg for Plain<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Plain(-self.0)
    }
}

impl<T: Arithmetic> Arithmetic for Plain<T> {
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        Plain(self.0 * a.0 + b.0)
    }
}

impl Scalar for Plain<f64> {
    #[inline(always)]
    fn constant(x: f64) -> Self {
        Plain(x)
    }
}

/// How a computation adds its products: [`Fused`] or [`Unfused`]. A type, so that each
/// formula is compiled for the rounding it runs in, with no test at run time.
pub trait Rounding: Copy + 'static + sealed::Sealed {
    /// Whether products are added rounded once.
    const FUSED: bool;
    /// A double in this rounding (`f64`, or [`Plain`]`<f64>`).
    type F64: Scalar + Wrap<f64>;
    /// Two doubles in one SSE2 register, for the sine kernel's pair.
    type Pair: Arithmetic + Wrap<wide::f64x2>;

    /// `x · a + b` in this rounding: [`Rounding::F64`]'s multiply–add.
    #[inline(always)]
    fn mul_add(x: f64, a: f64, b: f64) -> f64 {
        Self::F64::wrap(x).mul_add(Self::F64::wrap(a), Self::F64::wrap(b)).unwrap()
    }

    /// Runs `op` in this rounding as a part of a larger computation (a right-hand side in a
    /// stage loop): inlined where products are fused, so that it is compiled with the caller's
    /// FMA; a call where they are not, which keeps the unfused solver (for CPUs without FMA) a
    /// fraction of the size to compile, at the cost of a call per evaluation.
    fn apply<Op: InRounding>(op: Op) -> Op::Output;
}

/// A number type as the value it holds: `T` itself, or [`Plain`]`<T>`.
pub trait Wrap<T>: Copy {
    /// `x` in this type.
    fn wrap(x: T) -> Self;
    /// The value.
    fn unwrap(self) -> T;
}

impl<T: Copy> Wrap<T> for T {
    #[inline(always)]
    fn wrap(x: T) -> Self {
        x
    }
    #[inline(always)]
    fn unwrap(self) -> T {
        self
    }
}

impl<T: Copy> Wrap<T> for Plain<T> {
    #[inline(always)]
    fn wrap(x: T) -> Self {
        Plain(x)
    }
    #[inline(always)]
    fn unwrap(self) -> T {
        self.0
    }
}

/// Products rounded once (the CPU's FMA instruction).
#[derive(Debug, Clone, Copy)]
pub struct Fused;

impl Rounding for Fused {
    const FUSED: bool = true;
    type F64 = f64;
    type Pair = wide::f64x2;

    #[inline(always)]
    fn apply<Op: InRounding>(op: Op) -> Op::Output {
        op.run::<Fused>()
    }
}

/// Products rounded, then added (a CPU without FMA).
#[derive(Debug, Clone, Copy)]
pub struct Unfused;

impl Rounding for Unfused {
    const FUSED: bool = false;
    type F64 = Plain<f64>;
    type Pair = Plain<wide::f64x2>;

    #[inline(never)]
    fn apply<Op: InRounding>(op: Op) -> Op::Output {
        op.run::<Unfused>()
    }
}

/// A computation run in a [`Rounding`] chosen at run time by `run`: `run::<R>` and everything
/// it reaches is `#[inline(always)]`, so that it is compiled with the instruction set chosen for
/// `R` (closures are not always inlined: ARCHITECTURE.md, "Code on SIMD lanes").
pub trait InRounding {
    /// What the computation gives.
    type Output;
    /// The computation, with its products added in the rounding `R`.
    fn run<R: Rounding>(self) -> Self::Output;
}

/// Runs `op` in this process's rounding: [`Fused`], compiled with AVX2 and FMA, where the CPU has
/// them and `ROTPEND_NO_FMA` does not say otherwise; else [`Unfused`] in the baseline instruction
/// set (x86-64). Other architectures (aarch64 has FMA in its baseline) run [`Fused`].
#[inline(always)]
pub(crate) fn run<Op: InRounding>(op: Op) -> Op::Output {
    #[cfg(target_arch = "x86_64")]
    {
        match fma() {
            Some(v3) => pulp::Simd::vectorize(v3, WithFma(op)),
            None => op.run::<Unfused>(),
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        op.run::<Fused>()
    }
}

/// `op` in [`Fused`] rounding as a pulp operation, compiled with V3's features.
#[cfg(target_arch = "x86_64")]
struct WithFma<Op>(Op);

#[cfg(target_arch = "x86_64")]
impl<Op: InRounding> pulp::WithSimd for WithFma<Op> {
    type Output = Op::Output;
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Op::Output {
        self.0.run::<Fused>()
    }
}

/// Evaluates `$body` with the type `$r` this process's [`Rounding`], chosen by a test at run
/// time, in the caller's instruction set: for code outside the solver's hot path (an event
/// function, a summary's number), where [`run`]'s compilation for the CPU is not worth its
/// size. Both roundings are compiled.
macro_rules! in_rounding {
    ($r:ident => $body:expr) => {
        if $crate::arith::fuses() {
            type $r = $crate::arith::Fused;
            $body
        } else {
            type $r = $crate::arith::Unfused;
            $body
        }
    };
}
pub(crate) use in_rounding;

/// The name of the environment variable that makes rotpend add products unfused on a CPU with
/// FMA, as it does on one without: for tests and comparisons of the two paths.
pub const NO_FMA_VARIABLE: &str = "ROTPEND_NO_FMA";

/// The CPU's AVX2 and FMA (pulp's `V3`), unless [`NO_FMA_VARIABLE`] turns them off; detected
/// once (`V3::try_new` asks for each of its features anew, and a Jacobian, say, is entered at
/// every stage).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn fma() -> Option<pulp::x86::V3> {
    static V3: std::sync::OnceLock<Option<pulp::x86::V3>> = std::sync::OnceLock::new();
    *V3.get_or_init(|| if fma_turned_off() { None } else { pulp::x86::V3::try_new() })
}

/// Whether [`NO_FMA_VARIABLE`] is set to anything but empty or `0`.
fn fma_turned_off() -> bool {
    std::env::var_os(NO_FMA_VARIABLE).is_some_and(|v| !v.is_empty() && v != "0")
}

/// Whether this process adds products fused (`run`'s choice): what the solver, the formulas
/// and the ensemble's lanes all do.
pub fn fuses() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        fma().is_some()
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        true
    }
}

mod sealed {
    /// Only [`super::Fused`] and [`super::Unfused`] are roundings.
    pub trait Sealed {}
    impl Sealed for super::Fused {}
    impl Sealed for super::Unfused {}
}
