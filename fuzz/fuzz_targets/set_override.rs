//! `--set KEY=VALUE` lines on top of a preset: a scenario or a one-line error.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rotpend_scenario::{PRESETS, Source, load};

fuzz_target!(|text: &str| {
    let mut lines = text.lines();
    let preset = lines.next().and_then(|l| l.trim().parse::<usize>().ok()).unwrap_or(3);
    let preset = &PRESETS[preset % PRESETS.len()];
    let overrides: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once('='))
        .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
        .collect();
    if let Err(e) = load(&Source::Preset(preset), &overrides) {
        assert!(!e.to_string().contains('\n'), "{e}");
    }
});
