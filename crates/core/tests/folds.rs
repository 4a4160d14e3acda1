//! Critical points of the equilibria as Ω varies (docs/physics.md §7, §10): the report rig's pitchforks,
//! and the saddle-node folds that replace them once a hub offset breaks the θ → −θ symmetry;
//! `find_all` against a dense grid search, with and without an offset.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::f64::consts::{PI, TAU};

use common::{Rng, random_offset_params};
use rotpend_core::analysis::continuation::{Bifurcation, CriticalKind, continue_branches};
use rotpend_core::analysis::equilibria::{Equilibrium, find_all, refine, torus_distance};
use rotpend_core::model::{Model, ModelParams};

/// The report rig's critical spins (docs/physics.md §7's closed forms to ten digits), rad/s.
const PITCHFORKS: [f64; 4] = [2.680114012, 3.938979850, 4.891230284, 7.188670870];
/// Their agreement: the closed forms are given to 1e-9 rad/s.
const PITCHFORK_AGREEMENT: f64 = 1e-9;
/// A fold is a degenerate equilibrium: `|∇U| ≤ this · σ` and `|det K| ≤ this · σ²` there, σ the
/// model's torque scale (N·m).
const FOLD_RESIDUAL: f64 = 1e-9;
/// Half-width of the interval across which the equilibrium count must change by two, rad/s: the
/// located Ω* is within it of the true fold. The pair is then only ~√δ ≈ 3e-5 rad apart and
/// nearly degenerate, so this also checks that `find_all` counts each of them once (before
/// Newton's steps were polished past a small gradient it reported 17 equilibria 1e-9 rad/s
/// above the fold at 6.0246 rad/s instead of 8).
const FOLD_BRACKET: f64 = 1e-9;
/// The folds of r and −r agree (the mirror θ → −θ maps one rig onto the other), rad/s and rad.
const MIRROR_AGREEMENT: f64 = 1e-9;
/// Grid cells per angle of the dense search.
const DENSE_GRID: usize = 360;
/// Two equilibria found by different searches are the same within this, rad.
const SAME: f64 = 1e-8;

/// The report's rods with hub offset `r` (m).
fn rods(r: f64) -> ModelParams {
    ModelParams { hub_offset: r, ..ModelParams::default() }
}

fn at(base: &ModelParams, pole_rate: f64) -> Model {
    ModelParams { pole_rate, ..base.clone() }.validate().unwrap()
}

fn bifurcation(base: &ModelParams) -> Bifurcation {
    continue_branches(base, 0.0, 12.0, 240).unwrap()
}

#[test]
fn without_an_offset_the_pitchforks_stay() {
    let bif = bifurcation(&rods(0.0));
    let rates: Vec<f64> = bif.critical.iter().map(|c| c.pole_rate).collect();
    assert_eq!(rates.len(), PITCHFORKS.len(), "{:?}", bif.critical);
    for (c, expected) in bif.critical.iter().zip(PITCHFORKS) {
        assert_eq!(c.kind, CriticalKind::Pitchfork, "{c:?}");
        assert!((c.pole_rate - expected).abs() < PITCHFORK_AGREEMENT, "{} vs {expected}", c.pole_rate);
    }
}

#[test]
fn with_an_offset_equilibria_are_born_in_folds() {
    let base = rods(0.25);
    let bif = bifurcation(&base);
    assert!(!bif.critical.is_empty(), "the offset rig has folds");
    let count = |w: f64| find_all(&at(&base, w)).len() as i64;
    let mut change = 0;
    for c in &bif.critical {
        // The symmetry is broken: no pitchforks, only folds.
        assert_eq!(c.kind, CriticalKind::Fold, "{c:?}");
        let m = at(&base, c.pole_rate);
        let sigma = m.torque_scale();
        let [g1, g2] = m.effective_potential_gradient(c.theta1, c.theta2);
        let [[a, b], [_, d]] = m.effective_potential_hessian(c.theta1, c.theta2);
        let det = a * d - b * b;
        eprintln!(
            "fold at Ω = {:.12} rad/s, θ = ({:.6}, {:.6}): |∇U|/σ = {:.1e}, |det K|/σ² = {:.1e}, {}/{}",
            c.pole_rate,
            c.theta1,
            c.theta2,
            g1.abs().max(g2.abs()) / sigma,
            det.abs() / (sigma * sigma),
            c.kind_below.name(),
            c.kind_above.name()
        );
        assert!(g1.abs().max(g2.abs()) <= FOLD_RESIDUAL * sigma, "{c:?}: ∇U = ({g1}, {g2})");
        assert!(det.abs() <= FOLD_RESIDUAL * sigma * sigma, "{c:?}: det K = {det}");
        let (below, above) = (count(c.pole_rate - FOLD_BRACKET), count(c.pole_rate + FOLD_BRACKET));
        assert_eq!((above - below).abs(), 2, "{c:?}: {below} equilibria below, {above} above");
        change += above - below;
        // The two that meet there: a node and a saddle.
        assert_ne!(c.kind_below, c.kind_above, "{c:?}");
        assert!(c.partner.is_some_and(|p| p != c.branch));
    }
    // The folds account for every change of the count over the range.
    assert_eq!(change, count(12.0) - count(0.0), "{:?}", bif.critical);
}

