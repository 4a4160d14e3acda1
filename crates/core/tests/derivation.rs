//! Independent derivation: the closed-form accelerations of docs/physics.md §4 and §10 against the
//! Euler–Lagrange equations of a Lagrangian built here from full 3-D rigid-body kinematics in the
//! inertial frame, with the pole angle φ as a third coordinate, differentiated exactly with
//! hyper-dual numbers.
//!
//! Nothing here calls the model's formulas: positions are rotation matrices applied to the links'
//! body points, velocities their time derivatives by the chain rule, angular velocities read off
//! `Rᵀ Ṙ`, and the equations of motion come from the full 3×3 mass matrix `∂²L/∂q̇²`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{Rng, random_harmonic, random_offset_params, random_state, torque_law};
use rotpend_core::model::{
    Link, ModelParams, PoleDrive, RampShape, RateProfile, State, WithPole, WithPoleAndWork, WithWork,
};
use rotpend_core::ode::OdeSystem;
use std::ops::{Add, Mul, Neg, Sub};

/// Agreement required between the two derivations, relative to max(|θ̈|, 1 rad/s²) (or to
/// max(|τ|, 1 N·m) for torques): both are exact, so only rounding in sums of terms of order
/// 10²–10³ separates them (observed below 1e-12).
const DERIVATION_AGREEMENT: f64 = 1e-9;
/// Agreement of values that are single sums (energies, Izz, the mass matrix), relative.
const VALUE_AGREEMENT: f64 = 1e-12;
/// Random cases per test.
const CASES: usize = 300;

/// A hyper-dual number `a + b ε1 + c ε2 + d ε1ε2` with ε1² = ε2² = 0: evaluating `f` at
/// `x + e_i ε1 + e_j ε2` gives `∂f/∂x_i` in `b` and `∂²f/∂x_i∂x_j` in `d`, exactly.
#[derive(Clone, Copy, Debug)]
struct HyperDual {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
}

impl HyperDual {
    fn constant(a: f64) -> Self {
        Self { a, b: 0.0, c: 0.0, d: 0.0 }
    }
    fn sin(self) -> Self {
        let (s, c) = self.a.sin_cos();
        Self { a: s, b: c * self.b, c: c * self.c, d: c * self.d - s * self.b * self.c }
    }
    fn cos(self) -> Self {
        let (s, c) = self.a.sin_cos();
        Self { a: c, b: -s * self.b, c: -s * self.c, d: -s * self.d - c * self.b * self.c }
    }
}

impl Add for HyperDual {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self { a: self.a + o.a, b: self.b + o.b, c: self.c + o.c, d: self.d + o.d }
    }
}
impl Sub for HyperDual {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}
impl Neg for HyperDual {
    type Output = Self;
    fn neg(self) -> Self {
        Self { a: -self.a, b: -self.b, c: -self.c, d: -self.d }
    }
}
impl Mul for HyperDual {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self {
            a: self.a * o.a,
            b: self.a * o.b + self.b * o.a,
            c: self.a * o.c + self.c * o.a,
            d: self.a * o.d + self.b * o.c + self.c * o.b + self.d * o.a,
        }
    }
}
impl Mul<HyperDual> for f64 {
    type Output = HyperDual;
    fn mul(self, o: HyperDual) -> HyperDual {
        HyperDual::constant(self) * o
    }
}

type V3 = [HyperDual; 3];
type M3 = [[HyperDual; 3]; 3];

fn dot(u: &V3, v: &V3) -> HyperDual {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}
fn add(u: V3, v: V3) -> V3 {
    [u[0] + v[0], u[1] + v[1], u[2] + v[2]]
}
fn scale(k: HyperDual, u: V3) -> V3 {
    [k * u[0], k * u[1], k * u[2]]
}
fn apply(m: &M3, u: &V3) -> V3 {
    [dot(&m[0], u), dot(&m[1], u), dot(&m[2], u)]
}
fn product(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j]))
}
fn transpose(a: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
}
fn sum(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] + b[i][j]))
}
fn times(k: HyperDual, a: &M3) -> M3 {
    a.map(|row| row.map(|x| k * x))
}

