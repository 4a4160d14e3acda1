//! The Jacobian of the pendulum's right-hand side, for the variational equations.

use super::{Model, State};
use crate::ode::Jacobian;

/// Relative step of the central differences (error ~1e-10 relative: ample for Lyapunov
/// exponents, which are long-time averages).
const STEP: f64 = 1e-6;

impl Jacobian<4> for Model {
    /// `∂f/∂y` for `y = [θ1, θ2, θ̇1, θ̇2]`: the rate rows are exact, the acceleration rows
    /// central differences of [`Model::accelerations`].
    fn jacobian(&self, _t: f64, y: &[f64; 4]) -> [[f64; 4]; 4] {
        let mut j = [[0.0; 4]; 4];
        j[0][2] = 1.0;
        j[1][3] = 1.0;
        for k in 0..4 {
            let h = STEP * y[k].abs().max(1.0);
            let (mut plus, mut minus) = (*y, *y);
            plus[k] += h;
            minus[k] -= h;
            let ap = self.accelerations(&State::from_array(&plus));
            let am = self.accelerations(&State::from_array(&minus));
            let width = plus[k] - minus[k];
            j[2][k] = (ap[0] - am[0]) / width;
            j[3][k] = (ap[1] - am[1]) / width;
        }
        j
    }
}
