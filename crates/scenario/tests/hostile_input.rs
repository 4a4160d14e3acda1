//! Property tests over every reader of user text in this crate: the expression evaluator, the
//! scenario file (TOML → resolved scenario) and `--set KEY=VALUE`. Whatever the text, a reader
//! returns a value or a one-line error: it never panics, never overflows its stack, and answers
//! quickly. Deterministic (a fixed seed), so CI sees the same cases every run.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use rotpend_scenario::rate_expr::RateExpression;
use rotpend_scenario::{PRESETS, Source, apply_override, expr, keys, load};

/// Cases per property: enough to reach the odd corners, few enough for a fast CI run.
const CASES: u32 = 768;
/// Longest any one input may take to answer. Generous for a loaded 2-core CI machine; a reader
/// that hangs or goes quadratic on a few kilobytes misses it by orders of magnitude.
const TIME_LIMIT: Duration = Duration::from_secs(2);

fn config() -> Config {
    Config {
        cases: CASES,
        rng_seed: RngSeed::Fixed(0x0072_6f74_7065_6e64),
        failure_persistence: None,
        ..Config::default()
    }
}

/// Text made mostly of the expression grammar's own characters, so the parser goes deep.
fn expression_text() -> impl Strategy<Value = String> {
    prop_oneof![
        "[-+*/() .0-9eEpitaudgrmπ°_]{0,200}",
        "\\PC{0,60}",
        (1usize..5000, "[-+(]{1,2}").prop_map(|(n, unit)| format!("{}1", unit.repeat(n))),
    ]
}

/// Scenario-file-like text: lines of known or mangled keys with hostile values.
fn scenario_text() -> impl Strategy<Value = String> {
    let key = prop_oneof![
        proptest::sample::select(keys::KEYS.iter().map(|k| k.path.to_string()).collect::<Vec<_>>()),
        "[a-z_.]{1,24}",
    ];
    let value = prop_oneof![
        "-?[0-9]{1,4}(\\.[0-9]{1,4})?(e-?[0-9]{1,3})?".prop_map(|s| s),
        expression_text().prop_map(|s| format!("{s:?}")),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("true".to_string()),
        Just("[[1, 2], [3, 4]]".to_string()),
        Just("\"matrix\"".to_string()),
        (1usize..20_000).prop_map(|n| format!("\"{}\"", "x".repeat(n))),
        (1usize..300).prop_map(|n| format!("{}1{}", "[".repeat(n), "]".repeat(n))),
    ];
    proptest::collection::vec((key, value), 0..12).prop_map(|lines| {
        let mut text = String::new();
        for (k, v) in lines {
            let (table, leaf) = k.rsplit_once('.').unwrap_or(("", &k));
            if !table.is_empty() {
                text.push_str(&format!("[{table}]\n"));
            }
            text.push_str(&format!("{leaf} = {v}\n"));
        }
        text
    })
}

/// Longest message a reader may give: errors quote their input briefly (the longest, an
/// unknown key with no near match, lists the tables: about 200 characters).
const MAX_MESSAGE: usize = 1000;

fn one_line(e: &impl std::fmt::Display) -> bool {
    let text = e.to_string();
    !text.contains('\n') && text.chars().count() < MAX_MESSAGE
}

/// Text in the rate grammar's alphabet: `t`, functions, powers, commas.
fn rate_text() -> impl Strategy<Value = String> {
    prop_oneof![
        "[-+*/^(),. 0-9etpi]{0,120}",
        "((sin|cos|tan|exp|ln|sqrt|abs|tanh|min|max|t|pi|tau|2|0\\.5|[-+*/^(),]) ?){0,40}",
        "\\PC{0,60}",
        (1usize..3000).prop_map(|n| format!("{}t{}", "sin(".repeat(n), ")".repeat(n))),
        (1usize..3000).prop_map(|n| format!("t{}", "^t".repeat(n))),
    ]
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn rate_expressions_compile_or_say_why_in_one_line(text in rate_text()) {
        let start = Instant::now();
        match RateExpression::parse(&text) {
            Ok(rate) => {
                // Evaluation never panics (it may be non-finite: resolving checks that).
                let _ = (rate.rate(0.0), rate.rate(1.5), rate.rate(-2.0));
            }
            Err(e) => prop_assert!(one_line(&e), "{e}"),
        }
        prop_assert!(start.elapsed() < TIME_LIMIT);
    }

    #[test]
    fn expressions_evaluate_or_say_why(text in expression_text()) {
        let start = Instant::now();
        match expr::evaluate(&text) {
            Ok(v) => prop_assert!(v.is_finite()),
            Err(e) => prop_assert!(!e.contains('\n') && e.chars().count() < 400, "{e}"),
        }
        prop_assert!(start.elapsed() < TIME_LIMIT);
    }

    #[test]
    fn scenario_files_resolve_or_give_one_line(text in scenario_text()) {
        let start = Instant::now();
        if let Err(e) = load(&Source::Text { label: "fuzz", text: &text, name: "scenario" }, &[]) {
            prop_assert!(one_line(&e), "{e}");
        }
        prop_assert!(start.elapsed() < TIME_LIMIT);
    }

    #[test]
    fn set_overrides_resolve_or_give_one_line(
        preset in 0usize..PRESETS.len(),
        key in prop_oneof![
            proptest::sample::select(keys::KEYS.iter().map(|k| k.path.to_string()).collect::<Vec<_>>()),
            "\\PC{0,30}",
        ],
        value in prop_oneof![expression_text(), "\\PC{0,40}"],
    ) {
        let start = Instant::now();
        let mut table = toml::Table::new();
        if let Err(e) = apply_override(&mut table, &key, &value) {
            prop_assert!(one_line(&e), "{e}");
        }
        if let Err(e) = load(&Source::Preset(&PRESETS[preset]), &[(key.clone(), value.clone())]) {
            prop_assert!(one_line(&e), "{e}");
        }
        prop_assert!(start.elapsed() < TIME_LIMIT);
    }
}

#[test]
fn long_values_of_words_are_quoted_briefly() {
    // Review finding: serde's message quoted a whole 1 MB value of a word key.
    let big = "x".repeat(1 << 20);
    for key in ["simulate.integrator", "model.damping.kind", "simulate.max_steps"] {
        let e = load(&Source::Preset(&PRESETS[2]), &[(key.into(), format!("\"{big}\""))]).unwrap_err();
        assert!(one_line(&e), "{key}: {} characters", e.to_string().len());
    }
}

#[test]
fn the_crashing_case_is_an_error() {
    // 100 000 nested parentheses once overflowed the stack (issue 13).
    let deep = format!("{}1{}", "(".repeat(100_000), ")".repeat(100_000));
    let text = format!("[model]\npole_rate = \"{deep}\"\n");
    let e = load(&Source::Text { label: "deep.toml", text: &text, name: "scenario" }, &[]).unwrap_err().to_string();
    assert!(e.starts_with("deep.toml: model.pole_rate: ") && e.contains("nested deeper than 100 levels"), "{e}");
    assert!(e.len() < 300, "the error quotes the text briefly: {e}");
    let e = load(&Source::Preset(&PRESETS[2]), &[("model.pole_rate".into(), deep)]).unwrap_err().to_string();
    assert!(e.contains("model.pole_rate") && e.contains("nested deeper than 100 levels"), "{e}");
}
