//! The analysis commands as a user runs them.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::{Command, Output};

fn rotpend(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotpend")).current_dir(dir).args(args).output().expect("the binary runs")
}

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_str(&ok(o)).unwrap()
}

fn fails(dir: &Path, args: &[&str], needle: &str) {
    let o = rotpend(dir, args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.lines().count() == 1 && err.contains(needle), "{args:?}: {err}");
}

#[test]
fn equilibria_at_pi_match_physics() {
    let dir = tempfile::tempdir().unwrap();
    let v = json(&rotpend(dir.path(), &["equilibria", "--preset", "3", "--json"]));
    let list = v.as_array().unwrap();
    assert_eq!(list.len(), 6);
    let stable: Vec<_> = list.iter().filter(|e| e["kind"] == "stable").collect();
    assert_eq!(stable.len(), 2);
    for e in stable {
        assert!((e["theta1"].as_f64().unwrap().abs() - 0.6861586314).abs() < 1e-9);
        assert!((e["theta2"].as_f64().unwrap().abs() - 0.8516059023).abs() < 1e-9);
        assert_eq!(e["natural_frequencies"].as_array().unwrap().len(), 2);
        assert_eq!(e["eigenvalues"].as_array().unwrap().len(), 4);
        // Friction makes every eigenvalue decay.
        assert!(e["eigenvalues_damped"].as_array().unwrap().iter().all(|p| p[0].as_f64().unwrap() <= 1e-12));
    }
    let hanging = list.iter().find(|e| e["theta1"] == 0.0 && e["theta2"] == 0.0).unwrap();
    assert_eq!(hanging["kind"], "saddle");
    let v = json(&rotpend(dir.path(), &["equilibria", "--preset", "1", "--json"]));
    assert_eq!(v.as_array().unwrap().len(), 4);
}

#[test]
fn bifurcation_finds_the_critical_spins() {
    let dir = tempfile::tempdir().unwrap();
    ok(&rotpend(dir.path(), &["bifurcation", "--preset", "1", "--pole-rate", "0:12", "--steps", "120", "--out", "b"]));
    let critical: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("b/critical.json")).unwrap()).unwrap();
    let g = 9.81f64;
    let expected = [
        ((3.0 - 6.0 / 7f64.sqrt()) * g).sqrt(),
        ((3.0 * 22f64.sqrt() - 3.0) / 7.0 * g).sqrt(),
        ((3.0 * 22f64.sqrt() + 3.0) / 7.0 * g).sqrt(),
        ((3.0 + 6.0 / 7f64.sqrt()) * g).sqrt(),
    ];
    let got: Vec<f64> = critical.as_array().unwrap().iter().map(|c| c["pole_rate"].as_f64().unwrap()).collect();
    assert_eq!(got.len(), 4);
    for (a, b) in got.iter().zip(expected) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
    assert_eq!(critical[0]["kind_below"], "stable");
    assert_eq!(critical[0]["kind_above"], "saddle");
    let csv = std::fs::read_to_string(dir.path().join("b/branches.csv")).unwrap();
    assert!(csv.starts_with("pole_rate,theta1,theta2,kind,branch\n"));
    let at_end = csv.lines().filter(|l| l.starts_with("12,")).count();
    assert_eq!(at_end, 12);
    assert!(dir.path().join("b/bifurcation.png").is_file());
    fails(dir.path(), &["bifurcation", "--preset", "1", "--pole-rate", "3"], "--pole-rate");
    fails(dir.path(), &["bifurcation", "--preset", "1", "--pole-rate", "1:1"], "--pole-rate");
}

#[test]
fn poincare_crossings_lie_on_the_section_and_keep_h() {
    let dir = tempfile::tempdir().unwrap();
    let v = json(&rotpend(
        dir.path(),
        &["poincare", "--preset", "3", "--starts", "4", "--t-end", "100", "--json", "--out", "p"],
    ));
    let h0 = v["jacobi"].as_f64().unwrap();
    assert_eq!(v["starts"].as_array().unwrap().len(), 4);
    let csv = std::fs::read_to_string(dir.path().join("p/section.csv")).unwrap();
    let mut n = 0;
    for line in csv.lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert!(f[2].sin().abs() < 1e-10, "on θ1 = 0: {}", f[2]);
        assert!(f[4] > 0.0, "upwards");
        assert!((f[6] - h0).abs() < 1e-8, "h conserved");
        n += 1;
    }
    assert!(n > 50);
    fails(dir.path(), &["poincare", "--preset", "3", "--section", "theta3=0"], "--section");
}

