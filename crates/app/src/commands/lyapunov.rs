//! `rotpend lyapunov`.

use std::fmt::Write as _;
use std::ops::ControlFlow;

use anyhow::{Context, Result, anyhow};
use rotpend_core::analysis::lyapunov::LyapunovOptions;
use rotpend_core::analysis::rig_spectrum::{RigSpectrum, rig_spectrum};
use rotpend_scenario::Scenario;
use serde::Serialize;

use super::common::{load, out_dir, positive, print_json};
use crate::cli::LyapunovArgs;
use crate::output::plots::{self, CYCLE, Panel, Series, Style};
use crate::output::staging::{StagedDir, check_replaceable};

/// The spectrum as `--json` prints it.
#[derive(Debug, Serialize)]
pub struct LyapunovJson {
    /// 1/s, largest first: four for a prescribed pole (θ1, θ2, θ̇1, θ̇2), six for a free one
    /// (with φ and Ω).
    pub exponents: Vec<f64>,
    pub sum: f64,
    /// Time average along the orbit of −tr(M⁻¹D), plus dτ/dΩ/(Ip + Izz) for a free pole, 1/s:
    /// the phase-space contraction rate in canonical coordinates, what the sum tends to as
    /// t_end grows.
    pub mean_minus_trace: f64,
    pub t_end: f64,
}

/// The running estimates at each re-orthonormalization: `(t, exponents in QR order)`.
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovHistory {
    pub history: Vec<(f64, Vec<f64>)>,
}

/// The spectrum of `s` over `t_end` s, re-orthonormalized every `every` s, with the running
/// estimates; `on_interval` is called after each interval and stops the run with `Break`.
pub fn compute(
    s: &Scenario,
    t_end: f64,
    every: f64,
    mut on_interval: impl FnMut() -> ControlFlow<()>,
) -> Result<(LyapunovJson, LyapunovHistory)> {
    super::common::require_smooth_friction(s, "lyapunov")?;
    let model = s.params.validate().map_err(|e| anyhow!("model.{e}"))?;
    let opts = LyapunovOptions { t_end, renormalize_every: every, solver: s.spec.solver };
    let RigSpectrum { exponents, history, mean_minus_trace } =
        rig_spectrum(&model, s.initial, &opts, &mut on_interval).map_err(|e| anyhow!("{}: {e}", s.name))?;
    let sum: f64 = exponents.iter().sum();
    Ok((LyapunovJson { exponents, sum, mean_minus_trace, t_end }, LyapunovHistory { history }))
}

/// `rotpend lyapunov`.
pub fn lyapunov(args: &LyapunovArgs) -> Result<()> {
    let s = load(&args.scenario, &[])?;
    let t_end = positive("--t-end", &args.t_end)?;
    let every = positive("--every", &args.every)?;
    let dir = out_dir(&args.out, &s, "lyapunov");
    check_replaceable(&dir)?;
    let bar =
        super::common::progress_bar((t_end / every).ceil() as u64, "intervals", args.out.quiet || args.scenario.json);
    let (out, result) = compute(&s, t_end, every, || {
        bar.inc(1);
        ControlFlow::Continue(())
    })?;
    bar.finish_and_clear();
    let (sum, mean_minus_trace) = (out.sum, out.mean_minus_trace);
    let staged = StagedDir::create(&dir)?;
    let n = out.exponents.len();
    let mut csv = String::from("t");
    for j in 1..=n {
        let _ = write!(csv, ",lambda{j}");
    }
    csv.push('\n');
    for (t, e) in &result.history {
        let _ = write!(csv, "{t}");
        for x in e {
            let _ = write!(csv, ",{x}");
        }
        csv.push('\n');
    }
    std::fs::write(staged.file("lyapunov.csv"), csv).context("cannot write lyapunov.csv")?;
    let series = (0..n)
        .map(|j| Series {
            label: format!("λ{} → {:.4}", j + 1, result.history.last().map_or(0.0, |h| h.1[j])),
            color: CYCLE[j % CYCLE.len()],
            style: Style::Line,
            points: result.history.iter().map(|(t, e)| (*t, e[j])).collect(),
        })
        .collect();
    let panel = Panel {
        x_label: "time t (s)".into(),
        y_label: "running estimate (1/s)".into(),
        series,
        markers: Vec::new(),
        spans: Vec::new(),
        legend: true,
    };
    let title = format!(
        "{}: Lyapunov exponents (QR every {every} s), sum {sum:.2e} vs ⟨−tr M⁻¹D⟩ {mean_minus_trace:.2e} 1/s",
        s.name
    );
    plots::draw_both(&staged.file(""), "lyapunov", &title, &[panel])?;
    let dir = staged.commit()?;
    if args.scenario.json {
        return print_json(&out);
    }
    if !args.out.quiet {
        crate::say!("{}: Lyapunov spectrum over {t_end} s (1/s):", s.name)?;
        for (j, e) in out.exponents.iter().enumerate() {
            crate::say!("  λ{} = {e:+.6}", j + 1)?;
        }
        crate::say!("  sum = {sum:+.3e}; time average of −tr(M⁻¹D) = {mean_minus_trace:+.3e}")?;
        crate::say!("→ {}", dir.display())?;
    }
    Ok(())
}
