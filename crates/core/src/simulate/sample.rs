//! One instant of a run: the record that the CSV's rows, the animation's frames and the viewer's
//! plots are all made of.

use crate::model::{Energies, ExtendedState, Model, State};

/// Everything known at one instant of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// The state.
    pub state: State,
    /// `[θ̈1, θ̈2]`, rad/s².
    pub accelerations: [f64; 2],
    /// Energies, J (with a free pole's ½ Ip Ω²).
    pub energies: Energies,
    /// Pole angle φ(t) = φ(t0) + ∫ Ω dt, rad (φ(0) = 0 for a run from t = 0).
    pub pole_angle: f64,
    /// Pole rate Ω(t), rad/s.
    pub pole_rate: f64,
    /// Angular momentum about the pole axis, `L_z = (Ip + Izz) Ω`, kg·m²/s.
    pub angular_momentum: f64,
    /// The drive's torque on the pole, N·m: what a prescribed drive needs, or a free pole's
    /// torque law (docs/physics.md §10).
    pub motor_torque: f64,
    /// Motor power `τ Ω`, W.
    pub motor_power: f64,
    /// Motor work since the run's start, J.
    pub motor_work: f64,
    /// Dissipated work since the run's start (viscous and dry friction), J.
    pub dissipated_work: f64,
    /// Whether each hinge sticks (dry friction, docs/physics.md §11).
    pub stuck: [bool; 2],
}

impl Sample {
    /// The sample at time `t` of `model` (in its current contact mode) with the pole at angle
    /// `pole_angle` turning at `pole_rate`.
    pub(crate) fn at(model: &Model, t: f64, x: &ExtendedState, pole_angle: f64, pole_rate: f64) -> Self {
        let s = &x.state;
        let stuck = [model.contact().is_stuck(0), model.contact().is_stuck(1)];
        if model.has_constant_rate() && !model.has_dry_friction() {
            // The report's rig, computed exactly as it always was.
            return Self {
                t,
                state: *s,
                accelerations: model.accelerations(s),
                energies: model.energies(s),
                pole_angle,
                pole_rate,
                angular_momentum: model.axial_angular_momentum(s),
                motor_torque: model.motor_torque(s),
                motor_power: model.motor_power(s),
                motor_work: x.motor_work,
                dissipated_work: x.dissipated_work,
                stuck,
            };
        }
        let motor_torque = model.drive_torque(t, s, pole_rate);
        Self {
            t,
            state: *s,
            accelerations: model.accelerations_at(s, pole_rate),
            energies: model.energies_at(s, pole_rate),
            pole_angle,
            pole_rate,
            angular_momentum: model.angular_momentum(s, pole_rate),
            motor_torque,
            motor_power: motor_torque * pole_rate,
            motor_work: x.motor_work,
            dissipated_work: x.dissipated_work,
            stuck,
        }
    }
}
