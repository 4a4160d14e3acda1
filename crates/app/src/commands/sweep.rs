//! `rotpend sweep` and `rotpend merge`: grids of runs, in parallel, with a heat map.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use indicatif::ParallelProgressIterator;
use rayon::prelude::*;
use rotpend_core::analysis::equilibria::{nearest, settled_on};
use rotpend_core::analysis::lyapunov::{LyapunovOptions, spectrum};
use rotpend_core::model::{Model, State};
use rotpend_core::ode::Solver;
use rotpend_core::ode::events::locate_crossing;
use serde::{Deserialize, Serialize};

use super::common::{load, number, out_dir, parse_set, positive};
use crate::cli::{MergeArgs, MetricArg, SweepArgs};
use crate::output::heatmap::{self, Cell};
use crate::output::staging::StagedDir;
use crate::scenario::file::ScenarioFile;
use crate::scenario::{Scenario, keys};

/// Most grid points one sweep may have.
const MAX_POINTS: u64 = 100_000_000;

/// One grid axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    pub key: String,
    pub from: f64,
    pub to: f64,
    pub n: usize,
}

impl Axis {
    fn value(&self, i: usize) -> f64 {
        if self.n == 1 { self.from } else { self.from + (self.to - self.from) * i as f64 / (self.n - 1) as f64 }
    }
}

/// Keys a grid can run over: the numeric ones.
const NON_NUMERIC: &[&str] =
    &["name", "model.damping.kind", "model.damping.matrix", "simulate.integrator", "simulate.max_steps"];

fn parse_axis(text: &str) -> Result<Axis> {
    let (key, range) = text
        .split_once('=')
        .ok_or_else(|| anyhow!("--grid {text}: expected KEY=FROM:TO:N, e.g. initial.theta1=-pi:pi:256"))?;
    let key = key.trim();
    if !keys::VALUES.contains(&key) {
        bail!("--grid {text}: {}", keys::unknown_key_message(key));
    }
    if NON_NUMERIC.contains(&key) {
        bail!("--grid {text}: {key} is not a number and cannot be swept");
    }
    let parts: Vec<&str> = range.split(':').collect();
    let [from, to, n] = parts[..] else { bail!("--grid {text}: expected KEY=FROM:TO:N") };
    let n: usize =
        n.trim().parse().map_err(|_| anyhow!("--grid {text}: N must be a whole number ≥ 1 (got \"{n}\")"))?;
    if n == 0 {
        bail!("--grid {text}: N must be at least 1");
    }
    Ok(Axis { key: key.to_string(), from: number("--grid", from)?, to: number("--grid", to)?, n })
}

fn parse_shard(text: &str) -> Result<(usize, usize)> {
    let (k, n) = text.split_once('/').ok_or_else(|| anyhow!("--shard: expected K/N such as 3/16 (got \"{text}\")"))?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| anyhow!("--shard: K must be a whole number (got \"{k}\")"))?,
        n.trim().parse().map_err(|_| anyhow!("--shard: N must be a whole number (got \"{n}\")"))?,
    );
    if n == 0 || k == 0 || k > n {
        bail!("--shard: need 1 ≤ K ≤ N (got {k}/{n})");
    }
    Ok((k, n))
}

/// What `sweep.json` records, so shards can be checked and joined.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepMeta {
    pub version: String,
    pub scenario: ScenarioFile,
    pub axes: Vec<Axis>,
    pub metric: String,
    pub t_end: f64,
    /// `[K, N]` when this is one shard.
    pub shard: Option<[usize; 2]>,
    pub points_total: u64,
    pub points_written: u64,
}

fn metric_name(m: MetricArg) -> &'static str {
    match m {
        MetricArg::FinalState => "final-state",
        MetricArg::FlipTime => "flip-time",
        MetricArg::Lyapunov => "lyapunov",
        MetricArg::JacobiDrift => "jacobi-drift",
    }
}

fn metric_header(metric: &str) -> &'static str {
    match metric {
        "final-state" => {
            "final_theta1,final_theta2,final_theta1_dot,final_theta2_dot,eq_theta1,eq_theta2,kind,turns1,turns2,outcome"
        }
        "flip-time" => "flip_time",
        "lyapunov" => "lambda_max",
        _ => "jacobi_drift",
    }
}

