//! World-frame positions: the geometry the animation and viewer draw, checked against the
//! energies computed from the generalized coordinates.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{Rng, random_params, random_state};
use rotpend_core::model::{Point3, State};

const GEOMETRY: f64 = 1e-12;

fn dist(a: &Point3, b: &Point3) -> f64 {
    ((a.x - b.x).powi(2) + (a.y - b.y).powi(2) + (a.z - b.z).powi(2)).sqrt()
}

#[test]
fn positions_agree_with_lengths_potential_and_spin_inertia() {
    let mut rng = Rng::new(5);
    for _ in 0..200 {
        let p = random_params(&mut rng);
        let model = p.validate().unwrap();
        let s = random_state(&mut rng);
        let t = rng.uniform(0.0, 10.0);
        let x = model.positions(t, &s);
        assert!((dist(&x.hinge1, &x.hinge2) - p.link1.l).abs() < GEOMETRY);
        assert!((dist(&x.hinge2, &x.tip) - p.link2.l).abs() < GEOMETRY);
        assert!((dist(&x.hinge1, &x.com1) - p.link1.a).abs() < GEOMETRY);
        assert!((dist(&x.hinge2, &x.com2) - p.link2.a).abs() < GEOMETRY);
        // V = g Σ m z of the centres of mass.
        let v = p.g * (p.link1.m * x.com1.z + p.link2.m * x.com2.z);
        assert!((v - model.energies(&s).potential).abs() < 1e-10 * v.abs().max(1.0));
        // Izz = Σ m ρ² + J sin² θ + A cos² θ, with ρ the centre's distance from the pole.
        let rho2 = |q: &Point3| q.x * q.x + q.y * q.y;
        let izz = p.link1.m * rho2(&x.com1)
            + p.link2.m * rho2(&x.com2)
            + p.link1.j * s.theta1.sin().powi(2)
            + p.link2.j * s.theta2.sin().powi(2)
            + p.link1.axial * s.theta1.cos().powi(2)
            + p.link2.axial * s.theta2.cos().powi(2);
        assert!((izz - model.izz(s.theta1, s.theta2)).abs() < 1e-10 * izz.max(1.0));
        // The swing plane has turned by Ω t: the tip lies in the plane spanned by z and
        // (−sin Ωt, cos Ωt, 0).
        let phi = p.pole_rate * t;
        let normal = (phi.cos(), phi.sin());
        assert!((x.tip.x * normal.0 + x.tip.y * normal.1).abs() < GEOMETRY);
    }
}

#[test]
fn hanging_at_rest_is_straight_down() {
    let model = common::report_model(3.0, 0.0);
    let x = model.positions(1.7, &State::default());
    assert!(x.tip.x.abs() < 1e-15 && x.tip.y.abs() < 1e-15 && (x.tip.z + 2.0).abs() < 1e-15);
    assert!((x.com1.z + 0.5).abs() < 1e-15 && (x.com2.z + 1.5).abs() < 1e-15);
}
