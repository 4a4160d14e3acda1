//! Equilibrium branches as the pole rate Ω varies: continuation with detection of the points
//! where an equilibrium changes stability (det K = 0) and the branches born there: pitchforks
//! (docs/physics.md §7) and, once a hub offset breaks the θ → −θ symmetry, saddle-node folds where two
//! equilibria are born or annihilate together (docs/physics.md §10).

use super::equilibria::{Equilibrium, EquilibriumKind, classify, find_all, refine, torus_distance, wrap_angle};
use crate::model::{Model, ModelParams, ParamError};

/// Bisection on Ω stops below this interval, rad/s.
const CRITICAL_TOLERANCE: f64 = 1e-13;
/// A continuation step may move an equilibrium at most this far, rad; farther means it was lost.
const MAX_JUMP: f64 = 0.5;
/// Two equilibria that appear (or vanish) together within this distance, rad, with det K of
/// opposite signs, are the two halves of a fold: near one they separate like √|Ω − Ω*|, so a
/// whole step may carry them apart farther than [`MAX_JUMP`].
const FOLD_PAIR: f64 = 2.0 * MAX_JUMP;
/// Newton's method on the fold system stops when its step in θ (rad) and in Ω² (relative) falls
/// below this.
const FOLD_STEP_TOLERANCE: f64 = 1e-13;
/// Relative residual (to [`Model::torque_scale`], and its square for det K) a located fold must
/// reach.
const FOLD_RESIDUAL: f64 = 1e-11;
/// Step of the central differences of det K in θ inside the fold system's Jacobian, rad (only
/// the convergence rate depends on it; the residual is exact).
const FOLD_FD_STEP: f64 = 1e-6;

/// One point of a branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchPoint {
    /// Ω, rad/s.
    pub pole_rate: f64,
    /// The equilibrium there.
    pub equilibrium: Equilibrium,
}

/// What happens at a critical point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "lowercase"))]
pub enum CriticalKind {
    /// An equilibrium changes stability and continues through (det K changes sign along it);
    /// with the θ → −θ symmetry of a rig without hub offset, a mirror pair of branches is born.
    Pitchfork,
    /// A saddle-node: two equilibria (det K of opposite signs) meet and annihilate, or are born
    /// together; the branch turns back in Ω. Generic once a hub offset breaks the symmetry.
    Fold,
}

impl CriticalKind {
    /// Lowercase name (`pitchfork`, `fold`).
    pub fn name(self) -> &'static str {
        match self {
            CriticalKind::Pitchfork => "pitchfork",
            CriticalKind::Fold => "fold",
        }
    }
}

/// A point where an equilibrium changes stability (det K = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalPoint {
    /// Ω at which det K = 0, rad/s.
    pub pole_rate: f64,
    /// The equilibrium that changes stability, rad.
    pub theta1: f64,
    /// rad.
    pub theta2: f64,
    /// A pitchfork or a fold.
    pub kind: CriticalKind,
    /// For a pitchfork, the equilibrium's kind just below; for a fold, the kind of the
    /// equilibrium on `branch` (one of the two that meet, on the side of Ω where they exist).
    pub kind_below: EquilibriumKind,
    /// For a pitchfork, its kind just above; for a fold, the kind of the one on `partner`.
    pub kind_above: EquilibriumKind,
    /// Index of the branch it lies on.
    pub branch: usize,
    /// For a fold, the other branch that meets it there.
    pub partner: Option<usize>,
}

/// All branches between two spins.
#[derive(Debug, Clone, Default)]
pub struct Bifurcation {
    /// Each branch, its points in order of Ω.
    pub branches: Vec<Vec<BranchPoint>>,
    /// Where stability changes, in order of Ω.
    pub critical: Vec<CriticalPoint>,
}

impl Bifurcation {
    /// How many equilibria exist at grid step `k` (counting the branches that have a point there).
    pub fn count_at(&self, pole_rate: f64) -> usize {
        self.branches.iter().filter(|b| b.iter().any(|p| p.pole_rate == pole_rate)).count()
    }
}