/// Distance (rad) and rate (rad/s) within which a run counts as ending on an equilibrium.
const FINAL_DISTANCE: f64 = 1e-3;
const FINAL_RATE: f64 = 1e-2;

/// Runs one grid point and formats its metric columns.
fn evaluate(s: &Scenario, metric: MetricArg) -> Result<String> {
    let model = s.params.validate().map_err(|e| anyhow!("model.{e}"))?;
    let t_end = s.spec.t_end;
    let fail = |e: rotpend_core::ode::SolveError| anyhow!("{e}");
    Ok(match metric {
        MetricArg::FinalState => {
            let mut solver = Solver::new(model, 0.0, s.initial.to_array(), t_end, s.spec.solver).map_err(fail)?;
            let f = State::from_array(&solver.advance_to(t_end).map_err(fail)?);
            let found = settled_on(&model, &f).or_else(|| {
                nearest(&model, &f)
                    .filter(|(_, _, d)| *d < FINAL_DISTANCE && f.theta1_dot.abs().max(f.theta2_dot.abs()) < FINAL_RATE)
                    .map(|(e, t, _)| (e, t))
            });
            match found {
                Some((eq, [n1, n2])) => format!(
                    "{},{},{},{},{},{},{},{n1},{n2},{}({:+.6};{:+.6})[{n1};{n2}]",
                    f.theta1,
                    f.theta2,
                    f.theta1_dot,
                    f.theta2_dot,
                    eq.theta1,
                    eq.theta2,
                    eq.kind.name(),
                    eq.kind.name(),
                    eq.theta1,
                    eq.theta2
                ),
                None => format!("{},{},{},{},,,,,,moving", f.theta1, f.theta2, f.theta1_dot, f.theta2_dot),
            }
        }
        MetricArg::FlipTime => flip_time(&model, s).map_err(fail)?.map_or(String::new(), |t| t.to_string()),
        MetricArg::Lyapunov => {
            let opts = LyapunovOptions { t_end, renormalize_every: 0.5_f64.min(t_end), solver: s.spec.solver };
            let r = spectrum::<_, 4, 20>(model, s.initial.to_array(), &opts, |_| {}, |_, _| {}).map_err(fail)?;
            r.exponents[0].to_string()
        }
        MetricArg::JacobiDrift => {
            let h0 = model.energies(&s.initial).jacobi;
            let mut solver = Solver::new(model, 0.0, s.initial.to_array(), t_end, s.spec.solver).map_err(fail)?;
            let mut drift: f64 = 0.0;
            while solver.t() < t_end {
                solver.step().map_err(fail)?;
                drift = drift.max((model.energies(&State::from_array(solver.y())).jacobi - h0).abs());
            }
            drift.to_string()
        }
    })
}

/// First time a link passes over the top (θᵢ crosses an odd multiple of π), located on the
/// dense output; `None` if neither does before `t_end`.
fn flip_time(model: &Model, s: &Scenario) -> Result<Option<f64>, rotpend_core::ode::SolveError> {
    let mut solver = Solver::new(*model, 0.0, s.initial.to_array(), s.spec.t_end, s.spec.solver)?;
    while solver.t() < s.spec.t_end {
        let y0 = *solver.y();
        let t0 = solver.t();
        solver.step()?;
        let y1 = *solver.y();
        let t1 = solver.t();
        let mut first: Option<f64> = None;
        for i in 0..2 {
            // cos(θ/2) changes sign exactly at θ = (2k + 1)π.
            let (ga, gb) = ((y0[i] / 2.0).cos(), (y1[i] / 2.0).cos());
            let turns_apart = ((y1[i] - y0[i]) / std::f64::consts::TAU).abs() >= 1.0;
            if ga.signum() != gb.signum() || turns_apart {
                let seg = solver.dense_segment().clone();
                let t = if ga.signum() != gb.signum() {
                    locate_crossing(&seg, |y| (y[i] / 2.0).cos(), (t0, ga), (t1, gb), 1e-10).0
                } else {
                    t0
                };
                first = Some(first.map_or(t, |f: f64| f.min(t)));
            }
        }
        if first.is_some() {
            return Ok(first);
        }
    }
    Ok(None)
}