#[test]
fn lyapunov_json_has_four_exponents_summing_to_zero() {
    let dir = tempfile::tempdir().unwrap();
    let v = json(&rotpend(dir.path(), &["lyapunov", "--preset", "3", "--t-end", "1000", "--json", "--out", "l"]));
    let e: Vec<f64> = v["exponents"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert_eq!(e.len(), 4);
    assert!(e.windows(2).all(|w| w[0] >= w[1]), "largest first");
    assert!(e.iter().sum::<f64>().abs() < 1e-3);
    assert!(dir.path().join("l/lyapunov.png").is_file() && dir.path().join("l/lyapunov.csv").is_file());
}

fn csv(dir: &Path, sub: &str) -> String {
    std::fs::read_to_string(dir.join(sub).join("sweep.csv")).unwrap()
}

#[test]
fn sweeps_do_not_depend_on_threads_and_shards_merge_back() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = [
        "sweep",
        "--preset",
        "4",
        "--grid",
        "initial.theta1=-pi:pi:9",
        "--grid",
        "initial.theta2=-2:2:7",
        "--metric",
        "final-state",
        "--t-end",
        "8",
    ];
    let with = |extra: &[&str]| {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        a.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    let run = |args: Vec<String>| ok(&rotpend(d, &args.iter().map(String::as_str).collect::<Vec<_>>()));
    // The preset names dop853: the sweep says how it would run on SIMD lanes (not with --quiet).
    let stderr = |args: Vec<String>| {
        let o = rotpend(d, &args.iter().map(String::as_str).collect::<Vec<_>>());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let note = stderr(with(&["--threads", "1", "--out", "one"]));
    assert!(note.contains("with `--set simulate.integrator=auto` this sweep would run on SIMD lanes"), "{note}");
    assert_eq!(stderr(with(&["--quiet", "--out", "quiet"])), "");
    run(with(&["--threads", "2", "--out", "two"]));
    let meta: serde_json::Value =
        serde_json::from_str(&run(with(&["--threads", "2", "--json", "--out", "three"]))).unwrap();
    assert_eq!(meta["points_total"], serde_json::json!(63));
    assert_eq!(meta["metric"], "final-state");
    assert_eq!(csv(d, "one"), csv(d, "two"));
    assert_eq!(csv(d, "one").lines().count(), 1 + 63);
    assert!(d.join("one/heatmap.png").is_file());
    run(with(&["--shard", "1/2", "--out", "s1"]));
    run(with(&["--shard", "2/2", "--out", "s2"]));
    assert!(!d.join("s1/heatmap.png").exists(), "a shard alone draws no map");
    ok(&rotpend(d, &["merge", "s1", "s2", "--out", "merged"]));
    assert_eq!(csv(d, "merged"), csv(d, "one"));
    assert!(d.join("merged/heatmap.png").is_file());
    fails(d, &["merge", "s1", "--out", "m2"], "shard 2/2 is missing");
    fails(d, &["merge", "s1", "s1", "--out", "m3"], "given twice");
    fails(d, &["merge", "one", "--out", "m4"], "not a shard");
}

#[test]
fn sweeps_on_simd_lanes_do_not_depend_on_threads_or_shards() {
    // Vern9 at 1e-8 on the constant-drive rig: final-state runs go on SIMD lanes, in batches.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = [
        "sweep",
        "--preset",
        "3",
        "--grid",
        "initial.theta1=-pi:pi:23",
        "--grid",
        "initial.theta2=-pi:pi:13",
        "--metric",
        "final-state",
        "--t-end",
        "4",
        "--set",
        "simulate.integrator=auto",
        "--set",
        "simulate.rtol=1e-8",
        "--set",
        "simulate.atol=1e-8",
    ];
    let run = |extra: &[&str]| ok(&rotpend(d, &[&base[..], extra].concat()));
    let on_lanes = rotpend(d, &[&base[..], &["--out", "noteless"]].concat());
    assert!(!String::from_utf8_lossy(&on_lanes.stderr).contains("note:"), "already on lanes: no note");
    run(&["--threads", "1", "--out", "one"]);
    run(&["--threads", "2", "--out", "two"]);
    run(&["--shard", "1/3", "--out", "s1"]);
    run(&["--shard", "2/3", "--out", "s2"]);
    run(&["--shard", "3/3", "--out", "s3"]);
    ok(&rotpend(d, &["merge", "s1", "s2", "s3", "--out", "merged"]));
    assert_eq!(csv(d, "one"), csv(d, "two"));
    assert_eq!(csv(d, "merged"), csv(d, "one"));
    assert_eq!(csv(d, "one").lines().count(), 1 + 23 * 13);
}

#[test]
fn other_metrics_give_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (metric, t_end) in [("flip-time", "5"), ("jacobi-drift", "2"), ("lyapunov", "10")] {
        ok(&rotpend(
            d,
            &[
                "sweep",
                "--preset",
                "3",
                "--grid",
                "initial.theta1_dot=0:12:5",
                "--metric",
                metric,
                "--t-end",
                t_end,
                "--out",
                metric,
            ],
        ));
        let text = csv(d, metric);
        let rows: Vec<&str> = text.lines().skip(1).collect();
        assert_eq!(rows.len(), 5);
        let numbers = rows.iter().filter(|r| r.rsplit(',').next().unwrap().parse::<f64>().is_ok()).count();
        assert!(numbers >= 1, "{metric}: {text}");
    }
    // flip-time of the inverted start is immediate-ish, of a gentle start never.
    ok(&rotpend(
        d,
        &[
            "sweep",
            "--preset",
            "1",
            "--grid",
            "initial.theta1=0.1:2.5:2",
            "--set",
            "initial.theta2=0",
            "--metric",
            "flip-time",
            "--t-end",
            "3",
            "--out",
            "flip",
        ],
    ));
    let text = csv(d, "flip");
    let last: Vec<&str> = text.lines().skip(1).map(|r| r.rsplit(',').next().unwrap()).collect();
    assert_eq!(last[0], "", "a 0.1 rad swing never flips");
    fails(d, &["sweep", "--preset", "3", "--grid", "model.pole_rat=0:1:3", "--metric", "lyapunov"], "did you mean");
    fails(d, &["sweep", "--preset", "3", "--grid", "model.pole_rate=0:1:0", "--metric", "lyapunov"], "at least 1");
    fails(
        d,
        &["sweep", "--preset", "3", "--grid", "model.damping.kind=0:1:3", "--metric", "lyapunov"],
        "cannot be swept",
    );
    fails(
        d,
        &["sweep", "--preset", "3", "--grid", "model.pole_rate=0:1:3", "--metric", "lyapunov", "--shard", "3/2"],
        "--shard",
    );
    fails(d, &["sweep", "--preset", "3", "--grid", "model.link1.m=-1:1:3", "--metric", "lyapunov"], "model.link1.m");
}
