//! One grammar, two uses: the same text read as a number ([`expr::evaluate`]) and as a rate in
//! time ([`RateExpression::parse`]). Where the text has no `t`, the two agree: both succeed or
//! both fail, and the rate is the number, bit for bit, with a zero derivative, at every t.
//! Deterministic (a fixed seed), as `hostile_input.rs`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use rotpend_scenario::expr;
use rotpend_scenario::rate_expr::RateExpression;

/// Cases per property: enough to reach every rule of the grammar many times over.
const CASES: u32 = 2048;

/// Times at which a rate without `t` must be its number: zero, ordinary, negative, large.
const TIMES: [f64; 5] = [0.0, 1.5, -2.0, 1e3, 7.25e8];

fn config() -> Config {
    Config {
        cases: CASES,
        rng_seed: RngSeed::Fixed(0x6f6e_6567_7261_6d72),
        failure_persistence: None,
        ..Config::default()
    }
}

/// Well-formed expressions without `t`, from every rule of the grammar.
fn constant_expression() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        (0u32..1000).prop_map(|n| n.to_string()),
        (0u32..1000, 1u32..1000).prop_map(|(a, b)| format!("{a}.{b}")),
        (1u32..10, -5i32..5).prop_map(|(a, e)| format!("{a}e{e}")),
        proptest::sample::select(vec!["pi", "π", "tau", "PI", "2pi", "3tau", "0.5pi"]).prop_map(str::to_string),
    ];
    let tree = leaf.prop_recursive(5, 48, 3, |inner| {
        prop_oneof![
            (inner.clone(), proptest::sample::select(vec!["+", "-", "*", "/", "^"]), inner.clone())
                .prop_map(|(a, op, b)| format!("{a} {op} {b}")),
            inner.clone().prop_map(|a| format!("-{a}")),
            inner.clone().prop_map(|a| format!("({a})")),
            (proptest::sample::select(vec!["sin", "cos", "tan", "exp", "ln", "sqrt", "abs", "tanh"]), inner.clone())
                .prop_map(|(f, a)| format!("{f}({a})")),
            (proptest::sample::select(vec!["min", "max"]), proptest::collection::vec(inner, 2..4))
                .prop_map(|(f, args)| format!("{f}({})", args.join(", "))),
        ]
    });
    (tree, proptest::sample::select(vec!["", " deg", "°", " rad", " rpm"])).prop_map(|(e, unit)| format!("{e}{unit}"))
}

/// Text in the grammar's alphabet without `t`, mostly malformed.
fn constant_text() -> impl Strategy<Value = String> {
    prop_oneof![
        "((sin|cos|exp|sqrt|min|max|pi|tau|deg|rpm|°|2|0\\.5|1e-3|[-+*/^(),]) ?){0,30}",
        "[-+*/^(),. 0-9epiaudgrm°π]{0,60}",
    ]
}

/// Both readings of `text` agree.
fn agree(text: &str) -> Result<(), TestCaseError> {
    let number = expr::evaluate(text);
    let rate = RateExpression::parse(text);
    prop_assert_eq!(number.is_ok(), rate.is_ok(), "{:?}: number {:?}, rate {:?}", text, number, rate.as_ref().err());
    if let (Ok(x), Ok(rate)) = (number, rate) {
        for t in TIMES {
            let (v, d) = rate.rate(t);
            prop_assert_eq!(v.to_bits(), x.to_bits(), "{:?} at t = {}: rate {}, number {}", text, t, v, x);
            prop_assert_eq!(d, 0.0, "{:?} at t = {}", text, t);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn a_well_formed_expression_without_t_is_the_same_number_as_a_rate(text in constant_expression()) {
        agree(&text)?;
    }

    #[test]
    fn any_text_without_t_succeeds_as_a_rate_exactly_when_as_a_number(text in constant_text()) {
        agree(&text)?;
    }
}

#[test]
fn the_examples_of_the_docs_agree() {
    for text in ["pi/3", "-pi/2", "2*pi", "60 deg", "30 rpm", "90°", "1e-3", "(1 + 2) * 3", "2^0.5", "max(1, pi/3)"] {
        agree(text).unwrap();
    }
    // Correctly rounded as a rate too, where f64 arithmetic would round twice.
    assert_eq!(RateExpression::parse("pi/3").unwrap().rate(4.0), (std::f64::consts::FRAC_PI_3, 0.0));
    // And failing alike: a division by zero, a value that is not finite, a syntax error.
    for text in ["1/0", "1e400", "exp(1000)", "pi/", "3 furlongs"] {
        agree(text).unwrap();
        assert!(expr::evaluate(text).is_err(), "{text}");
    }
}
