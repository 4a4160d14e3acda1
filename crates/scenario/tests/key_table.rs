//! The key table of `rotpend keys` and docs/scenarios.md: its defaults are the resolver's.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use rotpend_scenario::key_table::{self, default_text};
use rotpend_scenario::keys::KEYS;
use rotpend_scenario::{Scenario, Source, load};

/// Files that leave out every key they can: the one that uses each table's kind with only its
/// required keys, so that every other key of that kind takes its default.
const MINIMAL_FILES: &[&str] = &[
    "",
    "[model.pole]\nkind = \"ramp\"\nto = 1.0\nend = 2.0",
    "[model.pole]\nkind = \"harmonic\"\nfrequency = 1.0",
    "[model.pole]\nkind = \"free\"\ninertia = 1.0",
    "[model.damping]\nkind = \"joint\"",
    "[simulate]\nintegrator = \"rk4\"",
];

fn resolve(text: &str) -> Scenario {
    load(&Source::Text { label: "minimal", text, name: "minimal" }, &[]).unwrap_or_else(|e| panic!("{text}: {e}"))
}

/// Each number key whose default is a number, resolved from a file that omits it, has that
/// value; and each such key is reached by one of the minimal files (so none goes unchecked).
#[test]
fn every_numeric_default_is_what_the_resolver_fills_in() {
    let scenarios: Vec<Scenario> = MINIMAL_FILES.iter().map(|text| resolve(text)).collect();
    let mut checked = 0;
    for key in KEYS.iter().filter(|k| k.is_number()) {
        let Some(Ok(default)) = default_text(key.path).map(str::parse::<f64>) else { continue };
        let mut values: Vec<f64> = scenarios.iter().filter_map(|s| s.number(key.path).ok()).collect();
        // A scenario writes no hub offset and no dry friction when it has none: read those from
        // the parameters.
        match key.path {
            "model.hub_offset" => values.extend(scenarios.iter().map(|s| s.params.hub_offset)),
            "model.dry_friction.hinge1" => values.extend(scenarios.iter().map(|s| s.params.dry_friction.hinge1)),
            "model.dry_friction.hinge2" => values.extend(scenarios.iter().map(|s| s.params.dry_friction.hinge2)),
            _ => {}
        }
        assert!(!values.is_empty(), "{}: no minimal file uses it", key.path);
        for v in values {
            assert_eq!(v, default, "{}: the table says {default}, the resolver gives {v}", key.path);
        }
        checked += 1;
    }
    // 28 of the keys have a plain number as their default; the scan must reach them all.
    assert!(checked >= 28, "only {checked} numeric defaults checked");
}

#[test]
fn the_formula_defaults_are_the_uniform_rods() {
    let s = resolve("[model.link1]\nm = 2.0\nl = 0.5\n[model.link2]\nm = 3.0\nl = 2.0");
    for (k, m, l) in [(1, 2.0, 0.5), (2, 3.0, 2.0)] {
        assert_eq!(default_text(&format!("model.link{k}.a")), Some("l/2"));
        assert_eq!(s.number(&format!("model.link{k}.a")).unwrap(), l / 2.0);
        assert_eq!(default_text(&format!("model.link{k}.j")), Some("m l²/12"));
        assert_eq!(s.number(&format!("model.link{k}.j")).unwrap(), m * l * l / 12.0);
    }
}

#[test]
fn the_markdown_table_lists_every_key_once() {
    let table = key_table::markdown();
    for key in KEYS {
        let row = format!("| `{}` |", key.path);
        assert_eq!(table.matches(&row).count(), 1, "{}", key.path);
    }
}
