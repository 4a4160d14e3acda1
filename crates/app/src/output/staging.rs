//! An output folder that appears complete or not at all.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{Context, Result};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A temporary folder beside `target`; [`StagedDir::commit`] renames it to `target` (replacing a
/// previous run there), and dropping it uncommitted removes it.
#[derive(Debug)]
pub struct StagedDir {
    temp: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl StagedDir {
    /// Creates the staging folder (and `target`'s parents).
    pub fn create(target: &Path) -> Result<Self> {
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent)
            .with_context(|| format!("--out {}: cannot create the output folder", target.display()))?;
        let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into());
        let temp =
            parent.join(format!(".{name}.partial-{}-{}", std::process::id(), COUNTER.fetch_add(1, Ordering::Relaxed)));
        std::fs::create_dir(&temp)
            .with_context(|| format!("--out {}: cannot write the output folder", target.display()))?;
        Ok(Self { temp, target: target.to_path_buf(), committed: false })
    }

    /// Path of a file inside the staging folder.
    pub fn file(&self, name: &str) -> PathBuf {
        self.temp.join(name)
    }

    /// Moves the finished folder into place.
    pub fn commit(mut self) -> Result<PathBuf> {
        if self.target.is_dir() {
            std::fs::remove_dir_all(&self.target)
                .with_context(|| format!("{}: cannot replace the previous output", self.target.display()))?;
        } else if self.target.exists() {
            anyhow::bail!("--out {}: exists and is not a folder", self.target.display());
        }
        std::fs::rename(&self.temp, &self.target)
            .with_context(|| format!("{}: cannot move the output into place", self.target.display()))?;
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.temp);
        }
    }
}
