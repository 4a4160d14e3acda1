//! Mass matrix and equations of motion (docs/physics.md §2, §4).

use super::contact::Contact;
use super::error::ParamError;
use super::{ExtendedState, ModelParams, PoleDrive, State};
use crate::arith::{self, Arithmetic, ByValue, Constants, InRounding, Rounding, Scalar, Wrap};
use crate::ode::OdeSystem;
use crate::trig::sin_cos2_in;

/// Sines and cosines of both angles, computed once per evaluation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Trig {
    pub s1: f64,
    pub c1: f64,
    pub s2: f64,
    pub c2: f64,
}

impl Trig {
    /// For callers outside the solver: in this process's rounding, compiled for the CPU
    /// ([`arith::run`]).
    #[inline]
    pub(crate) fn of(theta1: f64, theta2: f64) -> Self {
        arith::run(TrigOf(theta1, theta2))
    }

    /// [`Trig::of`] in the rounding `R`, in the caller's instruction set: for the right-hand
    /// sides, which the solver compiles for its rounding.
    #[inline(always)]
    pub(crate) fn here<R: Rounding>(theta1: f64, theta2: f64) -> Self {
        let ((s1, c1), (s2, c2)) = sin_cos2_in::<R>(theta1, theta2);
        Self { s1, c1, s2, c2 }
    }

    /// `[sin θ1, cos θ1, sin θ2, cos θ2]` as numbers of the rounding `R`.
    #[inline(always)]
    pub(crate) fn values<R: Rounding>(&self) -> [R::F64; 4] {
        [R::F64::wrap(self.s1), R::F64::wrap(self.c1), R::F64::wrap(self.s2), R::F64::wrap(self.c2)]
    }
}

/// [`Trig::here`] as a computation of [`arith::run`].
struct TrigOf(f64, f64);

impl InRounding for TrigOf {
    type Output = Trig;
    #[inline(always)]
    fn run<R: Rounding>(self) -> Trig {
        Trig::here::<R>(self.0, self.1)
    }
}

/// [`Model::accelerations_with`] at `Ω²` as a computation of [`arith::run`].
struct AccelerationsAt<'a>(&'a Model, &'a State, f64);

impl InRounding for AccelerationsAt<'_> {
    type Output = [f64; 2];
    #[inline(always)]
    fn run<R: Rounding>(self) -> [f64; 2] {
        let AccelerationsAt(m, s, omega2) = self;
        m.accelerations_with::<R>(&Trig::here::<R>(s.theta1, s.theta2), s, omega2)
    }
}

/// A validated parameter set with its constants precomputed (docs/physics.md §2, §10). Build one with
/// [`ModelParams::validate`]; it is then guaranteed to have a positive definite mass matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    params: ModelParams,
    /// `I1 = m1 a1² + m2 l1² + J1`, kg·m².
    pub(crate) i1: f64,
    /// `I2 = m2 a2² + J2`, kg·m².
    pub(crate) i2: f64,
    /// `B = m2 l1 a2`, kg·m².
    pub(crate) b: f64,
    /// `G1 = (m1 a1 + m2 l1) g`, N·m.
    pub(crate) g1: f64,
    /// `G2 = m2 a2 g`, N·m.
    pub(crate) g2: f64,
    /// Axial inertias `A1`, `A2`, kg·m².
    pub(crate) a1: f64,
    pub(crate) a2: f64,
    /// `I1 − A1`, `I2 − A2` and `I1 I2`, kg·m² and kg²·m⁴: the right-hand side's constant
    /// subexpressions, once (the same doubles as computed in place).
    pub(crate) i1_minus_a1: f64,
    pub(crate) i2_minus_a2: f64,
    pub(crate) i1_i2: f64,
    /// Ω², rad²/s².
    pub(crate) omega2: f64,
    /// Damping matrix `D`, N·m·s/rad.
    pub(crate) d: [[f64; 2]; 2],
    /// Hub offset terms `r (m1 a1 + m2 l1)`, `r m2 a2` (kg·m²) and `(m1 + m2) r²` (kg·m²).
    pub(crate) r1: f64,
    pub(crate) r2: f64,
    pub(crate) rr: f64,
    /// Whether the hub offset is non-zero (its terms are skipped otherwise, so a rig without
    /// one computes exactly what the report's does).
    pub(crate) has_offset: bool,
    /// Whether either hinge has dry friction (docs/physics.md §11).
    pub(crate) has_dry_friction: bool,
    /// Whether `D` has a non-zero entry. Without one the right-hand side skips the viscous
    /// forces, which are then zeros for finite rates: adding them could change only the sign of
    /// a force that is exactly zero (`−0 + 0 = +0`). With the constants above, the lanes execute
    /// fewer instructions on an undamped rig (see docs/performance.md, Measurement notes).
    pub(crate) has_viscous: bool,
    /// Which hinges stick and which way the others slip: the mode the equations are in. Only a
    /// [`super::StickSlip`] integration changes it, at the events where it switches.
    pub(crate) contact: Contact,
}

