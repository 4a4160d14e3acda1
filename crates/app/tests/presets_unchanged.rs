//! The report's ten presets give bit-identical trajectories from one change to the next unless
//! the change means to alter the arithmetic. The first 15 columns of each `trajectory.csv` (the
//! real rig's columns come after) are hashed and compared with the hashes pinned here, one set
//! for each rounding of the solver (`rotpend_core::arith`): fused multiply–adds where the CPU
//! has FMA, plain ones where it has not (or with `ROTPEND_NO_FMA` set). A change that moves
//! them on purpose pins them again and says in CHANGELOG.md how far the runs moved; the report
//! page (`out/index.html`) checks the report's claims against the runs themselves.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use rotpend_app::output::trajectory::TrajectoryWriter;
use rotpend_core::simulate::simulate;
use rotpend_scenario::{PRESETS, Source, load};

/// FNV-1a (64 bit) of the CSV text with every row cut to its first 15 columns, with fused
/// multiply–adds.
const PINNED_FUSED: [u64; 10] = [
    0xea2f6125c14062bd,
    0x41124e71f5a9a30d,
    0xc8c80fd39d0889a8,
    0xbaeef5f89fa567a9,
    0xcd58368fc9c659dd,
    0xbee90736a6affdd4,
    0x2971ba1f13400db8,
    0xe5d89f216a92073c,
    0x24e2c610625ab531,
    0x6184960c436bdfa4,
];

/// The same hashes with the products added unfused (a CPU without FMA).
const PINNED_UNFUSED: [u64; 10] = [
    0x0df89a8a497f7aac,
    0x5d7c07f57037cf6f,
    0x55a9c6d4bef353e7,
    0xc5b3a85227889f57,
    0xf4521437691bd771,
    0xa3cdf7f2bfc457c4,
    0x907df59e0775a72b,
    0x6d9163999980080c,
    0x4f12ee46f55f6a00,
    0x9746f55777e31ed9,
];

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x100000001b3))
}

#[test]
fn the_report_presets_give_the_pinned_csv() {
    let dir = std::env::temp_dir().join(format!("rotpend-presets-unchanged-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pinned = if rotpend_core::arith::fuses() { PINNED_FUSED } else { PINNED_UNFUSED };
    for (p, expected) in PRESETS.iter().zip(pinned) {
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
