//! The equations of motion on SIMD lanes, for ensembles ([`crate::ode::ensemble`]): the same
//! [`Model::acceleration_formula`] as the scalar right-hand side, evaluated on [`Lanes`].

use super::Model;
use super::dynamics::Scalar;
use crate::ode::ensemble::{LaneSystem, Lanes};
use crate::trig::sin_cos2_lanes;

impl<const L: usize> Scalar for Lanes<L> {
    #[inline(always)]
    fn constant(x: f64) -> Self {
        Lanes::splat(x)
    }
}

/// The four-state model on lanes, for a constant drive without dry friction (the report's rig
/// and the sweep's hot path): lane by lane exactly [`Model`]'s `OdeSystem::rhs`, whose sines and
/// cosines come from the same kernel (`trig::sin_cos2`) and whose accelerations from the same
/// formula. A prescribed rate Ω(t) or dry friction's contact modes run the scalar solver.
impl LaneSystem<4> for Model {
    fn has_lanes(&self) -> bool {
        self.has_constant_rate() && !self.has_dry_friction
    }

    #[inline(always)]
    fn rhs_lanes<const L: usize>(&self, y: &[Lanes<L>; 4]) -> [Lanes<L>; 4] {
        let [s1, c1, s2, c2] = sin_cos2_lanes(y[0].0, y[1].0);
        let trig = [Lanes(s1), Lanes(c1), Lanes(s2), Lanes(c2)];
        let [a1, a2] = self.acceleration_formula(trig, y[2], y[3], Lanes::splat(self.omega2));
        [y[2], y[3], a1, a2]
    }
}
