//! Property tests over the command line's small readers: `--grid KEY=FROM:TO:N`, `--shard K/N`,
//! `--size WxH`, `--camera AZ,EL`, `--fps`. Whatever the text: a value or a one-line error,
//! never a panic, and quickly. Deterministic (a fixed seed).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use rotpend_app::cli::{parse_camera, parse_fps, parse_size};
use rotpend_app::commands::sweep::grid::{Axis, Grid, parse_shard};

/// Cases per property.
const CASES: u32 = 1024;
/// Longest one input may take (generous for a loaded CI machine).
const TIME_LIMIT: Duration = Duration::from_secs(2);
/// Longest error message: the readers quote at most a short piece of the input.
const MAX_MESSAGE: usize = 600;

fn config() -> Config {
    Config { cases: CASES, rng_seed: RngSeed::Fixed(0x6772_6964), failure_persistence: None, ..Config::default() }
}

fn spec_text() -> impl Strategy<Value = String> {
    prop_oneof![
        "[-+*/() .0-9a-z_=:x,/]{0,80}",
        "\\PC{0,80}",
        ("(initial|model)\\.[a-z0-9_.]{1,20}", "[-0-9pi*.]{0,8}", "[-0-9pi*.]{0,8}", "[-0-9]{0,12}")
            .prop_map(|(k, a, b, n)| format!("{k}={a}:{b}:{n}")),
        (1usize..3000).prop_map(|n| format!("model.pole_rate={}1{}:2:3", "(".repeat(n), ")".repeat(n))),
    ]
}

fn check<T>(r: Result<T, String>, start: Instant) -> Result<(), TestCaseError> {
    if let Err(e) = r {
        prop_assert!(!e.contains('\n') && e.chars().count() < MAX_MESSAGE, "{e}");
    }
    prop_assert!(start.elapsed() < TIME_LIMIT);
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn grid_axes_parse_or_say_why(text in spec_text(), other in spec_text()) {
        let start = Instant::now();
        let axes = [Axis::parse(&text), Axis::parse(&other)];
        for a in &axes {
            check(a.as_ref().map(|_| ()).map_err(|e| e.to_string()), start)?;
        }
        if let [Ok(a), Ok(b)] = axes {
            check(Grid::new(vec![a, b]).map(|_| ()).map_err(|e| e.to_string()), start)?;
        }
    }

    #[test]
    fn shards_sizes_cameras_and_rates_parse_or_say_why(text in spec_text()) {
        let start = Instant::now();
        check(parse_shard(&text).map_err(|e| e.to_string()), start)?;
        check(parse_size(&text), start)?;
        check(parse_camera(&text), start)?;
        check(parse_fps(&text), start)?;
    }
}