impl ModelParams {
    /// Checks every field (naming the first one at fault) and precomputes the model constants.
    pub fn validate(&self) -> Result<Model, ParamError> {
        self.check()?;
        Ok(Model::from_valid(self.clone()))
    }
}

impl Model {
    pub(crate) fn from_valid(params: ModelParams) -> Self {
        let (l1, l2) = (params.link1, params.link2);
        let g = params.g;
        let r = params.hub_offset;
        let i1 = l1.m * l1.a * l1.a + l2.m * l1.l * l1.l + l1.j;
        let i2 = l2.m * l2.a * l2.a + l2.j;
        let d = params.damping.matrix();
        Self {
            r1: r * (l1.m * l1.a + l2.m * l1.l),
            r2: r * l2.m * l2.a,
            rr: (l1.m + l2.m) * r * r,
            has_offset: r != 0.0,
            has_dry_friction: params.dry_friction.hinge1 > 0.0 || params.dry_friction.hinge2 > 0.0,
            contact: Contact::default(),
            i1,
            i2,
            i1_minus_a1: i1 - l1.axial,
            i2_minus_a2: i2 - l2.axial,
            i1_i2: i1 * i2,
            b: l2.m * l1.l * l2.a,
            g1: (l1.m * l1.a + l2.m * l1.l) * g,
            g2: l2.m * l2.a * g,
            a1: l1.axial,
            a2: l2.axial,
            omega2: params.pole_rate * params.pole_rate,
            d,
            has_viscous: d.iter().flatten().any(|&x| x != 0.0),
            params,
        }
    }

    /// The parameters this model was built from.
    pub fn params(&self) -> &ModelParams {
        &self.params
    }

    /// The pole rate Ω of a constant drive, rad/s; with another drive, the rate at t = 0 for a
    /// free pole and `pole_rate` as given for a profile (use [`Model::prescribed_rate`]).
    pub fn pole_rate(&self) -> f64 {
        self.params.pole_rate
    }

    /// How the pole turns.
    pub fn drive(&self) -> &PoleDrive {
        &self.params.drive
    }

    /// Whether Ω is constant (the report's rig): only then are the Jacobi integral and the
    /// relative equilibria defined.
    pub fn has_constant_rate(&self) -> bool {
        matches!(self.params.drive, PoleDrive::Constant)
    }

    /// Whether the pole turns freely, with φ and Ω as state variables ([`super::WithPole`]).
    pub fn has_free_pole(&self) -> bool {
        matches!(self.params.drive, PoleDrive::Free { .. })
    }

    /// The same rig with the pole held at the constant rate `omega` (rad/s): the model whose
    /// relative equilibria an instant of a varying drive is compared with.
    pub fn frozen_at(&self, omega: f64) -> Model {
        Model::from_valid(ModelParams { pole_rate: omega, drive: PoleDrive::Constant, ..self.params.clone() })
    }

    /// The inertia of a free pole about its axis, kg·m² (0 for a prescribed pole, whose inertia
    /// is the drive's business).
    pub fn pole_inertia(&self) -> f64 {
        match self.params.drive {
            PoleDrive::Free { inertia, .. } => inertia,
            _ => 0.0,
        }
    }

    /// `(Ω(t), Ω̇(t))` of a prescribed drive, rad/s and rad/s²; a free pole's initial rate and 0.
    #[inline(always)]
    pub fn prescribed_rate(&self, t: f64) -> (f64, f64) {
        match &self.params.drive {
            PoleDrive::Profile(p) => p.rate(t),
            PoleDrive::Constant | PoleDrive::Free { .. } => (self.params.pole_rate, 0.0),
        }
    }

    /// Ω² at time `t` of a prescribed drive (exactly the precomputed Ω² when it is constant).
    #[inline(always)]
    fn prescribed_omega2(&self, t: f64) -> f64 {
        match &self.params.drive {
            PoleDrive::Profile(p) => {
                let w = p.rate(t).0;
                w * w
            }
            PoleDrive::Constant | PoleDrive::Free { .. } => self.omega2,
        }
    }

