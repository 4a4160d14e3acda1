//! An output folder that appears complete or not at all, even when the process is interrupted.
//!
//! Each run writes into a hidden staging folder `.NAME.partial-PID-N` beside its target and renames
//! it into place when complete. Dropping it uncommitted removes it; so does Ctrl-C or SIGTERM once
//! [`remove_on_interrupt`] is installed; and a staging folder left by a process of this host that
//! no longer exists (killed with SIGKILL, a power cut) is removed by the next run on this host
//! that writes beside it. The host's name is part of the folder's, so runs on other machines
//! sharing the folder (Slurm array jobs on a network file system) are never touched.
//!
//! A folder already at the target is replaced only if rotpend wrote it (it holds the marker file
//! [`MARKER`], or, from versions before the marker, nothing but the files rotpend writes, one of
//! them a file only rotpend writes such as `summary.json`) or it is empty: `--out` pointed at a
//! folder of the user's own is refused rather than wiped. Each command checks
//! ([`check_replaceable`]) before its work, and the commit checks again.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use anyhow::{Context, Result};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The staging folders of this process that are not committed yet.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Exit code after an interrupt: 128 + SIGINT, as shells report it.
pub const INTERRUPTED_EXIT_CODE: i32 = 130;

/// The infix of a staging folder's name.
const PARTIAL: &str = ".partial-";

/// An output folder that cannot be created, written or replaced. It shows as the CLI's
/// `--out PATH: REASON`; the Python package raises it as an `OSError` naming the path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputError {
    /// The folder (or file) the output was to go to.
    pub path: PathBuf,
    /// Why it cannot.
    pub reason: String,
}

impl std::fmt::Display for OutputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "--out {}: {}", self.path.display(), self.reason)
    }
}

impl std::error::Error for OutputError {}

/// An [`OutputError`] for `path` as an `anyhow` error.
fn output_error(path: &Path, reason: impl Into<String>) -> anyhow::Error {
    OutputError { path: path.to_path_buf(), reason: reason.into() }.into()
}

/// The hidden file every committed output folder holds, so that a later run may replace it.
pub const MARKER: &str = ".rotpend-output";

/// The files the versions before [`MARKER`] wrote: a folder holding only these, one of them a
/// [`LEGACY_SIGNATURES`], is theirs.
const LEGACY_OUTPUTS: &[&str] = &[
    "trajectory.csv",
    "summary.json",
    "scenario.toml",
    "states.png",
    "states.svg",
    "energy.png",
    "energy.svg",
    "animation.gif",
    "animation.mp4",
    "sweep.csv",
    "sweep.json",
    "heatmap.png",
    "branches.csv",
    "critical.json",
    "bifurcation.png",
    "bifurcation.svg",
    "section.csv",
    "section.png",
    "section.svg",
    "lyapunov.csv",
    "lyapunov.png",
    "lyapunov.svg",
];

/// The files only rotpend writes (a user may well keep a `scenario.toml` or a plot of that name,
/// not these): an older version's folder holds one.
const LEGACY_SIGNATURES: &[&str] = &["summary.json", "sweep.json", "branches.csv", "section.csv", "lyapunov.csv"];

