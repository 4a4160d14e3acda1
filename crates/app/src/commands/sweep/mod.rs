//! `rotpend sweep` and `rotpend merge`: grids of runs, in parallel, with a heat map.
//!
//! The base scenario is read once; each grid point sets its numbers on it by typed key
//! ([`rotpend_scenario::Scenario::with_numbers`]), so a point costs its integration and
//! nothing more.

pub mod grid;
mod merge;
pub mod output;

use std::fmt::Write as _;

use anyhow::{Context, Result, anyhow, bail};
use indicatif::ProgressBar;
use rayon::prelude::*;
use rotpend_scenario::Scenario;

use super::common::{load, out_dir, parse_set, positive};
use crate::cli::SweepArgs;
use crate::metric::Metric;
use crate::output::staging::check_replaceable;
use grid::{Axis, Grid, parse_shard};
pub use merge::merge;
use output::{SweepMeta, write_sweep};

/// Grid point `index`: the start of its CSV row (index and axis values) and its scenario.
fn point(base: &Scenario, grid: &Grid, index: u64) -> Result<(String, Scenario)> {
    let point = grid.point(index);
    // Room for the index, the values and the metric's columns (a final state's are ~200 bytes).
    let mut line = String::with_capacity(256);
    let _ = write!(line, "{index}");
    grid.write_values(index, &mut line);
    let s = base.with_numbers(&point).map_err(|e| anyhow!("{}: {e}", at(index, &line)))?;
    Ok((line, s))
}

/// "grid point N (values)" for errors, from the row's start.
fn at(index: u64, line: &str) -> String {
    format!("grid point {index} ({})", line.split_once(',').map_or("", |(_, v)| v).replace(',', ", "))
}

/// The CSV row of grid point `index`, point by point: index, axis values, metric columns.
#[cfg(test)]
fn row(base: &Scenario, grid: &Grid, metric: Metric, index: u64) -> Result<String> {
    let (mut line, s) = point(base, grid, index)?;
    let m = metric.evaluate(&s).map_err(|e| anyhow!("{}: {e}", at(index, &line)))?;
    line.push(',');
    line.push_str(&m);
    Ok(line)
}