    /// The damping matrix `D`, N·m·s/rad.
    pub fn damping_matrix(&self) -> [[f64; 2]; 2] {
        self.d
    }

    /// The constants `(I1, I2, B, G1, G2)` of docs/physics.md §2 (kg·m², kg·m², kg·m², N·m, N·m).
    pub fn constants(&self) -> (f64, f64, f64, f64, f64) {
        (self.i1, self.i2, self.b, self.g1, self.g2)
    }

    /// The mass matrix `M(θ) = [[I1, B cos δ], [B cos δ, I2]]`, δ = θ1 − θ2, kg·m².
    pub fn mass_matrix(&self, theta1: f64, theta2: f64) -> [[f64; 2]; 2] {
        let m12 = self.b * (theta1 - theta2).cos();
        [[self.i1, m12], [m12, self.i2]]
    }

    /// Generalized friction forces `Q = −D θ̇`, N·m.
    #[inline(always)]
    pub fn friction_forces(&self, theta1_dot: f64, theta2_dot: f64) -> [f64; 2] {
        self.friction_forces_in::<arith::Fused>(theta1_dot, theta2_dot)
    }

    /// [`Model::friction_forces`] in the rounding `R`.
    #[inline(always)]
    pub(crate) fn friction_forces_in<R: Rounding>(&self, theta1_dot: f64, theta2_dot: f64) -> [f64; 2] {
        let [q1, q2] = self.friction_formula(R::F64::wrap(theta1_dot), R::F64::wrap(theta2_dot));
        [q1.unwrap(), q2.unwrap()]
    }

    /// `Q = −D θ̇` in any number type (see [`Model::accelerations`]).
    #[inline(always)]
    pub(crate) fn friction_formula<T: Scalar>(&self, theta1_dot: T, theta2_dot: T) -> [T; 2] {
        self.friction_formula_in(ByValue, theta1_dot, theta2_dot)
    }

    /// [`Model::friction_formula`] with the constants made by `k`.
    #[inline(always)]
    pub(crate) fn friction_formula_in<T: Arithmetic>(
        &self,
        k: impl Constants<T>,
        theta1_dot: T,
        theta2_dot: T,
    ) -> [T; 2] {
        // Written out rather than with `map`, which is not always inlined into SIMD code.
        let d = [[k.of(self.d[0][0]), k.of(self.d[0][1])], [k.of(self.d[1][0]), k.of(self.d[1][1])]];
        [-d[0][0].mul_add(theta1_dot, d[0][1] * theta2_dot), -d[1][0].mul_add(theta1_dot, d[1][1] * theta2_dot)]
    }

    /// Angular accelerations `[θ̈1, θ̈2]`, rad/s², from docs/physics.md §4:
    ///
    /// ```text
    /// I1 θ̈1 + B cos δ θ̈2 = −B sin δ θ̇2² − G1 s1 + Ω² [(I1 − A1) s1 c1 + B c1 s2] + Q1
    /// B cos δ θ̈1 + I2 θ̈2 =  B sin δ θ̇1² − G2 s2 + Ω² [(I2 − A2) s2 c2 + B s1 c2] + Q2
    /// ```
    ///
    /// solved by Cramer's rule (det M > 0 for every valid model).
    ///
    /// This is at the model's constant rate; [`Model::accelerations_at`] takes any Ω.
    #[inline(always)]
    pub fn accelerations(&self, s: &State) -> [f64; 2] {
        arith::run(AccelerationsAt(self, s, self.omega2))
    }

    /// `[θ̈1, θ̈2]` with the pole turning at `omega` (rad/s) at this instant: Ω̇ does not enter
    /// (docs/physics.md §10).
    #[inline(always)]
    pub fn accelerations_at(&self, s: &State, omega: f64) -> [f64; 2] {
        arith::run(AccelerationsAt(self, s, omega * omega))
    }

    /// `[θ̈1, θ̈2]` at Ω², with the hinges' dry friction in the model's contact mode when it has
    /// any (docs/physics.md §11).
    #[inline(always)]
    pub(crate) fn accelerations_with<R: Rounding>(&self, trig: &Trig, s: &State, omega2: f64) -> [f64; 2] {
        if self.has_dry_friction {
            return self.contact_solution::<R>(trig, s, omega2, self.contact).accelerations;
        }
        let w = R::F64::wrap;
        let [a1, a2] = self.acceleration_formula(trig.values::<R>(), w(s.theta1_dot), w(s.theta2_dot), w(omega2));
        [a1.unwrap(), a2.unwrap()]
    }