/// `Ok` if a run may put its output at `target`: nothing is there, or an empty folder, or a
/// folder rotpend wrote (see the module's documentation).
pub fn check_replaceable(target: &Path) -> Result<()> {
    if !target.exists() {
        return Ok(());
    }
    if !target.is_dir() {
        return Err(output_error(target, "exists and is not a folder"));
    }
    if target.join(MARKER).is_file() {
        return Ok(());
    }
    let unreadable = |e: std::io::Error| output_error(target, format!("cannot read the folder: {e}"));
    let entries = std::fs::read_dir(target).map_err(unreadable)?;
    let (mut foreign, mut ours) = (Vec::new(), Vec::new());
    for entry in entries {
        let entry = entry.map_err(unreadable)?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let is_file = entry.file_type().map(|t| t.is_file()).unwrap_or(false);
        if is_file && LEGACY_OUTPUTS.contains(&name.as_str()) { ours.push(name) } else { foreign.push(name) }
    }
    if foreign.is_empty() && (ours.is_empty() || ours.iter().any(|n| LEGACY_SIGNATURES.contains(&n.as_str()))) {
        return Ok(());
    }
    if foreign.is_empty() {
        // Only names rotpend uses, but none that only rotpend writes: the user's own files.
        foreign = ours;
    }
    foreign.sort();
    let more = if foreign.len() > 3 { format!(" and {} more", foreign.len() - 3) } else { String::new() };
    Err(output_error(
        target,
        format!(
            "the folder exists and holds files rotpend did not write ({}{more}); name a new or empty folder, or remove it first",
            foreign[..foreign.len().min(3)].join(", ")
        ),
    ))
}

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
    /// folders of dead processes beside it. Fails if `target` is a folder a run may not
    /// replace ([`check_replaceable`]).
    pub fn create(target: &Path) -> Result<Self> {
        check_replaceable(target)?;
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent)
            .map_err(|e| output_error(target, format!("cannot create the output folder: {e}")))?;
        remove_stale(&parent);
        let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into());
        let temp = parent.join(format!(
            ".{name}{PARTIAL}{}-{}-{}",
            host(),
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir(&temp).map_err(|e| output_error(target, format!("cannot write the output folder: {e}")))?;
        live().push(temp.clone());
        let staged = Self { temp, target: target.to_path_buf(), committed: false };
        std::fs::write(staged.file(MARKER), "written by rotpend: a later run may replace this folder\n")
            .map_err(|e| output_error(target, format!("cannot write the output folder: {e}")))?;
        Ok(staged)
    }

    /// Path of a file inside the staging folder.
    pub fn file(&self, name: &str) -> PathBuf {
        self.temp.join(name)
    }

    /// Moves the finished folder into place.
    pub fn commit(mut self) -> Result<PathBuf> {
        check_replaceable(&self.target)?;
        if self.target.is_dir() {
            std::fs::remove_dir_all(&self.target)
                .map_err(|e| output_error(&self.target, format!("cannot replace the previous output: {e}")))?;
        }
        std::fs::rename(&self.temp, &self.target)
            .map_err(|e| output_error(&self.target, format!("cannot move the output into place: {e}")))?;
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

/// This host's name as staging folders carry it (letters, digits, `_` and `.` only), or `host`.
fn host() -> String {
    let name = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| std::fs::read_to_string("/etc/hostname"))
        .unwrap_or_default();
    let name: String = name.trim().chars().filter(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == '.').collect();
    if name.is_empty() { "host".into() } else { name }
}

/// The host and process id in a staging folder's name (`.NAME.partial-HOST-PID-N`), if it is one.
fn staging_owner(file_name: &str) -> Option<(&str, u32)> {
    if !file_name.starts_with('.') {
        return None;
    }
    let rest = &file_name[file_name.rfind(PARTIAL)? + PARTIAL.len()..];
    let mut parts = rest.rsplitn(3, '-');
    let (n, pid, host) = (parts.next()?, parts.next()?, parts.next()?);
    n.parse::<u64>().ok()?;
    Some((host, pid.parse().ok()?))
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

/// Removes the staging folders in `dir` of this host's processes that are gone.
fn remove_stale(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let here = host();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if let Some((host, pid)) = staging_owner(&name)
            && host == here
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

/// Set when Ctrl-C or SIGTERM arrived; then, once the staging folders are gone, `CLEANED`.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);
static CLEANED: AtomicBool = AtomicBool::new(false);

/// Installs a Ctrl-C / SIGTERM handler that removes the staging folders and exits with
/// [`INTERRUPTED_EXIT_CODE`]. For the `rotpend` binary; a library user keeps its own handler.
pub fn remove_on_interrupt() -> Result<()> {
    ctrlc::set_handler(|| {
        INTERRUPTED.store(true, Ordering::SeqCst);
        remove_all_live();
        CLEANED.store(true, Ordering::SeqCst);
        crate::note!("interrupted: no output written");
        std::process::exit(INTERRUPTED_EXIT_CODE);
    })
    .context("cannot install the Ctrl-C handler")
}

/// Whether an interrupt is being handled. A run whose staging folder the handler removed fails
/// with an I/O error; the binary then calls this, and [`wait_for_cleanup`], instead of reporting
/// that error.
pub fn was_interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// Waits (at most five seconds) until the interrupt handler has removed the staging folders.
pub fn wait_for_cleanup() {
    let start = std::time::Instant::now();
    while !CLEANED.load(Ordering::SeqCst) && start.elapsed() < std::time::Duration::from_secs(5) {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn staging_names_are_recognised() {
        assert_eq!(staging_owner(".report-03.partial-node7-1234-0"), Some(("node7", 1234)));
        assert_eq!(staging_owner(".a.partial-b.partial-h-77-12"), Some(("h", 77)));
        assert_eq!(staging_owner("report-03"), None);
        assert_eq!(staging_owner(".x.partial-12-3"), None, "no host");
        assert_eq!(staging_owner("x.partial-h-12-3"), None, "staging folders are hidden");
    }

    #[test]
    fn stale_folders_of_dead_processes_go_and_live_ones_stay() {
        let dir = std::env::temp_dir().join(format!("rotpend-stale-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        // PIDs on Linux stay below 2²², so 999999999 is never a running process.
        let dead = dir.join(format!(".run.partial-{}-999999999-0", host()));
        let mine = dir.join(format!(".run.partial-{}-{}-999", host(), std::process::id()));
        // A dead process id of another machine sharing the folder: not ours to judge.
        let elsewhere = dir.join(".run.partial-some.other.host-999999999-0");
        for d in [&dead, &mine, &elsewhere] {
            std::fs::create_dir_all(d).unwrap_or_else(|e| panic!("{e}"));
        }
        let staged = StagedDir::create(&dir.join("run")).unwrap_or_else(|e| panic!("{e}"));
        if Path::new("/proc/self").exists() {
            assert!(!dead.exists(), "the dead process's folder is removed");
        }
        assert!(mine.exists(), "this process's folder stays");
        assert!(elsewhere.exists(), "another host's folder stays");
        drop(staged);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn only_folders_rotpend_wrote_are_replaced() {
        let dir = std::env::temp_dir().join(format!("rotpend-replace-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let write = |path: &Path, text: &str| {
            std::fs::create_dir_all(path.parent().unwrap_or(Path::new("."))).unwrap_or_else(|e| panic!("{e}"));
            std::fs::write(path, text).unwrap_or_else(|e| panic!("{e}"));
        };
        let commit_into = |target: &Path| -> Result<PathBuf> {
            let staged = StagedDir::create(target)?;
            std::fs::write(staged.file("summary.json"), "{}\n")?;
            staged.commit()
        };

        // The user's own folder: refused before anything is written, and left as it was.
        let own = dir.join("own");
        write(&own.join("keep.txt"), "keep");
        std::fs::create_dir_all(own.join("sub")).unwrap_or_else(|e| panic!("{e}"));
        let err = commit_into(&own).expect_err("a folder of the user's is not replaced");
        let typed = err.downcast_ref::<OutputError>().expect("an OutputError");
        assert_eq!(typed.path, own);
        let err = err.to_string();
        assert!(err.starts_with(&format!("--out {}: the folder exists", own.display())), "{err}");
        assert!(err.contains("holds files rotpend did not write (keep.txt, sub)"), "{err}");
        assert!(own.join("keep.txt").is_file() && own.join("sub").is_dir());
        let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{e}")).flatten().collect();
        assert_eq!(leftovers.len(), 1, "no staging folder is left beside it");

        // A previous run's folder (with the marker), an older version's (only its files), an
        // empty folder and nothing at all: replaced or created.
        let previous = dir.join("previous");
        commit_into(&previous).unwrap_or_else(|e| panic!("{e}"));
        assert!(previous.join(MARKER).is_file(), "a committed folder carries the marker");
        write(&previous.join("notes.txt"), "a file of the user's beside the marker");
        commit_into(&previous).unwrap_or_else(|e| panic!("{e}"));
        assert!(!previous.join("notes.txt").exists());
        let legacy = dir.join("legacy");
        write(&legacy.join("trajectory.csv"), "t\n");
        write(&legacy.join("summary.json"), "{}");
        commit_into(&legacy).unwrap_or_else(|e| panic!("{e}"));
        assert!(legacy.join(MARKER).is_file() && !legacy.join("trajectory.csv").exists());
        // A file of the user's with a name rotpend uses, and none that only rotpend writes: kept.
        let project = dir.join("project");
        write(&project.join("scenario.toml"), "# my notes\n");
        let err = commit_into(&project).expect_err("the user's scenario file is not replaced").to_string();
        assert!(err.contains("holds files rotpend did not write (scenario.toml)"), "{err}");
        assert_eq!(std::fs::read_to_string(project.join("scenario.toml")).ok().as_deref(), Some("# my notes\n"));
        let empty = dir.join("empty");
        std::fs::create_dir_all(&empty).unwrap_or_else(|e| panic!("{e}"));
        commit_into(&empty).unwrap_or_else(|e| panic!("{e}"));
        commit_into(&dir.join("new")).unwrap_or_else(|e| panic!("{e}"));

        // A file where the folder would go.
        write(&dir.join("file"), "x");
        let err = commit_into(&dir.join("file")).expect_err("a file is not replaced").to_string();
        assert!(err.ends_with("exists and is not a folder"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
