//! Relative equilibria: where `∂U/∂q = 0`, and what kind they are (docs/physics.md §7).

use std::f64::consts::{PI, TAU};

use crate::model::{Model, State};

/// Relative tolerance (to [`Model::torque_scale`]) on `|∂U/∂q|` at a converged equilibrium.
pub const GRADIENT_TOLERANCE: f64 = 1e-12;
/// Relative tolerance on the Hessian's eigenvalues below which an equilibrium is degenerate.
pub const DEGENERACY_TOLERANCE: f64 = 1e-9;

/// The kind of a relative equilibrium, from the eigenvalues of `K = Hess U`. Without damping
/// there is no gyroscopic term, so an equilibrium is stable exactly when `K` is positive definite.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "lowercase"))]
pub enum EquilibriumKind {
    /// A minimum of U: stable.
    Stable,
    /// One direction up, one down: unstable.
    Saddle,
    /// A maximum of U: unstable.
    Maximum,
    /// An eigenvalue of K is (numerically) zero: a bifurcation point.
    Degenerate,
}

impl EquilibriumKind {
    /// Lowercase name (`stable`, `saddle`, `maximum`, `degenerate`).
    pub fn name(self) -> &'static str {
        match self {
            EquilibriumKind::Stable => "stable",
            EquilibriumKind::Saddle => "saddle",
            EquilibriumKind::Maximum => "maximum",
            EquilibriumKind::Degenerate => "degenerate",
        }
    }
}

/// A relative equilibrium.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    /// θ₁*, rad, in (−π, π].
    pub theta1: f64,
    /// θ₂*, rad, in (−π, π].
    pub theta2: f64,
    /// Its kind.
    pub kind: EquilibriumKind,
    /// U at the equilibrium, J.
    pub effective_potential: f64,
}

/// `x` wrapped into (−π, π].
pub fn wrap_angle(x: f64) -> f64 {
    let y = x - TAU * ((x + PI) / TAU).floor();
    if y <= -PI { y + TAU } else { y }
}

/// Eigenvalues of a symmetric 2×2 matrix, ascending.
pub fn symmetric_eigenvalues(k: [[f64; 2]; 2]) -> [f64; 2] {
    let mean = 0.5 * (k[0][0] + k[1][1]);
    let radius = (0.25 * (k[0][0] - k[1][1]).powi(2) + k[0][1] * k[0][1]).sqrt();
    [mean - radius, mean + radius]
}

/// The kind of the equilibrium at `(theta1, theta2)`.
pub fn classify(model: &Model, theta1: f64, theta2: f64) -> EquilibriumKind {
    kind_of(model, model.effective_potential_hessian(theta1, theta2))
}

/// The kind of a relative equilibrium `(theta1, theta2)` of `model`'s rate Ω when the pole turns
/// freely without torque, with inertia `pole_inertia` (kg·m²): then L_z, not Ω, is fixed, and
/// stability is that of `U_L = V + L_z²/(2 (Ip + Izz))`, whose Hessian at the equilibrium is
/// `K + Ω²/(Ip + Izz) ∇Izz ∇Izzᵀ` (docs/physics.md §10): a saddle of U may be stable here.
pub fn classify_at_fixed_momentum(model: &Model, theta1: f64, theta2: f64, pole_inertia: f64) -> EquilibriumKind {
    let mut k = model.effective_potential_hessian(theta1, theta2);
    let s = State { theta1, theta2, theta1_dot: 1.0, theta2_dot: 0.0 };
    let gradient = [model.izz_rate(&s), model.izz_rate(&State { theta1_dot: 0.0, theta2_dot: 1.0, ..s })];
    let weight = model.pole_rate() * model.pole_rate() / (pole_inertia + model.izz(theta1, theta2));
    for i in 0..2 {
        for j in 0..2 {
            k[i][j] += weight * gradient[i] * gradient[j];
        }
    }
    kind_of(model, k)
}

fn kind_of(model: &Model, k: [[f64; 2]; 2]) -> EquilibriumKind {
    let [lo, hi] = symmetric_eigenvalues(k);
    let tol = DEGENERACY_TOLERANCE * model.torque_scale();
    if lo.abs() <= tol || hi.abs() <= tol {
        EquilibriumKind::Degenerate
    } else if lo > 0.0 {
        EquilibriumKind::Stable
    } else if hi < 0.0 {
        EquilibriumKind::Maximum
    } else {
        EquilibriumKind::Saddle
    }
}

