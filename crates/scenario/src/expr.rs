//! Numbers written as short expressions: `"pi/3"`, `"-pi/2"`, `"2*pi"`, `"60 deg"`, `"30 rpm"`.
//!
//! Evaluated in double-double arithmetic (about 32 significant digits) and rounded once at the
//! end, so `"pi/3"` is the correctly rounded π/3 (equal to `std::f64::consts::FRAC_PI_3`), not
//! `PI / 3.0` with its second rounding.
//!
//! Grammar: `expr = term (("+" | "-") term)*`, `term = unary (("*" | "/") unary)*`,
//! `unary = ("-" | "+") unary | primary`, `primary = number ["pi"] | "pi" | "tau" | "(" expr ")"`,
//! and an optional unit at the very end: `deg` (× π/180), `rad` (× 1), `rpm` (× 2π/60).
//!
//! Hostile text is refused, never a crash: parentheses and signs nest at most [`MAX_DEPTH`]
//! levels (the parser recurses once per level; past that it stops at once, so its time is linear
//! in the text), and errors quote at most [`QUOTE_CHARS`] characters of it.

use crate::cursor::Cursor;

/// Deepest nesting of parentheses and signs, levels.
pub const MAX_DEPTH: usize = 100;
/// Longest piece of an expression quoted in an error, characters.
pub const QUOTE_CHARS: usize = 40;

/// `text` with control characters (newlines, NULs, …) escaped, so that it stays on one line.
pub fn escape_controls(text: &str) -> String {
    if !text.chars().any(char::is_control) {
        return text.to_string();
    }
    text.chars().flat_map(|c| if c.is_control() { c.escape_default().collect::<Vec<_>>() } else { vec![c] }).collect()
}

/// `text`, shortened to [`QUOTE_CHARS`] characters with `…` when longer and with control
/// characters escaped (`\n`, `\0`), for one-line error messages.
pub fn quote(text: &str) -> String {
    let mut head = String::new();
    let mut shown = 0;
    for (i, c) in text.char_indices() {
        // The quote's length counts the escapes, so control characters cannot lengthen it.
        let piece = escape_controls(&text[i..i + c.len_utf8()]);
        shown += piece.chars().count();
        if shown > QUOTE_CHARS {
            head.push('…');
            break;
        }
        head.push_str(&piece);
    }
    head
}

/// π as an unevaluated sum hi + lo (hi = f64 π, lo = the rounding error).
const PI_DD: Dd = Dd { hi: std::f64::consts::PI, lo: 1.2246467991473532e-16 };

/// A double-double number `hi + lo` with `|lo| ≤ ulp(hi)/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Dd {
    hi: f64,
    lo: f64,
}

impl Dd {
    fn from(x: f64) -> Self {
        Self { hi: x, lo: 0.0 }
    }
    /// Knuth's error-free sum.
    fn two_sum(a: f64, b: f64) -> Self {
        let s = a + b;
        let bb = s - a;
        Self { hi: s, lo: (a - (s - bb)) + (b - bb) }
    }
    fn quick(hi: f64, lo: f64) -> Self {
        let s = hi + lo;
        Self { hi: s, lo: lo - (s - hi) }
    }
    fn add(self, o: Self) -> Self {
        let s = Self::two_sum(self.hi, o.hi);
        Self::quick(s.hi, s.lo + self.lo + o.lo)
    }
    fn neg(self) -> Self {
        Self { hi: -self.hi, lo: -self.lo }
    }
    fn mul(self, o: Self) -> Self {
        let p = self.hi * o.hi;
        let err = self.hi.mul_add(o.hi, -p);
        Self::quick(p, err + self.hi * o.lo + self.lo * o.hi)
    }
    fn div(self, o: Self) -> Self {
        let q1 = self.hi / o.hi;
        let r = self.add(o.mul(Self::from(q1)).neg());
        let q2 = r.hi / o.hi;
        let r = r.add(o.mul(Self::from(q2)).neg());
        let q3 = r.hi / o.hi;
        Self::quick(q1, q2).add(Self::from(q3))
    }
    fn value(self) -> f64 {
        self.hi + self.lo
    }
}

