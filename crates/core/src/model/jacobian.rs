//! The exact Jacobian of the pendulum's right-hand side, for the variational equations:
//! forward-mode dual numbers (four directions, five with a free pole's rate) carried through the
//! same acceleration formula as the right-hand side ([`Model::accelerations`]), so it is exact to
//! rounding.

use std::ops::{Add, Div, Mul, Neg, Sub};

use std::marker::PhantomData;

use super::dynamics::Trig;
use super::{Model, PoleDrive, State, WithPole};
use crate::arith::{self, Arithmetic, InRounding, Rounding, Scalar};
use crate::ode::Jacobian;

/// `v + Σ d[k] ε_k` with `ε_j ε_k = 0`: a value and its derivatives along `K` state directions
/// (θ1, θ2, θ̇1, θ̇2, and Ω for a free pole); the value's multiply–adds in the rounding `R`, so
/// that it stays the right-hand side's bits.
#[derive(Debug, Clone, Copy)]
struct Dual<R, const K: usize> {
    v: f64,
    d: [f64; K],
    rounding: PhantomData<R>,
}

impl<R, const K: usize> Dual<R, K> {
    #[inline(always)]
    fn new(v: f64, d: [f64; K]) -> Self {
        Self { v, d, rounding: PhantomData }
    }

    /// A value whose derivative along direction `k` is `slope` (and 0 along the others).
    fn along(v: f64, k: usize, slope: f64) -> Self {
        let mut d = [0.0; K];
        d[k] = slope;
        Self::new(v, d)
    }

    /// The state variable of direction `k`.
    fn var(v: f64, k: usize) -> Self {
        Self::along(v, k, 1.0)
    }
}

impl<R: Rounding, const K: usize> Scalar for Dual<R, K> {
    #[inline(always)]
    fn constant(x: f64) -> Self {
        Self::new(x, [0.0; K])
    }
}

impl<R: Rounding, const K: usize> Add for Dual<R, K> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.v + o.v, std::array::from_fn(|k| self.d[k] + o.d[k]))
    }
}

impl<R: Rounding, const K: usize> Sub for Dual<R, K> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.v - o.v, std::array::from_fn(|k| self.d[k] - o.d[k]))
    }
}

impl<R: Rounding, const K: usize> Mul for Dual<R, K> {
    type Output = Self;
    /// The product rule: `(u v)' = u' v + u v'`.
    #[allow(clippy::suspicious_arithmetic_impl)]
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self::new(self.v * o.v, std::array::from_fn(|k| self.d[k] * o.v + self.v * o.d[k]))
    }
}

impl<R: Rounding, const K: usize> Div for Dual<R, K> {
    type Output = Self;
    /// The quotient rule: `(u / v)' = (u' − (u / v) v') / v`.
    #[allow(clippy::suspicious_arithmetic_impl)]
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let q = self.v * inv;
        Self::new(q, std::array::from_fn(|k| (self.d[k] - q * o.d[k]) * inv))
    }
}

impl<R: Rounding, const K: usize> Neg for Dual<R, K> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self::new(-self.v, self.d.map(|x| -x))
    }
}

impl<R: Rounding, const K: usize> Arithmetic for Dual<R, K> {
    /// The value in the rounding `R`, as the right-hand side's (so that it stays its bits); the
    /// derivatives by the product rule, `(u a + b)' = u' a + u a' + b'`.
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        Self::new(R::mul_add(self.v, a.v, b.v), std::array::from_fn(|k| self.d[k] * a.v + self.v * a.d[k] + b.d[k]))
    }
}

/// `[sin θ1, cos θ1, sin θ2, cos θ2]` as duals: d sin θ = cos θ dθ, d cos θ = −sin θ dθ, along
/// θ1 (direction 0) and θ2 (direction 1). The values are the right-hand side's own ([`Trig`],
/// the inline kernel), so the Jacobian's accelerations are its bits.
#[inline(always)]
fn dual_trig<R: Rounding, const K: usize>(s: &State) -> [Dual<R, K>; 4] {
    let Trig { s1, c1, s2, c2 } = Trig::here::<R>(s.theta1, s.theta2);
    [Dual::along(s1, 0, c1), Dual::along(c1, 0, -s1), Dual::along(s2, 1, c2), Dual::along(c2, 1, -s2)]
}

impl Model {
    /// `[θ̈1, θ̈2]` and their exact partial derivatives `∂θ̈ᵢ/∂(θ1, θ2, θ̇1, θ̇2)`, at the model's
    /// constant rate.
    pub fn acceleration_jacobian(&self, s: &State) -> ([f64; 2], [[f64; 4]; 2]) {
        arith::run(AccelerationJacobian(self, s))
    }