    /// docs/physics.md §4 (with §10's hub offset) solved for `[θ̈1, θ̈2]`, from
    /// `[sin θ1, cos θ1, sin θ2, cos θ2]`, the rates and Ω², in any number type: `f64` for the
    /// right-hand side, dual numbers for the exact Jacobian (`model/jacobian.rs`). One formula
    /// for both.
    #[inline(always)]
    pub(crate) fn acceleration_formula<T: Scalar>(
        &self,
        trig: [T; 4],
        theta1_dot: T,
        theta2_dot: T,
        omega2: T,
    ) -> [T; 2] {
        self.acceleration_formula_in(ByValue, trig, theta1_dot, theta2_dot, omega2)
    }

    /// [`Model::acceleration_formula`] with the constants made by `k` (the same arithmetic).
    #[inline(always)]
    pub(crate) fn acceleration_formula_in<T: Arithmetic>(
        &self,
        k: impl Constants<T>,
        trig: [T; 4],
        theta1_dot: T,
        theta2_dot: T,
        omega2: T,
    ) -> [T; 2] {
        let (i1, i2) = (k.of(self.i1), k.of(self.i2));
        let (m12, [r1, r2]) = self.force_formula_in(k, trig, theta1_dot, theta2_dot, omega2);
        let inv_det = k.of(1.0) / m12.neg_mul_add(m12, k.of(self.i1_i2));
        [m12.neg_mul_add(r2, i2 * r1) * inv_det, m12.neg_mul_add(r1, i1 * r2) * inv_det]
    }

    /// The two sides of docs/physics.md §4 before they are solved: the mass matrix's off-diagonal
    /// `B cos δ` and the generalized forces `[R1, R2]` (everything but `M θ̈`, viscous friction
    /// included), so that `M θ̈ = R`.
    #[inline(always)]
    pub(crate) fn force_formula<T: Scalar>(
        &self,
        trig: [T; 4],
        theta1_dot: T,
        theta2_dot: T,
        omega2: T,
    ) -> (T, [T; 2]) {
        self.force_formula_in(ByValue, trig, theta1_dot, theta2_dot, omega2)
    }

    /// [`Model::force_formula`] with the constants made by `k`.
    #[inline(always)]
    pub(crate) fn force_formula_in<T: Arithmetic>(
        &self,
        k: impl Constants<T>,
        [s1, c1, s2, c2]: [T; 4],
        theta1_dot: T,
        theta2_dot: T,
        omega2: T,
    ) -> (T, [T; 2]) {
        let (b, g1, g2) = (k.of(self.b), k.of(self.g1), k.of(self.g2));
        let (i1_minus_a1, i2_minus_a2) = (k.of(self.i1_minus_a1), k.of(self.i2_minus_a2));
        // Each product and the sum it joins added by `mul_add`, in the run's rounding, in the
        // scalar solver and on the lanes alike, so that their bits agree (`crate::arith`).
        let cos_d = c1.mul_add(c2, s1 * s2);
        let sin_d = c1.neg_mul_add(s2, s1 * c2);
        // Ω² [(I1 − A1) s1 c1 + B c1 s2] as c1 [Ω²(I1 − A1) s1 + Ω²B s2] (and its twin), and
        // B sin δ θ̇² as (B sin δ)(θ̇²), without the negated constant: two multiplications fewer
        // in the accelerations (28 of them), and fewer still where Ω² is constant and the
        // compiler takes its products out of the stage loop.
        let (k1, kb, k2) = (omega2 * i1_minus_a1, omega2 * b, omega2 * i2_minus_a2);
        let [mut spin1, mut spin2] = [k1.mul_add(s1, kb * s2), k2.mul_add(s2, kb * s1)];
        if self.has_offset {
            spin1 = omega2.mul_add(k.of(self.r1), spin1);
            spin2 = omega2.mul_add(k.of(self.r2), spin2);
        }
        let b_sin_d = b * sin_d;
        let mut r1 = b_sin_d.neg_mul_add(theta2_dot * theta2_dot, g1.neg_mul_add(s1, c1 * spin1));
        let mut r2 = b_sin_d.mul_add(theta1_dot * theta1_dot, g2.neg_mul_add(s2, c2 * spin2));
        if self.has_viscous {
            let [q1, q2] = self.friction_formula_in(k, theta1_dot, theta2_dot);
            (r1, r2) = (r1 + q1, r2 + q2);
        }
        (b * cos_d, [r1, r2])
    }

