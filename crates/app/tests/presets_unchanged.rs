//! The report's ten presets give bit-identical trajectories to those of the release before the
//! real rig (drives, hub offset) was added: the new keys, absent, change nothing. The first 15
//! columns of each `trajectory.csv` (the new ones come after) are hashed and compared with the
//! hashes of the CSVs written by commit 4bb73cc.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use rotpend_app::output::trajectory::TrajectoryWriter;
use rotpend_core::simulate::simulate;
use rotpend_scenario::{PRESETS, Source, load};

/// FNV-1a (64 bit) of the CSV text with every row cut to its first 15 columns.
const BEFORE: [u64; 10] = [
    0xb003cc815e9072ee,
    0x4cb9065f65838df7,
    0xe32fcf5629c3bc6b,
    0xed50d59583a7d9ee,
    0x7d994fffe73ce587,
    0x7fdcff84caced833,
    0xc60a702c29dbf95e,
    0xd04504228eabe001,
    0x668272b261d94bb6,
    0xc1b6438fbb1ac6fc,
];

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x100000001b3))
}

#[test]
fn the_report_presets_give_the_same_csv_as_before() {
    let dir = std::env::temp_dir().join(format!("rotpend-presets-unchanged-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (p, expected) in PRESETS.iter().zip(BEFORE) {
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