/// Newton's method on `∂U/∂q = 0` from `(theta1, theta2)`; the equilibrium it converges to, with
/// angles wrapped into (−π, π], or `None` if it does not converge within 60 iterations.
pub fn refine(model: &Model, theta1: f64, theta2: f64) -> Option<Equilibrium> {
    let (mut x1, mut x2) = (theta1, theta2);
    let tol = GRADIENT_TOLERANCE * model.torque_scale();
    for _ in 0..60 {
        let [g1, g2] = model.effective_potential_gradient(x1, x2);
        if g1.abs().max(g2.abs()) <= tol {
            (x1, x2) = polish(model, x1, x2);
            let snap = |x: f64| {
                // Land exactly on 0 and π when Newton ends within round-off of them.
                let w = wrap_angle(x);
                if w.abs() < 1e-13 {
                    0.0
                } else if (w.abs() - PI).abs() < 1e-13 {
                    PI
                } else {
                    w
                }
            };
            let (t1, t2) = (snap(x1), snap(x2));
            return Some(Equilibrium {
                theta1: t1,
                theta2: t2,
                kind: classify(model, t1, t2),
                effective_potential: model.effective_potential(t1, t2),
            });
        }
        let [[a, b], [_, d]] = model.effective_potential_hessian(x1, x2);
        let det = a * d - b * b;
        if det.abs() < f64::MIN_POSITIVE || !det.is_finite() {
            return None;
        }
        let (dx1, dx2) = ((d * g1 - b * g2) / det, (a * g2 - b * g1) / det);
        // Damp long steps: stay in the basin we started in.
        let len = dx1.abs().max(dx2.abs());
        let f = if len > 0.5 { 0.5 / len } else { 1.0 };
        x1 -= f * dx1;
        x2 -= f * dx2;
    }
    None
}

/// Most Newton steps [`polish`] takes.
const POLISH_STEPS: usize = 20;

/// Newton steps past a small gradient, for as long as they shrink. Near a degenerate
/// equilibrium (close to a fold or a pitchfork) `|∇U| ≤ tol` leaves the position loose along
/// the soft direction by about √(tol/U‴), far more than [`SAME_EQUILIBRIUM`], so that one
/// equilibrium reached from two seeds would count twice; Newton's method still converges there.
fn polish(model: &Model, mut x1: f64, mut x2: f64) -> (f64, f64) {
    let mut last = f64::INFINITY;
    for _ in 0..POLISH_STEPS {
        let [g1, g2] = model.effective_potential_gradient(x1, x2);
        let [[a, b], [_, d]] = model.effective_potential_hessian(x1, x2);
        let det = a * d - b * b;
        let (dx1, dx2) = ((d * g1 - b * g2) / det, (a * g2 - b * g1) / det);
        let len = dx1.abs().max(dx2.abs());
        if !(len < last && len < SAME_EQUILIBRIUM.sqrt()) {
            break;
        }
        x1 -= dx1;
        x2 -= dx2;
        last = len;
    }
    (x1, x2)
}

/// Seeds per angle of the grid from which [`find_all`] starts Newton's method.
pub const SEED_GRID: usize = 24;
/// Two equilibria closer than this (rad, on the torus) are the same.
pub const SAME_EQUILIBRIUM: f64 = 1e-7;

/// Distance of two points on the torus, rad (largest of the wrapped differences).
pub fn torus_distance(a: (f64, f64), b: (f64, f64)) -> f64 {
    wrap_angle(a.0 - b.0).abs().max(wrap_angle(a.1 - b.1).abs())
}