/// The scenario at one grid point: the axes' keys overridden.
fn point_scenario(args: &SweepArgs, extra: &[(String, String)], axes: &[Axis], index: u64) -> Result<Scenario> {
    let mut overrides = extra.to_vec();
    let mut rest = index as usize;
    for a in axes {
        let i = rest % a.n;
        rest /= a.n;
        // Round-trip formatting: the value is exactly the grid value.
        overrides.push((a.key.clone(), format!("{:?}", a.value(i))));
    }
    load(&args.scenario, &overrides)
}

pub fn sweep(args: &SweepArgs) -> Result<()> {
    if args.grid.len() > 2 {
        bail!("--grid: give one or two axes (got {})", args.grid.len());
    }
    let axes: Vec<Axis> = args.grid.iter().map(|g| parse_axis(g)).collect::<Result<_>>()?;
    if axes.len() == 2 && axes[0].key == axes[1].key {
        bail!("--grid: the two axes must be different keys (both {})", axes[0].key);
    }
    let total: u64 = axes.iter().map(|a| a.n as u64).product();
    if total > MAX_POINTS {
        bail!("--grid: {total} points is more than {MAX_POINTS}");
    }
    let mut extra = Vec::new();
    if let Some(t) = &args.t_end {
        positive("--t-end", t)?;
        extra.push(("simulate.t_end".to_string(), t.clone()));
    }
    let _ = parse_set(&args.scenario.source.set)?;
    let base = load(&args.scenario, &extra)?;
    // Check every axis value up front (a bad corner fails before hours of work).
    for a in &axes {
        for i in [0, a.n - 1] {
            let mut o = extra.clone();
            o.push((a.key.clone(), format!("{:?}", a.value(i))));
            load(&args.scenario, &o).map_err(|e| anyhow!("--grid {}: {e}", a.key))?;
        }
    }
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    let threads = args.threads.unwrap_or(0);
    if args.threads == Some(0) {
        bail!("--threads: must be at least 1");
    }
    let indices: Vec<u64> = (0..total).filter(|i| shard.is_none_or(|(k, n)| (*i as usize) % n == k - 1)).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().context("cannot start worker threads")?;
    let bar = super::common::progress_bar(indices.len() as u64, "runs", args.out.quiet);

    let rows: Vec<Result<String>> = pool.install(|| {
        indices
            .par_iter()
            .progress_with(bar.clone())
            .map(|&i| {
                let s = point_scenario(args, &extra, &axes, i)?;
                let values: Vec<String> = {
                    let mut rest = i as usize;
                    axes.iter()
                        .map(|a| {
                            let j = rest % a.n;
                            rest /= a.n;
                            format!("{:?}", a.value(j))
                        })
                        .collect()
                };
                let m =
                    evaluate(&s, args.metric).map_err(|e| anyhow!("grid point {i} ({}): {e}", values.join(", ")))?;
                Ok(format!("{i},{},{m}", values.join(",")))
            })
            .collect()
    });
    bar.finish_and_clear();
    let rows = rows.into_iter().collect::<Result<Vec<_>>>()?;
    let metric = metric_name(args.metric).to_string();
    let meta = SweepMeta {
        version: env!("CARGO_PKG_VERSION").into(),
        scenario: base.to_file(),
        axes: axes.clone(),
        metric: metric.clone(),
        t_end: base.spec.t_end,
        shard: shard.map(|(k, n)| [k, n]),
        points_total: total,
        points_written: rows.len() as u64,
    };
    let suffix = shard.map_or(String::new(), |(k, n)| format!("-shard-{k}-of-{n}"));
    let dir = out_dir(&args.out, &base, &format!("sweep{suffix}"));
    let out = write_sweep(&dir, &meta, &rows)?;
    if args.scenario.json {
        return super::common::print_json(&meta);
    }
    if !args.out.quiet {
        println!("{}: {} of {total} grid points, metric {metric} → {}", base.name, rows.len(), out.display());
    }
    Ok(())
}

