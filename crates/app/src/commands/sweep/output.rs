//! A sweep's files: `sweep.csv` (a row per grid point), `sweep.json` (what was swept, so shards
//! can be checked and joined) and, for a whole sweep, `heatmap.png`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use rotpend_scenario::file::ScenarioFile;
use serde::{Deserialize, Serialize};

use super::grid::Axis;
use crate::metric::Metric;
use crate::output::heatmap::{self, Cell};
use crate::output::staging::StagedDir;

/// What `sweep.json` records.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepMeta {
    /// rotpend's version.
    pub version: String,
    /// The base scenario, every value explicit.
    pub scenario: ScenarioFile,
    /// The grid axes, first varying fastest.
    pub axes: Vec<Axis>,
    /// The metric.
    pub metric: Metric,
    /// Length of each run, s.
    pub t_end: f64,
    /// `[K, N]` when this is one shard.
    pub shard: Option<[usize; 2]>,
    /// Points of the whole grid.
    pub points_total: u64,
    /// Points in this folder's CSV.
    pub points_written: u64,
}

impl SweepMeta {
    /// Whether `other` is a part of the same sweep.
    pub fn same_sweep(&self, other: &SweepMeta) -> bool {
        self.axes == other.axes
            && self.metric == other.metric
            && self.scenario == other.scenario
            && self.t_end == other.t_end
    }
}

/// Writes sweep.csv, sweep.json and the heat map (when the sweep is complete) into `dir`, whole
/// or not at all. `rows` are the CSV rows without their line ends.
pub fn write_sweep(dir: &Path, meta: &SweepMeta, rows: &[String]) -> Result<PathBuf> {
    let staged = StagedDir::create(dir)?;
    write_files(&staged, meta, rows).with_context(|| dir.display().to_string())?;
    staged.commit()
}

fn write_files(staged: &StagedDir, meta: &SweepMeta, rows: &[String]) -> Result<()> {
    let mut csv = String::from("index");
    for a in &meta.axes {
        let _ = write!(csv, ",{}", a.key);
    }
    let _ = writeln!(csv, ",{}", meta.metric.columns().join(","));
    for r in rows {
        csv.push_str(r);
        csv.push('\n');
    }
    std::fs::write(staged.file("sweep.csv"), &csv).context("cannot write sweep.csv")?;
    std::fs::write(staged.file("sweep.json"), serde_json::to_string_pretty(meta)? + "\n")
        .context("cannot write sweep.json")?;
    if meta.points_written == meta.points_total {
        draw_heatmap(&staged.file("heatmap.png"), meta, rows)?;
    }
    Ok(())
}

/// `name (unit)`, or the name alone where there is no unit.
fn with_unit(name: &str, unit: Option<&str>) -> String {
    match unit {
        Some(unit) => format!("{name} ({unit})"),
        None => name.to_string(),
    }
}

/// The heat map of the metric's last column over the grid.
fn draw_heatmap(path: &Path, meta: &SweepMeta, rows: &[String]) -> Result<()> {
    let cells: Vec<Cell> = rows
        .iter()
        .map(|l| {
            let v = l.rsplit(',').next().unwrap_or("");
            if meta.metric.is_categorical() { Cell::Category(v.to_string()) } else { Cell::Number(v.parse().ok()) }
        })
        .collect();
    let title = format!(
        "{}: {} over {}",
        meta.scenario.name.clone().unwrap_or_default(),
        meta.metric.name(),
        meta.axes.iter().map(|a| a.key.as_str()).collect::<Vec<_>>().join(" × ")
    );
    let axes: Vec<(String, f64, f64, usize)> = meta
        .axes
        .iter()
        .map(|a| (with_unit(&a.key, rotpend_scenario::keys::unit(&a.key)), a.from, a.to, a.n))
        .collect();
    let value = with_unit(meta.metric.value_column(), meta.metric.value_unit());
    let labels = heatmap::ValueLabels { value: &value, missing: meta.metric.missing_label() };
    heatmap::draw(path, &title, &axes, &cells, &labels)
}
