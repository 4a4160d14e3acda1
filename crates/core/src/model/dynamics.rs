//! Mass matrix and equations of motion (PHYSICS §2, §4).

use super::{ExtendedState, ModelParams, State};
use crate::ode::OdeSystem;
use crate::trig::sin_cos2;

/// The arithmetic the equations of motion need: `f64`, and the dual numbers of the exact
/// Jacobian.
pub(crate) trait Scalar:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
{
    /// A constant (a parameter of the model).
    fn constant(x: f64) -> Self;
}

impl Scalar for f64 {
    #[inline(always)]
    fn constant(x: f64) -> Self {
        x
    }
}

/// Sines and cosines of both angles, computed once per evaluation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Trig {
    pub s1: f64,
    pub c1: f64,
    pub s2: f64,
    pub c2: f64,
}

impl Trig {
    #[inline(always)]
    pub(crate) fn of(theta1: f64, theta2: f64) -> Self {
        let ((s1, c1), (s2, c2)) = sin_cos2(theta1, theta2);
        Self { s1, c1, s2, c2 }
    }
}

/// A validated parameter set with its constants precomputed (PHYSICS §2). Build one with
/// [`ModelParams::validate`]; it is then guaranteed to have a positive definite mass matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    /// Ω², rad²/s².
    pub(crate) omega2: f64,
    /// Damping matrix `D`, N·m·s/rad.
    pub(crate) d: [[f64; 2]; 2],
}

impl Model {
    pub(crate) fn from_valid(params: ModelParams) -> Self {
        let (l1, l2) = (params.link1, params.link2);
        let g = params.g;
        Self {
            params,
            i1: l1.m * l1.a * l1.a + l2.m * l1.l * l1.l + l1.j,
            i2: l2.m * l2.a * l2.a + l2.j,
            b: l2.m * l1.l * l2.a,
            g1: (l1.m * l1.a + l2.m * l1.l) * g,
            g2: l2.m * l2.a * g,
            a1: l1.axial,
            a2: l2.axial,
            omega2: params.pole_rate * params.pole_rate,
            d: params.damping.matrix(),
        }
    }

    /// The parameters this model was built from.
    pub fn params(&self) -> &ModelParams {
        &self.params
    }

    /// The pole rate Ω, rad/s.
    pub fn pole_rate(&self) -> f64 {
        self.params.pole_rate
    }

    /// The damping matrix `D`, N·m·s/rad.
    pub fn damping_matrix(&self) -> [[f64; 2]; 2] {
        self.d
    }

