//! The state of the pendulum, and the one place where it maps to a raw vector.

/// Generalized coordinates and rates (docs/physics.md §1): absolute link angles from straight down,
/// positive towards +y of the pole frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// θ₁, rad.
    pub theta1: f64,
    /// θ₂, rad.
    pub theta2: f64,
    /// θ̇₁, rad/s.
    pub theta1_dot: f64,
    /// θ̇₂, rad/s.
    pub theta2_dot: f64,
}

impl State {
    /// `[θ1, θ2, θ̇1, θ̇2]`.
    pub fn to_array(self) -> [f64; 4] {
        [self.theta1, self.theta2, self.theta1_dot, self.theta2_dot]
    }

    /// From `[θ1, θ2, θ̇1, θ̇2]`.
    pub fn from_array(y: &[f64; 4]) -> Self {
        Self { theta1: y[0], theta2: y[1], theta1_dot: y[2], theta2_dot: y[3] }
    }

    /// The same configuration moving the other way (for reversibility checks).
    pub fn reversed(self) -> Self {
        Self { theta1_dot: -self.theta1_dot, theta2_dot: -self.theta2_dot, ..self }
    }
}

/// The state plus the running work integrals, integrated together so that the energy balance
/// `E(t) − E(0) = W_motor − W_diss` can be checked (docs/physics.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ExtendedState {
    /// The mechanical state.
    pub state: State,
    /// Work done by the pole's motor since the start, `∫ τ Ω dt`, J.
    pub motor_work: f64,
    /// Work dissipated by friction since the start, `∫ θ̇ᵀ D θ̇ dt`, J (≥ 0).
    pub dissipated_work: f64,
}

impl ExtendedState {
    /// `[θ1, θ2, θ̇1, θ̇2, W_motor, W_diss]`.
    pub fn to_array(self) -> [f64; 6] {
        let [a, b, c, d] = self.state.to_array();
        [a, b, c, d, self.motor_work, self.dissipated_work]
    }

    /// From `[θ1, θ2, θ̇1, θ̇2, W_motor, W_diss]`.
    pub fn from_array(y: &[f64; 6]) -> Self {
        Self { state: State::from_array(&[y[0], y[1], y[2], y[3]]), motor_work: y[4], dissipated_work: y[5] }
    }
}
