//! Linearization about a relative equilibrium, `M ẍ + D ẋ + K x = 0` (docs/physics.md §7).

use nalgebra::Matrix4;

use crate::model::{Model, State};

/// Relative tolerance (to [`Model::torque_scale`]) on `|∂U/∂q|` for a state to count as an
/// equilibrium: far above the round-off of `sin(π) ≈ 1.2e-16`, far below any real imbalance.
pub const EQUILIBRIUM_GRADIENT_TOLERANCE: f64 = 1e-10;
/// Largest rate, rad/s, of a state that counts as being at rest in the rotating frame.
pub const EQUILIBRIUM_RATE_TOLERANCE: f64 = 1e-10;

/// Relative size (to the largest eigenvalue's modulus) below which the fastest real part counts
/// as zero: far above the eigensolver's round-off, far below any real growth.
pub const GROWTH_RATE_TOLERANCE: f64 = 1e-9;

/// One complex eigenvalue `re + i im`, 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eigenvalue {
    /// Real part: growth (> 0) or decay (< 0) rate, 1/s.
    pub re: f64,
    /// Imaginary part: angular frequency, rad/s.
    pub im: f64,
}

/// The linearization of the model about the configuration `(theta1, theta2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linearization {
    /// Mass matrix `M`, kg·m².
    pub mass: [[f64; 2]; 2],
    /// Damping matrix `D`, N·m·s/rad.
    pub damping: [[f64; 2]; 2],
    /// Stiffness `K = Hess U`, N·m/rad.
    pub stiffness: [[f64; 2]; 2],
}

impl Linearization {
    /// Linearizes `model` about `(theta1, theta2)`.
    pub fn at(model: &Model, theta1: f64, theta2: f64) -> Self {
        Self {
            mass: model.mass_matrix(theta1, theta2),
            damping: model.damping_matrix(),
            stiffness: model.effective_potential_hessian(theta1, theta2),
        }
    }

    /// The four eigenvalues of the first-order system `[[0, I], [−M⁻¹K, −M⁻¹D]]`, sorted by real
    /// part, largest first; `damped = false` drops `D`.
    pub fn eigenvalues(&self, damped: bool) -> [Eigenvalue; 4] {
        let [[m11, m12], [_, m22]] = self.mass;
        let det = m11 * m22 - m12 * m12;
        let inv = [[m22 / det, -m12 / det], [-m12 / det, m11 / det]];
        let mul = |a: &[[f64; 2]; 2]| {
            let mut out = [[0.0; 2]; 2];
            for i in 0..2 {
                for j in 0..2 {
                    out[i][j] = -(inv[i][0] * a[0][j] + inv[i][1] * a[1][j]);
                }
            }
            out
        };
        let mk = mul(&self.stiffness);
        let md = if damped { mul(&self.damping) } else { [[0.0; 2]; 2] };
        #[rustfmt::skip]
        let a = Matrix4::new(
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            mk[0][0], mk[0][1], md[0][0], md[0][1],
            mk[1][0], mk[1][1], md[1][0], md[1][1],
        );
        let ev = a.complex_eigenvalues();
        let mut out = [Eigenvalue { re: 0.0, im: 0.0 }; 4];
        for (o, e) in out.iter_mut().zip(ev.iter()) {
            *o = Eigenvalue { re: e.re, im: e.im };
        }
        out.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
        out
    }
}

/// What a start at rest on an equilibrium means for a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquilibriumStart {
    /// Eigenvalues of the damped linearization, largest real part first, 1/s.
    pub eigenvalues: [Eigenvalue; 4],
    /// Fastest growth rate, 1/s (≤ 0 when no mode grows; exactly 0 where the fastest real part is
    /// round-off, [`GROWTH_RATE_TOLERANCE`]).
    pub growth_rate: f64,
}

impl EquilibriumStart {
    /// Whether some mode grows: the departure is then set by round-off (docs/physics.md §9).
    pub fn is_unstable(&self) -> bool {
        self.growth_rate > 0.0
    }

    /// e-folding time `1 / growth_rate` of the fastest growing mode, s (`None` if none grows).
    pub fn e_folding_time(&self) -> Option<f64> {
        self.is_unstable().then(|| 1.0 / self.growth_rate)
    }
}

/// If `s` is at rest on a relative equilibrium, its linear stability; otherwise `None`.
pub fn equilibrium_start(model: &Model, s: &State) -> Option<EquilibriumStart> {
    let at_rest = s.theta1_dot.abs() <= EQUILIBRIUM_RATE_TOLERANCE && s.theta2_dot.abs() <= EQUILIBRIUM_RATE_TOLERANCE;
    let [g1, g2] = model.effective_potential_gradient(s.theta1, s.theta2);
    let balanced = g1.abs().max(g2.abs()) <= EQUILIBRIUM_GRADIENT_TOLERANCE * model.torque_scale();
    if !(at_rest && balanced) {
        return None;
    }
    let eigenvalues = Linearization::at(model, s.theta1, s.theta2).eigenvalues(true);
    // An undamped stable equilibrium's eigenvalues are imaginary; their computed real parts are
    // round-off (~1e-15 of their size), which is no growth.
    let scale = eigenvalues.iter().map(|e| e.re.hypot(e.im)).fold(0.0, f64::max);
    let fastest = eigenvalues[0].re;
    let growth_rate = if fastest.abs() <= GROWTH_RATE_TOLERANCE * scale { 0.0 } else { fastest };
    Some(EquilibriumStart { eigenvalues, growth_rate })
}
