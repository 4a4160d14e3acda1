//! `rotpend equilibria`.

use anyhow::{Result, anyhow};
use rotpend_core::analysis::equilibria::{EquilibriumKind, find_all};
use rotpend_core::analysis::linear_stability::{Eigenvalue, Linearization};
use rotpend_core::model::Model;
use serde::Serialize;

use super::common::{load, print_json};
use crate::cli::EquilibriaArgs;

/// One equilibrium as printed with `--json`.
#[derive(Debug, Serialize)]
pub struct EquilibriumRow {
    pub theta1: f64,
    pub theta2: f64,
    /// U, J.
    pub effective_potential: f64,
    pub kind: EquilibriumKind,
    /// Eigenvalues without damping, [re, im] in 1/s.
    pub eigenvalues: Vec<[f64; 2]>,
    /// Eigenvalues with the scenario's damping.
    pub eigenvalues_damped: Vec<[f64; 2]>,
    /// Natural frequencies of a stable equilibrium, rad/s, ascending (empty otherwise).
    pub natural_frequencies: Vec<f64>,
}

fn pairs(ev: &[Eigenvalue; 4]) -> Vec<[f64; 2]> {
    ev.iter().map(|e| [e.re, e.im]).collect()
}

/// Every relative equilibrium of `model`, with its linear stability.
pub fn rows(model: &Model) -> Vec<EquilibriumRow> {
    find_all(model)
        .into_iter()
        .map(|eq| {
            let lin = Linearization::at(model, eq.theta1, eq.theta2);
            let ev = lin.eigenvalues(false);
            let mut natural_frequencies: Vec<f64> = Vec::new();
            if eq.kind == EquilibriumKind::Stable {
                natural_frequencies = ev.iter().filter(|e| e.im > 0.0).map(|e| e.im).collect();
                natural_frequencies.sort_by(f64::total_cmp);
            }
            EquilibriumRow {
                theta1: eq.theta1,
                theta2: eq.theta2,
                effective_potential: eq.effective_potential,
                kind: eq.kind,
                eigenvalues: pairs(&ev),
                eigenvalues_damped: pairs(&lin.eigenvalues(true)),
                natural_frequencies,
            }
        })
        .collect()
}

/// `rotpend equilibria`.
pub fn equilibria(args: &EquilibriaArgs) -> Result<()> {
    let s = load(&args.scenario, &[])?;
    super::common::require_constant_rate(&s, "equilibria")?;
    let model = s.params.validate().map_err(|e| anyhow!("model.{e}"))?;
    let rows = rows(&model);
    if args.scenario.json {
        return print_json(&rows);
    }
    crate::say!("Relative equilibria of {} (Ω = {} rad/s): {}", s.name, s.params.pole_rate, rows.len())?;
    crate::say!(
        "{:>10} {:>10} {:>8} {:>8} {:>12}  {:<10} {:<36} natural frequencies (rad/s)",
        "θ1 (rad)",
        "θ2 (rad)",
        "θ1 (°)",
        "θ2 (°)",
        "U (J)",
        "kind",
        "eigenvalues (1/s)"
    )?;
    for r in &rows {
        let ev: Vec<String> = r
            .eigenvalues
            .iter()
            .map(|[re, im]| if im.abs() > 1e-12 { format!("{re:.3}{im:+.3}i") } else { format!("{re:.3}") })
            .collect();
        let nf: Vec<String> = r.natural_frequencies.iter().map(|w| format!("{w:.4}")).collect();
        crate::say!(
            "{:>10.6} {:>10.6} {:>8.2} {:>8.2} {:>12.6}  {:<10} {:<36} {}",
            r.theta1,
            r.theta2,
            r.theta1.to_degrees(),
            r.theta2.to_degrees(),
            r.effective_potential,
            r.kind.name(),
            ev.join(" "),
            nf.join(", ")
        )?;
    }
    Ok(())
}
