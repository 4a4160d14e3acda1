//! An output folder that appears complete or not at all, even when the process is interrupted.
//!
//! Each run writes into a hidden staging folder `.NAME.partial-PID-N` beside its target and renames
//! it into place when complete. Dropping it uncommitted removes it; so does Ctrl-C or SIGTERM once
//! [`remove_on_interrupt`] is installed; and a staging folder left by a process that no longer
//! exists (killed with SIGKILL, a power cut) is removed by the next run that writes beside it.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{Context, Result};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The staging folders of this process that are not committed yet.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Exit code after an interrupt: 128 + SIGINT, as shells report it.
pub const INTERRUPTED_EXIT_CODE: i32 = 130;

/// The infix of a staging folder's name.
const PARTIAL: &str = ".partial-";

/// A temporary folder beside `target`; [`StagedDir::commit`] renames it to `target` (replacing a
/// previous run there), and dropping it uncommitted removes it.
#[derive(Debug)]
pub struct StagedDir {
    temp: PathBuf,
    target: PathBuf,
    committed: bool,
}

fn live() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    LIVE.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

impl StagedDir {
    /// Creates the staging folder (and `target`'s parents), first removing stale staging
    /// folders of dead processes beside it.
    pub fn create(target: &Path) -> Result<Self> {
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent)
            .with_context(|| format!("--out {}: cannot create the output folder", target.display()))?;
        remove_stale(&parent);
        let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into());
        let temp =
            parent.join(format!(".{name}{PARTIAL}{}-{}", std::process::id(), COUNTER.fetch_add(1, Ordering::Relaxed)));
        std::fs::create_dir(&temp)
            .with_context(|| format!("--out {}: cannot write the output folder", target.display()))?;
        live().push(temp.clone());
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
        live().retain(|p| p != &self.temp);
        Ok(self.target.clone())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.temp);
            live().retain(|p| p != &self.temp);
        }
    }
}

/// The process id in a staging folder's name (`.NAME.partial-PID-N`), if it is one.
fn staging_pid(file_name: &str) -> Option<u32> {
    let rest = &file_name[file_name.rfind(PARTIAL)? + PARTIAL.len()..];
    let (pid, n) = rest.split_once('-')?;
    n.parse::<u64>().ok()?;
    if !file_name.starts_with('.') {
        return None;
    }
    pid.parse().ok()
}

/// Whether process `pid` is running. Only Linux can tell (through `/proc`); elsewhere every
/// process counts as running, so nothing is removed.
fn is_running(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    let proc = Path::new("/proc");
    !proc.join("self").exists() || proc.join(pid.to_string()).exists()
}

/// Removes the staging folders in `dir` whose process is gone.
fn remove_stale(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if let Some(pid) = staging_pid(&name)
            && !is_running(pid)
            && entry.path().is_dir()
        {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

/// Removes every uncommitted staging folder of this process. A worker may still be writing into
/// one, so each removal is tried a few times.
pub fn remove_all_live() {
    let dirs = live().clone();
    for dir in dirs {
        for _ in 0..5 {
            if std::fs::remove_dir_all(&dir).is_ok() || !dir.exists() {
                break;
            }
        }
    }
}

/// Installs a Ctrl-C / SIGTERM handler that removes the staging folders and exits with
/// [`INTERRUPTED_EXIT_CODE`]. For the `rotpend` binary; a library user keeps its own handler.
pub fn remove_on_interrupt() -> Result<()> {
    ctrlc::set_handler(|| {
        remove_all_live();
        eprintln!("interrupted: no output written");
        std::process::exit(INTERRUPTED_EXIT_CODE);
    })
    .context("cannot install the Ctrl-C handler")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn staging_names_are_recognised() {
        assert_eq!(staging_pid(".report-03.partial-1234-0"), Some(1234));
        assert_eq!(staging_pid(".a.partial-b.partial-77-12"), Some(77));
        assert_eq!(staging_pid("report-03"), None);
        assert_eq!(staging_pid(".x.partial-12"), None);
        assert_eq!(staging_pid("x.partial-12-3"), None, "staging folders are hidden");
    }

    #[test]
    fn stale_folders_of_dead_processes_go_and_live_ones_stay() {
        let dir = std::env::temp_dir().join(format!("rotpend-stale-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        // PIDs on Linux stay below 2²², so 999999999 is never a running process.
        let dead = dir.join(".run.partial-999999999-0");
        let mine = dir.join(format!(".run.partial-{}-999", std::process::id()));
        for d in [&dead, &mine] {
            std::fs::create_dir_all(d).unwrap_or_else(|e| panic!("{e}"));
        }
        let staged = StagedDir::create(&dir.join("run")).unwrap_or_else(|e| panic!("{e}"));
        if Path::new("/proc/self").exists() {
            assert!(!dead.exists(), "the dead process's folder is removed");
        }
        assert!(mine.exists(), "this process's folder stays");
        drop(staged);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