fn model_at(base: &ModelParams, pole_rate: f64) -> Result<Model, ParamError> {
    ModelParams { pole_rate, ..base.clone() }.validate()
}

fn det_k(model: &Model, t1: f64, t2: f64) -> f64 {
    let [[a, b], [_, d]] = model.effective_potential_hessian(t1, t2);
    a * d - b * b
}

/// Follows every equilibrium of `base` from Ω = `from` to `to` in `steps` equal steps.
///
/// At each step every equilibrium is found afresh ([`find_all`]) and each branch continues to
/// the one nearest its secant predictor (one-to-one, nearest pairs first). A sign change of
/// det K along a branch is located by bisection on Ω (to about 1e-13 rad/s): a pitchfork. Two
/// branches that end together, or two equilibria that appear together, with det K of opposite
/// signs, are the halves of a fold: it is located by Newton's method on `∇U = 0, det K = 0` for
/// `(θ1, θ2, Ω)`, and the branches end (or start) there. Any other equilibrium
/// that no branch claims starts a new branch, rooted at the critical point of this step it is
/// nearest to (the pitchfork it was born in), if any. A fold whose pair is born and dies within
/// one step is not seen: take more steps.
pub fn continue_branches(base: &ModelParams, from: f64, to: f64, steps: usize) -> Result<Bifurcation, ParamError> {
    let steps = steps.max(1);
    let omega = |k: usize| from + (to - from) * k as f64 / steps as f64;
    let potential = Potential::new(base)?;
    let mut out = Bifurcation::default();
    let start = model_at(base, omega(0))?;
    let mut active: Vec<usize> = Vec::new();
    for eq in find_all(&start) {
        out.branches.push(vec![BranchPoint { pole_rate: omega(0), equilibrium: eq }]);
        active.push(out.branches.len() - 1);
    }
    for k in 1..=steps {
        let (w0, w1) = (omega(k - 1), omega(k));
        let (prev_model, model) = (model_at(base, w0)?, model_at(base, w1)?);
        let found = find_all(&model);
        let pairs = nearest_pairs(&out.branches, &active, &found, w1);
        let (mut branch_done, mut eq_taken) = (Vec::new(), vec![false; found.len()]);
        let mut next_active = Vec::new();
        let mut critical_here = Vec::new();
        for (_, b, i) in pairs {
            if branch_done.contains(&b) || eq_taken[i] {
                continue;
            }
            branch_done.push(b);
            eq_taken[i] = true;
            let last = out.branches[b][out.branches[b].len() - 1];
            let eq = found[i];
            // A branch's first point may be its birth at a critical point (det K = 0 there).
            let born_here = last.equilibrium.kind == EquilibriumKind::Degenerate;
            let d0 = det_k(&prev_model, last.equilibrium.theta1, last.equilibrium.theta2);
            let d1 = det_k(&model, eq.theta1, eq.theta2);
            if !born_here && d0 != 0.0 && d1 != 0.0 && d0.signum() != d1.signum() {
                let c = locate(base, b, last, w1)?;
                critical_here.push(c);
                out.critical.push(c);
            }
            out.branches[b].push(BranchPoint { pole_rate: w1, equilibrium: eq });
            next_active.push(b);
        }
        // Branches that found no equilibrium at w1: pairs of them ended in a fold.
        let ended: Vec<(usize, Equilibrium, f64)> = active
            .iter()
            .filter(|b| !branch_done.contains(b))
            .map(|&b| {
                let e = out.branches[b][out.branches[b].len() - 1].equilibrium;
                (b, e, det_k(&prev_model, e.theta1, e.theta2))
            })
            .collect();
        for (x, y) in fold_pairs(&ended) {
            let ((b, eb, _), (c, ec, _)) = (ended[x], ended[y]);
            let Some(fold) = locate_fold(&potential, midpoint(&eb, &ec), (w0, w1)) else { continue };
            let point = fold.critical(b, Some(c), eb.kind, ec.kind);
            out.critical.push(point);
            for branch in [b, c] {
                out.branches[branch].push(fold.branch_point());
            }
        }
        // Equilibria no branch claimed: a pitchfork's children, the two halves of a fold, or
        // (if neither) a branch entering the torus of seeds unannounced.
        let unclaimed: Vec<Equilibrium> =
            found.iter().zip(&eq_taken).filter(|(_, taken)| !**taken).map(|(eq, _)| *eq).collect();
        let (children, rest): (Vec<Equilibrium>, Vec<Equilibrium>) =
            unclaimed.into_iter().partition(|eq| nearest_critical(&critical_here, eq).is_some());
        for eq in children {
            out.branches.push(new_branch(base, nearest_critical(&critical_here, &eq), eq, w1)?);
            next_active.push(out.branches.len() - 1);
        }
        let born: Vec<(usize, Equilibrium, f64)> =
            rest.iter().enumerate().map(|(i, e)| (i, *e, det_k(&model, e.theta1, e.theta2))).collect();
        let mut rooted = vec![false; born.len()];
        for (x, y) in fold_pairs(&born) {
            let (eb, ec) = (born[x].1, born[y].1);
            let Some(fold) = locate_fold(&potential, midpoint(&eb, &ec), (w0, w1)) else { continue };
            let (b, c) = (out.branches.len(), out.branches.len() + 1);
            let point = fold.critical(b, Some(c), eb.kind, ec.kind);
            for eq in [eb, ec] {
                out.branches.push(new_branch(base, Some(&point), eq, w1)?);
                next_active.push(out.branches.len() - 1);
            }
            out.critical.push(point);
            rooted[x] = true;
            rooted[y] = true;
        }
        for (eq, _) in born.iter().map(|(_, e, _)| e).zip(&rooted).filter(|(_, r)| !**r) {
            out.branches.push(new_branch(base, None, *eq, w1)?);
            next_active.push(out.branches.len() - 1);
        }
        active = next_active;
    }
    out.critical.sort_by(|a, b| a.pole_rate.total_cmp(&b.pole_rate));
    Ok(out)
}