    /// `dIzz/dt = 2 [(I1 − A1) s1 c1 θ̇1 + B (c1 s2 θ̇1 + s1 c2 θ̇2) + (I2 − A2) s2 c2 θ̇2
    /// + r (G1/g) c1 θ̇1 + r (G2/g) c2 θ̇2]`, kg·m²/s.
    #[inline(always)]
    pub fn izz_rate(&self, s: &State) -> f64 {
        self.izz_rate_with(&Trig::of(s.theta1, s.theta2), s)
    }

    #[inline(always)]
    pub(crate) fn izz_rate_with(&self, trig: &Trig, s: &State) -> f64 {
        let Trig { s1, c1, s2, c2 } = *trig;
        self.izz_rate_formula([s1, c1, s2, c2], s.theta1_dot, s.theta2_dot)
    }

    /// `dIzz/dt` in any number type.
    #[inline(always)]
    pub(crate) fn izz_rate_formula<T: Scalar>(&self, [s1, c1, s2, c2]: [T; 4], theta1_dot: T, theta2_dot: T) -> T {
        let k = T::constant;
        let (i1_minus_a1, i2_minus_a2, b) = (k(self.i1_minus_a1), k(self.i2_minus_a2), k(self.b));
        let mut sum = i1_minus_a1 * s1 * c1 * theta1_dot
            + b * (c1 * s2 * theta1_dot + s1 * c2 * theta2_dot)
            + i2_minus_a2 * s2 * c2 * theta2_dot;
        if self.has_offset {
            sum = sum + k(self.r1) * c1 * theta1_dot + k(self.r2) * c2 * theta2_dot;
        }
        k(2.0) * sum
    }

    /// `Izz(q; r) = I1 s1² + 2 B s1 s2 + I2 s2² + A1 c1² + A2 c2² + 2 r (G1 s1 + G2 s2)/g
    /// + (m1 + m2) r²` in any number type.
    #[inline(always)]
    pub(crate) fn izz_formula<T: Scalar>(&self, [s1, c1, s2, c2]: [T; 4]) -> T {
        let k = T::constant;
        let mut izz = k(self.i1) * s1 * s1
            + k(2.0) * k(self.b) * s1 * s2
            + k(self.i2) * s2 * s2
            + k(self.a1) * c1 * c1
            + k(self.a2) * c2 * c2;
        if self.has_offset {
            izz = izz + k(2.0) * (k(self.r1) * s1 + k(self.r2) * s2) + k(self.rr);
        }
        izz
    }

    /// The motor torque that holds Ω constant, `τ = Ω dIzz/dt`, N·m (docs/physics.md §6), at the
    /// model's constant rate.
    pub fn motor_torque(&self, s: &State) -> f64 {
        self.params.pole_rate * self.izz_rate(s)
    }

    /// The motor's power `P_motor = τ Ω`, W, at the model's constant rate.
    pub fn motor_power(&self, s: &State) -> f64 {
        self.omega2 * self.izz_rate(s)
    }

    /// The torque a prescribed drive needs to impose `(Ω, Ω̇)`, `τ = Izz Ω̇ + Ω dIzz/dt`, N·m
    /// (docs/physics.md §10).
    pub fn prescribed_torque(&self, s: &State, omega: f64, omega_dot: f64) -> f64 {
        let trig = Trig::of(s.theta1, s.theta2);
        let Trig { s1, c1, s2, c2 } = trig;
        self.izz_formula([s1, c1, s2, c2]) * omega_dot + omega * self.izz_rate_with(&trig, s)
    }

    /// The torque on the pole at time `t`, N·m: the motor's law on a free pole turning at
    /// `omega`, the torque the drive needs otherwise.
    pub fn drive_torque(&self, t: f64, s: &State, omega: f64) -> f64 {
        match &self.params.drive {
            PoleDrive::Constant => self.motor_torque(s),
            PoleDrive::Profile(p) => {
                let (rate, rate_dot) = p.rate(t);
                self.prescribed_torque(s, rate, rate_dot)
            }
            PoleDrive::Free { torque, .. } => torque.torque(omega),
        }
    }

