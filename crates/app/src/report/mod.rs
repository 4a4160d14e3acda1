//! The HTML report of a batch of runs: `index.html` with an overview table, the report's §7.2
//! claims held against the runs, its errata, and a section per run. Offline, every asset
//! relative.

pub mod claims;
pub mod html;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};

use crate::output::summary::Summary;
use rotpend_scenario::{self as scenario, Scenario};

/// One run folder, read back.
#[derive(Debug, Clone)]
pub struct RunRecord {
    /// The folder.
    pub dir: PathBuf,
    /// Its summary.json.
    pub summary: Summary,
    /// The resolved scenario.
    pub scenario: Scenario,
}

impl RunRecord {
    /// Reads `dir/summary.json`.
    pub fn load(dir: &Path) -> Result<Self> {
        let path = dir.join("summary.json");
        if !path.is_file() {
            bail!("{}: not a rotpend run folder (no summary.json)", dir.display());
        }
        let text = std::fs::read_to_string(&path).with_context(|| format!("{}: cannot read", path.display()))?;
        let summary: Summary =
            serde_json::from_str(&text).map_err(|e| anyhow!("{}: not a rotpend summary: {e}", path.display()))?;
        let name = summary.scenario.name.clone().unwrap_or_else(|| "run".into());
        let scenario =
            scenario::resolve(summary.scenario.clone(), &name).map_err(|e| anyhow!("{}: {e}", path.display()))?;
        Ok(Self { dir: dir.to_path_buf(), summary, scenario })
    }

    /// `file` inside the run folder, as seen from `page_dir` (with `/` separators).
    pub fn asset(&self, page_dir: &Path, file: &str) -> String {
        let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
        let rel = pathdiff::diff_paths(abs(&self.dir), abs(page_dir)).unwrap_or_else(|| self.dir.clone());
        let mut parts: Vec<String> = rel.components().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect();
        parts.retain(|p| p != ".");
        parts.push(file.to_string());
        parts.join("/")
    }
}

/// Writes `out_dir/index.html` for `runs` (atomically: a partial file is renamed into place).
pub fn write_page(runs: &[RunRecord], out_dir: &Path) -> Result<PathBuf> {
    std::fs::create_dir_all(out_dir)
        .with_context(|| format!("--out {}: cannot create the folder", out_dir.display()))?;
    let page = html::page(runs, out_dir);
    let target = out_dir.join("index.html");
    let partial = out_dir.join(format!(".index.html.partial-{}", std::process::id()));
    std::fs::write(&partial, page).with_context(|| format!("--out {}: cannot write index.html", out_dir.display()))?;
    std::fs::rename(&partial, &target).with_context(|| format!("{}: cannot move into place", target.display()))?;
    Ok(target)
}
