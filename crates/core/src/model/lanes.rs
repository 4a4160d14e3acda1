//! The equations of motion on SIMD lanes, for ensembles ([`crate::ode::ensemble`]): the same
//! [`Model::acceleration_formula`] as the scalar right-hand side, evaluated on [`Lanes`].

use super::Model;
use crate::ode::ensemble::{LaneSystem, Lanes};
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
        let simd = y[0].simd();
        let [s1, c1, s2, c2] = sin_cos2_simd(simd, y[0].vectors(), y[1].vectors());
        let lanes = |v| Lanes::from_vectors(simd, v);
        let trig = [lanes(s1), lanes(c1), lanes(s2), lanes(c2)];
        let k = |x| Lanes::splat(simd, x);
        let [a1, a2] = self.acceleration_formula_in(k, trig, y[2], y[3], k(self.omega2));
        [y[2], y[3], a1, a2]
    }
}
