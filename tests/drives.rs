//! The real rig from the command line (docs/physics.md §10): the named examples, the new CSV columns and
//! summary fields, the analysis commands that need a constant Ω, folds, sweeps over the new keys.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::TAU;
use std::path::Path;
use std::process::{Command, Output};

fn rotpend(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotpend")).current_dir(dir).args(args).output().expect("the binary runs")
}

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn one_error(o: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: ") && err.contains(needle), "{err}");
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// The CSV as named columns (empty cells as NaN).
fn columns(dir: &Path) -> std::collections::HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
    let mut out: std::collections::HashMap<String, Vec<f64>> = names.iter().map(|n| (n.clone(), Vec::new())).collect();
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), names.len(), "{line}");
        for (n, c) in names.iter().zip(cells) {
            out.get_mut(n).unwrap().push(if c.is_empty() { f64::NAN } else { c.parse().unwrap() });
        }
    }
    out
}

#[test]
fn spin_up_turns_the_pole_along_the_smooth_ramp() {
    let dir = tempfile::tempdir().unwrap();
    ok(&rotpend(dir.path(), &["run", "--preset", "spin-up", "--video", "none", "--out", "s"]));
    let c = columns(&dir.path().join("s"));
    let (t, phi, omega) = (&c["t"], &c["pole_angle"], &c["pole_rate"]);
    assert!(c["jacobi"].iter().all(|h| h.is_nan()), "h is not defined while Ω varies");
    for k in (0..t.len()).step_by(97) {
        // Ω = 2π (1 − cos(π t/5))/2 up to 5 s, then 2π; φ its integral.
        let (w, p) = if t[k] < 5.0 {
            let s = t[k] / 5.0;
            (
                TAU * 0.5 * (1.0 - (std::f64::consts::PI * s).cos()),
                TAU * 5.0 * 0.5 * (s - (std::f64::consts::PI * s).sin() / std::f64::consts::PI),
            )
        } else {
            (TAU, TAU * (2.5 + t[k] - 5.0))
        };
        assert!(
            (omega[k] - w).abs() < 1e-12 && (phi[k] - p).abs() < 1e-9,
            "t = {}: ({}, {}) vs ({w}, {p})",
            t[k],
            omega[k],
            phi[k]
        );
    }
    let s = summary(&dir.path().join("s"));
    assert_eq!(s["drive"], "ramp");
    assert!(s["max_jacobi_drift"].is_null() && s["conserved"]["jacobi"].is_null());
    assert!(s["energy_balance_residual"].as_f64().unwrap() < 1e-7, "{}", s["energy_balance_residual"]);
    assert!(s["final"]["motor_work"].as_f64().unwrap() > 1.0, "the drive did work");
}

#[test]
fn a_free_pole_without_torque_keeps_its_energy_and_angular_momentum() {
    let dir = tempfile::tempdir().unwrap();
    let out = ok(&rotpend(
        dir.path(),
        &["run", "--preset", "free-pole", "--video", "none", "--out", "f", "--rtol", "1e-12", "--atol", "1e-12"],
    ));
    assert!(out.contains("free pole"), "{out}");
    let s = summary(&dir.path().join("f"));
    let conserved = &s["conserved"];
    assert_eq!(conserved["energy"]["applies"], true);
    assert_eq!(conserved["angular_momentum"]["applies"], true);
    assert!(conserved["energy"]["max_drift"].as_f64().unwrap() < 1e-8, "{conserved}");
    assert!(conserved["angular_momentum"]["max_drift"].as_f64().unwrap() < 1e-8, "{conserved}");
    // The swinging links slow the pole (the figure-skater effect).
    let c = columns(&dir.path().join("f"));
    let slowest = c["pole_rate"].iter().copied().fold(f64::INFINITY, f64::min);
    assert!(slowest < 0.95 * TAU, "Ω never dropped below {slowest}");
}

