//! Joint friction: the Rayleigh dissipation function `F = ½ θ̇ᵀ D θ̇` (docs/physics.md §5).

use super::error::{ParamError, finite};

/// Relative tolerance on symmetry and on the sign of the smallest eigenvalue of `D`.
const PSD_TOLERANCE: f64 = 1e-12;

/// The damping model; each form gives a symmetric positive semi-definite matrix `D` (N·m·s/rad)
/// with generalized forces `Q = −D θ̇`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damping {
    /// The report's form `F = ½(c1 θ̇1² + c2 θ̇2² + c12 θ̇1 θ̇2)`: `D = [[c1, c12/2], [c12/2, c2]]`.
    Absolute {
        /// On θ̇1, N·m·s/rad.
        c1: f64,
        /// On θ̇2, N·m·s/rad.
        c2: f64,
        /// Cross term, N·m·s/rad.
        c12: f64,
    },
    /// Viscous friction in each hinge on its relative rate: `c1` in the pole–link-1 hinge, `c2` in
    /// the link-1–link-2 hinge: `D = [[c1 + c2, −c2], [−c2, c2]]`.
    Joint {
        /// Pole–link-1 hinge, N·m·s/rad.
        c1: f64,
        /// Link-1–link-2 hinge, N·m·s/rad.
        c2: f64,
    },
    /// `D` given directly (symmetric positive semi-definite).
    Matrix([[f64; 2]; 2]),
}

impl Default for Damping {
    /// No friction.
    fn default() -> Self {
        Damping::Absolute { c1: 0.0, c2: 0.0, c12: 0.0 }
    }
}

impl Damping {
    /// The matrix `D`, N·m·s/rad.
    pub fn matrix(&self) -> [[f64; 2]; 2] {
        match *self {
            Damping::Absolute { c1, c2, c12 } => [[c1, 0.5 * c12], [0.5 * c12, c2]],
            Damping::Joint { c1, c2 } => [[c1 + c2, -c2], [-c2, c2]],
            Damping::Matrix(d) => d,
        }
    }

    /// The form's name as used in scenario files.
    pub fn kind(&self) -> &'static str {
        match self {
            Damping::Absolute { .. } => "absolute",
            Damping::Joint { .. } => "joint",
            Damping::Matrix(_) => "matrix",
        }
    }

    /// Checks that every coefficient is finite and `D` is symmetric positive semi-definite.
    pub fn validate(&self) -> Result<(), ParamError> {
        let nonneg = |field: &str, v: f64| {
            finite(field, v)?;
            if v < 0.0 { Err(ParamError::value(field, v, "must be ≥ 0 N·m·s/rad")) } else { Ok(()) }
        };
        match *self {
            Damping::Absolute { c1, c2, c12 } => {
                nonneg("damping.c1", c1)?;
                nonneg("damping.c2", c2)?;
                finite("damping.c12", c12)?;
                if c12 * c12 > 4.0 * c1 * c2 * (1.0 + PSD_TOLERANCE) {
                    return Err(ParamError::value(
                        "damping.c12",
                        c12,
                        format!("c12² ≤ 4 c1 c2 is needed for non-negative dissipation (c1 = {c1}, c2 = {c2})"),
                    ));
                }
            }
            Damping::Joint { c1, c2 } => {
                nonneg("damping.c1", c1)?;
                nonneg("damping.c2", c2)?;
            }
            Damping::Matrix(d) => {
                for v in d.iter().flatten() {
                    finite("damping.matrix", *v)?;
                }
                let scale = d.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
                if (d[0][1] - d[1][0]).abs() > PSD_TOLERANCE * scale {
                    return Err(ParamError::new(
                        "damping.matrix",
                        format!("must be symmetric (got {})", matrix_text(&d)),
                    ));
                }
                let det = d[0][0] * d[1][1] - d[0][1] * d[1][0];
                if d[0][0] < 0.0 || d[1][1] < 0.0 || det < -PSD_TOLERANCE * scale * scale {
                    return Err(ParamError::new(
                        "damping.matrix",
                        format!("must be positive semi-definite (got {})", matrix_text(&d)),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// `[[a, b], [c, d]]`, as the matrix is written in a scenario file.
fn matrix_text(d: &[[f64; 2]; 2]) -> String {
    format!("[[{}, {}], [{}, {}]]", d[0][0], d[0][1], d[1][0], d[1][1])
}