/// The critical point of this step nearest to `eq` within [`MAX_JUMP`] (the pitchfork it was
/// born in), if any.
fn nearest_critical<'a>(critical_here: &'a [CriticalPoint], eq: &Equilibrium) -> Option<&'a CriticalPoint> {
    critical_here
        .iter()
        .map(|c| (torus_distance((c.theta1, c.theta2), (eq.theta1, eq.theta2)), c))
        .filter(|(d, _)| *d < MAX_JUMP)
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .map(|(_, c)| c)
}

/// Disjoint pairs `(x, y)` of `candidates` (`(id, equilibrium, det K)`) that may be the two halves
/// of a fold: det K of opposite signs, within [`FOLD_PAIR`] of each other, nearest pairs first.
fn fold_pairs(candidates: &[(usize, Equilibrium, f64)]) -> Vec<(usize, usize)> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (x, (_, a, da)) in candidates.iter().enumerate() {
        for (y, (_, b, db)) in candidates.iter().enumerate().skip(x + 1) {
            let d = torus_distance((a.theta1, a.theta2), (b.theta1, b.theta2));
            if d < FOLD_PAIR && da * db < 0.0 {
                pairs.push((d, x, y));
            }
        }
    }
    pairs.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut used = vec![false; candidates.len()];
    let mut out = Vec::new();
    for (_, x, y) in pairs {
        if !used[x] && !used[y] {
            used[x] = true;
            used[y] = true;
            out.push((x, y));
        }
    }
    out
}

/// The point halfway between two equilibria on the torus.
fn midpoint(a: &Equilibrium, b: &Equilibrium) -> (f64, f64) {
    (a.theta1 + 0.5 * wrap_angle(b.theta1 - a.theta1), a.theta2 + 0.5 * wrap_angle(b.theta2 - a.theta2))
}

/// `∇U` and `K = Hess U` as functions of `(θ, w = Ω²)`: both are affine in w, so two models (at
/// Ω = 0 and Ω = 1) give them, and their w-derivatives, exactly.
struct Potential {
    at_rest: Model,
    unit: Model,
}

impl Potential {
    fn new(base: &ModelParams) -> Result<Self, ParamError> {
        Ok(Self { at_rest: model_at(base, 0.0)?, unit: model_at(base, 1.0)? })
    }

