//! The tree one parse of an expression gives, the same for a number (`"pi/3"`, `"60 deg"`) and for
//! a rate in time (`"pi*min(t/5, 1)"`).

use super::function::Function;

/// One of the four operations of a chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Op {
    Add,
    Sub,
    Mul,
    Div,
}

/// A unit after a whole expression.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Unit {
    /// `deg` or `°`: × π/180.
    Deg,
    /// `rad`: × 1.
    Rad,
    /// `rpm`, revolutions per minute: × 2π/60.
    Rpm,
}

impl Unit {
    /// The unit called `name` (in lower case), if there is one.
    pub(super) fn named(name: &str) -> Option<Unit> {
        match name {
            "deg" | "°" => Some(Unit::Deg),
            "rad" => Some(Unit::Rad),
            "rpm" => Some(Unit::Rpm),
            _ => None,
        }
    }
}

/// An expression as parsed.
///
/// Sums and products are chains read left to right rather than nested pairs, so that the depth
/// of a tree is bounded by the nesting of its text (at most [`super::MAX_DEPTH`] levels), however
/// many terms it has: evaluating it, and dropping it, recurse no deeper than the parser did.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Node {
    /// A number literal, as read (rounded once to `f64`).
    Number(f64),
    /// `pi` or `π`.
    Pi,
    /// `tau`: 2π.
    Tau,
    /// `t`, the time, s.
    Time,
    /// `-a`.
    Neg(Box<Node>),
    /// `first op₁ a₁ op₂ a₂ …`, evaluated left to right: a sum (`+`, `-`) or a product (`*`, `/`,
    /// and a number followed by a name, `2pi`).
    Chain(Box<Node>, Vec<(Op, Node)>),
    /// `a ^ b`.
    Pow(Box<Node>, Box<Node>),
    /// `f(a)`.
    Call(Function, Box<Node>),
    /// `min(a, b, …)`, two or more arguments.
    Min(Vec<Node>),
    /// `max(a, b, …)`, two or more arguments.
    Max(Vec<Node>),
    /// A whole expression followed by a unit (`60 deg`).
    Scaled(Box<Node>, Unit),
}