/// Every relative equilibrium on the torus, found without a starting guess: the four states
/// (mπ, nπ), which are equilibria at every spin without a hub offset (with one, Newton's method
/// starts from them), and Newton's method from a [`SEED_GRID`]² grid of starts, duplicates
/// merged. Sorted by (θ₁, θ₂).
pub fn find_all(model: &Model) -> Vec<Equilibrium> {
    let mut found: Vec<Equilibrium> = Vec::new();
    let mut add = |eq: Equilibrium| {
        if !found.iter().any(|f| torus_distance((f.theta1, f.theta2), (eq.theta1, eq.theta2)) < SAME_EQUILIBRIUM) {
            found.push(eq);
        }
    };
    let tol = GRADIENT_TOLERANCE * model.torque_scale();
    for (a, b) in [(0.0, 0.0), (0.0, PI), (PI, 0.0), (PI, PI)] {
        // Exact equilibria at every spin without a hub offset; with one (and Ω ≠ 0) they are
        // not, and serve as seeds.
        let [g1, g2] = model.effective_potential_gradient(a, b);
        if g1.abs().max(g2.abs()) <= tol {
            add(Equilibrium {
                theta1: a,
                theta2: b,
                kind: classify(model, a, b),
                effective_potential: model.effective_potential(a, b),
            });
        } else if let Some(eq) = refine(model, a, b) {
            add(eq);
        }
    }
    for i in 0..SEED_GRID {
        for j in 0..SEED_GRID {
            // Cell centres, so no seed sits on a symmetry line.
            let t1 = -PI + TAU * (i as f64 + 0.5) / SEED_GRID as f64;
            let t2 = -PI + TAU * (j as f64 + 0.5) / SEED_GRID as f64;
            if let Some(eq) = refine(model, t1, t2) {
                add(eq);
            }
        }
    }
    found.sort_by(|a, b| a.theta1.total_cmp(&b.theta1).then(a.theta2.total_cmp(&b.theta2)));
    found
}

/// The relative equilibrium Newton's method reaches from a state's angles, the whole turns
/// `(n1, n2)` between the state's angles and it, and the distance (rad, largest of the two
/// wrapped differences). [`crate::analysis::end_state`] builds on it.
pub fn nearest(model: &Model, s: &State) -> Option<(Equilibrium, [i64; 2], f64)> {
    let eq = refine(model, s.theta1, s.theta2)?;
    let d1 = wrap_angle(s.theta1 - eq.theta1);
    let d2 = wrap_angle(s.theta2 - eq.theta2);
    let turns = |x: f64, e: f64| ((x - e) / TAU).round() as i64;
    Some((eq, [turns(s.theta1, eq.theta1), turns(s.theta2, eq.theta2)], d1.abs().max(d2.abs())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelParams;

    fn model(pole_rate: f64) -> Model {
        ModelParams { pole_rate, ..ModelParams::default() }.validate().unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn equilibria_of_the_report_model() {
        // Ω = 0 and π: docs/physics.md §7.
        let at0 = find_all(&model(0.0));
        assert_eq!(at0.len(), 4);
        assert_eq!(at0.iter().filter(|e| e.kind == EquilibriumKind::Stable).count(), 1);
        let at_pi = find_all(&model(PI));
        assert_eq!(at_pi.len(), 6, "{at_pi:?}");
        let stable: Vec<_> = at_pi.iter().filter(|e| e.kind == EquilibriumKind::Stable).collect();
        assert_eq!(stable.len(), 2);
        for e in stable {
            assert!((e.theta1.abs() - 0.6861586314).abs() < 1e-9 && (e.theta2.abs() - 0.8516059023).abs() < 1e-9);
        }
        // Hessian kinds agree with the linearization's eigenvalues.
        for e in at_pi {
            let ev =
                crate::analysis::linear_stability::Linearization::at(&model(PI), e.theta1, e.theta2).eigenvalues(false);
            let growing = ev.iter().filter(|l| l.re > 1e-6).count();
            let expected = match e.kind {
                EquilibriumKind::Stable => 0,
                EquilibriumKind::Saddle => 1,
                EquilibriumKind::Maximum => 2,
                EquilibriumKind::Degenerate => continue,
            };
            assert_eq!(growing, expected, "{e:?}: {ev:?}");
        }
    }

    #[test]
    fn wrapping() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(3.0 * PI + 0.1) - (-PI + 0.1)).abs() < 1e-12);
        assert!((wrap_angle(-0.3) + 0.3).abs() < 1e-15);
    }

    #[test]
    fn the_tilted_pair_at_pi() {
        // docs/physics.md §7: ±(0.6861586314, 0.8516059023) at Ω = π, stable; (0, 0) a saddle there.
        let m = model(PI);
        let eq = refine(&m, 0.7, 0.8).unwrap_or_else(|| panic!("converges"));
        assert!((eq.theta1 - 0.6861586314).abs() < 1e-9 && (eq.theta2 - 0.8516059023).abs() < 1e-9);
        assert_eq!(eq.kind, EquilibriumKind::Stable);
        assert_eq!(classify(&m, 0.0, 0.0), EquilibriumKind::Saddle);
        assert_eq!(classify(&m, PI, PI), EquilibriumKind::Maximum);
        assert_eq!(classify(&model(0.0), 0.0, 0.0), EquilibriumKind::Stable);
    }
}