/// `Rz(φ)` (the pole turning about the vertical) and its derivative `dRz/dφ`.
fn rot_z(phi: HyperDual) -> (M3, M3) {
    let (s, c) = (phi.sin(), phi.cos());
    let (o, l) = (HyperDual::constant(0.0), HyperDual::constant(1.0));
    ([[c, -s, o], [s, c, o], [o, o, l]], [[-s, -c, o], [c, -s, o], [o, o, o]])
}

/// `Rx(θ)` (a link turned about its hinge, the pole frame's x axis) and `dRx/dθ`.
fn rot_x(theta: HyperDual) -> (M3, M3) {
    let (s, c) = (theta.sin(), theta.cos());
    let (o, l) = (HyperDual::constant(0.0), HyperDual::constant(1.0));
    ([[l, o, o], [o, c, -s], [o, s, c]], [[o, o, o], [o, -s, -c], [o, c, -s]])
}

/// What the Lagrangian needs beyond the model's parameters: the pole's own inertia about its
/// axis (a free pole's; a prescribed pole's belongs to the drive and is 0 here).
fn pole_inertia(p: &ModelParams) -> f64 {
    match p.drive {
        PoleDrive::Free { inertia, .. } => inertia,
        _ => 0.0,
    }
}

/// `(T, V)` at `x = (θ1, θ2, φ, θ̇1, θ̇2, φ̇)` from the rig's 3-D kinematics in the inertial frame.
///
/// Link i's orientation is `world_from_link = Rz(φ) Rx(θi)`; a body point `b` of link 1 is at
/// `Rz(φ) [(0, r, 0) + Rx(θ1) b]`, one of link 2 at `Rz(φ) [(0, r, 0) + Rx(θ1) (0, 0, −l1) +
/// Rx(θ2) b]`, the centres of mass at `b = (0, 0, −ai)`. Velocities by the chain rule, the body
/// angular velocity from `skew(ω) = Rᵀ Ṙ`, inertia `diag(J, J, A)` in the link frame, and the
/// pole's `½ Ip φ̇²`.
fn energies(p: &ModelParams, x: [HyperDual; 6]) -> (HyperDual, HyperDual) {
    let [th1, th2, phi, w1, w2, wp] = x;
    let k = HyperDual::constant;
    let (l1, l2): (Link, Link) = (p.link1, p.link2);
    let (rz, drz) = rot_z(phi);
    let (rx1, drx1) = rot_x(th1);
    let (rx2, drx2) = rot_x(th2);
    let down = |d: f64| [k(0.0), k(0.0), k(-d)];
    let hub = [k(0.0), k(p.hub_offset), k(0.0)];

    // Pole-frame positions u and their rates u̇ = Σ dRx/dθk θ̇k bk; then world p = Rz u and
    // v = dRz/dφ φ̇ u + Rz u̇.
    let u1 = add(hub, apply(&rx1, &down(l1.a)));
    let du1 = scale(w1, apply(&drx1, &down(l1.a)));
    let u2 = add(add(hub, apply(&rx1, &down(l1.l))), apply(&rx2, &down(l2.a)));
    let du2 = add(scale(w1, apply(&drx1, &down(l1.l))), scale(w2, apply(&drx2, &down(l2.a))));
    let world = |u: &V3, du: &V3| (apply(&rz, u), add(scale(wp, apply(&drz, u)), apply(&rz, du)));
    let (p1, v1) = world(&u1, &du1);
    let (p2, v2) = world(&u2, &du2);

    let rotational = |link: &Link, rx: &M3, drx: &M3, w: HyperDual| {
        let r = product(&rz, rx);
        let r_dot = sum(&times(wp, &product(&drz, rx)), &times(w, &product(&rz, drx)));
        let skew = product(&transpose(&r), &r_dot);
        let body = [skew[2][1], skew[0][2], skew[1][0]];
        0.5 * (link.j * (body[0] * body[0] + body[1] * body[1]) + link.axial * (body[2] * body[2]))
    };
    let t = 0.5 * (l1.m * dot(&v1, &v1) + l2.m * dot(&v2, &v2))
        + rotational(&l1, &rx1, &drx1, w1)
        + rotational(&l2, &rx2, &drx2, w2)
        + 0.5 * pole_inertia(p) * (wp * wp);
    let v = p.g * (l1.m * p1[2] + l2.m * p2[2]);
    (t, v)
}

