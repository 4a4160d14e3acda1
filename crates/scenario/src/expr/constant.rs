//! An expression's value as a constant: evaluated in double-double arithmetic and rounded once at
//! the end. Sums, products and units are exact to about 32 digits; powers and functions take the
//! `f64` nearest their argument and give theirs.

use super::ast::{Node, Op, Unit};
use super::double_double::{Dd, PI};
use super::quote::quote;

/// The value of `root`, parsed from `text`: a finite number, or why not.
pub(super) fn value(root: &Node, text: &str) -> Result<f64, String> {
    let v = exact(root)?.value();
    if v.is_finite() { Ok(v) } else { Err(format!("\"{}\" is not a finite number", quote(text))) }
}

/// The value of `node` in double-double; refuses `t` and a division by zero.
pub(super) fn exact(node: &Node) -> Result<Dd, String> {
    Ok(match node {
        Node::Number(x) => Dd::from(*x),
        Node::Pi => PI,
        Node::Tau => PI.mul(Dd::from(2.0)),
        Node::Time => return Err("`t` has no value in a constant".into()),
        Node::Neg(a) => exact(a)?.neg(),
        Node::Chain(first, rest) => chain(first, rest)?,
        Node::Pow(a, b) => Dd::from(exact(a)?.value().powf(exact(b)?.value())),
        Node::Call(f, a) => Dd::from(f.value(exact(a)?.value())),
        Node::Min(args) => extreme(args, |a, b| b.lt(a))?,
        Node::Max(args) => extreme(args, |a, b| a.lt(b))?,
        Node::Scaled(a, unit) => scale(exact(a)?, *unit),
    })
}

/// `first op₁ a₁ op₂ a₂ …`, left to right.
pub(super) fn chain(first: &Node, rest: &[(Op, Node)]) -> Result<Dd, String> {
    let mut v = exact(first)?;
    for (op, a) in rest {
        let a = exact(a)?;
        v = match op {
            Op::Add => v.add(a),
            Op::Sub => v.add(a.neg()),
            Op::Mul => v.mul(a),
            Op::Div if a.hi == 0.0 => return Err("division by zero".into()),
            Op::Div => v.div(a),
        };
    }
    Ok(v)
}

/// The argument that `replaces` the one before it each time (the first of equals).
fn extreme(args: &[Node], replaces: impl Fn(Dd, Dd) -> bool) -> Result<Dd, String> {
    let mut best: Option<Dd> = None;
    for a in args {
        let a = exact(a)?;
        best = Some(match best {
            Some(b) if !replaces(b, a) => b,
            _ => a,
        });
    }
    best.ok_or_else(|| "`min` and `max` take two or more arguments".into())
}

/// `x` in `unit`, in radians (per second).
pub(super) fn scale(x: Dd, unit: Unit) -> Dd {
    match unit {
        Unit::Deg => x.mul(PI).div(Dd::from(180.0)),
        Unit::Rad => x,
        Unit::Rpm => x.mul(PI).div(Dd::from(30.0)),
    }
}
