//! The command line as a user meets it: outputs, round trips and every kind of bad input.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::{Command, Output};

const HEADER: &str = "t,theta1,theta2,theta1_dot,theta2_dot,theta1_ddot,theta2_ddot,kinetic,potential,energy,jacobi,motor_torque,motor_power,motor_work,dissipated_work,pole_angle,pole_rate,angular_momentum,hinge1_stuck,hinge2_stuck";

fn rotpend(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotpend")).current_dir(dir).args(args).output().expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs a command that must fail: exit code 2, one `error:` line naming `field`, no panic, and
/// no output folder (nor a staging folder) left behind.
fn assert_fails(args: &[&str], field: &str, setup: impl FnOnce(&Path)) {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path());
    let before: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    let o = rotpend(dir.path(), args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert!(lines.len() == 1 && lines[0].starts_with("error: "), "{args:?}: not one error line: {err}");
    assert!(err.contains(field), "{args:?}: error does not name `{field}`: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    let after: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(before, after, "{args:?}: left files behind");
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

#[test]
fn preset_run_writes_every_output_with_the_exact_header() {
    let dir = tempfile::tempdir().unwrap();
    let o = rotpend(dir.path(), &["run", "--preset", "3", "--t-end", "1", "--out", "r3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["trajectory.csv", "summary.json", "states.png", "states.svg", "energy.png", "energy.svg", "scenario.toml"]
    {
        assert!(dir.path().join("r3").join(f).is_file(), "missing {f}");
    }
    let csv = std::fs::read_to_string(dir.path().join("r3/trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(HEADER));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 101, "one row per 0.01 s from 0 to 1 inclusive");
    assert_eq!(rows[100][0], 1.0);
    assert!(rows.iter().all(|r| r.len() == 20));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("r3/summary.json")).unwrap()).unwrap();
    for key in [
        "program",
        "scenario",
        "integrator",
        "statistics",
        "initial",
        "final",
        "max_jacobi_drift",
        "energy_balance_residual",
        "wall_time_secs",
    ] {
        assert!(summary.get(key).is_some(), "summary lacks {key}");
    }
    assert_eq!(summary["scenario"]["model"]["link1"]["j"], serde_json::json!(1.0 / 12.0));
    assert!(summary["max_jacobi_drift"].as_f64().unwrap() < 1e-8);
    assert!(summary["equilibrium_start"].is_null());
}

#[test]
fn preset_toml_round_trips_through_run() {
    let dir = tempfile::tempdir().unwrap();
    for n in ["4", "9"] {
        let toml = rotpend(dir.path(), &["presets", "--toml", n]);
        assert!(toml.status.success());
        write(dir.path(), "edit.toml", &String::from_utf8(toml.stdout).unwrap());
        let a = rotpend(dir.path(), &["run", "--preset", n, "--t-end", "2", "--out", "a"]);
        let b = rotpend(dir.path(), &["run", "edit.toml", "--t-end", "2", "--out", "b"]);
        assert!(a.status.success() && b.status.success(), "{} {}", stderr(&a), stderr(&b));
        let read = |d: &str| std::fs::read_to_string(dir.path().join(d).join("trajectory.csv")).unwrap();
        assert_eq!(read("a"), read("b"), "preset {n}: the printed file must reproduce the preset exactly");
    }
}

#[test]
fn resolved_scenario_reproduces_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let a = rotpend(dir.path(), &["run", "--preset", "8", "--t-end", "1", "--set", "model.link2.m=0.5", "--out", "a"]);
    assert!(a.status.success(), "{}", stderr(&a));
    let b = rotpend(dir.path(), &["run", "a/scenario.toml", "--out", "b"]);
    assert!(b.status.success(), "{}", stderr(&b));
    let read = |d: &str| std::fs::read_to_string(dir.path().join(d).join("trajectory.csv")).unwrap();
    assert_eq!(read("a"), read("b"));
}

#[test]
fn unstable_start_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let o = rotpend(dir.path(), &["run", "--preset", "5", "--t-end", "0.5", "--out", "r5"]);
    assert!(o.status.success());
    assert!(stderr(&o).contains("unstable equilibrium") && stderr(&o).contains("e-folding time"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("r5/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["equilibrium_start"]["unstable"], serde_json::json!(true));
    assert!(summary["equilibrium_start"]["e_folding_time"].as_f64().unwrap() > 0.0);
}

#[test]
fn run_all_writes_ten_folders() {
    let dir = tempfile::tempdir().unwrap();
    let o = rotpend(dir.path(), &["run", "--all", "--t-end", "0.2", "--out", "all"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for n in 1..=10 {
        assert!(dir.path().join(format!("all/report-{n:02}/trajectory.csv")).is_file());
    }
}

#[test]
fn a_closed_pipe_on_stdout_ends_quietly_after_the_output_is_written() {
    // `rotpend … | head -1`: the reader has gone before the first line. No panic, no message,
    // the exit code of a tool that SIGPIPE stops, and a run's folder whole.
    let dir = tempfile::tempdir().unwrap();
    let run = ["run", "--preset", "1", "--t-end", "0.5", "--video", "none", "--out", "r1"];
    let commands: [&[&str]; 5] = [
        &["presets"],
        &["presets", "--toml", "3"],
        &["equilibria", "--preset", "3"],
        &["equilibria", "--preset", "3", "--json"],
        &run,
    ];
    for args in commands {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = Command::new(env!("CARGO_BIN_EXE_rotpend"))
            .current_dir(dir.path())
            .args(args)
            .stdout(writer)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(141), "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o), "", "{args:?}");
    }
    let mut files: Vec<_> = std::fs::read_dir(dir.path().join("r1")).unwrap().map(|e| e.unwrap().file_name()).collect();
    files.sort();
    assert_eq!(
        files,
        [
            ".rotpend-output",
            "energy.png",
            "energy.svg",
            "scenario.toml",
            "states.png",
            "states.svg",
            "summary.json",
            "trajectory.csv"
        ]
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "a staging folder was left");
    // With stderr closed too, a bad input still exits 2 (`eprintln!` would panic: 101).
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let status = Command::new(env!("CARGO_BIN_EXE_rotpend"))
        .current_dir(dir.path())
        .args(["run", "--preset", "99"])
        .stderr(writer)
        .status()
        .unwrap();
    assert_eq!(status.code(), Some(2));
}

#[test]
fn presets_lists_all_ten() {
    let dir = tempfile::tempdir().unwrap();
    let o = rotpend(dir.path(), &["presets"]);
    let out = String::from_utf8(o.stdout).unwrap();
    for n in 1..=10 {
        assert!(out.contains(&format!("report-{n:02}")));
    }
}

#[test]
fn bad_files_are_one_line_errors() {
    let none = |_: &Path| {};
    assert_fails(&["run", "missing.toml"], "missing.toml", none);
    assert_fails(&["run", "bad.toml"], "line 2", |d| write(d, "bad.toml", "[model]\npole_rate = = 3\n"));
    assert_fails(&["run", "t.toml"], "model.link1.m", |d| write(d, "t.toml", "[model.link1]\nm = \"heavy\"\n"));
    assert_fails(&["run", "t.toml"], "model.link1.m", |d| write(d, "t.toml", "[model.link1]\nm = true\n"));
    assert_fails(&["run", "u.toml"], "did you mean `model.pole_rate`", |d| {
        write(d, "u.toml", "[model]\npole_rat = 1.0\n")
    });
    assert_fails(&["run", "u.toml"], "did you mean `initial.theta1`", |d| {
        write(d, "u.toml", "[initial]\ntheta_1 = 1.0\n")
    });
    assert_fails(&["run", "n.toml"], "model.g", |d| write(d, "n.toml", "[model]\ng = nan\n"));
    assert_fails(&["run", "n.toml"], "initial.theta2", |d| write(d, "n.toml", "[initial]\ntheta2 = inf\n"));
    assert_fails(&["run", "m.toml"], "model.link2.m", |d| write(d, "m.toml", "[model.link2]\nm = -1.0\n"));
    assert_fails(&["run", "m.toml"], "model.link1.l", |d| write(d, "m.toml", "[model.link1]\nl = 0\n"));
    assert_fails(&["run", "a.toml"], "model.link1.a", |d| write(d, "a.toml", "[model.link1]\na = 1.5\n"));
    assert_fails(&["run", "d.toml"], "model.damping.matrix", |d| {
        write(d, "d.toml", "[model.damping]\nkind = \"matrix\"\nmatrix = [[1.0, 2.0], [2.0, 1.0]]\n")
    });
    assert_fails(&["run", "d.toml"], "model.damping.matrix", |d| {
        write(d, "d.toml", "[model.damping]\nkind = \"matrix\"\nmatrix = [[1.0, 0.5], [0.0, 1.0]]\n")
    });
    assert_fails(&["run", "d.toml"], "model.damping.c1", |d| write(d, "d.toml", "[model.damping]\nc1 = -2\n"));
    assert_fails(&["run", "d.toml"], "model.damping.kind", |d| {
        write(d, "d.toml", "[model.damping]\nkind = \"sticky\"\n")
    });
}

#[test]
fn bad_flags_are_one_line_errors() {
    let none = |_: &Path| {};
    assert_fails(&["run", "--preset", "3", "--t-end", "0"], "simulate.t_end", none);
    assert_fails(&["run", "--preset", "3", "--t-end", "-1"], "simulate.t_end", none);
    assert_fails(&["run", "--preset", "3", "--dt-out", "0"], "simulate.dt_out", none);
    assert_fails(&["run", "--preset", "3", "--dt-out", "30"], "simulate.dt_out", none);
    assert_fails(&["run", "--preset", "3", "--rtol", "0"], "simulate.rtol", none);
    assert_fails(&["run", "--preset", "3", "--atol", "1.5"], "simulate.atol", none);
    assert_fails(&["run", "--preset", "3", "--integrator", "euler"], "euler", none);
    assert_fails(&["run", "--preset", "11"], "--preset", none);
    assert_fails(&["run", "--preset", "3", "--set", "model.g=nan"], "model.g", none);
    assert_fails(&["run", "--preset", "3", "--set", "model.pole_rte=1"], "did you mean `model.pole_rate`", none);
    assert_fails(&["run", "--preset", "3", "--set", "model.pole_rate"], "KEY=VALUE", none);
    assert_fails(&["run", "--preset", "3", "--set", "model.pole_rate=2*"], "model.pole_rate", none);
    assert_fails(&["run", "--preset", "3", "--integrator", "dop853", "--dt", "0.01"], "simulate.dt", none);
    assert_fails(&["run", "--preset", "3", "--integrator", "rk4", "--dt", "-0.01"], "dt", none);
    assert_fails(&["run"], "--preset", none);
    assert_fails(&["presets", "--toml", "0"], "--toml", none);
    assert_fails(&["run", "--preset", "3", "--t-end", "0.1", "--out", "blocker/sub"], "blocker/sub", |d| {
        write(d, "blocker", "a file")
    });
    assert_fails(&["run", "--all", "--t-end", "0.1", "--set", "model.link1.m=0"], "model.link1.m", none);
}