fn lagrangian(p: &ModelParams, x: [HyperDual; 6]) -> HyperDual {
    let (t, v) = energies(p, x);
    t - v
}

/// `x = (θ1, θ2, φ, θ̇1, θ̇2, φ̇)` for the links' state `s`, the pole at `phi` turning at `omega`.
fn coordinates(s: &State, phi: f64, omega: f64) -> [f64; 6] {
    [s.theta1, s.theta2, phi, s.theta1_dot, s.theta2_dot, omega]
}

/// `(∂L/∂x_i, ∂²L/∂x_i∂x_j)` at `x`.
fn derivatives(p: &ModelParams, x: [f64; 6], i: usize, j: usize) -> (f64, f64) {
    let mut hx = x.map(HyperDual::constant);
    hx[i].b = 1.0;
    hx[j].c = 1.0;
    let l = lagrangian(p, hx);
    (l.b, l.d)
}

/// The Euler–Lagrange equations `M q̈ = f + Q` for q = (θ1, θ2, φ): `M = ∂²L/∂q̇²` and
/// `f = ∂L/∂q − (∂²L/∂q̇∂q) q̇`.
struct EulerLagrange {
    mass: [[f64; 3]; 3],
    force: [f64; 3],
}

impl EulerLagrange {
    fn at(p: &ModelParams, x: [f64; 6]) -> Self {
        let mut mass = [[0.0; 3]; 3];
        let mut force = [0.0; 3];
        for i in 0..3 {
            force[i] = derivatives(p, x, i, i).0;
            for j in 0..3 {
                mass[i][j] = derivatives(p, x, 3 + i, 3 + j).1;
                force[i] -= derivatives(p, x, 3 + i, j).1 * x[3 + j];
            }
        }
        Self { mass, force }
    }

    /// θ̈ with φ̈ prescribed, and the generalised force on φ that this motion needs,
    /// `τ = d/dt ∂L/∂φ̇ − ∂L/∂φ = (M q̈)_φ − f_φ`.
    fn prescribed(&self, q_theta: [f64; 2], phi_ddot: f64) -> ([f64; 2], f64) {
        let (m, f) = (&self.mass, &self.force);
        let rhs = [0, 1].map(|i| f[i] + q_theta[i] - m[i][2] * phi_ddot);
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let a = [(m[1][1] * rhs[0] - m[0][1] * rhs[1]) / det, (m[0][0] * rhs[1] - m[1][0] * rhs[0]) / det];
        let torque = m[2][0] * a[0] + m[2][1] * a[1] + m[2][2] * phi_ddot - f[2];
        (a, torque)
    }

    /// `q̈ = M⁻¹ (f + Q)` with the generalised forces `Q` on all three coordinates (Cramer).
    fn free(&self, q: [f64; 3]) -> [f64; 3] {
        let m = &self.mass;
        let b: [f64; 3] = std::array::from_fn(|i| self.force[i] + q[i]);
        let det3 = |a: &[[f64; 3]; 3]| {
            a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
        };
        let det = det3(m);
        std::array::from_fn(|k| {
            let mut mk = *m;
            for i in 0..3 {
                mk[i][k] = b[i];
            }
            det3(&mk) / det
        })
    }
}

/// `Q = −D θ̇` of the damping form, N·m.
fn friction(p: &ModelParams, s: &State) -> [f64; 2] {
    let d = p.damping.matrix();
    [0, 1].map(|i| -(d[i][0] * s.theta1_dot + d[i][1] * s.theta2_dot))
}

/// `|a − b| / max(|reference|, 1)`, largest over the components.
fn relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).map(|(x, y)| (x - y).abs() / scale).fold(0.0, f64::max)
}

