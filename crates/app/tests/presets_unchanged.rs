//! The report's ten presets give bit-identical trajectories from one change to the next unless
//! the change means to alter the arithmetic. The first 15 columns of each `trajectory.csv` (the
//! real rig's columns come after) are hashed and compared with the hashes pinned here.
//!
//! They were those of commit 4bb73cc, the release before the real rig (drives, hub offset), up to
//! 4a99b97: the new keys, absent, changed nothing, nor did the integrators as data or the lanes.
//! The sine and cosine without fdlibm's reduction tail (`trig.rs`) then moved the right-hand side
//! by at most an ulp, and the hashes were pinned again: at 20 s the runs moved by 1e-14 to 9e-9
//! rad, except scenarios 5 and 9, whose chaos amplifies it to order one after 11 s and 8 s (the
//! report page's checks and equilibria unchanged). The generalized forces written with two
//! multiplications fewer (`model/dynamics.rs`, `force_formula_in`) moved them again: by at most
//! 8.5e-9 rad over the 20 s, except scenario 5 (6e-4 rad) and scenario 9 (order one after
//! 12.8 s), with the same checks and equilibria. Fused multiply–adds in the right-hand side and
//! the stage sums (`model::Arithmetic::mul_add`, `ode/fused.rs`) moved them once more: by at
//! most 6.8e-9 rad (scenario 6; the others 1e-15 to 9e-10), except scenario 5 (3.8e-3 rad,
//! beyond 1e-3 from 17.4 s) and scenario 9 (order one after 13.5 s).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use rotpend_app::output::trajectory::TrajectoryWriter;
use rotpend_core::simulate::simulate;
use rotpend_scenario::{PRESETS, Source, load};

/// FNV-1a (64 bit) of the CSV text with every row cut to its first 15 columns.
const PINNED: [u64; 10] = [
    0xc1647c5a0a7c81ab,
    0x7b88bfa0daa8d0b1,
    0x07a35600a0e3ab7c,
    0x59d7be98542e66fd,
    0x54349edb35d2e278,
    0x27e190b70bf83053,
    0xd93bc1f1308cbc07,
    0xa25ed9cd60b689ec,
    0x387652f91f39dfd9,
    0x66181b4662d843c6,
];

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x100000001b3))
}

#[test]
fn the_report_presets_give_the_pinned_csv() {
    let dir = std::env::temp_dir().join(format!("rotpend-presets-unchanged-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (p, expected) in PRESETS.iter().zip(PINNED) {
        let s = load(&Source::Preset(p), &[]).unwrap();
        let model = s.params.validate().unwrap();
        let path = dir.join(format!("{}.csv", s.name));
        let mut writer = TrajectoryWriter::create(&path, model.has_constant_rate()).unwrap();
        simulate(&model, s.initial, &s.spec, |sample| writer.write(sample)).unwrap();
        writer.finish().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let mut first15 = String::new();
        for line in text.lines() {
            first15.push_str(&line.split(',').take(15).collect::<Vec<_>>().join(","));
            first15.push('\n');
        }
        assert_eq!(fnv1a(first15.as_bytes()), expected, "{}: the trajectory changed", s.name);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
