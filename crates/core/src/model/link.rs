//! One link of the pendulum.

use super::error::{ParamError, finite};

/// A rigid link hinged at its proximal end (docs/physics.md §1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Mass `m`, kg (> 0).
    pub m: f64,
    /// Length `l` from its hinge to its tip (where the next link hangs), m (> 0).
    pub l: f64,
    /// Distance `a` of the centre of mass from the hinge, along the rod, m (0 ≤ a ≤ l).
    pub a: f64,
    /// Transverse moment of inertia `J` about the centre of mass, kg·m² (≥ 0).
    pub j: f64,
    /// Axial moment of inertia `A` about the rod's own axis, kg·m² (≥ 0; 0 for a thin rod).
    pub axial: f64,
}

impl Link {
    /// A thin uniform rod: `a = l/2`, `J = m l²/12`, `A = 0` (the report's links).
    pub fn uniform_rod(m: f64, l: f64) -> Self {
        Self { m, l, a: 0.5 * l, j: m * l * l / 12.0, axial: 0.0 }
    }

    /// Checks every field; `name` is the link's path (`link1`, `link2`).
    pub fn validate(&self, name: &str) -> Result<(), ParamError> {
        let field = |f: &str| format!("{name}.{f}");
        let Link { m, l, a, j, axial } = *self;
        for (f, v) in [("m", m), ("l", l), ("a", a), ("j", j), ("axial", axial)] {
            // The field's name is formatted only for an error: sweeps validate per point.
            if !v.is_finite() {
                finite(&field(f), v)?;
            }
        }
        if m <= 0.0 {
            return Err(ParamError::value(field("m"), m, "mass must be > 0 kg"));
        }
        if l <= 0.0 {
            return Err(ParamError::value(field("l"), l, "length must be > 0 m"));
        }
        if !(0.0..=l).contains(&a) {
            return Err(ParamError::value(
                field("a"),
                a,
                format!("centre of mass must lie on the rod, 0 ≤ a ≤ l = {l} m"),
            ));
        }
        if j < 0.0 {
            return Err(ParamError::value(field("j"), j, "inertia must be ≥ 0 kg·m²"));
        }
        if axial < 0.0 {
            return Err(ParamError::value(field("axial"), axial, "inertia must be ≥ 0 kg·m²"));
        }
        Ok(())
    }
}

impl Default for Link {
    /// The report's link with rotpend's preset numbers: a 1 kg, 1 m uniform rod.
    fn default() -> Self {
        Self::uniform_rod(1.0, 1.0)
    }
}