    /// The constants `(I1, I2, B, G1, G2)` of PHYSICS §2 (kg·m², kg·m², kg·m², N·m, N·m).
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
        self.friction_formula(theta1_dot, theta2_dot)
    }

    /// `Q = −D θ̇` in any number type (see [`Model::accelerations`]).
    #[inline(always)]
    pub(crate) fn friction_formula<T: Scalar>(&self, theta1_dot: T, theta2_dot: T) -> [T; 2] {
        let d = self.d.map(|row| row.map(T::constant));
        [-(d[0][0] * theta1_dot + d[0][1] * theta2_dot), -(d[1][0] * theta1_dot + d[1][1] * theta2_dot)]
    }

    /// Angular accelerations `[θ̈1, θ̈2]`, rad/s², from PHYSICS §4:
    ///
    /// ```text
    /// I1 θ̈1 + B cos δ θ̈2 = −B sin δ θ̇2² − G1 s1 + Ω² [(I1 − A1) s1 c1 + B c1 s2] + Q1
    /// B cos δ θ̈1 + I2 θ̈2 =  B sin δ θ̇1² − G2 s2 + Ω² [(I2 − A2) s2 c2 + B s1 c2] + Q2
    /// ```
    ///
    /// solved by Cramer's rule (det M > 0 for every valid model).
    #[inline(always)]
    pub fn accelerations(&self, s: &State) -> [f64; 2] {
        self.accelerations_with(&Trig::of(s.theta1, s.theta2), s)
    }

    #[inline(always)]
    pub(crate) fn accelerations_with(&self, trig: &Trig, s: &State) -> [f64; 2] {
        let Trig { s1, c1, s2, c2 } = *trig;
        self.acceleration_formula([s1, c1, s2, c2], s.theta1_dot, s.theta2_dot)
    }

    /// PHYSICS §4 solved for `[θ̈1, θ̈2]`, from `[sin θ1, cos θ1, sin θ2, cos θ2]` and the rates,
    /// in any number type: `f64` for the right-hand side, dual numbers for the exact Jacobian
    /// (`model/jacobian.rs`). One formula for both.
    #[inline(always)]
    pub(crate) fn acceleration_formula<T: Scalar>(
        &self,
        [s1, c1, s2, c2]: [T; 4],
        theta1_dot: T,
        theta2_dot: T,
    ) -> [T; 2] {
        let k = T::constant;
        let (i1, i2, b, g1, g2) = (k(self.i1), k(self.i2), k(self.b), k(self.g1), k(self.g2));
        let (a1, a2, omega2) = (k(self.a1), k(self.a2), k(self.omega2));
        let cos_d = c1 * c2 + s1 * s2;
        let sin_d = s1 * c2 - c1 * s2;
        let [q1, q2] = self.friction_formula(theta1_dot, theta2_dot);
        let r1 = -b * sin_d * theta2_dot * theta2_dot - g1 * s1 + omega2 * ((i1 - a1) * s1 * c1 + b * c1 * s2) + q1;
        let r2 = b * sin_d * theta1_dot * theta1_dot - g2 * s2 + omega2 * ((i2 - a2) * s2 * c2 + b * s1 * c2) + q2;
        let m12 = b * cos_d;
        let inv_det = k(1.0) / (i1 * i2 - m12 * m12);
        [(i2 * r1 - m12 * r2) * inv_det, (i1 * r2 - m12 * r1) * inv_det]
    }

    /// `dIzz/dt = 2 [(I1 − A1) s1 c1 θ̇1 + B (c1 s2 θ̇1 + s1 c2 θ̇2) + (I2 − A2) s2 c2 θ̇2]`, kg·m²/s.
    #[inline(always)]
    pub(crate) fn izz_rate(&self, s: &State) -> f64 {
        self.izz_rate_with(&Trig::of(s.theta1, s.theta2), s)
    }

    #[inline(always)]
    pub(crate) fn izz_rate_with(&self, trig: &Trig, s: &State) -> f64 {
        let Trig { s1, c1, s2, c2 } = *trig;
        2.0 * ((self.i1 - self.a1) * s1 * c1 * s.theta1_dot
            + self.b * (c1 * s2 * s.theta1_dot + s1 * c2 * s.theta2_dot)
            + (self.i2 - self.a2) * s2 * c2 * s.theta2_dot)
    }

    /// The motor torque that holds Ω constant, `τ = Ω dIzz/dt`, N·m (PHYSICS §6).
    pub fn motor_torque(&self, s: &State) -> f64 {
        self.params.pole_rate * self.izz_rate(s)
    }

    /// The motor's power `P_motor = τ Ω`, W.
    pub fn motor_power(&self, s: &State) -> f64 {
        self.omega2 * self.izz_rate(s)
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
        let [q1, q2] = self.friction_forces(s.theta1_dot, s.theta2_dot);
        -(q1 * s.theta1_dot + q2 * s.theta2_dot)
    }
}

/// The model as a first-order system in `[θ1, θ2, θ̇1, θ̇2]`; autonomous, `t` unused.
impl OdeSystem<4> for Model {
    #[inline(always)]
    fn rhs(&self, _t: f64, y: &[f64; 4]) -> [f64; 4] {
        let s = State::from_array(y);
        let [a1, a2] = self.accelerations(&s);
        [y[2], y[3], a1, a2]
    }
}

/// The model with the motor and dissipated work integrated alongside the state
/// (`[θ1, θ2, θ̇1, θ̇2, W_motor, W_diss]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WithWork(pub Model);

impl OdeSystem<6> for WithWork {
    #[inline(always)]
    fn rhs(&self, _t: f64, y: &[f64; 6]) -> [f64; 6] {
        let x = ExtendedState::from_array(y);
        let s = &x.state;
        let trig = Trig::of(s.theta1, s.theta2);
        let [a1, a2] = self.0.accelerations_with(&trig, s);
        let motor_power = self.0.omega2 * self.0.izz_rate_with(&trig, s);
        [s.theta1_dot, s.theta2_dot, a1, a2, motor_power, self.0.dissipated_power(s)]
    }
}