/// Writes sweep.csv, sweep.json and the heat map (when the sweep is complete) into `dir`.
fn write_sweep(dir: &Path, meta: &SweepMeta, rows: &[String]) -> Result<std::path::PathBuf> {
    let staged = StagedDir::create(dir)?;
    let mut csv = String::from("index");
    for a in &meta.axes {
        let _ = write!(csv, ",{}", a.key);
    }
    let _ = writeln!(csv, ",{}", metric_header(&meta.metric));
    for r in rows {
        csv.push_str(r);
        csv.push('\n');
    }
    std::fs::write(staged.file("sweep.csv"), &csv).context("cannot write sweep.csv")?;
    std::fs::write(staged.file("sweep.json"), serde_json::to_string_pretty(meta)? + "\n")
        .context("cannot write sweep.json")?;
    if meta.points_written == meta.points_total {
        let value_column = metric_header(&meta.metric).split(',').next_back().unwrap_or("");
        let header: Vec<&str> = csv.lines().next().unwrap_or("").split(',').collect();
        let col = header.iter().position(|h| *h == value_column).unwrap_or(header.len() - 1);
        let cells: Vec<Cell> = csv
            .lines()
            .skip(1)
            .map(|l| {
                let v = l.split(',').nth(col).unwrap_or("");
                if meta.metric == "final-state" { Cell::Category(v.to_string()) } else { Cell::Number(v.parse().ok()) }
            })
            .collect();
        let title = format!(
            "{}: {} over {}",
            meta.scenario.name.clone().unwrap_or_default(),
            meta.metric,
            meta.axes.iter().map(|a| a.key.as_str()).collect::<Vec<_>>().join(" × ")
        );
        heatmap::draw(
            &staged.file("heatmap.png"),
            &title,
            &meta.axes.iter().map(|a| (a.key.clone(), a.from, a.to, a.n)).collect::<Vec<_>>(),
            &cells,
            value_column,
        )?;
    }
    staged.commit()
}

pub fn merge(args: &MergeArgs) -> Result<()> {
    let mut metas = Vec::new();
    let mut rows: Vec<(u64, String)> = Vec::new();
    for dir in &args.shards {
        let text = std::fs::read_to_string(dir.join("sweep.json"))
            .with_context(|| format!("{}: not a sweep folder (no sweep.json)", dir.display()))?;
        let meta: SweepMeta = serde_json::from_str(&text).map_err(|e| anyhow!("{}: sweep.json: {e}", dir.display()))?;
        let csv = std::fs::read_to_string(dir.join("sweep.csv"))
            .with_context(|| format!("{}: no sweep.csv", dir.display()))?;
        for line in csv.lines().skip(1) {
            let i: u64 = line
                .split(',')
                .next()
                .and_then(|v| v.parse().ok())
                .ok_or_else(|| anyhow!("{}: sweep.csv: malformed row \"{line}\"", dir.display()))?;
            rows.push((i, line.to_string()));
        }
        metas.push((dir.clone(), meta));
    }
    let (first_dir, first) = &metas[0];
    let Some([_, n]) = first.shard else { bail!("{}: not a shard (written without --shard)", first_dir.display()) };
    let mut seen = vec![false; n];
    for (dir, m) in &metas {
        let same =
            m.axes == first.axes && m.metric == first.metric && m.scenario == first.scenario && m.t_end == first.t_end;
        if !same {
            bail!("{}: a shard of a different sweep than {}", dir.display(), first_dir.display());
        }
        match m.shard {
            Some([k, nn]) if nn == n && !seen[k - 1] => seen[k - 1] = true,
            Some([k, nn]) if nn == n => bail!("{}: shard {k}/{n} given twice", dir.display()),
            _ => bail!("{}: not one of the {n} shards of this sweep", dir.display()),
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        bail!("shard {}/{n} is missing", k + 1);
    }
    rows.sort_by_key(|r| r.0);
    rows.dedup_by_key(|r| r.0);
    if rows.len() as u64 != first.points_total {
        bail!("the shards hold {} of {} grid points", rows.len(), first.points_total);
    }
    let meta = SweepMeta { shard: None, points_written: rows.len() as u64, ..first.clone() };
    let lines: Vec<String> = rows.into_iter().map(|r| r.1).collect();
    let out = write_sweep(&args.out, &meta, &lines)?;
    println!("{} shards, {} grid points → {}", metas.len(), meta.points_total, out.display());
    Ok(())
}