#[test]
fn closed_form_accelerations_match_the_lagrangian() {
    // Constant Ω with a hub offset: φ̇ = Ω, φ̈ = 0.
    let mut rng = Rng::new(20261212);
    let mut forms = std::collections::HashSet::new();
    let mut worst = 0.0f64;
    for case in 0..CASES {
        let params = random_offset_params(&mut rng);
        forms.insert(params.damping.kind());
        let model = params.validate().unwrap();
        let s = random_state(&mut rng);
        let phi = rng.uniform(-10.0, 10.0);
        let closed = model.accelerations(&s);
        let el = EulerLagrange::at(&params, coordinates(&s, phi, params.pole_rate));
        let (lagrange, torque) = el.prescribed(friction(&params, &s), 0.0);
        let diff = relative(&closed, &lagrange);
        worst = worst.max(diff);
        assert!(diff < DERIVATION_AGREEMENT, "case {case}: {closed:?} vs {lagrange:?} ({params:?}, {s:?})");
        // The torque that holds Ω constant, docs/physics.md §6 with §10's Izz.
        let motor = model.motor_torque(&s);
        assert!(relative(&[motor], &[torque]) < DERIVATION_AGREEMENT, "case {case}: τ {motor} vs {torque}");
    }
    assert_eq!(forms.len(), 3, "every damping form is exercised");
    eprintln!("constant Ω with offset: worst relative difference {worst:.1e}");
}

#[test]
fn prescribed_rate_accelerations_and_torque_match_the_lagrangian() {
    let mut rng = Rng::new(31);
    let mut worst = 0.0f64;
    for case in 0..CASES {
        let base = random_offset_params(&mut rng);
        // Harmonic profiles, and every third case a ramp evaluated inside it (Ω̇ ≠ 0).
        let profile = if case % 3 == 2 {
            let shape = if case % 2 == 0 { RampShape::Linear } else { RampShape::Smooth };
            RateProfile::Ramp { from: rng.uniform(-6.0, 6.0), to: rng.uniform(-6.0, 6.0), start: 0.5, end: 9.5, shape }
        } else {
            random_harmonic(&mut rng)
        };
        let params = ModelParams { drive: PoleDrive::Profile(profile.clone()), ..base };
        let model = params.validate().unwrap();
        let s = random_state(&mut rng);
        let t = rng.uniform(1.0, 9.0);
        let (omega, omega_dot) = profile.rate(t);
        let phi = rng.uniform(-10.0, 10.0);
        let el = EulerLagrange::at(&params, coordinates(&s, phi, omega));
        let (lagrange, torque) = el.prescribed(friction(&params, &s), omega_dot);

        let y = s.to_array();
        let four = model.rhs(t, &y);
        let work = WithWork(model.clone()).rhs(t, &[y[0], y[1], y[2], y[3], 0.0, 0.0]);
        // The state's Ω (a wrong 1.234) must not matter: a prescribed pole follows Ω(t).
        let pole = WithPole(model.clone()).rhs(t, &[y[0], y[1], y[2], y[3], phi, 1.234]);
        for (what, a) in
            [("Model", [four[2], four[3]]), ("WithWork", [work[2], work[3]]), ("WithPole", [pole[2], pole[3]])]
        {
            let diff = relative(&a, &lagrange);
            worst = worst.max(diff);
            assert!(diff < DERIVATION_AGREEMENT, "case {case}, {what}: {a:?} vs {lagrange:?} ({params:?}, t = {t})");
        }
        assert_eq!([pole[4], pole[5]], [omega, omega_dot], "case {case}: φ' = Ω(t), Ω' = Ω̇(t)");
        for (what, tau) in [
            ("prescribed_torque", model.prescribed_torque(&s, omega, omega_dot)),
            ("drive_torque", model.drive_torque(t, &s, omega)),
            ("WithWork power / Ω", work[4] / omega),
        ] {
            let diff = relative(&[torque], &[tau]);
            worst = worst.max(diff);
            assert!(diff < DERIVATION_AGREEMENT, "case {case}, {what}: {tau} vs the Lagrangian's {torque}");
        }
    }
    eprintln!("prescribed Ω(t): worst relative difference {worst:.1e}");
}