/// Evaluates an expression; the error says what was expected where.
pub fn evaluate(text: &str) -> Result<f64, String> {
    let mut p = Parser { cur: Cursor::new(text) };
    let value = p.expr()?;
    let value = match p.word().as_deref() {
        None => value,
        Some("deg") | Some("°") => value.mul(PI_DD).div(Dd::from(180.0)),
        Some("rad") => value,
        Some("rpm") => value.mul(PI_DD).div(Dd::from(30.0)),
        Some(other) => {
            return Err(format!("unknown unit `{}` in \"{}\" (use deg, rad or rpm)", quote(other), quote(text)));
        }
    };
    if let Some(rest) = p.cur.rest() {
        return Err(format!("unexpected `{}` in \"{}\"", quote(&rest), quote(text)));
    }
    let v = value.value();
    if v.is_finite() { Ok(v) } else { Err(format!("\"{}\" is not a finite number", quote(text))) }
}

/// A run of letters (or a degree sign), if one starts here, in lower case.
fn word(cur: &mut Cursor) -> Option<String> {
    let letter = |c: char| c.is_alphabetic() || c == '°';
    cur.run(letter, letter).map(|w| w.to_lowercase())
}

struct Parser {
    cur: Cursor,
}

impl Parser {
    fn eat(&mut self, c: char) -> bool {
        self.cur.eat(c)
    }
    fn word(&mut self) -> Option<String> {
        word(&mut self.cur)
    }
    fn expr(&mut self) -> Result<Dd, String> {
        let mut v = self.term()?;
        loop {
            if self.eat('+') {
                v = v.add(self.term()?);
            } else if self.eat('-') {
                v = v.add(self.term()?.neg());
            } else {
                return Ok(v);
            }
        }
    }
    fn term(&mut self) -> Result<Dd, String> {
        let mut v = self.unary()?;
        loop {
            if self.eat('*') {
                v = v.mul(self.unary()?);
            } else if self.eat('/') {
                let d = self.unary()?;
                if d.hi == 0.0 {
                    return Err("division by zero".into());
                }
                v = v.div(d);
            } else {
                return Ok(v);
            }
        }
    }
    /// Runs `inner` one nesting level deeper, refusing past [`MAX_DEPTH`].
    fn nested(&mut self, inner: impl FnOnce(&mut Self) -> Result<Dd, String>) -> Result<Dd, String> {
        self.cur.enter()?;
        let v = inner(self);
        self.cur.leave();
        v
    }
    fn unary(&mut self) -> Result<Dd, String> {
        if self.eat('-') {
            return self.nested(|p| Ok(p.unary()?.neg()));
        }
        if self.eat('+') {
            return self.nested(Self::unary);
        }
        self.primary()
    }
    fn primary(&mut self) -> Result<Dd, String> {
        if self.eat('(') {
            return self.nested(|p| {
                let v = p.expr()?;
                if !p.eat(')') {
                    return Err("missing `)`".into());
                }
                Ok(v)
            });
        }
        let number = self.cur.number()?.map(Dd::from);
        let constant = self.cur.attempt(|cur| match word(cur)?.as_str() {
            "pi" | "π" => Some(PI_DD),
            "tau" => Some(PI_DD.mul(Dd::from(2.0))),
            _ => None,
        });
        match (number, constant) {
            (Some(n), Some(c)) => Ok(n.mul(c)),
            (Some(n), None) => Ok(n),
            (None, Some(c)) => Ok(c),
            (None, None) => Err("expected a number, `pi` or `(`".into()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{MAX_DEPTH, evaluate};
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
    fn errors_quote_long_text_briefly() {
        let err = evaluate(&format!("1{}", "x".repeat(5_000))).unwrap_err();
        assert!(err.chars().count() < 200, "{err}");
        assert!(err.contains('…'));
    }
}
