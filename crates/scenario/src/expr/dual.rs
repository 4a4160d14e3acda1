//! An expression as a function of `t`: compiled once (every part without `t` replaced by its
//! value as a [constant](super::constant)), then evaluated on dual numbers `(v, dv/dt)`, so that
//! the derivative is exact, never a finite difference.

use super::ast::{Node, Op};
use super::constant;
use super::double_double::Dd;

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

/// An expression in `t`, compiled.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Compiled(Node);

impl Compiled {
    /// Compiles `root`, parsed from `text`. Without `t` it is one number, the value and errors of
    /// [`constant::value`]; with `t`, each of its largest parts without `t` is one, and a division
    /// by one that is zero is refused.
    pub(super) fn new(root: &Node, text: &str) -> Result<Self, String> {
        Ok(Compiled(match fold(root)? {
            Folded::Constant => Node::Number(constant::value(root, text)?),
            Folded::Timed(node) => node,
        }))
    }

    /// `(f(t), f'(t))`.
    pub(crate) fn eval(&self, t: f64) -> (f64, f64) {
        let x = eval(&self.0, t);
        (x.v, x.d)
    }
}

/// A part of a tree, compiled.
enum Folded {
    /// The part does not use `t`: its caller takes its value.
    Constant,
    /// The part uses `t`; this is it with its constant parts evaluated.
    Timed(Node),
}

/// `node` with each of its largest parts without `t` evaluated once, each node looked at once.
fn fold(node: &Node) -> Result<Folded, String> {
    let timed = |node: Node| Ok(Folded::Timed(node));
    match node {
        Node::Number(_) | Node::Pi | Node::Tau => Ok(Folded::Constant),
        Node::Time => timed(Node::Time),
        Node::Neg(a) => lift(a, |a| Node::Neg(Box::new(a))),
        Node::Call(f, a) => lift(a, |a| Node::Call(*f, Box::new(a))),
        Node::Scaled(a, unit) => {
            let factor = constant::scale(Dd::from(1.0), *unit).value();
            lift(a, |a| Node::Chain(Box::new(a), vec![(Op::Mul, Node::Number(factor))]))
        }
        Node::Pow(a, b) => match (fold(a)?, fold(b)?) {
            (Folded::Constant, Folded::Constant) => Ok(Folded::Constant),
            (fa, fb) => timed(Node::Pow(Box::new(take(fa, a)?), Box::new(take(fb, b)?))),
        },
        Node::Min(args) => fold_all(args)?.map_or(Ok(Folded::Constant), |args| timed(Node::Min(args))),
        Node::Max(args) => fold_all(args)?.map_or(Ok(Folded::Constant), |args| timed(Node::Max(args))),
        Node::Chain(first, rest) => fold_chain(first, rest),
    }
}

/// A node of one argument `a`, rebuilt by `build` when `a` uses `t`.
fn lift(a: &Node, build: impl FnOnce(Node) -> Node) -> Result<Folded, String> {
    Ok(match fold(a)? {
        Folded::Constant => Folded::Constant,
        Folded::Timed(a) => Folded::Timed(build(a)),
    })
}

/// The compiled `node`, whatever it uses.
fn take(folded: Folded, node: &Node) -> Result<Node, String> {
    match folded {
        Folded::Constant => Ok(Node::Number(constant::exact(node)?.value())),
        Folded::Timed(node) => Ok(node),
    }
}

/// The arguments compiled, or `None` if none of them uses `t`.
fn fold_all(args: &[Node]) -> Result<Option<Vec<Node>>, String> {
    let folded = args.iter().map(fold).collect::<Result<Vec<_>, _>>()?;
    if folded.iter().all(|f| matches!(f, Folded::Constant)) {
        return Ok(None);
    }
    folded.into_iter().zip(args).map(|(f, a)| take(f, a)).collect::<Result<_, _>>().map(Some)
}

/// A chain whose leading run without `t` becomes one number: `pi/3*t` is `(π/3)·t`, with π/3
/// correctly rounded.
fn fold_chain(first: &Node, rest: &[(Op, Node)]) -> Result<Folded, String> {
    let folded_first = fold(first)?;
    let folded = rest.iter().map(|(_, a)| fold(a)).collect::<Result<Vec<_>, _>>()?;
    let Some(k) = std::iter::once(&folded_first).chain(&folded).position(|f| matches!(f, Folded::Timed(_))) else {
        return Ok(Folded::Constant);
    };
    let (head, tail) = if k == 0 {
        (take(folded_first, first)?, rest.iter().zip(folded).collect::<Vec<_>>())
    } else {
        let lead: Dd = constant::chain(first, &rest[..k - 1])?;
        (Node::Number(lead.value()), rest[k - 1..].iter().zip(folded.into_iter().skip(k - 1)).collect())
    };
    let mut compiled = Vec::with_capacity(tail.len());
    for ((op, a), f) in tail {
        let a = take(f, a)?;
        if *op == Op::Div && a == Node::Number(0.0) {
            return Err("division by zero".into());
        }
        compiled.push((*op, a));
    }
    Ok(Folded::Timed(Node::Chain(Box::new(head), compiled)))
}

fn eval(node: &Node, t: f64) -> Dual {
    match node {
        Node::Number(x) => Dual::constant(*x),
        Node::Pi => Dual::constant(std::f64::consts::PI),
        Node::Tau => Dual::constant(std::f64::consts::TAU),
        Node::Time => Dual { v: t, d: 1.0 },
        Node::Neg(a) => {
            let a = eval(a, t);
            Dual { v: -a.v, d: -a.d }
        }
        Node::Chain(first, rest) => rest.iter().fold(eval(first, t), |a, (op, b)| operation(*op, a, eval(b, t))),
        Node::Pow(a, b) => {
            let (a, b) = (eval(a, t), eval(b, t));
            let v = a.v.powf(b.v);
            // d(a^b) = b a^(b−1) a' + ln(a) a^b b'; the second term only when b varies.
            let from_base = if a.d == 0.0 { 0.0 } else { b.v * a.v.powf(b.v - 1.0) * a.d };
            let from_exponent = if b.d == 0.0 { 0.0 } else { a.v.ln() * v * b.d };
            Dual { v, d: from_base + from_exponent }
        }
        Node::Call(f, a) => {
            let a = eval(a, t);
            a.chain(f.value(a.v), f.slope(a.v))
        }
        // At a tie the first argument's derivative is taken (a one-sided value).
        Node::Min(args) => args
            .iter()
            .map(|a| eval(a, t))
            .reduce(|a, b| if b.v < a.v { b } else { a })
            .unwrap_or(Dual::constant(f64::NAN)),
        Node::Max(args) => args
            .iter()
            .map(|a| eval(a, t))
            .reduce(|a, b| if b.v > a.v { b } else { a })
            .unwrap_or(Dual::constant(f64::NAN)),
        Node::Scaled(a, unit) => {
            let a = eval(a, t);
            let factor = constant::scale(Dd::from(1.0), *unit).value();
            Dual { v: a.v * factor, d: a.d * factor }
        }
    }
}

/// `a op b` on dual numbers.
fn operation(op: Op, a: Dual, b: Dual) -> Dual {
    match op {
        Op::Add => Dual { v: a.v + b.v, d: a.d + b.d },
        Op::Sub => Dual { v: a.v - b.v, d: a.d - b.d },
        Op::Mul => Dual { v: a.v * b.v, d: a.d * b.v + a.v * b.d },
        Op::Div => {
            let q = a.v / b.v;
            Dual { v: q, d: (a.d - q * b.d) / b.v }
        }
    }
}
