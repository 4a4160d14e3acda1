//! A whole scenario file (TOML → resolved scenario): a scenario or a one-line error.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rotpend_scenario::{Source, load};

fuzz_target!(|text: &str| {
    match load(&Source::Text { label: "fuzz.toml", text, name: "scenario" }, &[]) {
        Ok(s) => {
            // What resolves also writes back and loads back the same.
            let again = s.to_toml().expect("a resolved scenario writes as TOML");
            let back = load(&Source::Text { label: "again", text: &again, name: "scenario" }, &[]).expect("and loads back");
            assert_eq!(back, s);
        }
        Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
    }
});
