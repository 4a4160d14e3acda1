//! The command line's small readers, one per line of input: `--grid`, `--shard`, `--size`,
//! `--camera`, `--fps`. Each gives a value or a short one-line error.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rotpend_app::cli::{parse_camera, parse_fps, parse_size};
use rotpend_app::commands::sweep::grid::{Axis, Grid, parse_shard};

fn one_line(e: &str) {
    assert!(!e.contains('\n') && e.chars().count() < 600, "{e}");
}

fuzz_target!(|text: &str| {
    let mut axes = Vec::new();
    for line in text.lines() {
        match Axis::parse(line) {
            Ok(a) => axes.push(a),
            Err(e) => one_line(&e.to_string()),
        }
        for r in [parse_shard(line).map(|_| ()).map_err(|e| e.to_string()), parse_size(line).map(|_| ()), parse_camera(line).map(|_| ()), parse_fps(line).map(|_| ())] {
            if let Err(e) = r {
                one_line(&e);
            }
        }
    }
    axes.truncate(2);
    if let Err(e) = Grid::new(axes) {
        one_line(&e.to_string());
    }
});
