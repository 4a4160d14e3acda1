//! Expressions, one grammar for two uses: numbers (`"pi/3"`, `"-pi/2"`, `"2*pi"`, `"60 deg"`,
//! `"30 rpm"`), read by [`evaluate`], and the pole's rate as a function of time
//! (`"pi*min(t/5, 1)"`), compiled by [`crate::rate_expr::RateExpression`].
//!
//! Grammar (names in any case):
//!
//! ```text
//! input   = expr [unit]
//! expr    = term (("+" | "-") term)*
//! term    = unary (("*" | "/") unary)*
//! unary   = ("-" | "+") unary | power               so -t^2 = −(t²)
//! power   = primary ["^" unary]
//! primary = number [name] | name | "(" expr ")"     a number followed by a name multiplies: 2pi, 3t
//! name    = "t" | "pi" | "π" | "tau" | function "(" expr ("," expr)* ")"
//! unit    = "deg" | "°" (× π/180) | "rad" (× 1) | "rpm" (× 2π/60), applying to the whole expression
//! ```
//!
//! where `t` is the time (s), and a function is one of `sin cos tan exp ln sqrt abs tanh` (one
//! argument) or `min max` (two or more). A number has no `t`; a rate may.
//!
//! A number is evaluated in double-double arithmetic (about 32 significant digits) and rounded
//! once at the end, so `"pi/3"` is the correctly rounded π/3 (equal to
//! `std::f64::consts::FRAC_PI_3`), not `PI / 3.0` with its second rounding. A rate's parts without
//! `t` are evaluated the same way, once, when it is compiled; so a rate without `t` is the number
//! [`evaluate`] gives, at every t.
//!
//! Hostile text is refused, never a crash: parentheses, signs, powers and calls nest at most
//! [`MAX_DEPTH`] levels (the parser recurses once per level; past that it stops at once, so its
//! time is linear in the text, and sums and products are chains, so no tree is deeper than its
//! text's nesting), and errors quote at most [`QUOTE_CHARS`] characters of it ([`quote`]).
//!
//! The pieces: `cursor.rs` reads the tokens, `parse.rs` builds the tree of `ast.rs`,
//! `constant.rs` evaluates it as a number (in `double_double.rs`'s arithmetic), `dual.rs` compiles
//! it as a function of `t` and evaluates that with its derivative; `function.rs` holds the
//! functions, `quote.rs` the quoting of text in messages, `rewrite.rs` the replacing of `t` in a
//! text.

mod ast;
mod constant;
mod cursor;
mod double_double;
mod dual;
mod function;
mod parse;
mod quote;
mod rewrite;

pub(crate) use dual::Compiled;
pub use parse::MAX_DEPTH;
pub use quote::{QUOTE_CHARS, escape_controls, quote};

/// Evaluates an expression without `t`; the error says what was expected where.
pub fn evaluate(text: &str) -> Result<f64, String> {
    constant::value(&parse::parse(text)?, text)
}

/// Compiles an expression that may use `t`; the error says what was expected where.
pub(crate) fn compile(text: &str) -> Result<Compiled, String> {
    Compiled::new(&parse::parse(text)?, text)
}

/// `text` with every `t` replaced by the parenthesised expression `by`, tokens read as the parser
/// reads them.
pub(crate) fn replace_time(text: &str, by: &str) -> String {
    rewrite::replace_time(text, by)
}