#[test]
fn free_pole_matches_the_lagrangian() {
    let mut rng = Rng::new(4242);
    let mut worst = 0.0f64;
    let mut laws = std::collections::HashSet::new();
    for case in 0..CASES {
        let base = random_offset_params(&mut rng);
        let torque = torque_law(&mut rng, case);
        laws.insert(torque.kind());
        let inertia = 10f64.powf(rng.uniform(-2.0, 1.0));
        let params = ModelParams { drive: PoleDrive::Free { inertia, torque }, ..base };
        let model = params.validate().unwrap();
        let s = random_state(&mut rng);
        let (phi, omega, t) = (rng.uniform(-10.0, 10.0), rng.uniform(-7.0, 7.0), rng.uniform(0.0, 10.0));
        let [q1, q2] = friction(&params, &s);
        let tau = torque.torque(omega);
        let lagrange = EulerLagrange::at(&params, coordinates(&s, phi, omega)).free([q1, q2, tau]);

        let y = [s.theta1, s.theta2, s.theta1_dot, s.theta2_dot, phi, omega];
        let pole = WithPole(model.clone()).rhs(t, &y);
        assert_eq!(pole[4], omega, "φ' = Ω");
        let closed = [pole[2], pole[3], pole[5]];
        let diff = relative(&closed, &lagrange);
        worst = worst.max(diff);
        assert!(
            diff < DERIVATION_AGREEMENT,
            "case {case}: {closed:?} vs {lagrange:?} ({params:?}, {s:?}, Ω = {omega})"
        );
        let omega_dot = model.pole_acceleration(t, &s, omega);
        assert!(relative(&[omega_dot], &[lagrange[2]]) < DERIVATION_AGREEMENT, "case {case}: pole_acceleration");
        let with_work = WithPoleAndWork(model.clone()).rhs(t, &[y[0], y[1], y[2], y[3], phi, omega, 0.0, 0.0]);
        let power = -(q1 * s.theta1_dot + q2 * s.theta2_dot);
        assert!(relative(&[tau * omega], &[with_work[6]]) < DERIVATION_AGREEMENT, "case {case}: motor power");
        assert!(relative(&[power], &[with_work[7]]) < DERIVATION_AGREEMENT, "case {case}: dissipated power");
        assert!(relative(&closed, &[with_work[2], with_work[3], with_work[5]]) < DERIVATION_AGREEMENT);
    }
    assert_eq!(laws.len(), 4, "every torque law is exercised");
    eprintln!("free pole: worst relative difference {worst:.1e}");
}

#[test]
fn mass_matrix_matches_the_lagrangian_and_has_no_pole_coupling() {
    // docs/physics.md §10: the swing plane is a principal plane and the offset lies in it, so
    // ∂²L/∂θ̇∂φ̇ = 0 (φ̈ does not enter the θ equations) and ∂²L/∂φ̇² = Ip + Izz.
    let mut rng = Rng::new(7);
    for case in 0..CASES {
        let base = random_offset_params(&mut rng);
        let inertia = if case % 2 == 0 { rng.uniform(0.01, 5.0) } else { 0.0 };
        let drive = if inertia > 0.0 {
            PoleDrive::Free { inertia, torque: torque_law(&mut rng, case) }
        } else {
            base.drive.clone()
        };
        let params = ModelParams { drive, ..base };
        let model = params.validate().unwrap();
        let s = random_state(&mut rng);
        let x = coordinates(&s, rng.uniform(-10.0, 10.0), rng.uniform(-7.0, 7.0));
        let m = model.mass_matrix(s.theta1, s.theta2);
        let exact = EulerLagrange::at(&params, x).mass;
        let scale = exact.iter().flatten().fold(1.0f64, |a, b| a.max(b.abs()));
        for i in 0..2 {
            for j in 0..2 {
                assert!((m[i][j] - exact[i][j]).abs() < VALUE_AGREEMENT * scale, "case {case}: M{i}{j}");
            }
            assert!(exact[i][2].abs() < VALUE_AGREEMENT * scale, "case {case}: ∂²L/∂θ̇{}∂φ̇ = {}", i + 1, exact[i][2]);
        }
        let izz = model.izz(s.theta1, s.theta2);
        assert!(
            (izz - (exact[2][2] - inertia)).abs() < VALUE_AGREEMENT * scale,
            "case {case}: Izz {izz} vs ∂²L/∂φ̇² − Ip = {}",
            exact[2][2] - inertia
        );
    }
}

