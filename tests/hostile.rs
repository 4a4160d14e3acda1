//! Hostile and unlucky input as a user meets it: absurdly nested expressions, runs that end but
//! should not be trusted, and a disk that fills up. Always one line, exit code 2, nothing left.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::{Command, Output};

fn rotpend(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotpend")).current_dir(dir).args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

/// Exit 2, one `error:` line naming `needle`, no panic or debug text, nothing new in `dir`.
fn assert_one_line_error(dir: &Path, o: &Output, before: &[String], needle: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: ") && err.contains(needle), "{err}");
    for debug in ["panicked", "overflowed", "Custom {", "Os {", "kind:", "Error("] {
        assert!(!err.contains(debug), "{err}");
    }
    assert_eq!(entries(dir), before, "files left behind");
}

#[test]
fn deeply_nested_expressions_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let deep = |n: usize| format!("{}1{}", "(".repeat(n), ")".repeat(n));
    std::fs::write(d.join("deep.toml"), format!("[model]\npole_rate = \"{}\"\n", deep(100_000))).unwrap();
    let before = entries(d);
    let o = rotpend(d, &["run", "deep.toml"]);
    assert_one_line_error(d, &o, &before, "deep.toml: model.pole_rate: ");
    assert!(stderr(&o).contains("expression nested deeper than 100 levels"));
    assert!(stderr(&o).len() < 300, "the error quotes the expression briefly");
    // Through --set (one argument may hold at most 128 KiB on Linux).
    let set = format!("model.pole_rate={}", deep(60_000));
    let o = rotpend(d, &["run", "--preset", "3", "--set", &set]);
    assert_one_line_error(d, &o, &before, "model.pole_rate: ");
    assert!(stderr(&o).contains("expression nested deeper than 100 levels"));
    let grid = format!("model.pole_rate={}:2:3", deep(60_000));
    let o = rotpend(d, &["sweep", "--preset", "3", "--grid", &grid, "--metric", "flip-time"]);
    assert_one_line_error(d, &o, &before, "--grid");
}

#[test]
fn a_run_whose_energy_balance_misses_its_tolerance_says_so_and_the_presets_do_not() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Ω = 300 001 rad/s at the default tolerances: the run ends, but its energy balance closes
    // hundreds of times worse than rtol promises.
    let o = rotpend(
        d,
        &[
            "run",
            "--preset",
            "3",
            "--set",
            "model.pole_rate=300001",
            "--t-end",
            "0.2",
            "--video",
            "none",
            "--out",
            "fast",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("warning: report-03: the energy balance closes only to") && out.contains("simulate.rtol"),
        "{out}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("fast/summary.json")).unwrap()).unwrap();
    assert!(summary["warnings"][0].as_str().unwrap().contains("--rtol"), "{summary}");
    // A coarse RK4 step names the step.
    let o = rotpend(
        d,
        &[
            "run",
            "--preset",
            "7",
            "--integrator",
            "rk4",
            "--dt",
            "0.02",
            "--t-end",
            "5",
            "--video",
            "none",
            "--out",
            "rk4",
        ],
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("simulate.dt"));
    // The report's ten do not earn one.
    let o = rotpend(d, &["run", "--all", "--video", "none", "--out", "all"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!String::from_utf8_lossy(&o.stdout).contains("warning"));
    for n in 1..=10 {
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join(format!("all/report-{n:02}/summary.json"))).unwrap())
                .unwrap();
        assert_eq!(s["warnings"], serde_json::json!([]), "preset {n}");
    }
}

/// Mounts a tmpfs of `size` at `dir`; false where this process may not (not root, no mount).
fn mount_small_disk(dir: &Path, size: &str) -> bool {
    Command::new("mount")
        .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
        .arg(dir)
        .output()
        .is_ok_and(|o| o.status.success())
}

fn unmount(dir: &Path) {
    let _ = Command::new("umount").arg(dir).status();
}

#[test]
fn a_full_disk_is_a_sentence_and_leaves_nothing() {
    let base = tempfile::tempdir().unwrap();
    // Sizes at which the run fails writing the CSV, the plots, the animation.
    for size in ["300k", "1200k", "2500k", "4M"] {
        let disk = base.path().join(format!("disk-{size}"));
        std::fs::create_dir(&disk).unwrap();
        if !mount_small_disk(&disk, size) {
            eprintln!("skipped: cannot mount a small tmpfs here (needs root)");
            return;
        }
        let o = rotpend(&disk, &["run", "--preset", "3", "--out", "run"]);
        let result = std::panic::catch_unwind(|| {
            assert_one_line_error(&disk, &o, &[], "No space left on device");
            assert!(stderr(&o).contains("run"), "names the output folder: {}", stderr(&o));
            assert!(!stderr(&o).contains(".partial-"), "names the folder the user asked for: {}", stderr(&o));
        });
        unmount(&disk);
        if let Err(e) = result {
            std::panic::resume_unwind(e);
        }
    }
}

#[test]
fn merge_refuses_a_corrupt_sweep_description_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for k in ["1", "2"] {
        let o = rotpend(
            d,
            &[
                "sweep",
                "--preset",
                "3",
                "--grid",
                "model.pole_rate=0:1:4",
                "--metric",
                "jacobi-drift",
                "--t-end",
                "0.1",
                "--shard",
                &format!("{k}/2"),
                "--out",
                &format!("s{k}"),
            ],
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let meta = d.join("s1/sweep.json");
    let good = std::fs::read_to_string(&meta).unwrap();
    // Each once crashed or misled `merge` (review): K = 0, an empty grid, a huge N, a row index
    // beyond the grid.
    let edits: [(&str, &str, &str); 3] = [
        ("\"shard\": [\n    1,\n    2\n  ]", "\"shard\": [\n    0,\n    2\n  ]", "shard 0/2"),
        ("\"shard\": [\n    1,\n    2\n  ]", "\"shard\": [\n    1,\n    99999999999\n  ]", "is not a part"),
        ("\"n\": 4", "\"n\": 0", "at least 1"),
    ];
    for (from, to, needle) in edits {
        assert!(good.contains(from), "{good}");
        std::fs::write(&meta, good.replace(from, to)).unwrap();
        let before = entries(d);
        let o = rotpend(d, &["merge", "s1", "s2", "--out", "m"]);
        assert_one_line_error(d, &o, &before, needle);
    }
    std::fs::write(&meta, good).unwrap();
    let csv = d.join("s2/sweep.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    std::fs::write(&csv, text.replacen("\n1,", "\n7,", 1)).unwrap();
    let before = entries(d);
    let o = rotpend(d, &["merge", "s1", "s2", "--out", "m"]);
    assert_one_line_error(d, &o, &before, "malformed row");
}