    #[inline(always)]
    fn acceleration_jacobian_at<R: Rounding>(&self, s: &State, omega2: f64) -> ([f64; 2], [[f64; 4]; 2]) {
        let trig = dual_trig::<R, 4>(s);
        let [a1, a2] = self.acceleration_formula(
            trig,
            Dual::var(s.theta1_dot, 2),
            Dual::var(s.theta2_dot, 3),
            Dual::constant(omega2),
        );
        ([a1.v, a2.v], [a1.d, a2.d])
    }
}

impl Jacobian<4> for Model {
    /// `∂f/∂y` for `y = [θ1, θ2, θ̇1, θ̇2]`, exact (forward-mode dual numbers), with Ω(t) of a
    /// prescribed drive.
    fn jacobian(&self, t: f64, y: &[f64; 4]) -> [[f64; 4]; 4] {
        arith::run(Here(self, t, y))
    }

    #[inline(always)]
    fn jacobian_in<R: Rounding>(&self, t: f64, y: &[f64; 4]) -> [[f64; 4]; 4] {
        self.jacobian_here::<R>(t, y)
    }
}

/// A Jacobian as a computation of [`arith::run`].
struct Here<'a, S, const N: usize>(&'a S, f64, &'a [f64; N]);

impl InRounding for Here<'_, Model, 4> {
    type Output = [[f64; 4]; 4];
    #[inline(always)]
    fn run<R: Rounding>(self) -> Self::Output {
        self.0.jacobian_here::<R>(self.1, self.2)
    }
}

impl InRounding for Here<'_, WithPole, 6> {
    type Output = [[f64; 6]; 6];
    #[inline(always)]
    fn run<R: Rounding>(self) -> Self::Output {
        self.0.jacobian_here::<R>(self.1, self.2)
    }
}

/// [`Model::acceleration_jacobian`] as a computation of [`arith::run`].
struct AccelerationJacobian<'a>(&'a Model, &'a State);

impl InRounding for AccelerationJacobian<'_> {
    type Output = ([f64; 2], [[f64; 4]; 2]);
    #[inline(always)]
    fn run<R: Rounding>(self) -> Self::Output {
        self.0.acceleration_jacobian_at::<R>(self.1, self.0.omega2)
    }
}

impl Model {
    /// [`Jacobian::jacobian`] in the rounding `R`, in the caller's instruction set.
    #[inline(always)]
    fn jacobian_here<R: Rounding>(&self, t: f64, y: &[f64; 4]) -> [[f64; 4]; 4] {
        let (omega, _) = self.prescribed_rate(t);
        let omega2 = if self.has_constant_rate() { self.omega2 } else { omega * omega };
        let (_, [row1, row2]) = self.acceleration_jacobian_at::<R>(&State::from_array(y), omega2);
        [[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], row1, row2]
    }
}

impl Jacobian<6> for WithPole {
    /// `∂f/∂y` for `y = [θ1, θ2, θ̇1, θ̇2, φ, Ω]`, exact; nothing depends on φ, and with a
    /// prescribed drive nothing depends on Ω either (Ω(t) is imposed).
    fn jacobian(&self, t: f64, y: &[f64; 6]) -> [[f64; 6]; 6] {
        arith::run(Here(self, t, y))
    }

    #[inline(always)]
    fn jacobian_in<R: Rounding>(&self, t: f64, y: &[f64; 6]) -> [[f64; 6]; 6] {
        self.jacobian_here::<R>(t, y)
    }
}

