//! The expression evaluator (`"pi/3"`, `"60 deg"`): a finite number or a short one-line error.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rotpend_scenario::expr;

fuzz_target!(|text: &str| {
    match expr::evaluate(text) {
        Ok(v) => assert!(v.is_finite(), "{text:?} gave {v}"),
        Err(e) => assert!(!e.contains('\n') && e.chars().count() < 400, "{e}"),
    }
});