/// Every row, in the order of `indices`: in batches of [`Metric::batch_size`] points
/// ([`Metric::evaluate_batch`]) where the metric and the base run on SIMD lanes, else point by
/// point ([`Metric::evaluate`]).
fn rows(base: &Scenario, grid: &Grid, metric: Metric, indices: &[u64], bar: &ProgressBar) -> Result<Vec<String>> {
    let batch = metric.batch_size(base);
    let finish = |mut line: String, index: u64, columns: Result<String>| {
        let columns = columns.map_err(|e| anyhow!("{}: {e}", at(index, &line)))?;
        line.push(',');
        line.push_str(&columns);
        Ok(line)
    };
    if batch == 1 {
        // Point by point, without a batch's vectors: moving scenarios between them was a
        // noticeable part of a sweep of short runs.
        return indices
            .par_iter()
            .map(|&index| {
                let (line, s) = point(base, grid, index)?;
                let row = finish(line, index, metric.evaluate(&s));
                bar.inc(1);
                row
            })
            .collect();
    }
    let batches: Result<Vec<Vec<String>>> = indices
        .par_chunks(batch)
        .map(|batch| {
            let points = batch.iter().map(|&i| point(base, grid, i)).collect::<Result<Vec<_>>>()?;
            let (lines, scenarios): (Vec<String>, Vec<Scenario>) = points.into_iter().unzip();
            let columns = metric.evaluate_batch(base, &scenarios);
            let rows =
                lines.into_iter().zip(batch).zip(columns).map(|((line, &index), m)| finish(line, index, m)).collect();
            bar.inc(batch.len() as u64);
            rows
        })
        .collect();
    Ok(batches?.into_iter().flatten().collect())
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
    let suffix = shard.map_or(String::new(), |(k, n)| format!("-shard-{k}-of-{n}"));
    let dir = out_dir(&args.out, &base, &format!("sweep{suffix}"));
    check_replaceable(&dir)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .context("cannot start worker threads")?;
    if !args.out.quiet {
        let keys: Vec<String> = grid.axes.iter().map(|a| a.key.clone()).collect();
        if let Some(note) = args.metric.lanes_hint(&base, &keys, "`--set simulate.integrator=auto`") {
            crate::note!("note: {note}");
        }
    }
    let bar = super::common::progress_bar(indices.len() as u64, "runs", args.out.quiet);
    let rows = pool.install(|| rows(&base, &grid, args.metric, &indices, &bar));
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
    let out = write_sweep(&dir, &meta, &rows)?;
    if args.scenario.json {
        return super::common::print_json(&meta);
    }
    if !args.out.quiet {
        crate::say!(
            "{}: {} of {total} grid points, metric {} → {}",
            base.name,
            rows.len(),
            args.metric.name(),
            out.display()
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Preset 3 at the given tolerance with `integrator = "auto"` (Vern9 at 1e-8: on lanes).
    fn preset3(tol: &str) -> Scenario {
        let source = rotpend_scenario::Source::preset("3").unwrap_or_else(|e| panic!("{e}"));
        let set = |k: &str, v: &str| (k.to_string(), v.to_string());
        let overrides = [
            set("simulate.integrator", "auto"),
            set("simulate.rtol", tol),
            set("simulate.atol", tol),
            set("simulate.t_end", "6"),
        ];
        rotpend_scenario::load(&source, &overrides).unwrap_or_else(|e| panic!("{e}"))
    }

    fn grid(axes: &[&str]) -> Grid {
        Grid::new(axes.iter().map(|a| Axis::parse(a).unwrap_or_else(|e| panic!("{e}"))).collect())
            .unwrap_or_else(|e| panic!("{e}"))
    }

    /// The rows on lanes are, byte for byte, the rows computed point by point.
    fn lanes_match_points(base: &Scenario, grid: &Grid, batch: &[u64]) {
        let metric = Metric::FinalState;
        assert!(metric.lanes_model(base).is_some(), "preset 3 runs on lanes");
        let on_lanes = rows(base, grid, metric, batch, &ProgressBar::hidden()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(on_lanes.len(), batch.len());
        for (&i, got) in batch.iter().zip(&on_lanes) {
            assert_eq!(got, &row(base, grid, metric, i).unwrap_or_else(|e| panic!("{e}")), "point {i}");
        }
    }

    #[test]
    fn final_state_rows_on_lanes_are_the_rows_point_by_point() {
        let torus = grid(&["initial.theta1=-pi:pi:12", "initial.theta2=-pi:pi:11"]);
        let all: Vec<u64> = (0..torus.total()).collect();
        lanes_match_points(&preset3("1e-8"), &torus, &all);
        // Rates too, a shard's order, and a tolerance where auto runs Vern7 (no lanes).
        let rates = grid(&["initial.theta1_dot=-6:6:9", "initial.theta2=-3:3:5"]);
        lanes_match_points(&preset3("1e-7"), &rates, &[44, 3, 17, 0, 9, 30, 31, 2]);
        lanes_match_points(&preset3("1e-5"), &rates, &[1, 2, 3]);
        // Points whose model differs from the base's (Ω = 1.5 and 3.5 rad/s, not 2.5) run point
        // by point, beside those on lanes.
        let omega = grid(&["model.pole_rate=1.5:3.5:3", "initial.theta1=0:2:3"]);
        let rate = rotpend_scenario::keys::find_number("model.pole_rate").unwrap_or_else(|e| panic!("{e}"));
        let base = preset3("1e-8").with_numbers(&[(rate, 2.5)]).unwrap_or_else(|e| panic!("{e}"));
        lanes_match_points(&base, &omega, &(0..9).collect::<Vec<_>>());
    }

    #[test]
    fn a_sweep_that_could_run_on_lanes_says_how() {
        let with = |integrator: &str, tol: &str| {
            let source = rotpend_scenario::Source::preset("3").unwrap_or_else(|e| panic!("{e}"));
            let overrides = [
                ("simulate.integrator".to_string(), integrator.to_string()),
                ("simulate.rtol".to_string(), tol.to_string()),
                ("simulate.atol".to_string(), tol.to_string()),
            ];
            rotpend_scenario::load(&source, &overrides).unwrap_or_else(|e| panic!("{e}"))
        };
        let starts = ["initial.theta1".to_string(), "initial.theta2".to_string()];
        let final_state = Metric::FinalState;
        // The preset's own DOP853 at 1e-8: the note, naming what would change.
        let how = "`--set simulate.integrator=auto`";
        let note = final_state.lanes_hint(&with("dop853", "1e-8"), &starts, how).expect("a note for dop853 at 1e-8");
        assert!(
            note.contains("report-03 integrates with dop853") && note.contains("simulate.integrator=auto"),
            "{note}"
        );
        assert!(!note.contains('\n'));
        // Lanes already (auto, vern9), a tolerance where auto is not Vern9, another metric, or a
        // swept model parameter: no note.
        assert_eq!(final_state.lanes_hint(&with("auto", "1e-8"), &starts, how), None);
        assert_eq!(final_state.lanes_hint(&with("vern9", "1e-8"), &starts, how), None);
        assert_eq!(final_state.lanes_hint(&with("dop853", "1e-5"), &starts, how), None);
        assert_eq!(Metric::FlipTime.lanes_hint(&with("dop853", "1e-8"), &starts, how), None);
        let over_omega = ["model.pole_rate".to_string(), "initial.theta1".to_string()];
        assert_eq!(final_state.lanes_hint(&with("dop853", "1e-8"), &over_omega, how), None);
        let over_t_end = ["simulate.t_end".to_string()];
        assert!(final_state.lanes_hint(&with("dopri5", "1e-8"), &over_t_end, how).is_some());
    }
}