    /// `(∇U, ∂∇U/∂w)`, N·m and N·m·s².
    fn gradient(&self, t1: f64, t2: f64, w: f64) -> ([f64; 2], [f64; 2]) {
        let (g0, g1) =
            (self.at_rest.effective_potential_gradient(t1, t2), self.unit.effective_potential_gradient(t1, t2));
        let dw = [g1[0] - g0[0], g1[1] - g0[1]];
        ([g0[0] + w * dw[0], g0[1] + w * dw[1]], dw)
    }

    /// `(K, ∂K/∂w)`, N·m/rad and N·m·s²/rad.
    fn hessian(&self, t1: f64, t2: f64, w: f64) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
        let (k0, k1) =
            (self.at_rest.effective_potential_hessian(t1, t2), self.unit.effective_potential_hessian(t1, t2));
        let dw: [[f64; 2]; 2] = std::array::from_fn(|i| std::array::from_fn(|j| k1[i][j] - k0[i][j]));
        (std::array::from_fn(|i| std::array::from_fn(|j| k0[i][j] + w * dw[i][j])), dw)
    }

    /// `(det K, ∂ det K/∂w)`.
    fn det(&self, t1: f64, t2: f64, w: f64) -> (f64, f64) {
        let (k, dw) = self.hessian(t1, t2, w);
        let det = k[0][0] * k[1][1] - k[0][1] * k[1][0];
        (det, dw[0][0] * k[1][1] + k[0][0] * dw[1][1] - dw[0][1] * k[1][0] - k[0][1] * dw[1][0])
    }

    /// `U` at `(θ, w)`, J.
    fn value(&self, t1: f64, t2: f64, w: f64) -> f64 {
        let u0 = self.at_rest.effective_potential(t1, t2);
        u0 + w * (self.unit.effective_potential(t1, t2) - u0)
    }

    /// The torque scale at `w` ([`Model::torque_scale`], affine in w too).
    fn scale(&self, w: f64) -> f64 {
        let (s0, s1) = (self.at_rest.torque_scale(), self.unit.torque_scale());
        (s0 + w * (s1 - s0)).max(f64::MIN_POSITIVE)
    }
}

/// A located fold.
#[derive(Debug, Clone, Copy)]
struct Fold {
    pole_rate: f64,
    theta1: f64,
    theta2: f64,
    effective_potential: f64,
}

impl Fold {
    fn critical(
        &self,
        branch: usize,
        partner: Option<usize>,
        kind_below: EquilibriumKind,
        kind_above: EquilibriumKind,
    ) -> CriticalPoint {
        CriticalPoint {
            pole_rate: self.pole_rate,
            theta1: self.theta1,
            theta2: self.theta2,
            kind: CriticalKind::Fold,
            kind_below,
            kind_above,
            branch,
            partner,
        }
    }

    fn branch_point(&self) -> BranchPoint {
        BranchPoint {
            pole_rate: self.pole_rate,
            equilibrium: Equilibrium {
                theta1: self.theta1,
                theta2: self.theta2,
                kind: EquilibriumKind::Degenerate,
                effective_potential: self.effective_potential,
            },
        }
    }
}

