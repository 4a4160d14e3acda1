//! `rotpend bifurcation`.

use std::fmt::Write as _;

use anyhow::{Context, Result, anyhow, bail};
use rotpend_core::analysis::continuation::{Bifurcation, BranchPoint, CriticalKind, continue_branches};
use rotpend_core::analysis::equilibria::EquilibriumKind;
use serde::Serialize;

use super::common::{load, number, out_dir, print_json};
use crate::cli::BifurcationArgs;
use crate::output::plots::{self, CYCLE, Panel, Series, Style};
use crate::output::staging::{StagedDir, check_replaceable};

/// One critical point as written to critical.json.
#[derive(Debug, Serialize)]
pub struct CriticalRow {
    pub pole_rate: f64,
    pub theta1: f64,
    pub theta2: f64,
    /// `pitchfork` or `fold`.
    #[serde(rename = "type")]
    pub kind: CriticalKind,
    /// For a pitchfork the equilibrium's kind just below and above; for a fold the kinds of the
    /// two equilibria that meet there.
    pub kind_below: EquilibriumKind,
    pub kind_above: EquilibriumKind,
}

/// Splits a branch into pieces of one stability and without ±π wrap jumps, for drawing.
fn pieces(branch: &[BranchPoint], coord: impl Fn(&BranchPoint) -> f64) -> Vec<(bool, Vec<(f64, f64)>)> {
    let mut out: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
    for p in branch {
        let stable = p.equilibrium.kind == EquilibriumKind::Stable;
        let birth = p.equilibrium.kind == EquilibriumKind::Degenerate;
        let point = (p.pole_rate, coord(p));
        let last = out.last().and_then(|(s, pts)| pts.last().map(|q| (*s, *q)));
        match last {
            Some((_, q)) if (q.1 - point.1).abs() > std::f64::consts::PI => out.push((stable, vec![point])),
            Some((s, _)) if s == stable || birth => {
                if let Some((_, pts)) = out.last_mut() {
                    pts.push(point);
                }
            }
            // A change of stability: the new piece starts where the old one ends.
            Some((_, q)) => out.push((stable, vec![q, point])),
            None => out.push((stable, vec![point])),
        }
    }
    out
}

/// `--pole-rate FROM:TO` and `--steps`, checked.
fn range(args: &BifurcationArgs) -> Result<(f64, f64)> {
    let (from, to) = args
        .pole_rate
        .split_once(':')
        .ok_or_else(|| anyhow!("--pole-rate: expected FROM:TO, e.g. 0:12 (got \"{}\")", args.pole_rate))?;
    let (from, to) = (number("--pole-rate", from)?, number("--pole-rate", to)?);
    if from == to {
        bail!("--pole-rate: FROM and TO must differ (got {from}:{to})");
    }
    if args.steps == 0 || args.steps > 1_000_000 {
        bail!("--steps: must be between 1 and 1000000 (got {})", args.steps);
    }
    Ok((from, to))
}

/// `branches.csv`: every point of every branch.
fn branches_csv(bif: &Bifurcation) -> String {
    let mut csv = String::from("pole_rate,theta1,theta2,kind,branch\n");
    for (b, branch) in bif.branches.iter().enumerate() {
        for p in branch {
            let e = &p.equilibrium;
            let _ = writeln!(csv, "{},{},{},{},{b}", p.pole_rate, e.theta1, e.theta2, e.kind.name());
        }
    }
    csv
}

/// The two panels (θ₁*, θ₂* against Ω), a colour per branch, solid where stable.
fn panels(bif: &Bifurcation) -> [Panel; 2] {
    let panel = |label: &str, coord: &dyn Fn(&BranchPoint) -> f64, marks: Vec<(f64, f64)>| {
        let mut series = Vec::new();
        for (b, branch) in bif.branches.iter().enumerate() {
            for (stable, pts) in pieces(branch, coord) {
                series.push(Series {
                    label: String::new(),
                    color: CYCLE[b % CYCLE.len()],
                    style: if stable { Style::Line } else { Style::Dashed },
                    points: pts,
                });
            }
        }
        Panel {
            x_label: "pole rate Ω (rad/s)".into(),
            y_label: label.into(),
            series,
            markers: marks,
            spans: Vec::new(),
            legend: false,
        }
    };
    [
        panel("θ₁* (rad)", &|p| p.equilibrium.theta1, bif.critical.iter().map(|c| (c.pole_rate, c.theta1)).collect()),
        panel("θ₂* (rad)", &|p| p.equilibrium.theta2, bif.critical.iter().map(|c| (c.pole_rate, c.theta2)).collect()),
    ]
}

fn print_table(critical: &[CriticalRow]) -> std::io::Result<()> {
    crate::say!("{:>16} {:>12} {:>12}  {:<9}  change", "Ω (rad/s)", "θ1 (rad)", "θ2 (rad)", "type")?;
    for c in critical {
        let name = c.kind.name();
        let arrow = match c.kind {
            CriticalKind::Pitchfork => "→",
            CriticalKind::Fold => "meets",
        };
        crate::say!(
            "{:>16.12} {:>12.6} {:>12.6}  {name:<9}  {} {arrow} {}",
            c.pole_rate,
            c.theta1,
            c.theta2,
            c.kind_below.name(),
            c.kind_above.name()
        )?;
    }
    Ok(())
}

/// `rotpend bifurcation`.
pub fn bifurcation(args: &BifurcationArgs) -> Result<()> {
    let s = load(&args.scenario, &[])?;
    super::common::require_constant_rate(&s, "bifurcation")?;
    let (from, to) = range(args)?;
    let dir = out_dir(&args.out, &s, "bifurcation");
    check_replaceable(&dir)?;
    let bif = continue_branches(&s.params, from, to, args.steps).map_err(|e| anyhow!("model.{e}"))?;
    let staged = StagedDir::create(&dir)?;
    std::fs::write(staged.file("branches.csv"), branches_csv(&bif)).context("cannot write branches.csv")?;
    let critical: Vec<CriticalRow> = bif
        .critical
        .iter()
        .map(|c| CriticalRow {
            pole_rate: c.pole_rate,
            theta1: c.theta1,
            theta2: c.theta2,
            kind: c.kind,
            kind_below: c.kind_below,
            kind_above: c.kind_above,
        })
        .collect();
    std::fs::write(staged.file("critical.json"), serde_json::to_string_pretty(&critical)? + "\n")
        .context("cannot write critical.json")?;
    let title = format!("{}: equilibria against Ω (solid stable, dashed unstable, rings: critical spins)", s.name);
    plots::draw_both(&staged.file(""), "bifurcation", &title, &panels(&bif))?;
    let dir = staged.commit()?;
    if args.scenario.json {
        return print_json(&critical);
    }
    if !args.out.quiet {
        let n = bif.branches.len();
        crate::say!("{}: {n} branches over Ω ∈ [{from}, {to}] rad/s, {} critical spins:", s.name, critical.len())?;
        print_table(&critical)?;
        crate::say!("→ {}", dir.display())?;
    }
    Ok(())
}
