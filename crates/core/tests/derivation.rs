//! Independent derivation: the closed-form accelerations of PHYSICS §4 against the Euler–Lagrange
//! equations of a Lagrangian built here from full 3-D rigid-body kinematics, differentiated
//! exactly with hyper-dual numbers.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{Rng, random_params, random_state};
use rotpend_core::model::{Link, ModelParams, State};
use std::ops::{Add, Mul, Neg, Sub};

/// Agreement required between the two derivations, relative to max(|θ̈|, 1 rad/s²).
const DERIVATION_AGREEMENT: f64 = 1e-9;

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

fn cross(u: &V3, v: &V3) -> V3 {
    [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
}
fn dot(u: &V3, v: &V3) -> HyperDual {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

/// L = T − V from the kinematics of PHYSICS §1, computed in the pole frame (which turns at Ω about
/// z): a point at `p` moves with `v = ṗ + Ω ẑ × p`; link i is turned by θi about the pole's x axis,
/// so its angular velocity `(θ̇i, 0, Ω)` in the pole frame is `(θ̇i, Ω sin θi, Ω cos θi)` in its own.
fn lagrangian(p: &ModelParams, x: [HyperDual; 4]) -> HyperDual {
    let [th1, th2, w1, w2] = x;
    let k = HyperDual::constant;
    let zero = k(0.0);
    let omega = [zero, zero, k(p.pole_rate)];
    let along = |th: HyperDual, r: f64| [zero, r * th.sin(), -(r * th.cos())];
    let along_rate = |th: HyperDual, w: HyperDual, r: f64| [zero, r * th.cos() * w, r * th.sin() * w];
    let add = |u: V3, v: V3| [u[0] + v[0], u[1] + v[1], u[2] + v[2]];
    let (l1, l2): (Link, Link) = (p.link1, p.link2);

    let p1 = along(th1, l1.a);
    let v1 = add(along_rate(th1, w1, l1.a), cross(&omega, &p1));
    let tip1 = along(th1, l1.l);
    let p2 = add(tip1, along(th2, l2.a));
    let v2 = add(add(along_rate(th1, w1, l1.l), along_rate(th2, w2, l2.a)), cross(&omega, &p2));

    let rot = |link: &Link, th: HyperDual, w: HyperDual| {
        let body = [w, k(p.pole_rate) * th.sin(), k(p.pole_rate) * th.cos()];
        0.5 * (link.j * (body[0] * body[0] + body[1] * body[1]) + link.axial * (body[2] * body[2]))
    };
    let t = 0.5 * (l1.m * dot(&v1, &v1) + l2.m * dot(&v2, &v2)) + rot(&l1, th1, w1) + rot(&l2, th2, w2);
    let v = p.g * (l1.m * p1[2] + l2.m * p2[2]);
    t - v
}

/// `(∂L/∂x_i, ∂²L/∂x_i∂x_j)` at the state `x`.
fn derivatives(p: &ModelParams, x: [f64; 4], i: usize, j: usize) -> (f64, f64) {
    let mut hx = x.map(HyperDual::constant);
    hx[i].b = 1.0;
    hx[j].c = 1.0;
    let l = lagrangian(p, hx);
    (l.b, l.d)
}

/// θ̈ from `M q̈ + C q̇ − ∂L/∂q = Q`, with `M = ∂²L/∂q̇²`, `C = ∂²L/∂q̇∂q`, `Q = −D q̇`.
fn accelerations_from_lagrangian(p: &ModelParams, s: &State) -> [f64; 2] {
    let x = s.to_array();
    let mut m = [[0.0; 2]; 2];
    let mut rhs = [0.0; 2];
    let d = p.damping.matrix();
    for i in 0..2 {
        rhs[i] = derivatives(p, x, i, i).0 - (d[i][0] * x[2] + d[i][1] * x[3]);
        for j in 0..2 {
            m[i][j] = derivatives(p, x, 2 + i, 2 + j).1;
            rhs[i] -= derivatives(p, x, 2 + i, j).1 * x[2 + j];
        }
    }
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    [(m[1][1] * rhs[0] - m[0][1] * rhs[1]) / det, (m[0][0] * rhs[1] - m[1][0] * rhs[0]) / det]
}

#[test]
fn closed_form_accelerations_match_the_lagrangian() {
    let mut rng = Rng::new(20261212);
    let mut forms = std::collections::HashSet::new();
    for case in 0..300 {
        let params = random_params(&mut rng);
        forms.insert(params.damping.kind());
        let model = params.validate().unwrap();
        let s = random_state(&mut rng);
        let closed = model.accelerations(&s);
        let lagrange = accelerations_from_lagrangian(&params, &s);
        let scale = closed[0].abs().max(closed[1].abs()).max(1.0);
        for k in 0..2 {
            let diff = (closed[k] - lagrange[k]).abs() / scale;
            assert!(
                diff < DERIVATION_AGREEMENT,
                "case {case}, θ̈{}: {} vs {} ({params:?}, {s:?})",
                k + 1,
                closed[k],
                lagrange[k]
            );
        }
    }
    assert_eq!(forms.len(), 3, "every damping form is exercised");
}

#[test]
fn mass_matrix_matches_the_lagrangian() {
    let mut rng = Rng::new(7);
    for _ in 0..100 {
        let params = random_params(&mut rng);
        let model = params.validate().unwrap();
        let s = random_state(&mut rng);
        let m = model.mass_matrix(s.theta1, s.theta2);
        for i in 0..2 {
            for j in 0..2 {
                let exact = derivatives(&params, s.to_array(), 2 + i, 2 + j).1;
                assert!((m[i][j] - exact).abs() < 1e-12 * exact.abs().max(1.0));
            }
        }
    }
}

#[test]
fn energies_match_the_lagrangian() {
    // L = T − V and, with the same kinematics, T0 is the part of T that survives θ̇ = 0.
    let mut rng = Rng::new(99);
    for _ in 0..100 {
        let params = random_params(&mut rng);
        let model = params.validate().unwrap();
        let s = random_state(&mut rng);
        let e = model.energies(&s);
        let l = lagrangian(&params, s.to_array().map(HyperDual::constant)).a;
        let rest = State { theta1_dot: 0.0, theta2_dot: 0.0, ..s };
        let l_rest = lagrangian(&params, rest.to_array().map(HyperDual::constant)).a;
        assert!((l - (e.kinetic - e.potential)).abs() < 1e-12 * l.abs().max(1.0));
        assert!((l_rest - (e.kinetic_spin - e.potential)).abs() < 1e-12 * l_rest.abs().max(1.0));
    }
}
