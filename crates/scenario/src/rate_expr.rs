//! Pole rates written as expressions in time: `model.pole.rate = "pi*min(t/5, 1)"`.
//!
//! The text is compiled once into a tree and evaluated on dual numbers `(v, dv/dt)`, so Ω̇ is
//! exact (docs/physics.md §10 needs it for the drive's torque), never a finite difference.
//!
//! Grammar: `expr = term (("+" | "-") term)*`, `term = unary (("*" | "/") unary)*`,
//! `unary = ("-" | "+") unary | power`, `power = primary ["^" unary]` (so `-t^2 = −(t²)`),
//! `primary = number [name] | name | name "(" expr ("," expr)* ")" | "(" expr ")"`, where a name
//! is `t` (s), `pi`, `tau` or a function: `sin cos tan exp ln sqrt abs tanh` of one argument,
//! `min max` of two or more. A number followed by a name multiplies (`2pi`, `3t`). Nesting is
//! limited to [`crate::expr::MAX_DEPTH`] levels, as for plain expressions.

use std::sync::Arc;

use rotpend_core::model::{RateCurve, RateFunction};

use crate::cursor::Cursor;
use crate::expr::quote;

/// The functions of one argument, by name.
const UNARY: [&str; 8] = ["sin", "cos", "tan", "exp", "ln", "sqrt", "abs", "tanh"];

/// A value and its derivative with respect to t.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Dual {
    v: f64,
    d: f64,
}

impl Dual {
    fn constant(v: f64) -> Self {
        Self { v, d: 0.0 }
    }
    /// `f(self)` given `f(v)` and `f'(v)` (the chain rule).
    fn chain(self, value: f64, slope: f64) -> Self {
        Self { v: value, d: slope * self.d }
    }
}

/// A compiled expression.
#[derive(Debug, Clone, PartialEq)]
enum Node {
    Number(f64),
    Time,
    Neg(Box<Node>),
    Add(Box<Node>, Box<Node>),
    Sub(Box<Node>, Box<Node>),
    Mul(Box<Node>, Box<Node>),
    Div(Box<Node>, Box<Node>),
    Pow(Box<Node>, Box<Node>),
    Call(&'static str, Box<Node>),
    Min(Vec<Node>),
    Max(Vec<Node>),
}

impl Node {
    fn eval(&self, t: f64) -> Dual {
        match self {
            Node::Number(x) => Dual::constant(*x),
            Node::Time => Dual { v: t, d: 1.0 },
            Node::Neg(a) => {
                let a = a.eval(t);
                Dual { v: -a.v, d: -a.d }
            }
            Node::Add(a, b) => {
                let (a, b) = (a.eval(t), b.eval(t));
                Dual { v: a.v + b.v, d: a.d + b.d }
            }
            Node::Sub(a, b) => {
                let (a, b) = (a.eval(t), b.eval(t));
                Dual { v: a.v - b.v, d: a.d - b.d }
            }
            Node::Mul(a, b) => {
                let (a, b) = (a.eval(t), b.eval(t));
                Dual { v: a.v * b.v, d: a.d * b.v + a.v * b.d }
            }
            Node::Div(a, b) => {
                let (a, b) = (a.eval(t), b.eval(t));
                let q = a.v / b.v;
                Dual { v: q, d: (a.d - q * b.d) / b.v }
            }
            Node::Pow(a, b) => {
                let (a, b) = (a.eval(t), b.eval(t));
                let v = a.v.powf(b.v);
                // d(a^b) = b a^(b−1) a' + ln(a) a^b b'; the second term only when b varies.
                let from_base = if a.d == 0.0 { 0.0 } else { b.v * a.v.powf(b.v - 1.0) * a.d };
                let from_exponent = if b.d == 0.0 { 0.0 } else { a.v.ln() * v * b.d };
                Dual { v, d: from_base + from_exponent }
            }
            Node::Call(name, a) => {
                let a = a.eval(t);
                let x = a.v;
                match *name {
                    "sin" => a.chain(x.sin(), x.cos()),
                    "cos" => a.chain(x.cos(), -x.sin()),
                    "tan" => a.chain(x.tan(), 1.0 / (x.cos() * x.cos())),
                    "exp" => a.chain(x.exp(), x.exp()),
                    "ln" => a.chain(x.ln(), 1.0 / x),
                    "sqrt" => a.chain(x.sqrt(), 0.5 / x.sqrt()),
                    "abs" => a.chain(x.abs(), if x < 0.0 { -1.0 } else { 1.0 }),
                    "tanh" => a.chain(x.tanh(), 1.0 - x.tanh() * x.tanh()),
                    _ => Dual::constant(f64::NAN),
                }
            }
            // At a tie the first argument's derivative is taken (a one-sided value).
            Node::Min(args) => args
                .iter()
                .map(|a| a.eval(t))
                .reduce(|a, b| if b.v < a.v { b } else { a })
                .unwrap_or(Dual::constant(f64::NAN)),
            Node::Max(args) => args
                .iter()
                .map(|a| a.eval(t))
                .reduce(|a, b| if b.v > a.v { b } else { a })
                .unwrap_or(Dual::constant(f64::NAN)),
        }
    }
}

/// A pole rate Ω(t) compiled from its text.
#[derive(Debug, Clone, PartialEq)]
pub struct RateExpression {
    text: String,
    root: Node,
}

impl RateExpression {
    /// Compiles `text`; the error says what was expected where.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut p = Parser { cur: Cursor::new(text), text };
        let root = p.expr()?;
        if let Some(rest) = p.cur.rest() {
            return Err(format!("unexpected `{}` in \"{}\"", quote(&rest), quote(text)));
        }
        Ok(Self { text: text.to_string(), root })
    }