/// 3×3 solve by Cramer's rule; `None` if singular.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det3 = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let det = det3(&a);
    if !det.is_finite() || det == 0.0 {
        return None;
    }
    let x: [f64; 3] = std::array::from_fn(|k| {
        let mut m = a;
        for i in 0..3 {
            m[i][k] = b[i];
        }
        det3(&m) / det
    });
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Newton's method on the fold system `∇U(θ, w) = 0, det K(θ, w) = 0` in `(θ1, θ2, w = Ω²)`,
/// from `start` and the middle of the bracket; the fold if it converges with Ω in
/// the bracket (widened by half its width) and θ within [`FOLD_PAIR`] of `start`.
///
/// At a fold the system is regular (K has a one-dimensional kernel that ∂∇U/∂w does not lie
/// in, and det K changes along it), so Newton converges quadratically; the θ-derivatives of
/// det K are central differences of the exact Hessian.
fn locate_fold(potential: &Potential, start: (f64, f64), bracket: (f64, f64)) -> Option<Fold> {
    let (lo, hi) = (bracket.0.min(bracket.1), bracket.0.max(bracket.1));
    let sign = if lo + hi < 0.0 { -1.0 } else { 1.0 };
    let mid = 0.5 * (lo + hi);
    let (mut t1, mut t2, mut w) = (start.0, start.1, mid * mid);
    let det_only = |t1: f64, t2: f64, w: f64| potential.det(t1, t2, w).0;
    for _ in 0..60 {
        let (g, gw) = potential.gradient(t1, t2, w);
        let (k, _) = potential.hessian(t1, t2, w);
        let (det, det_w) = potential.det(t1, t2, w);
        let h = FOLD_FD_STEP;
        let det_t1 = (det_only(t1 + h, t2, w) - det_only(t1 - h, t2, w)) / (2.0 * h);
        let det_t2 = (det_only(t1, t2 + h, w) - det_only(t1, t2 - h, w)) / (2.0 * h);
        let sigma = potential.scale(w);
        let jac =
            [[k[0][0], k[0][1], gw[0]], [k[1][0], k[1][1], gw[1]], [det_t1 / sigma, det_t2 / sigma, det_w / sigma]];
        let [d1, d2, dw] = solve3(jac, [-g[0], -g[1], -det / sigma])?;
        // Damp long steps in θ, and keep w = Ω² ≥ 0.
        let len = d1.abs().max(d2.abs());
        let f = if len > 0.2 { 0.2 / len } else { 1.0 };
        let (n1, n2, nw) = (t1 + f * d1, t2 + f * d2, (w + f * dw).max(0.0));
        let converged = f == 1.0 && len < FOLD_STEP_TOLERANCE && (nw - w).abs() < FOLD_STEP_TOLERANCE * (1.0 + w);
        (t1, t2, w) = (n1, n2, nw);
        if converged {
            break;
        }
    }
    let (g, _) = potential.gradient(t1, t2, w);
    let (det, _) = potential.det(t1, t2, w);
    let sigma = potential.scale(w);
    let converged = g[0].abs().max(g[1].abs()) <= FOLD_RESIDUAL * sigma && det.abs() <= FOLD_RESIDUAL * sigma * sigma;
    let pole_rate = sign * w.sqrt();
    let slack = 0.5 * (hi - lo);
    let nearby = torus_distance(start, (t1, t2)) < FOLD_PAIR;
    if !(converged && nearby && pole_rate >= lo - slack && pole_rate <= hi + slack) {
        return None;
    }
    let (theta1, theta2) = (wrap_angle(t1), wrap_angle(t2));
    let effective_potential = potential.value(theta1, theta2, w);
    Some(Fold { pole_rate, theta1, theta2, effective_potential })
}

/// The secant prediction of where `branch` lies at Ω = `w1`.
fn predict(branch: &[BranchPoint], w1: f64) -> (f64, f64) {
    let last = branch[branch.len() - 1];
    let (x, y) = (last.equilibrium.theta1, last.equilibrium.theta2);
    if branch.len() < 2 {
        return (x, y);
    }
    let before = branch[branch.len() - 2];
    let span = last.pole_rate - before.pole_rate;
    if span.abs() < 1e-15 {
        return (x, y);
    }
    let f = (w1 - last.pole_rate) / span;
    (x + f * wrap_angle(x - before.equilibrium.theta1), y + f * wrap_angle(y - before.equilibrium.theta2))
}