#[test]
fn a_motor_spins_a_free_pole_up_and_the_energy_balance_closes() {
    let dir = tempfile::tempdir().unwrap();
    ok(&rotpend(dir.path(), &["run", "--preset", "motor", "--video", "none", "--out", "m"]));
    let s = summary(&dir.path().join("m"));
    assert_eq!((s["drive"].as_str(), s["conserved"]["energy"]["applies"].as_bool()), (Some("free"), Some(false)));
    assert!(s["energy_balance_residual"].as_f64().unwrap() < 1e-7);
    let c = columns(&dir.path().join("m"));
    let n = c["t"].len() - 1;
    assert_eq!(c["pole_rate"][0], 0.0);
    assert!(c["pole_rate"][n] > 5.0 && c["pole_rate"][n] < TAU, "Ω(20 s) = {}", c["pole_rate"][n]);
    // τ = stall·(1 − Ω/free speed) in every row.
    for k in 0..=n {
        let tau = 4.0 * (1.0 - c["pole_rate"][k] / TAU);
        assert!((c["motor_torque"][k] - tau).abs() < 1e-12, "row {k}");
    }
}

#[test]
fn analysis_of_the_rotating_frame_needs_a_constant_rate() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &["equilibria", "--preset", "spin-up"][..],
        &["bifurcation", "--preset", "motor", "--pole-rate", "0:5"],
        &["poincare", "--preset", "free-pole"],
    ] {
        one_error(&rotpend(dir.path(), args), "needs a constant pole rate");
    }
    one_error(
        &rotpend(
            dir.path(),
            &["sweep", "--preset", "spin-up", "--grid", "initial.theta1=0:1:2", "--metric", "jacobi-drift"],
        ),
        "jacobi-drift",
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "nothing written");
}

#[test]
fn with_a_hub_offset_bifurcation_reports_folds() {
    let dir = tempfile::tempdir().unwrap();
    let out = ok(&rotpend(dir.path(), &["bifurcation", "--preset", "hub-offset", "--pole-rate", "0:12", "--out", "b"]));
    assert!(out.contains("fold"), "{out}");
    let critical: Vec<serde_json::Value> =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("b/critical.json")).unwrap()).unwrap();
    assert!(!critical.is_empty() && critical.iter().all(|c| c["type"] == "fold"), "{critical:?}");
    // Without the offset the same rods give pitchforks.
    let out =
        ok(&rotpend(dir.path(), &["bifurcation", "--preset", "4", "--pole-rate", "0:12", "--out", "p", "--json"]));
    assert!(out.contains("\"pitchfork\"") && !out.contains("\"fold\""), "{out}");
}

#[test]
fn the_new_keys_are_sweep_axes_and_lyapunov_takes_a_free_pole() {
    let dir = tempfile::tempdir().unwrap();
    ok(&rotpend(
        dir.path(),
        &[
            "sweep",
            "--preset",
            "spin-up",
            "--grid",
            "model.hub_offset=0:0.5:2",
            "--grid",
            "model.pole.to=2:8:2",
            "--metric",
            "final-state",
            "--t-end",
            "2",
            "--out",
            "s",
        ],
    ));
    let csv = std::fs::read_to_string(dir.path().join("s/sweep.csv")).unwrap();
    assert!(csv.starts_with("index,model.hub_offset,model.pole.to,"), "{csv}");
    assert_eq!(csv.lines().count(), 5);
    let out = ok(&rotpend(dir.path(), &["lyapunov", "--preset", "free-pole", "--t-end", "20", "--json", "--out", "l"]));
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let exponents = j["exponents"].as_array().unwrap();
    assert_eq!(exponents.len(), 6, "θ1, θ2, θ̇1, θ̇2, φ, Ω");
    let header = std::fs::read_to_string(dir.path().join("l/lyapunov.csv")).unwrap();
    assert!(header.starts_with("t,lambda1,lambda2,lambda3,lambda4,lambda5,lambda6\n"));
}