#[test]
fn the_folds_of_opposite_offsets_are_mirror_images() {
    let (plus, minus) = (bifurcation(&rods(0.25)), bifurcation(&rods(-0.25)));
    assert_eq!(plus.critical.len(), minus.critical.len());
    for (p, m) in plus.critical.iter().zip(&minus.critical) {
        assert!((p.pole_rate - m.pole_rate).abs() < MIRROR_AGREEMENT, "{p:?} vs {m:?}");
        assert!(torus_distance((p.theta1, p.theta2), (-m.theta1, -m.theta2)) < MIRROR_AGREEMENT, "{p:?} vs {m:?}");
    }
}

/// Every equilibrium, by Newton's method from each cell of a `DENSE_GRID`² grid in which both
/// components of ∇U change sign (over the cell and its neighbours, so that a zero curve that
/// enters and leaves a cell through one edge is not missed).
fn dense_search(model: &Model) -> Vec<Equilibrium> {
    let n = DENSE_GRID;
    let node = |k: usize| -PI + TAU * k as f64 / n as f64;
    let grad: Vec<Vec<[f64; 2]>> =
        (0..n).map(|i| (0..n).map(|j| model.effective_potential_gradient(node(i), node(j))).collect()).collect();
    let mut found: Vec<Equilibrium> = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let mut sign_change = [false; 2];
            for c in 0..2 {
                let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                for di in 0..4 {
                    for dj in 0..4 {
                        let v = grad[(i + n + di - 1) % n][(j + n + dj - 1) % n][c];
                        (lo, hi) = (lo.min(v), hi.max(v));
                    }
                }
                sign_change[c] = lo <= 0.0 && hi >= 0.0;
            }
            if sign_change == [true, true] {
                let half = 0.5 * TAU / n as f64;
                if let Some(eq) = refine(model, node(i) + half, node(j) + half) {
                    let new =
                        !found.iter().any(|f| torus_distance((f.theta1, f.theta2), (eq.theta1, eq.theta2)) < SAME);
                    if new {
                        found.push(eq);
                    }
                }
            }
        }
    }
    found
}

fn check_against_dense_search(model: &Model, what: &str) {
    let fast = find_all(model);
    let dense = dense_search(model);
    let tol = 1e-12 * model.torque_scale();
    for e in &fast {
        let [g1, g2] = model.effective_potential_gradient(e.theta1, e.theta2);
        assert!(g1.abs().max(g2.abs()) <= tol, "{what}: {e:?} is not an equilibrium (∇U = ({g1}, {g2}))");
    }
    for d in &dense {
        assert!(
            fast.iter().any(|f| torus_distance((f.theta1, f.theta2), (d.theta1, d.theta2)) < SAME),
            "{what}: find_all missed {d:?} (found {fast:?})"
        );
    }
    assert_eq!(fast.len(), dense.len(), "{what}: {fast:?} vs {dense:?}");
}

#[test]
fn find_all_with_an_offset_matches_a_dense_grid_search() {
    for r in [0.0, 0.25, -0.7] {
        // Spins across and near the folds of r = 0.25 (3.6458, 6.0246, 6.8046, 10.2821 rad/s).
        for w in [0.0, 1.0, PI, 3.65, 5.0, 6.03, 6.81, 2.0 * PI, 10.29, 12.0] {
            check_against_dense_search(&at(&rods(r), w), &format!("r = {r}, Ω = {w}"));
        }
    }
    let mut rng = Rng::new(2026);
    for case in 0..8 {
        let params = random_offset_params(&mut rng);
        check_against_dense_search(&params.validate().unwrap(), &format!("random case {case}: {params:?}"));
    }
}
