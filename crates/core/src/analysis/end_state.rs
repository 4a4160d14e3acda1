//! How a run ends: at rest on a relative equilibrium, settling onto one, or still moving.
//!
//! The one definition of "ended on an equilibrium" that the run summary, the sweeps, the report
//! page and the viewer share. A state is classified by the relative equilibrium that Newton's
//! method reaches from its angles ([`nearest`]), the distance to it and the largest rate.

use crate::analysis::equilibria::{Equilibrium, nearest};
use crate::model::{Model, State};

/// Largest rate, rad/s, of a state that has come to rest: a damped pendulum at rest to the eye
/// (10⁻⁴ rad/s is a turn in about 17 hours).
pub const AT_REST_RATE: f64 = 1e-4;
/// Largest distance, rad, of a state at rest from the equilibrium it sits on.
pub const AT_REST_DISTANCE: f64 = 1e-4;
/// Largest rate, rad/s, of a state still counted as settling onto an equilibrium: within this
/// and [`SETTLING_DISTANCE`] the linearization about the equilibrium describes the motion.
pub const SETTLING_RATE: f64 = 0.05;
/// Largest distance, rad, of a state still counted as settling onto an equilibrium (≈ 3°).
pub const SETTLING_DISTANCE: f64 = 0.05;

/// Whether a state is at rest, settling or moving (the thresholds above).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "kebab-case"))]
pub enum Motion {
    /// Rates ≤ [`AT_REST_RATE`] and within [`AT_REST_DISTANCE`] of an equilibrium.
    AtRest,
    /// Rates ≤ [`SETTLING_RATE`] and within [`SETTLING_DISTANCE`] of an equilibrium, not at rest.
    Settling,
    /// Anything else.
    Moving,
}

impl Motion {
    /// `at-rest`, `settling` or `moving`.
    pub fn name(self) -> &'static str {
        match self {
            Motion::AtRest => "at-rest",
            Motion::Settling => "settling",
            Motion::Moving => "moving",
        }
    }
}

/// The equilibrium a state is at rest on or settling onto.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearEquilibrium {
    /// The equilibrium, angles in (−π, π].
    pub equilibrium: Equilibrium,
    /// Whole turns `(n1, n2)` between the state's angles and the equilibrium's.
    pub turns: [i64; 2],
    /// Distance of the state's angles from it, rad (the larger wrapped difference).
    pub distance: f64,
}

/// How a state stands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndState {
    /// At rest, settling or moving.
    pub motion: Motion,
    /// Largest of |θ̇₁|, |θ̇₂|, rad/s.
    pub max_rate: f64,
    /// The equilibrium when `motion` is not [`Motion::Moving`].
    pub near: Option<NearEquilibrium>,
}

/// Classifies a state (usually a run's last) against the thresholds of this module.
pub fn classify_end(model: &Model, s: &State) -> EndState {
    let max_rate = s.theta1_dot.abs().max(s.theta2_dot.abs());
    let moving = EndState { motion: Motion::Moving, max_rate, near: None };
    if max_rate > SETTLING_RATE {
        return moving;
    }
    let Some((equilibrium, turns, distance)) = nearest(model, s) else { return moving };
    let motion = if max_rate <= AT_REST_RATE && distance <= AT_REST_DISTANCE {
        Motion::AtRest
    } else if distance <= SETTLING_DISTANCE {
        Motion::Settling
    } else {
        return moving;
    };
    EndState { motion, max_rate, near: Some(NearEquilibrium { equilibrium, turns, distance }) }
}

/// The end of a run of `model` with the pole at `final_rate` (rad/s): against `model` itself for
/// a constant Ω, otherwise against the relative equilibria of that rate held fixed; for a free pole
/// without torque their kinds are those at fixed L_z
/// ([`super::equilibria::classify_at_fixed_momentum`]).
pub fn classify_end_at(model: &Model, s: &State, final_rate: f64) -> EndState {
    if model.has_constant_rate() {
        return classify_end(model, s);
    }
    let frozen = model.frozen_at(final_rate);
    let mut end = classify_end(&frozen, s);
    if let crate::model::PoleDrive::Free { inertia, torque: crate::model::TorqueLaw::None } = model.drive()
        && let Some(near) = &mut end.near
    {
        let eq = &mut near.equilibrium;
        eq.kind = super::equilibria::classify_at_fixed_momentum(&frozen, eq.theta1, eq.theta2, *inertia);
    }
    end
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::analysis::equilibria::EquilibriumKind;
    use crate::model::ModelParams;

    /// The stable tilted equilibrium at Ω = π (docs/physics.md §7).
    const TILTED: (f64, f64) = (0.6861586314, 0.8516059023);

    fn model_at_pi() -> Model {
        ModelParams { pole_rate: PI, ..ModelParams::default() }.validate().unwrap_or_else(|e| panic!("{e}"))
    }

    fn state(theta1: f64, theta2: f64, rate: f64) -> State {
        State { theta1, theta2, theta1_dot: rate, theta2_dot: -rate }
    }

    #[test]
    fn at_rest_on_the_tilted_equilibrium_with_turns() {
        let m = model_at_pi();
        let e = classify_end(&m, &state(TILTED.0 + 2.0 * std::f64::consts::TAU, TILTED.1 + 1e-6, 1e-6));
        assert_eq!(e.motion, Motion::AtRest);
        let near = e.near.unwrap_or_else(|| panic!("an equilibrium"));
        assert_eq!(near.equilibrium.kind, EquilibriumKind::Stable);
        assert_eq!(near.turns, [2, 0]);
        assert!(near.distance < 2e-6);
    }

    #[test]
    fn settling_when_close_but_not_yet_still() {
        let m = model_at_pi();
        // Close in angle, rate above the at-rest threshold.
        let e = classify_end(&m, &state(TILTED.0, TILTED.1, 0.01));
        assert_eq!(e.motion, Motion::Settling);
        // Still in angle but 0.02 rad away.
        let e = classify_end(&m, &state(TILTED.0 + 0.02, TILTED.1, 0.0));
        assert_eq!(e.motion, Motion::Settling);
        assert!((e.near.map_or(0.0, |n| n.distance) - 0.02).abs() < 1e-9);
    }

    #[test]
    fn moving_when_fast_or_far() {
        let m = model_at_pi();
        let fast = classify_end(&m, &state(TILTED.0, TILTED.1, 0.5));
        assert_eq!((fast.motion, fast.near), (Motion::Moving, None));
        let far = classify_end(&m, &state(TILTED.0 + 0.3, TILTED.1 - 0.2, 0.0));
        assert_eq!(far.motion, Motion::Moving);
    }

    #[test]
    fn unstable_equilibria_are_recognised_too() {
        // At rest exactly inverted: a maximum of U.
        let e = classify_end(&model_at_pi(), &state(PI, -PI, 0.0));
        assert_eq!(e.motion, Motion::AtRest);
        assert_eq!(e.near.map(|n| n.equilibrium.kind), Some(EquilibriumKind::Maximum));
    }

    #[test]
    fn thresholds_are_ordered() {
        const { assert!(AT_REST_RATE < SETTLING_RATE && AT_REST_DISTANCE < SETTLING_DISTANCE) };
    }
}
