//! `rotpend lyapunov`.

use std::fmt::Write as _;

use anyhow::{Context, Result, anyhow};
use rotpend_core::analysis::lyapunov::{LyapunovOptions, spectrum};
use rotpend_core::model::State;
use serde::Serialize;

use super::common::{load, out_dir, positive, print_json};
use crate::cli::LyapunovArgs;
use crate::output::plots::{self, CYCLE, Panel, Series, Style};
use crate::output::staging::StagedDir;

#[derive(Debug, Serialize)]
struct LyapunovJson {
    /// 1/s, largest first.
    exponents: [f64; 4],
    sum: f64,
    /// Time average of −tr(M⁻¹D) along the orbit, 1/s: what the sum must equal.
    mean_minus_trace: f64,
    t_end: f64,
}

pub fn lyapunov(args: &LyapunovArgs) -> Result<()> {
    let s = load(&args.scenario, &[])?;
    let model = s.params.validate().map_err(|e| anyhow!("model.{e}"))?;
    let t_end = positive("--t-end", &args.t_end)?;
    let every = positive("--every", &args.every)?;
    let opts = LyapunovOptions { t_end, renormalize_every: every, solver: s.spec.solver };
    let bar =
        super::common::progress_bar((t_end / every).ceil() as u64, "intervals", args.out.quiet || args.scenario.json);
    let (mut trace_sum, mut samples) = (0.0, 0usize);
    let result = spectrum::<_, 4, 20>(
        model,
        s.initial.to_array(),
        &opts,
        |_| bar.inc(1),
        |_, y| {
            let st = State::from_array(y);
            trace_sum -= model.damping_rate(st.theta1, st.theta2);
            samples += 1;
        },
    )
    .map_err(|e| anyhow!("{}: {e}", s.name))?;
    bar.finish_and_clear();
    let mean_minus_trace = trace_sum / samples.max(1) as f64;
    let sum: f64 = result.exponents.iter().sum();
    let dir = out_dir(&args.out, &s, "lyapunov");
    let staged = StagedDir::create(&dir)?;
    let mut csv = String::from("t,lambda1,lambda2,lambda3,lambda4\n");
    for (t, e) in &result.history {
        let _ = writeln!(csv, "{t},{},{},{},{}", e[0], e[1], e[2], e[3]);
    }
    std::fs::write(staged.file("lyapunov.csv"), csv).context("cannot write lyapunov.csv")?;
    let series = (0..4)
        .map(|j| Series {
            label: format!("λ{} → {:.4}", j + 1, result.history.last().map_or(0.0, |h| h.1[j])),
            color: CYCLE[j],
            style: Style::Line,
            points: result.history.iter().map(|(t, e)| (*t, e[j])).collect(),
        })
        .collect();
    let panel = Panel {
        x_label: "time t (s)".into(),
        y_label: "running estimate (1/s)".into(),
        series,
        markers: Vec::new(),
        legend: true,
    };
    let title = format!(
        "{}: Lyapunov exponents (QR every {every} s), sum {sum:.2e} vs ⟨−tr M⁻¹D⟩ {mean_minus_trace:.2e} 1/s",
        s.name
    );
    plots::draw_both(&staged.file(""), "lyapunov", &title, &[panel])?;
    let dir = staged.commit()?;
    let out = LyapunovJson { exponents: result.exponents, sum, mean_minus_trace, t_end };
    if args.scenario.json {
        return print_json(&out);
    }
    if !args.out.quiet {
        println!("{}: Lyapunov spectrum over {t_end} s (1/s):", s.name);
        for (j, e) in out.exponents.iter().enumerate() {
            println!("  λ{} = {e:+.6}", j + 1);
        }
        println!("  sum = {sum:+.3e}; time average of −tr(M⁻¹D) = {mean_minus_trace:+.3e}");
        println!("→ {}", dir.display());
    }
    Ok(())
}