    /// The pole's angular acceleration Ω̇, rad/s², at time `t` with the pole turning at `omega`:
    /// the profile's for a prescribed drive, `(τ − Ω dIzz/dt)/(Ip + Izz)` for a free pole.
    pub fn pole_acceleration(&self, t: f64, s: &State, omega: f64) -> f64 {
        match &self.params.drive {
            PoleDrive::Constant => 0.0,
            PoleDrive::Profile(p) => p.rate(t).1,
            PoleDrive::Free { inertia, torque } => {
                let Trig { s1, c1, s2, c2 } = Trig::of(s.theta1, s.theta2);
                let trig = [s1, c1, s2, c2];
                (torque.torque(omega) - omega * self.izz_rate_formula(trig, s.theta1_dot, s.theta2_dot))
                    / (inertia + self.izz_formula(trig))
            }
        }
    }

    /// `tr(M⁻¹D)`, 1/s: the rate at which friction contracts phase-space volume, so the time
    /// average of `−tr(M⁻¹D)` along an orbit is the sum of its Lyapunov exponents (0 without
    /// friction).
    pub fn damping_rate(&self, theta1: f64, theta2: f64) -> f64 {
        let [[m11, m12], [m21, m22]] = self.mass_matrix(theta1, theta2);
        let d = &self.d;
        (m22 * d[0][0] - m12 * d[1][0] - m21 * d[0][1] + m11 * d[1][1]) / (m11 * m22 - m12 * m21)
    }

    /// The power dissipated by friction, `θ̇ᵀ D θ̇`, W (≥ 0).
    pub fn dissipated_power(&self, s: &State) -> f64 {
        self.dissipated_power_in::<arith::Fused>(s)
    }

    /// [`Model::dissipated_power`] in the rounding `R`.
    #[inline(always)]
    pub(crate) fn dissipated_power_in<R: Rounding>(&self, s: &State) -> f64 {
        let [q1, q2] = self.friction_forces_in::<R>(s.theta1_dot, s.theta2_dot);
        let viscous = -(q1 * s.theta1_dot + q2 * s.theta2_dot);
        if self.has_dry_friction { viscous + self.dry_friction_power(s, self.contact) } else { viscous }
    }
}

/// The model as a first-order system in `[θ1, θ2, θ̇1, θ̇2]`, with Ω(t) of a prescribed drive
/// (autonomous when it is constant). A free pole's rate is a state variable: integrate
/// [`super::WithPole`] for it; as a four-state system the model holds Ω at its initial value.
impl OdeSystem<4> for Model {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        self.rhs_in::<arith::Fused>(t, y)
    }

    #[inline(always)]
    fn rhs_in<R: Rounding>(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        let s = State::from_array(y);
        let trig = Trig::here::<R>(s.theta1, s.theta2);
        let [a1, a2] = self.accelerations_with::<R>(&trig, &s, self.prescribed_omega2(t));
        [y[2], y[3], a1, a2]
    }
}

/// The model with the motor and dissipated work integrated alongside the state
/// (`[θ1, θ2, θ̇1, θ̇2, W_motor, W_diss]`), for a prescribed drive (constant or Ω(t)).
#[derive(Debug, Clone, PartialEq)]
pub struct WithWork(pub Model);

impl OdeSystem<6> for WithWork {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; 6]) -> [f64; 6] {
        self.rhs_in::<arith::Fused>(t, y)
    }

    #[inline(always)]
    fn rhs_in<R: Rounding>(&self, t: f64, y: &[f64; 6]) -> [f64; 6] {
        let x = ExtendedState::from_array(y);
        let s = &x.state;
        let m = &self.0;
        let trig = Trig::here::<R>(s.theta1, s.theta2);
        let (a, motor_power) = match &m.params.drive {
            PoleDrive::Profile(p) => {
                let (omega, omega_dot) = p.rate(t);
                let Trig { s1, c1, s2, c2 } = trig;
                let izz = m.izz_formula([s1, c1, s2, c2]);
                let torque = izz * omega_dot + omega * m.izz_rate_with(&trig, s);
                (m.accelerations_with::<R>(&trig, s, omega * omega), torque * omega)
            }
            PoleDrive::Constant | PoleDrive::Free { .. } => {
                (m.accelerations_with::<R>(&trig, s, m.omega2), m.omega2 * m.izz_rate_with(&trig, s))
            }
        };
        [s.theta1_dot, s.theta2_dot, a[0], a[1], motor_power, m.dissipated_power_in::<R>(s)]
    }
}
