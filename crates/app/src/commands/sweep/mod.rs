//! `rotpend sweep` and `rotpend merge`: grids of runs, in parallel, with a heat map.
//!
//! The base scenario is read once; each grid point sets its numbers on it by typed key
//! ([`rotpend_scenario::Scenario::with_numbers`]), so a point costs its integration and
//! nothing more.

pub mod grid;
mod merge;
pub mod metric;
pub mod output;

use std::fmt::Write as _;

use anyhow::{Context, Result, anyhow, bail};
use indicatif::ParallelProgressIterator;
use rayon::prelude::*;
use rotpend_scenario::Scenario;

use super::common::{load, out_dir, parse_set, positive};
use crate::cli::SweepArgs;
use grid::{Axis, Grid, parse_shard};
pub use merge::merge;
use metric::Metric;
use output::{SweepMeta, write_sweep};

/// The CSV row of grid point `index`: index, axis values, metric columns.
fn row(base: &Scenario, grid: &Grid, metric: Metric, index: u64) -> Result<String> {
    let point = grid.point(index);
    let mut line = index.to_string();
    for (_, v) in &point {
        // Round-trip formatting: the value is exactly the grid value.
        let _ = write!(line, ",{v:?}");
    }
    let at = || format!("grid point {index} ({})", line.split_once(',').map_or("", |(_, v)| v).replace(',', ", "));
    let s = base.with_numbers(&point).map_err(|e| anyhow!("{}: {e}", at()))?;
    let m = metric.evaluate(&s).map_err(|e| anyhow!("{}: {e}", at()))?;
    line.push(',');
    line.push_str(&m);
    Ok(line)
}

/// The base scenario (with `--t-end`) and the grid, every corner checked up front so a bad
/// corner fails before hours of work.
fn prepare(args: &SweepArgs) -> Result<(Scenario, Grid)> {
    let axes: Vec<Axis> = args.grid.iter().map(|g| Axis::parse(g)).collect::<Result<_>>()?;
    let grid = Grid::new(axes)?;
    let mut extra = Vec::new();
    if let Some(t) = &args.t_end {
        positive("--t-end", t)?;
        extra.push(("simulate.t_end".to_string(), t.clone()));
    }
    let _ = parse_set(&args.scenario.source.set)?;
    let base = load(&args.scenario, &extra)?;
    for corner in grid.corners() {
        match base.with_numbers(&corner) {
            Err(e) => bail!("--grid: {e}"),
            Ok(s) => args.metric.check_applies(&s)?,
        }
    }
    Ok((base, grid))
}

/// `rotpend sweep`.
pub fn sweep(args: &SweepArgs) -> Result<()> {
    let (base, grid) = prepare(args)?;
    let total = grid.total();
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    if args.threads == Some(0) {
        bail!("--threads: must be at least 1");
    }
    let indices: Vec<u64> = (0..total).filter(|i| shard.is_none_or(|(k, n)| (*i as usize) % n == k - 1)).collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .context("cannot start worker threads")?;
    let bar = super::common::progress_bar(indices.len() as u64, "runs", args.out.quiet);
    let rows: Result<Vec<String>> = pool.install(|| {
        indices.par_iter().progress_with(bar.clone()).map(|&i| row(&base, &grid, args.metric, i)).collect()
    });
    bar.finish_and_clear();
    let rows = rows?;
    let meta = SweepMeta {
        version: env!("CARGO_PKG_VERSION").into(),
        scenario: base.to_file(),
        axes: grid.axes.clone(),
        metric: args.metric,
        t_end: base.spec.t_end,
        shard: shard.map(|(k, n)| [k, n]),
        points_total: total,
        points_written: rows.len() as u64,
    };
    let suffix = shard.map_or(String::new(), |(k, n)| format!("-shard-{k}-of-{n}"));
    let out = write_sweep(&out_dir(&args.out, &base, &format!("sweep{suffix}")), &meta, &rows)?;
    if args.scenario.json {
        return super::common::print_json(&meta);
    }
    if !args.out.quiet {
        println!(
            "{}: {} of {total} grid points, metric {} → {}",
            base.name,
            rows.len(),
            args.metric.name(),
            out.display()
        );
    }
    Ok(())
}
