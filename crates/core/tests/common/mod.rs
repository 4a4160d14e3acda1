//! Helpers shared by the core's integration tests.
#![allow(dead_code)]

use rotpend_core::model::{Damping, Link, Model, ModelParams, RateProfile, State, TorqueLaw};
use std::f64::consts::PI;

/// SplitMix64: a tiny deterministic generator, so the random cases are the same on every run.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The report's model (m = 1 kg, l = 1 m, g = 9.81) at pole rate Ω with absolute damping c1 = c2 = c.
pub fn report_model(pole_rate: f64, c: f64) -> Model {
    let params =
        ModelParams { pole_rate, damping: Damping::Absolute { c1: c, c2: c, c12: 0.0 }, ..ModelParams::default() };
    params.validate().unwrap()
}

/// The report's non-equilibrium start (π/3, π/2, 0, 0).
pub fn report_start() -> State {
    State { theta1: PI / 3.0, theta2: PI / 2.0, theta1_dot: 0.0, theta2_dot: 0.0 }
}

/// A random valid parameter set: general links (A ≠ 0 included) and a random damping form.
pub fn random_params(rng: &mut Rng) -> ModelParams {
    let link = |rng: &mut Rng| {
        let m = rng.uniform(0.2, 3.0);
        let l = rng.uniform(0.3, 2.0);
        Link { m, l, a: rng.uniform(0.0, l), j: rng.uniform(0.01, 0.3) * m * l * l, axial: rng.uniform(0.0, 0.2) }
    };
    let link1 = link(rng);
    let link2 = link(rng);
    let damping = match rng.next_u64() % 3 {
        0 => {
            let (c1, c2) = (rng.uniform(0.0, 3.0), rng.uniform(0.0, 3.0));
            Damping::Absolute { c1, c2, c12: rng.uniform(-1.0, 1.0) * 2.0 * (c1 * c2).sqrt() }
        }
        1 => Damping::Joint { c1: rng.uniform(0.0, 3.0), c2: rng.uniform(0.0, 3.0) },
        _ => {
            let (p, q, r) = (rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5));
            // D = LLᵀ with L = [[p, 0], [q, r]]: symmetric positive semi-definite by construction.
            Damping::Matrix([[p * p, p * q], [p * q, q * q + r * r]])
        }
    };
    ModelParams {
        link1,
        link2,
        g: rng.uniform(0.0, 20.0),
        pole_rate: rng.uniform(-7.0, 7.0),
        damping,
        ..ModelParams::default()
    }
}

/// A random state with angles anywhere on the torus and rates up to 5 rad/s.
pub fn random_state(rng: &mut Rng) -> State {
    State {
        theta1: rng.uniform(-PI, PI),
        theta2: rng.uniform(-PI, PI),
        theta1_dot: rng.uniform(-5.0, 5.0),
        theta2_dot: rng.uniform(-5.0, 5.0),
    }
}

/// [`random_params`] with a random hub offset r ∈ [−1, 1) m (docs/physics.md §10).
pub fn random_offset_params(rng: &mut Rng) -> ModelParams {
    let params = random_params(rng);
    ModelParams { hub_offset: rng.uniform(-1.0, 1.0), ..params }
}

/// Torque law number `k % 4` (none, constant, speed control, DC motor) with random numbers.
pub fn torque_law(rng: &mut Rng, k: usize) -> TorqueLaw {
    match k % 4 {
        0 => TorqueLaw::None,
        1 => TorqueLaw::Constant { torque: rng.uniform(-3.0, 3.0) },
        2 => TorqueLaw::SpeedControl { gain: rng.uniform(0.0, 5.0), target: rng.uniform(-7.0, 7.0) },
        _ => TorqueLaw::DcMotor { stall_torque: rng.uniform(0.0, 5.0), free_speed: rng.uniform(1.0, 10.0) },
    }
}

/// A random harmonic pole rate `Ω(t) = mean + amplitude·sin(2π f t + phase)`.
pub fn random_harmonic(rng: &mut Rng) -> RateProfile {
    RateProfile::Harmonic {
        mean: rng.uniform(-6.0, 6.0),
        amplitude: rng.uniform(0.0, 3.0),
        frequency: rng.uniform(0.0, 2.0),
        phase: rng.uniform(-PI, PI),
    }
}
