//! The report's solved equations (6.1.7/6.1.8, 6.2.7/6.2.8), transcribed as printed, are the
//! correct equations with the rods' inertia doubled (J = m l²/6): docs/physics.md §8, erratum 1.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{Rng, random_state};
use rotpend_core::model::{Damping, Link, ModelParams, State};

/// Agreement of the transcription with the general model, relative to max(|θ̈|, 1).
const TRANSCRIPTION_AGREEMENT: f64 = 1e-12;
/// A difference that cannot be round-off: the default model must differ by more than this.
const MEANINGFUL_DIFFERENCE: f64 = 1e-3;

/// Equations 6.2.7 and 6.2.8 of the report (6.1.7/6.1.8 when Q = 0), with the generalized
/// friction forces `Q` passed in: θ̈ = num / (85 − 36 cos² δ).
fn report_accelerations(m: f64, l: f64, g: f64, omega: f64, s: &State, q: [f64; 2]) -> [f64; 2] {
    let (t1, t2, w1, w2) = (s.theta1, s.theta2, s.theta1_dot, s.theta2_dot);
    let (sd, cd) = (t1 - t2).sin_cos();
    let (s1, c1, s2, c2) = (t1.sin(), t1.cos(), t2.sin(), t2.cos());
    let o2 = omega * omega;
    let ml2 = m * l * l;
    let den = 85.0 - 36.0 * cd * cd;
    let a1 = (-36.0 * w1 * w1 * sd * cd - 30.0 * w2 * w2 * sd + 5.0 * o2 * c1 * (17.0 * s1 + 6.0 * s2)
        - 6.0 * o2 * cd * c2 * (6.0 * s1 + 5.0 * s2)
        + 18.0 * g / l * (2.0 * s2 * cd - 5.0 * s1)
        + 60.0 * q[0] / ml2
        - 72.0 * cd * q[1] / ml2)
        / den;
    let a2 = (102.0 * w1 * w1 * sd + 36.0 * w2 * w2 * sd * cd + 17.0 * o2 * c2 * (6.0 * s1 + 5.0 * s2)
        - 6.0 * o2 * cd * c1 * (17.0 * s1 + 6.0 * s2)
        + 6.0 * g / l * (18.0 * s1 * cd - 17.0 * s2)
        - 72.0 * cd * q[0] / ml2
        + 204.0 * q[1] / ml2)
        / den;
    [a1, a2]
}

#[test]
fn report_equations_are_the_model_with_doubled_rod_inertia() {
    let mut rng = Rng::new(42);
    let mut largest_difference_from_default: f64 = 0.0;
    for _ in 0..200 {
        let (m, l) = (rng.uniform(0.3, 3.0), rng.uniform(0.3, 2.0));
        let (g, omega) = (rng.uniform(0.0, 20.0), rng.uniform(-7.0, 7.0));
        let (c1, c2) = (rng.uniform(0.0, 3.0), rng.uniform(0.0, 3.0));
        let damping = Damping::Absolute { c1, c2, c12: rng.uniform(-1.0, 1.0) * 2.0 * (c1 * c2).sqrt() };
        let report_link = Link { j: m * l * l / 6.0, ..Link::uniform_rod(m, l) };
        let params = ModelParams {
            link1: report_link,
            link2: report_link,
            g,
            pole_rate: omega,
            damping,
            ..ModelParams::default()
        };
        let report_model = params.validate().unwrap();
        let default_model = ModelParams { link1: Link::uniform_rod(m, l), link2: Link::uniform_rod(m, l), ..params }
            .validate()
            .unwrap();
        let s = random_state(&mut rng);
        let q = report_model.friction_forces(s.theta1_dot, s.theta2_dot);
        let oracle = report_accelerations(m, l, g, omega, &s, q);
        let ours = report_model.accelerations(&s);
        let scale = oracle[0].abs().max(oracle[1].abs()).max(1.0);
        for k in 0..2 {
            assert!(
                (oracle[k] - ours[k]).abs() / scale < TRANSCRIPTION_AGREEMENT,
                "θ̈{}: {} vs {}",
                k + 1,
                oracle[k],
                ours[k]
            );
        }
        let default = default_model.accelerations(&s);
        for k in 0..2 {
            largest_difference_from_default =
                largest_difference_from_default.max((oracle[k] - default[k]).abs() / scale);
        }
    }
    assert!(largest_difference_from_default > MEANINGFUL_DIFFERENCE, "the default model must not be the report's");
}