#[test]
fn set_turns_a_report_preset_into_a_driven_rig_and_presets_print_the_examples() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "run",
        "--preset",
        "3",
        "--set",
        "model.pole.kind=ramp",
        "--set",
        "model.pole.to=2*pi",
        "--set",
        "model.pole.end=5",
        "--t-end",
        "6",
        "--video",
        "none",
        "--out",
        "r",
    ];
    ok(&rotpend(dir.path(), &args));
    let c = columns(&dir.path().join("r"));
    assert_eq!(c["pole_rate"][0], 0.0);
    assert_eq!(*c["pole_rate"].last().unwrap(), TAU);
    let listing = ok(&rotpend(dir.path(), &["presets"]));
    for name in ["spin-up", "motor", "free-pole", "hub-offset"] {
        assert!(listing.contains(name), "{listing}");
    }
    // An example printed as a file runs exactly as the preset does.
    std::fs::write(dir.path().join("motor.toml"), ok(&rotpend(dir.path(), &["presets", "--toml", "motor"]))).unwrap();
    ok(&rotpend(dir.path(), &["run", "motor.toml", "--t-end", "2", "--video", "none", "--out", "from-file"]));
    ok(&rotpend(dir.path(), &["run", "--preset", "motor", "--t-end", "2", "--video", "none", "--out", "from-preset"]));
    let read = |d: &str| std::fs::read_to_string(dir.path().join(d).join("trajectory.csv")).unwrap();
    assert_eq!(read("from-file"), read("from-preset"));
    one_error(&rotpend(dir.path(), &["run", "--preset", "spin-dn"]), "spin-up, motor, free-pole, hub-offset");
}

#[test]
fn the_report_page_shows_the_drive() {
    let dir = tempfile::tempdir().unwrap();
    ok(&rotpend(dir.path(), &["run", "--preset", "spin-up", "--t-end", "2", "--video", "none", "--out", "s"]));
    ok(&rotpend(dir.path(), &["report", "s", "--out", "page"]));
    let html = std::fs::read_to_string(dir.path().join("page/index.html")).unwrap();
    assert!(html.contains("smooth ramp 0.0000 → 6.2832 rad/s over [0, 5] s"), "the drive is named");
    assert!(html.contains("h is defined for a constant Ω only"));
}

#[test]
fn dry_friction_from_the_command_line_sticks_and_says_when() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("dry.toml"),
        "[model.dry_friction]\nhinge1 = 1.5\nhinge2 = 0.8\n[initial]\ntheta1 = 1.2\ntheta2 = 0.4\n[simulate]\nt_end = 15\n",
    )
    .unwrap();
    let out = ok(&rotpend(dir.path(), &["run", "dry.toml", "--video", "none", "--out", "d"]));
    assert!(out.contains("stuck at rest from t = "), "{out}");
    let c = columns(&dir.path().join("d"));
    let n = c["t"].len() - 1;
    assert_eq!((c["hinge1_stuck"][n], c["hinge2_stuck"][n]), (1.0, 1.0));
    assert_eq!((c["theta1_dot"][n], c["theta2_dot"][n]), (0.0, 0.0));
    assert!(c["hinge1_stuck"].contains(&0.0), "it slipped first");
    let s = summary(&dir.path().join("d"));
    let dry = &s["dry_friction"];
    assert!(dry["at_rest_from"].as_f64().unwrap() > 0.5, "{dry}");
    assert!(s["final_equilibrium"].is_null(), "stuck is not an equilibrium of U");
    assert!(s["energy_balance_residual"].as_f64().unwrap() < 1e-7);
    // A sweep over starts ends stuck at different places: a band of rest positions.
    let sweep = [
        "sweep",
        "dry.toml",
        "--grid",
        "initial.theta1=0.8:1.4:4",
        "--metric",
        "final-state",
        "--t-end",
        "15",
        "--out",
        "s",
    ];
    ok(&rotpend(dir.path(), &sweep));
    let csv = std::fs::read_to_string(dir.path().join("s/sweep.csv")).unwrap();
    let outcomes: Vec<&str> = csv.lines().skip(1).map(|l| l.rsplit(',').next().unwrap()).collect();
    assert!(outcomes.iter().all(|o| o.starts_with("stuck(")), "{outcomes:?}");
    let distinct: std::collections::HashSet<&&str> = outcomes.iter().collect();
    assert!(distinct.len() > 1, "{outcomes:?}");
    for args in [
        &["lyapunov", "dry.toml"][..],
        &["sweep", "dry.toml", "--grid", "initial.theta1=0:1:2", "--metric", "flip-time"],
    ] {
        one_error(&rotpend(dir.path(), args), "dry friction");
    }
}
