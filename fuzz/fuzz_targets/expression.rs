//! The expression evaluators: plain numbers (`"pi/3"`, `"60 deg"`) give a finite number or a
//! short one-line error; rates in time (`"pi*min(t/5, 1)"`) compile or say why in one line, and a
//! compiled rate evaluates without panicking.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rotpend_scenario::expr;
use rotpend_scenario::rate_expr::RateExpression;

fuzz_target!(|text: &str| {
    match expr::evaluate(text) {
        Ok(v) => assert!(v.is_finite(), "{text:?} gave {v}"),
        Err(e) => assert!(!e.contains('\n') && e.chars().count() < 400, "{e}"),
    }
    match RateExpression::parse(text) {
        Ok(rate) => {
            let _ = rate.rate(0.0);
            let _ = rate.rate(1.5);
        }
        Err(e) => assert!(!e.contains('\n') && e.chars().count() < 400, "{e}"),
    }
});