impl WithPole {
    /// [`Jacobian::jacobian`] in the rounding `R`, in the caller's instruction set.
    #[inline(always)]
    fn jacobian_here<R: Rounding>(&self, t: f64, y: &[f64; 6]) -> [[f64; 6]; 6] {
        let m = &self.0;
        let s = State::from_array(&[y[0], y[1], y[2], y[3]]);
        let trig = dual_trig::<R, 5>(&s);
        let (w1, w2) = (Dual::var(s.theta1_dot, 2), Dual::var(s.theta2_dot, 3));
        let (accelerations, pole) = match &m.params().drive {
            PoleDrive::Free { inertia, torque } => {
                let omega = Dual::var(y[5], 4);
                let a = m.acceleration_formula(trig, w1, w2, omega * omega);
                let izz_rate = m.izz_rate_formula(trig, w1, w2);
                let izz = m.izz_formula(trig);
                (a, (torque.formula(omega) - omega * izz_rate) / (Dual::constant(*inertia) + izz))
            }
            PoleDrive::Constant | PoleDrive::Profile(_) => {
                let (omega, _) = m.prescribed_rate(t);
                (m.acceleration_formula(trig, w1, w2, Dual::constant(omega * omega)), Dual::constant(0.0))
            }
        };
        // Columns: θ1, θ2, θ̇1, θ̇2 (directions 0–3), φ (none), Ω (direction 4).
        let row = |x: Dual<R, 5>| [x.d[0], x.d[1], x.d[2], x.d[3], 0.0, x.d[4]];
        let phi_row = if m.has_free_pole() { [0.0, 0.0, 0.0, 0.0, 0.0, 1.0] } else { [0.0; 6] };
        [
            [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
            row(accelerations[0]),
            row(accelerations[1]),
            phi_row,
            row(pole),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::equilibria::find_all;
    use crate::analysis::linear_stability::Linearization;
    use crate::model::{Damping, Link, ModelParams};

    /// Central differences with step 1e-6 are accurate to about 1e-9 here (rounding ~1e-10,
    /// truncation ~1e-12 × third derivatives); the exact Jacobian must agree to this.
    const FD_AGREEMENT: f64 = 1e-7;
    /// The Jacobian at an equilibrium against the linearization (both exact): rounding only.
    const LINEARIZATION_AGREEMENT: f64 = 1e-9;

    fn fd_jacobian(m: &Model, y: &[f64; 4]) -> [[f64; 4]; 2] {
        let mut out = [[0.0; 4]; 2];
        for k in 0..4 {
            let h = 1e-6 * y[k].abs().max(1.0);
            let (mut p, mut q) = (*y, *y);
            p[k] += h;
            q[k] -= h;
            let (ap, aq) = (m.accelerations(&State::from_array(&p)), m.accelerations(&State::from_array(&q)));
            for i in 0..2 {
                out[i][k] = (ap[i] - aq[i]) / (p[k] - q[k]);
            }
        }
        out
    }

    fn models() -> Vec<Model> {
        let rod = |m: f64, l: f64, axial: f64| Link { axial, ..Link::uniform_rod(m, l) };
        [
            ModelParams::default(),
            ModelParams {
                pole_rate: std::f64::consts::PI,
                damping: Damping::Absolute { c1: 2.0, c2: 1.0, c12: 0.5 },
                ..ModelParams::default()
            },
            ModelParams {
                pole_rate: 7.3,
                link1: rod(0.7, 1.3, 0.01),
                link2: rod(1.9, 0.6, 0.003),
                damping: Damping::Matrix([[1.0, 0.3], [0.3, 0.5]]),
                ..ModelParams::default()
            },
        ]
        .iter()
        .map(|p| p.validate().unwrap_or_else(|e| panic!("{e}")))
        .collect()
    }

    #[test]
    fn the_exact_jacobian_matches_central_differences() {
        for m in models() {
            for k in 0..40 {
                let x = k as f64;
                let y =
                    [(1.7 * x).sin() * 3.0, (2.3 * x + 1.0).cos() * 3.0, (0.9 * x).cos() * 4.0, (1.3 * x).sin() * 5.0];
                let (acc, exact) = m.acceleration_jacobian(&State::from_array(&y));
                let rhs = m.accelerations(&State::from_array(&y));
                // The same sines and cosines through the same formula: the same bits.
                assert_eq!(acc.map(f64::to_bits), rhs.map(f64::to_bits), "accelerations at {y:?}");
                let fd = fd_jacobian(&m, &y);
                for i in 0..2 {
                    for j in 0..4 {
                        let scale = exact[i][j].abs().max(1.0);
                        assert!(
                            (exact[i][j] - fd[i][j]).abs() < FD_AGREEMENT * scale,
                            "∂θ̈{}/∂y{j} at {y:?}: {} vs {}",
                            i + 1,
                            exact[i][j],
                            fd[i][j]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn at_an_equilibrium_the_jacobian_is_the_linearization() {
        // ∂θ̈/∂θ = −M⁻¹K and ∂θ̈/∂θ̇ = −M⁻¹D there, from the closed-form Hessian of U.
        for m in models() {
            for eq in find_all(&m) {
                let lin = Linearization::at(&m, eq.theta1, eq.theta2);
                let [[m11, m12], [_, m22]] = lin.mass;
                let det = m11 * m22 - m12 * m12;
                let inv = [[m22 / det, -m12 / det], [-m12 / det, m11 / det]];
                let minus_inv_times =
                    |a: [[f64; 2]; 2], i: usize, j: usize| -(inv[i][0] * a[0][j] + inv[i][1] * a[1][j]);
                let (_, jac) =
                    m.acceleration_jacobian(&State { theta1: eq.theta1, theta2: eq.theta2, ..State::default() });
                for i in 0..2 {
                    for j in 0..2 {
                        let (k_part, d_part) =
                            (minus_inv_times(lin.stiffness, i, j), minus_inv_times(lin.damping, i, j));
                        assert!(
                            (jac[i][j] - k_part).abs() < LINEARIZATION_AGREEMENT * k_part.abs().max(1.0),
                            "{eq:?} K {i}{j}"
                        );
                        assert!(
                            (jac[i][2 + j] - d_part).abs() < LINEARIZATION_AGREEMENT * d_part.abs().max(1.0),
                            "{eq:?} D {i}{j}"
                        );
                    }
                }
            }
        }
    }
}
