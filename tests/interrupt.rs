//! Interrupting a run leaves nothing behind: Ctrl-C (SIGINT) and SIGTERM remove the staging
//! folder, and a staging folder of a process that died without cleaning up (SIGKILL) is removed
//! by the next run that writes beside it.

#![allow(clippy::unwrap_used, clippy::expect_used)]
#![cfg(unix)]

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Longest wait for a run to start writing or to exit: generous for a loaded CI machine.
const PATIENCE: Duration = Duration::from_secs(60);

/// Starts `rotpend run` on a preset long enough (animation included) to be interrupted.
fn start_run(dir: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_rotpend"))
        .current_dir(dir)
        .args(["run", "--preset", "3", "--t-end", "60", "--out", "run"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Names of the staging folders in `dir`.
fn staging(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".partial-"))
        .collect()
}

/// Waits until the run has created its staging folder.
fn wait_for_staging(dir: &Path, child: &mut Child) {
    let start = Instant::now();
    while staging(dir).is_empty() {
        assert!(child.try_wait().unwrap().is_none(), "the run ended before it was interrupted");
        assert!(start.elapsed() < PATIENCE, "no staging folder appeared");
        std::thread::sleep(Duration::from_millis(5));
    }
    // Let it write a file or two into the folder.
    std::thread::sleep(Duration::from_millis(200));
}

fn signal(child: &Child, name: &str) {
    let ok = Command::new("kill").args([&format!("-{name}"), &child.id().to_string()]).status().unwrap();
    assert!(ok.success());
}

fn wait(mut child: Child) -> std::process::ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        if start.elapsed() > PATIENCE {
            let _ = child.kill();
            panic!("the run did not exit after the signal");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn sigint_and_sigterm_leave_no_staging_folder() {
    for name in ["INT", "TERM"] {
        let dir = tempfile::tempdir().unwrap();
        let mut child = start_run(dir.path());
        wait_for_staging(dir.path(), &mut child);
        signal(&child, name);
        let status = wait(child);
        assert_eq!(status.code(), Some(130), "SIG{name}: exit code");
        assert_eq!(staging(dir.path()), Vec::<String>::new(), "SIG{name}: staging folder left behind");
        assert!(!dir.path().join("run").exists(), "SIG{name}: a half-written output folder");
    }
}

#[test]
fn a_later_run_removes_the_staging_folder_of_a_killed_one() {
    let dir = tempfile::tempdir().unwrap();
    let mut child = start_run(dir.path());
    wait_for_staging(dir.path(), &mut child);
    child.kill().unwrap();
    child.wait().unwrap();
    let left = staging(dir.path());
    assert_eq!(left.len(), 1, "SIGKILL cannot clean up: {left:?}");
    let o = Command::new(env!("CARGO_BIN_EXE_rotpend"))
        .current_dir(dir.path())
        .args(["run", "--preset", "1", "--t-end", "0.5", "--video", "none", "--out", "next"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(staging(dir.path()), Vec::<String>::new(), "the dead run's folder is removed");
    assert!(dir.path().join("next/trajectory.csv").is_file());
}
