//! Equilibrium branches as the pole rate Ω varies: continuation with detection of the points
//! where an equilibrium changes stability (det K = 0) and the branches born there (pitchforks,
//! PHYSICS §7).

use super::equilibria::{Equilibrium, EquilibriumKind, classify, find_all, refine, torus_distance, wrap_angle};
use crate::model::{Model, ModelParams, ParamError};

/// Bisection on Ω stops below this interval, rad/s.
const CRITICAL_TOLERANCE: f64 = 1e-13;
/// A continuation step may move an equilibrium at most this far, rad; farther means it was lost.
const MAX_JUMP: f64 = 0.5;

/// One point of a branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchPoint {
    /// Ω, rad/s.
    pub pole_rate: f64,
    /// The equilibrium there.
    pub equilibrium: Equilibrium,
}

/// A point where an equilibrium changes stability.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalPoint {
    /// Ω at which det K = 0, rad/s.
    pub pole_rate: f64,
    /// The equilibrium that changes stability, rad.
    pub theta1: f64,
    /// rad.
    pub theta2: f64,
    /// Its kind just below and just above.
    pub kind_below: EquilibriumKind,
    /// Its kind just above.
    pub kind_above: EquilibriumKind,
    /// Index of the branch it lies on.
    pub branch: usize,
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
    ModelParams { pole_rate, ..*base }.validate()
}

fn det_k(model: &Model, t1: f64, t2: f64) -> f64 {
    let [[a, b], [_, d]] = model.effective_potential_hessian(t1, t2);
    a * d - b * b
}

/// Follows every equilibrium of `base` from Ω = `from` to `to` in `steps` equal steps.
///
/// At each step every equilibrium is found afresh ([`find_all`]) and each branch continues to
/// the one nearest its secant predictor (one-to-one, nearest pairs first). A sign change of
/// det K along a branch is located by bisection on Ω (to about 1e-13 rad/s); an equilibrium that
/// no branch claims starts a new branch, rooted at the critical point of this step it is nearest
/// to (the pitchfork it was born in), if any.
pub fn continue_branches(base: &ModelParams, from: f64, to: f64, steps: usize) -> Result<Bifurcation, ParamError> {
    let steps = steps.max(1);
    let omega = |k: usize| from + (to - from) * k as f64 / steps as f64;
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
        for (eq, _) in found.iter().zip(&eq_taken).filter(|(_, taken)| !**taken) {
            out.branches.push(new_branch(base, &critical_here, *eq, w1)?);
            next_active.push(out.branches.len() - 1);
        }
        active = next_active;
    }
    out.critical.sort_by(|a, b| a.pole_rate.total_cmp(&b.pole_rate));
    Ok(out)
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

/// A new branch through `eq` at Ω = `w1`, rooted at the critical point of this step nearest to
/// it (the pitchfork it was born in), if any is within [`MAX_JUMP`].
fn new_branch(
    base: &ModelParams,
    critical_here: &[CriticalPoint],
    eq: Equilibrium,
    w1: f64,
) -> Result<Vec<BranchPoint>, ParamError> {
    let parent = critical_here
        .iter()
        .map(|c| (torus_distance((c.theta1, c.theta2), (eq.theta1, eq.theta2)), c))
        .filter(|(d, _)| *d < MAX_JUMP)
        .min_by(|x, y| x.0.total_cmp(&y.0));
    let mut branch = Vec::new();
    if let Some((_, c)) = parent {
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
        kind_below: kind_at(&below),
        kind_above: kind_at(&above),
        branch,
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
