//! The two roundings of the solver (`rotpend_core::arith`): with `ROTPEND_NO_FMA` set, a run adds
//! its products unfused, as on a CPU without FMA. Both are correct to the tolerance; on a CPU
//! with FMA their last bits differ.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::Command;

/// How far the two roundings may part over the 2 s of preset 3 at rtol = atol = 1e-10: each
/// step's rounding differs by ~1e-16, the tolerance allows 1e-10 per step, and the chaotic
/// motion amplifies either by at most e^(2 λ) with λ below 2/s.
const ROUNDINGS_AGREE: f64 = 1e-7;

fn run(dir: &Path, no_fma: bool) -> Vec<Vec<f64>> {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_rotpend"));
    cmd.args(["run", "--preset", "3", "--t-end", "2", "--video", "none", "--quiet", "--out"]).arg(dir);
    if no_fma {
        cmd.env("ROTPEND_NO_FMA", "1");
    } else {
        cmd.env_remove("ROTPEND_NO_FMA");
    }
    let out = cmd.output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    csv.lines().skip(1).map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap_or(f64::NAN)).collect()).collect()
}

#[test]
fn a_run_without_fma_agrees_with_one_with_it_to_the_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    let (fused, plain) = (run(&dir.path().join("fused"), false), run(&dir.path().join("plain"), true));
    assert_eq!(fused.len(), plain.len());
    let mut largest: f64 = 0.0;
    let mut differ = false;
    for (a, b) in fused.iter().zip(&plain) {
        // t, θ1, θ2, θ̇1, θ̇2: the first five columns.
        for k in 0..5 {
            largest = largest.max((a[k] - b[k]).abs());
            differ |= a[k].to_bits() != b[k].to_bits();
        }
    }
    assert!(largest < ROUNDINGS_AGREE, "the roundings part by {largest:e}");
    // Elsewhere than on x86-64 the baseline has FMA and the variable changes nothing.
    #[cfg(target_arch = "x86_64")]
    let cpu_has_fma = std::is_x86_feature_detected!("fma") && std::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    let cpu_has_fma = false;
    assert_eq!(differ, cpu_has_fma, "the variable changes the bits exactly where the CPU has FMA");
}