#[test]
fn energies_and_angular_momentum_match_the_lagrangian() {
    // T and V from the 3-D kinematics; L_z is the momentum conjugate to φ, ∂L/∂φ̇.
    let mut rng = Rng::new(99);
    for case in 0..CASES {
        let base = random_offset_params(&mut rng);
        let inertia = if case % 2 == 0 { rng.uniform(0.01, 5.0) } else { 0.0 };
        let drive = match case % 3 {
            _ if inertia > 0.0 => PoleDrive::Free { inertia, torque: torque_law(&mut rng, case) },
            1 => PoleDrive::Profile(random_harmonic(&mut rng)),
            _ => PoleDrive::Constant,
        };
        let params = ModelParams { drive, ..base };
        let model = params.validate().unwrap();
        let s = random_state(&mut rng);
        let omega = rng.uniform(-7.0, 7.0);
        let x = coordinates(&s, rng.uniform(-10.0, 10.0), omega);
        let (t, v) = energies(&params, x.map(HyperDual::constant));
        let rest = coordinates(&State { theta1_dot: 0.0, theta2_dot: 0.0, ..s }, x[2], omega);
        let (t_rest, _) = energies(&params, rest.map(HyperDual::constant));
        let e = model.energies_at(&s, omega);
        let scale = t.a.abs().max(v.a.abs()).max(1.0);
        let close = |a: f64, b: f64| (a - b).abs() < VALUE_AGREEMENT * scale;
        assert!(close(e.kinetic, t.a), "case {case}: T {} vs {}", e.kinetic, t.a);
        assert!(close(e.potential, v.a), "case {case}: V {} vs {}", e.potential, v.a);
        assert!(close(e.energy, t.a + v.a), "case {case}: E");
        assert!(close(e.kinetic_pole, 0.5 * inertia * omega * omega), "case {case}: ½ Ip Ω²");
        // T at θ̇ = 0 is the spin's and the pole's part.
        assert!(close(e.kinetic_spin + e.kinetic_pole, t_rest.a), "case {case}: T0 {} vs {}", e.kinetic_spin, t_rest.a);
        assert!(close(e.kinetic_planar, t.a - t_rest.a), "case {case}: T2");
        let p_phi = derivatives(&params, x, 5, 5).0;
        let l_z = model.angular_momentum(&s, omega);
        assert!(
            (l_z - p_phi).abs() < VALUE_AGREEMENT * p_phi.abs().max(1.0),
            "case {case}: L_z {l_z} vs ∂L/∂φ̇ {p_phi}"
        );
        if matches!(params.drive, PoleDrive::Constant) {
            let h = e.kinetic_planar - e.kinetic_spin + e.potential;
            assert!(close(e.jacobi, h), "case {case}: h");
        }
    }
}

#[test]
fn effective_potential_and_its_derivatives_match_the_lagrangian() {
    // At θ̇ = 0 with the pole turning at the constant Ω, L = T0 − V = −U: so ∇U = −∂L/∂θ and
    // K = Hess U = −∂²L/∂θ² (the hub offset included); equilibria and folds rest on these.
    let mut rng = Rng::new(1234);
    for case in 0..CASES {
        let params = random_offset_params(&mut rng);
        let model = params.validate().unwrap();
        let s = State { theta1_dot: 0.0, theta2_dot: 0.0, ..random_state(&mut rng) };
        let x = coordinates(&s, rng.uniform(-10.0, 10.0), params.pole_rate);
        let u = -lagrangian(&params, x.map(HyperDual::constant)).a;
        let scale = model.torque_scale();
        let close = |a: f64, b: f64| (a - b).abs() < VALUE_AGREEMENT * scale.max(1.0);
        let closed_u = model.effective_potential(s.theta1, s.theta2);
        assert!(close(closed_u, u), "case {case}: U {closed_u} vs {u}");
        let g = model.effective_potential_gradient(s.theta1, s.theta2);
        let k = model.effective_potential_hessian(s.theta1, s.theta2);
        for i in 0..2 {
            let dl = derivatives(&params, x, i, i).0;
            assert!(close(g[i], -dl), "case {case}: ∂U/∂θ{} {} vs {}", i + 1, g[i], -dl);
            for j in 0..2 {
                let d2l = derivatives(&params, x, i, j).1;
                assert!(close(k[i][j], -d2l), "case {case}: K{i}{j} {} vs {}", k[i][j], -d2l);
            }
        }
    }
}
