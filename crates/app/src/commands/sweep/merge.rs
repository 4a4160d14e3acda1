//! `rotpend merge`: the shards of one sweep joined into the sweep a single run would write.

use std::path::PathBuf;

use anyhow::{Context, Result, anyhow, bail};

use rotpend_scenario::expr::quote;

use super::grid::Grid;
use super::output::{SweepMeta, write_sweep};
use crate::cli::MergeArgs;

/// One shard folder's description and rows (by grid index).
fn read_shard(dir: &std::path::Path) -> Result<(SweepMeta, Vec<(u64, String)>)> {
    let text = std::fs::read_to_string(dir.join("sweep.json"))
        .with_context(|| format!("{}: not a sweep folder (no sweep.json)", dir.display()))?;
    let meta: SweepMeta = serde_json::from_str(&text).map_err(|e| anyhow!("{}: sweep.json: {e}", dir.display()))?;
    check_meta(&meta).map_err(|e| anyhow!("{}: sweep.json: {e}", dir.display()))?;
    let csv =
        std::fs::read_to_string(dir.join("sweep.csv")).with_context(|| format!("{}: no sweep.csv", dir.display()))?;
    let mut rows = Vec::new();
    for line in csv.lines().skip(1) {
        let i: u64 = line
            .split(',')
            .next()
            .and_then(|v| v.parse().ok())
            .filter(|i| *i < meta.points_total)
            .ok_or_else(|| anyhow!("{}: sweep.csv: malformed row \"{}\"", dir.display(), quote(line)))?;
        rows.push((i, line.to_string()));
    }
    Ok((meta, rows))
}

/// A description that can have been written by `rotpend sweep`: a valid grid of
/// `points_total` points and, for a shard, `1 ≤ K ≤ N ≤ points_total`.
fn check_meta(meta: &SweepMeta) -> Result<()> {
    let grid = Grid::new(meta.axes.clone())?;
    if grid.total() != meta.points_total {
        bail!("points_total {} does not match the grid's {}", meta.points_total, grid.total());
    }
    if let Some([k, n]) = meta.shard
        && !(1 <= k && k <= n && n as u64 <= meta.points_total.max(1))
    {
        bail!("shard {k}/{n} is not a part of a {}-point sweep", meta.points_total);
    }
    Ok(())
}

/// Checks that `metas` are each of the N shards of one sweep, once.
fn check_shards(metas: &[(PathBuf, SweepMeta)]) -> Result<()> {
    let (first_dir, first) = &metas[0];
    let Some([_, n]) = first.shard else { bail!("{}: not a shard (written without --shard)", first_dir.display()) };
    let mut seen = vec![false; n];
    for (dir, m) in metas {
        if !m.same_sweep(first) {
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
    Ok(())
}

/// `rotpend merge SHARD_DIR… --out DIR`.
pub fn merge(args: &MergeArgs) -> Result<()> {
    let mut metas = Vec::new();
    let mut rows: Vec<(u64, String)> = Vec::new();
    for dir in &args.shards {
        let (meta, shard_rows) = read_shard(dir)?;
        rows.extend(shard_rows);
        metas.push((dir.clone(), meta));
    }
    check_shards(&metas)?;
    let first = &metas[0].1;
    rows.sort_by_key(|r| r.0);
    rows.dedup_by_key(|r| r.0);
    // Indices are checked to lie below points_total, so as many distinct ones cover the grid.
    if rows.len() as u64 != first.points_total {
        bail!("the shards hold {} of {} grid points", rows.len(), first.points_total);
    }
    let meta = SweepMeta { shard: None, points_written: rows.len() as u64, ..first.clone() };
    let lines: Vec<String> = rows.into_iter().map(|r| r.1).collect();
    let out = write_sweep(&args.out, &meta, &lines)?;
    crate::say!("{} shards, {} grid points → {}", metas.len(), meta.points_total, out.display())?;
    Ok(())
}