#[cfg(test)]
mod tests {
    use super::{MAX_DEPTH, compile, evaluate};
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_4, FRAC_PI_6, PI, TAU};

    #[test]
    fn fractions_of_pi_are_correctly_rounded() {
        assert_eq!(evaluate("pi/3"), Ok(FRAC_PI_3));
        assert_eq!(evaluate("pi/2"), Ok(FRAC_PI_2));
        assert_eq!(evaluate("pi / 4"), Ok(FRAC_PI_4));
        assert_eq!(evaluate("pi/6"), Ok(FRAC_PI_6));
        assert_eq!(evaluate("-pi/2"), Ok(-FRAC_PI_2));
        assert_eq!(evaluate("2*pi"), Ok(TAU));
        assert_eq!(evaluate("2pi"), Ok(TAU));
        assert_eq!(evaluate("pi"), Ok(PI));
        assert_eq!(evaluate("60 deg"), Ok(FRAC_PI_3));
        assert_eq!(evaluate("90deg"), Ok(FRAC_PI_2));
        // π/3 computed naively differs from the correctly rounded value in the last bit.
        assert_ne!(PI / 3.0, FRAC_PI_3, "this case shows why double-double is needed");
    }

    #[test]
    fn plain_numbers_and_arithmetic() {
        assert_eq!(evaluate("1.5"), Ok(1.5));
        assert_eq!(evaluate("1e-3"), Ok(1e-3));
        assert_eq!(evaluate("(1 + 2) * 3"), Ok(9.0));
        assert_eq!(evaluate("60 rpm"), Ok(TAU));
        assert_eq!(evaluate("-(1)"), Ok(-1.0));
    }

    #[test]
    fn bad_expressions_say_why() {
        assert!(evaluate("").is_err());
        assert!(evaluate("pi/").is_err());
        assert!(evaluate("1/0").unwrap_err().contains("division by zero"));
        assert!(evaluate("3 furlongs").unwrap_err().contains("unknown unit"));
        assert!(evaluate("(1").unwrap_err().contains(")"));
        assert!(evaluate("nan").is_err());
        assert!(evaluate("1e400").is_err());
    }

    #[test]
    fn deep_nesting_is_refused_not_a_stack_overflow() {
        let nested = |n: usize| format!("{}1{}", "(".repeat(n), ")".repeat(n));
        assert_eq!(evaluate(&nested(MAX_DEPTH)), Ok(1.0));
        let err = evaluate(&nested(MAX_DEPTH + 1)).unwrap_err();
        assert_eq!(err, format!("expression nested deeper than {MAX_DEPTH} levels"));
        // The case that crashed: 100 000 levels, in parentheses and in signs.
        assert!(evaluate(&nested(100_000)).unwrap_err().contains("nested deeper"));
        assert!(evaluate(&format!("{}1", "-".repeat(5_000))).unwrap_err().contains("nested deeper"));
        assert!(evaluate(&format!("{}1", "-(".repeat(2_000))).unwrap_err().contains("nested deeper"));
    }

    #[test]
    fn errors_stay_on_one_line_whatever_the_text_holds() {
        // Fuzz finding (expression target, first second): a newline in the text reached the
        // message through the quote.
        let err = evaluate("π\0\0\0\0\0\0\0\ngs").unwrap_err();
        assert!(!err.contains('\n') && !err.contains('\0'), "{err:?}");
        assert!(err.contains("\\n"), "the newline is shown escaped: {err}");
        // Second finding: escapes lengthened the quote sixfold (`\u{4}` for each U+0004).
        let err = evaluate(&format!("pi{}", "\u{4}".repeat(100))).unwrap_err();
        assert!(err.chars().count() < 120, "{err}");
    }

    #[test]
    fn one_grammar_gives_numbers_powers_functions_and_names_in_any_case() {
        assert_eq!(evaluate("2^10"), Ok(1024.0));
        assert_eq!(evaluate("-2^2"), Ok(-4.0), "the sign applies after the power");
        assert_eq!(evaluate("sqrt(4) + min(1, 2, -3)"), Ok(-1.0));
        assert_eq!(evaluate("max(pi/3, 1)"), Ok(FRAC_PI_3));
        assert_eq!(evaluate("PI/3"), Ok(FRAC_PI_3));
        assert_eq!(evaluate("60 DEG"), Ok(FRAC_PI_3));
        assert_eq!(evaluate("2 cos(0)"), Ok(2.0), "a number followed by a call multiplies");
    }

    #[test]
    fn a_number_has_no_t_and_names_no_unknowns() {
        assert_eq!(evaluate("pi*t"), Err("`t` has no value in a constant".into()));
        let err = evaluate("nan").unwrap_err();
        assert!(err.starts_with("unknown name `nan`") && err.contains("t, pi, tau, sin"), "{err}");
        assert!(evaluate("sin(1, 2)").unwrap_err().contains("one argument"));
        assert!(evaluate("(1 + 2) furlongs").unwrap_err().contains("unknown unit `furlongs`"));
    }

    #[test]
    fn long_sums_and_products_are_no_deeper_than_their_nesting() {
        // A sum of 200 000 terms is one chain: evaluating and dropping it recurse one level.
        let sum = vec!["1"; 200_000].join("+");
        assert_eq!(evaluate(&sum), Ok(200_000.0));
        let product = format!("1{}", "*1".repeat(200_000));
        assert_eq!(evaluate(&product), Ok(1.0));
        assert!(compile(&format!("{sum}+t")).is_ok());
    }

    #[test]
    fn errors_quote_long_text_briefly() {
        let err = evaluate(&format!("1{}", "x".repeat(5_000))).unwrap_err();
        assert!(err.chars().count() < 200, "{err}");
        assert!(err.contains('…'));
    }
}