/// Every (distance, branch, equilibrium) pair within [`MAX_JUMP`] of a branch's prediction,
/// nearest first.
fn nearest_pairs(
    branches: &[Vec<BranchPoint>],
    active: &[usize],
    found: &[Equilibrium],
    w1: f64,
) -> Vec<(f64, usize, usize)> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for &b in active {
        let p = predict(&branches[b], w1);
        for (i, eq) in found.iter().enumerate() {
            let d = torus_distance(p, (eq.theta1, eq.theta2));
            if d < MAX_JUMP {
                pairs.push((d, b, i));
            }
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    pairs
}

/// A new branch through `eq` at Ω = `w1`, rooted at `parent` (the critical point it was born
/// in), if any.
fn new_branch(
    base: &ModelParams,
    parent: Option<&CriticalPoint>,
    eq: Equilibrium,
    w1: f64,
) -> Result<Vec<BranchPoint>, ParamError> {
    let mut branch = Vec::new();
    if let Some(c) = parent {
        let root = Equilibrium {
            theta1: c.theta1,
            theta2: c.theta2,
            kind: EquilibriumKind::Degenerate,
            effective_potential: model_at(base, c.pole_rate)?.effective_potential(c.theta1, c.theta2),
        };
        branch.push(BranchPoint { pole_rate: c.pole_rate, equilibrium: root });
    }
    branch.push(BranchPoint { pole_rate: w1, equilibrium: eq });
    Ok(branch)
}

/// Bisection on Ω for det K = 0 along branch `branch` between its last point and `w1`.
fn locate(base: &ModelParams, branch: usize, last: BranchPoint, w1: f64) -> Result<CriticalPoint, ParamError> {
    let (mut lo, mut hi) = (last.pole_rate, w1);
    let mut theta = (last.equilibrium.theta1, last.equilibrium.theta2);
    let sign_lo = det_k(&model_at(base, lo)?, theta.0, theta.1).signum();
    while (hi - lo).abs() > CRITICAL_TOLERANCE * (1.0 + hi.abs()) {
        let mid = 0.5 * (lo + hi);
        let m = model_at(base, mid)?;
        if let Some(eq) = refine(&m, theta.0, theta.1) {
            theta = (eq.theta1, eq.theta2);
        }
        if det_k(&m, theta.0, theta.1).signum() == sign_lo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let w = 0.5 * (lo + hi);
    let below = model_at(base, lo - 1e-6 * (1.0 + lo.abs()))?;
    let above = model_at(base, hi + 1e-6 * (1.0 + hi.abs()))?;
    let kind_at = |m: &Model| {
        refine(m, theta.0, theta.1).map_or(EquilibriumKind::Degenerate, |e| classify(m, e.theta1, e.theta2))
    };
    Ok(CriticalPoint {
        pole_rate: w,
        theta1: theta.0,
        theta2: theta.1,
        kind: CriticalKind::Pitchfork,
        kind_below: kind_at(&below),
        kind_above: kind_at(&above),
        branch,
        partner: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    #[test]
    fn critical_spins_and_counts_of_the_report_model() {
        let base = ModelParams::default();
        let bif = continue_branches(&base, 0.0, 12.0, 240).unwrap_or_else(|e| panic!("{e}"));
        let s7 = 7f64.sqrt();
        let s22 = 22f64.sqrt();
        let expected = [
            (((3.0 - 6.0 / s7) * G).sqrt(), (0.0, 0.0)),
            (((3.0 * s22 - 3.0) / 7.0 * G).sqrt(), (0.0, std::f64::consts::PI)),
            (((3.0 * s22 + 3.0) / 7.0 * G).sqrt(), (std::f64::consts::PI, 0.0)),
            (((3.0 + 6.0 / s7) * G).sqrt(), (0.0, 0.0)),
        ];
        assert_eq!(bif.critical.len(), expected.len(), "{:?}", bif.critical);
        for (c, (w, at)) in bif.critical.iter().zip(expected) {
            assert!((c.pole_rate - w).abs() < 1e-9, "critical {} vs {w}", c.pole_rate);
            assert!(torus_distance((c.theta1, c.theta2), at) < 1e-9);
        }
        // 4 → 6 → 8 → 10 → 12 equilibria.
        let counts: Vec<usize> = [1.0, 3.0, 4.5, 6.0, 11.95]
            .iter()
            .map(|&w| find_all(&model_at(&base, w).unwrap_or_else(|e| panic!("{e}"))).len())
            .collect();
        assert_eq!(counts, vec![4, 6, 8, 10, 12]);
        let end = bif.branches.iter().filter(|b| b.last().is_some_and(|p| (p.pole_rate - 12.0).abs() < 1e-12)).count();
        assert_eq!(end, 12, "twelve branches reach Ω = 12");
    }
}
