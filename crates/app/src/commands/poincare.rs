//! `rotpend poincare`.

use std::fmt::Write as _;

use anyhow::{Context, Result, anyhow, bail};
use rotpend_core::analysis::equilibria::wrap_angle;
use rotpend_core::analysis::poincare::{Section, SectionAngle, crossings, starts_with_jacobi};
use rotpend_core::model::State;
use serde::Serialize;

use super::common::{load, number, out_dir, positive, print_json};
use crate::cli::PoincareArgs;
use crate::output::plots::{self, CYCLE, Panel, Series, Style};
use crate::output::staging::{StagedDir, check_replaceable};

#[derive(Debug, Serialize)]
struct StartRow {
    theta1: f64,
    theta2: f64,
    theta1_dot: f64,
    theta2_dot: f64,
    crossings: usize,
}

#[derive(Debug, Serialize)]
struct PoincareJson {
    section: String,
    jacobi: f64,
    t_end: f64,
    starts: Vec<StartRow>,
}

fn parse_section(text: &str) -> Result<Section> {
    let (k, v) = text
        .split_once('=')
        .ok_or_else(|| anyhow!("--section: expected theta1=VALUE or theta2=VALUE (got \"{text}\")"))?;
    let angle = match k.trim() {
        "theta1" => SectionAngle::Theta1,
        "theta2" => SectionAngle::Theta2,
        other => bail!("--section: unknown angle \"{other}\" (use theta1 or theta2)"),
    };
    Ok(Section { angle, value: number("--section", v)? })
}

pub fn poincare(args: &PoincareArgs) -> Result<()> {
    let s = load(&args.scenario, &[])?;
    super::common::require_constant_rate(&s, "poincare")?;
    super::common::require_smooth_friction(&s, "poincare")?;
    let model = s.params.validate().map_err(|e| anyhow!("model.{e}"))?;
    let section = parse_section(&args.section)?;
    let t_end = positive("--t-end", &args.t_end)?;
    if args.starts == 0 || args.starts > 1000 {
        bail!("--starts: must be between 1 and 1000 (got {})", args.starts);
    }
    let dir = out_dir(&args.out, &s, "poincare");
    check_replaceable(&dir)?;
    let h0 = model.energies(&s.initial).jacobi;
    let starts = starts_with_jacobi(&model, section, h0, args.starts);
    if starts.is_empty() {
        bail!("--section {}: no state on the section has the Jacobi integral h = {h0} J of the start", args.section);
    }
    let bar = super::common::progress_bar(starts.len() as u64, "starts", args.out.quiet || args.scenario.json);
    let mut csv = String::from("start,t,theta1,theta2,theta1_dot,theta2_dot,jacobi\n");
    let mut rows = Vec::new();
    let mut series = Vec::new();
    // The section shows the other link's angle and rate.
    let other = |c: &State| match section.angle {
        SectionAngle::Theta1 => (c.theta2, c.theta2_dot),
        SectionAngle::Theta2 => (c.theta1, c.theta1_dot),
    };
    for (k, start) in starts.iter().enumerate() {
        let mut pts = Vec::new();
        let n = crossings(&model, *start, t_end, s.spec.solver, section, &mut |t, c| {
            let _ = writeln!(
                csv,
                "{k},{t},{},{},{},{},{}",
                c.theta1,
                c.theta2,
                c.theta1_dot,
                c.theta2_dot,
                model.energies(c).jacobi
            );
            let (angle, rate) = other(c);
            pts.push((wrap_angle(angle), rate));
        })
        .map_err(|e| anyhow!("{}: start {k}: {e}", s.name))?;
        rows.push(StartRow {
            theta1: start.theta1,
            theta2: start.theta2,
            theta1_dot: start.theta1_dot,
            theta2_dot: start.theta2_dot,
            crossings: n,
        });
        series.push(Series {
            label: format!("start {k}"),
            color: CYCLE[k % CYCLE.len()],
            style: Style::Points,
            points: pts,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let staged = StagedDir::create(&dir)?;
    std::fs::write(staged.file("section.csv"), csv).context("cannot write section.csv")?;
    let (x, y) = match section.angle {
        SectionAngle::Theta1 => ("θ₂ (rad)", "dθ₂/dt (rad/s)"),
        SectionAngle::Theta2 => ("θ₁ (rad)", "dθ₁/dt (rad/s)"),
    };
    let panel = Panel {
        x_label: x.into(),
        y_label: y.into(),
        series,
        markers: Vec::new(),
        spans: Vec::new(),
        legend: rows.len() <= 12,
    };
    let title = format!("{}: Poincaré section {} (upwards), h = {h0:.6} J, {t_end} s per start", s.name, args.section);
    plots::draw_both(&staged.file(""), "section", &title, &[panel])?;
    let dir = staged.commit()?;
    if args.scenario.json {
        return print_json(&PoincareJson { section: args.section.clone(), jacobi: h0, t_end, starts: rows });
    }
    if !args.out.quiet {
        crate::say!("{}: section {}, h = {h0} J, {} starts × {t_end} s", s.name, args.section, rows.len())?;
        for (k, r) in rows.iter().enumerate() {
            crate::say!(
                "  start {k:>2}: θ = ({:+.4}, {:+.4}) rad, θ̇ = ({:+.4}, {:+.4}) rad/s → {} crossings",
                r.theta1,
                r.theta2,
                r.theta1_dot,
                r.theta2_dot,
                r.crossings
            )?;
        }
        crate::say!("→ {}", dir.display())?;
    }
    Ok(())
}
