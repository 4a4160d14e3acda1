//! The equations of motion on SIMD lanes, for ensembles ([`crate::ode::ensemble`]): the same
//! [`Model::acceleration_formula`] as the scalar right-hand side, evaluated on [`Lanes`].

use super::Model;
use crate::arith::{Arithmetic, Constants};
use crate::ode::ensemble::{LaneSystem, Lanes, Splat};
use crate::trig::sin_cos2_simd;

/// The four-state model on lanes, for a constant drive without dry friction (the report's rig
/// and the sweep's hot path): lane by lane exactly [`Model`]'s `OdeSystem::rhs`, whose sines and
/// cosines come from the same kernel (`trig::sin_cos2`) and whose accelerations from the same
/// formula. A prescribed rate Ω(t) or dry friction's contact modes run the scalar solver.
impl LaneSystem<4> for Model {
    fn has_lanes(&self) -> bool {
        self.has_constant_rate() && !self.has_dry_friction
    }

    #[inline(always)]
    fn rhs_lanes<S: pulp::Simd>(&self, y: &[Lanes<S>; 4]) -> [Lanes<S>; 4] {
        let k = Splat(y[0].simd());
        let trig = sin_cos2_simd(y[0], y[1]);
        let [a1, a2] = self.acceleration_formula_in(k, trig, y[2], y[3], k.of(self.omega2));
        [y[2], y[3], a1, a2]
    }
}

/// The formulas' multiply–adds on lanes: [`Lanes::mul_add`], each lane rounded as the scalar
/// solver's (`crate::arith`).
impl<S: pulp::Simd, const R: usize> Arithmetic for Lanes<S, R> {
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        Lanes::mul_add(self, a, b)
    }

    #[inline(always)]
    fn neg_mul_add(self, a: Self, b: Self) -> Self {
        Lanes::neg_mul_add(self, a, b)
    }
}

/// Lanes make their constants with the instruction set's token.
impl<S: pulp::Simd, const R: usize> Constants<Lanes<S, R>> for Splat<S> {
    #[inline(always)]
    fn of(self, x: f64) -> Lanes<S, R> {
        Lanes::splat(self.0, x)
    }
}

impl Model {
    /// [`crate::ode::ensemble::solve_ensemble`] of this model: each trajectory's end state,
    /// bit for bit the scalar solver's, computed on the CPU's SIMD lanes. Compiled here once
    /// (a generic call is compiled again in every crate that makes it).
    pub fn solve_on_lanes(
        &self,
        trajectories: &[crate::ode::ensemble::Trajectory<4>],
        options: crate::ode::SolverOptions,
    ) -> Vec<Result<[f64; 4], crate::ode::SolveError>> {
        crate::ode::ensemble::solve_ensemble(self, trajectories, options)
    }
}