    /// `(Ω(t), Ω̇(t))`.
    pub fn rate(&self, t: f64) -> (f64, f64) {
        let x = self.root.eval(t);
        (x.v, x.d)
    }

    /// The expression's text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// As the core's rate profile.
    pub fn into_function(self) -> RateFunction {
        RateFunction(Arc::new(self))
    }
}

impl RateCurve for RateExpression {
    fn rate(&self, t: f64) -> (f64, f64) {
        RateExpression::rate(self, t)
    }
    fn describe(&self) -> &str {
        &self.text
    }
}

struct Parser<'a> {
    cur: Cursor,
    text: &'a str,
}

impl Parser<'_> {
    fn eat(&mut self, c: char) -> bool {
        self.cur.eat(c)
    }
    fn nested(&mut self, inner: impl FnOnce(&mut Self) -> Result<Node, String>) -> Result<Node, String> {
        self.cur.enter()?;
        let v = inner(self);
        self.cur.leave();
        v
    }
    fn expr(&mut self) -> Result<Node, String> {
        let mut v = self.term()?;
        loop {
            if self.eat('+') {
                v = Node::Add(Box::new(v), Box::new(self.term()?));
            } else if self.eat('-') {
                v = Node::Sub(Box::new(v), Box::new(self.term()?));
            } else {
                return Ok(v);
            }
        }
    }
    fn term(&mut self) -> Result<Node, String> {
        let mut v = self.unary()?;
        loop {
            if self.eat('*') {
                v = Node::Mul(Box::new(v), Box::new(self.unary()?));
            } else if self.eat('/') {
                v = Node::Div(Box::new(v), Box::new(self.unary()?));
            } else {
                return Ok(v);
            }
        }
    }
    fn power(&mut self) -> Result<Node, String> {
        let base = self.primary()?;
        if self.eat('^') {
            return self.nested(|p| Ok(Node::Pow(Box::new(base), Box::new(p.unary()?))));
        }
        Ok(base)
    }
    fn unary(&mut self) -> Result<Node, String> {
        if self.eat('-') {
            return self.nested(|p| Ok(Node::Neg(Box::new(p.unary()?))));
        }
        if self.eat('+') {
            return self.nested(Self::unary);
        }
        self.power()
    }
    fn primary(&mut self) -> Result<Node, String> {
        if self.eat('(') {
            return self.nested(|p| {
                let v = p.expr()?;
                if !p.eat(')') {
                    return Err("missing `)`".into());
                }
                Ok(v)
            });
        }
        let number = self.cur.number()?.map(Node::Number);
        // A name starts with a letter, `_` or `π` and goes on with digits too.
        let name_char = |c: char| c.is_alphanumeric() || c == '_' || c == 'π';
        let named = match self.cur.run(|c| name_char(c) && !c.is_ascii_digit(), name_char) {
            Some(name) => Some(self.named(&name)?),
            None => None,
        };
        match (number, named) {
            (Some(n), Some(v)) => Ok(Node::Mul(Box::new(n), Box::new(v))),
            (Some(n), None) => Ok(n),
            (None, Some(v)) => Ok(v),
            (None, None) => Err(format!("expected a number, `t`, a function or `(` in \"{}\"", quote(self.text))),
        }
    }
    /// A name: `t`, a constant, or a function call.
    fn named(&mut self, name: &str) -> Result<Node, String> {
        match name {
            "t" => return Ok(Node::Time),
            "pi" | "π" => return Ok(Node::Number(std::f64::consts::PI)),
            "tau" => return Ok(Node::Number(std::f64::consts::TAU)),
            _ => {}
        }
        let function = UNARY.iter().copied().find(|f| *f == name);
        let is_min_max = name == "min" || name == "max";
        if function.is_none() && !is_min_max {
            return Err(format!(
                "unknown name `{}` in \"{}\" (a rate may use t, pi, tau and {}, min, max)",
                quote(name),
                quote(self.text),
                UNARY.join(", ")
            ));
        }
        if !self.eat('(') {
            return Err(format!("`{name}` needs its arguments in parentheses"));
        }
        self.nested(|p| {
            let mut args = vec![p.expr()?];
            while p.eat(',') {
                args.push(p.expr()?);
            }
            if !p.eat(')') {
                return Err("missing `)`".into());
            }
            match (function, name) {
                (Some(f), _) if args.len() == 1 => Ok(Node::Call(f, Box::new(args.remove(0)))),
                (Some(f), _) => Err(format!("`{f}` takes one argument, got {}", args.len())),
                (None, "min") if args.len() >= 2 => Ok(Node::Min(args)),
                (None, "max") if args.len() >= 2 => Ok(Node::Max(args)),
                (None, other) => Err(format!("`{other}` takes two or more arguments")),
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotpend_core::model::{RampShape, RateProfile};
    use std::f64::consts::PI;

    fn rate(text: &str, t: f64) -> (f64, f64) {
        RateExpression::parse(text).unwrap_or_else(|e| panic!("{text}: {e}")).rate(t)
    }

    #[test]
    fn the_dual_derivative_of_a_ramp_expression_is_the_closed_form_ramps() {
        let ramp = RateProfile::Ramp { from: 0.0, to: PI, start: 0.0, end: 5.0, shape: RampShape::Linear };
        let smooth = RateProfile::Ramp { from: 1.0, to: 2.0 * PI, start: 0.0, end: 5.0, shape: RampShape::Smooth };
        for k in 0..200 {
            let t = 0.0371 + 0.05 * k as f64;
            let (v, d) = rate("pi*min(t/5, 1)", t);
            let (rv, rd) = ramp.rate(t);
            assert!((v - rv).abs() < 1e-15 && (d - rd).abs() < 1e-15, "t = {t}: ({v}, {d}) vs ({rv}, {rd})");
            let (v, d) = rate("1 + (2pi - 1)*(1 - cos(pi*min(t/5, 1)))/2", t);
            let (sv, sd) = smooth.rate(t);
            assert!((v - sv).abs() < 1e-14 && (d - sd).abs() < 1e-14, "t = {t}: ({v}, {d}) vs ({sv}, {sd})");
        }
    }

    #[test]
    fn derivatives_of_every_function_match_central_differences() {
        for text in [
            "sin(3t) + cos(t^2)",
            "exp(-t/2)*tanh(t)",
            "sqrt(1 + t) - ln(2 + t)",
            "abs(t - 1.5)^1.5",
            "max(t, 2, 3 - t)",
            "2^t / (1 + t)",
            "tan(t/4)",
        ] {
            for t in [0.3, 0.9, 1.7, 2.6] {
                let h = 1e-6;
                let fd = (rate(text, t + h).0 - rate(text, t - h).0) / (2.0 * h);
                let d = rate(text, t).1;
                assert!((d - fd).abs() < 1e-7 * d.abs().max(1.0), "{text} at {t}: {d} vs {fd}");
            }
        }
    }

    #[test]
    fn names_other_than_t_are_refused_with_the_list() {
        let err = RateExpression::parse("pi*min(x/5, 1)").unwrap_err();
        assert!(err.contains("unknown name `x`") && err.contains("t, pi"), "{err}");
        assert!(RateExpression::parse("sin(t, 2)").unwrap_err().contains("one argument"));
        assert!(RateExpression::parse("min(t)").unwrap_err().contains("two or more"));
        assert!(RateExpression::parse("sin t").unwrap_err().contains("parentheses"));
        assert!(RateExpression::parse("2*").is_err());
        assert!(RateExpression::parse("t)").unwrap_err().contains("unexpected"));
        let deep = format!("{}t{}", "sin(".repeat(200), ")".repeat(200));
        assert!(RateExpression::parse(&deep).unwrap_err().contains("nested deeper"));
    }

    #[test]
    fn numbers_constants_and_implicit_products() {
        assert_eq!(rate("2pi", 0.0), (2.0 * PI, 0.0));
        assert_eq!(rate("3t", 2.0), (6.0, 3.0));
        assert_eq!(rate("-t^2", 3.0), (-9.0, -6.0));
        assert_eq!(rate("1e-3*t", 1.0), (1e-3, 1e-3));
    }
}
