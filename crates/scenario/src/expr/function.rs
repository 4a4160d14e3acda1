//! The functions of one argument an expression may call, with their values and slopes.

/// A function of one argument: `sin cos tan exp ln sqrt abs tanh`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Function {
    Sin,
    Cos,
    Tan,
    Exp,
    Ln,
    Sqrt,
    Abs,
    Tanh,
}

impl Function {
    /// Every function, in the order messages list them.
    pub(super) const ALL: [Function; 8] = [
        Function::Sin,
        Function::Cos,
        Function::Tan,
        Function::Exp,
        Function::Ln,
        Function::Sqrt,
        Function::Abs,
        Function::Tanh,
    ];

    /// The name an expression calls it by.
    pub(super) fn name(self) -> &'static str {
        match self {
            Function::Sin => "sin",
            Function::Cos => "cos",
            Function::Tan => "tan",
            Function::Exp => "exp",
            Function::Ln => "ln",
            Function::Sqrt => "sqrt",
            Function::Abs => "abs",
            Function::Tanh => "tanh",
        }
    }

    /// The function called `name` (in lower case), if there is one.
    pub(super) fn named(name: &str) -> Option<Function> {
        Function::ALL.into_iter().find(|f| f.name() == name)
    }

    /// `f(x)`.
    pub(super) fn value(self, x: f64) -> f64 {
        match self {
            Function::Sin => x.sin(),
            Function::Cos => x.cos(),
            Function::Tan => x.tan(),
            Function::Exp => x.exp(),
            Function::Ln => x.ln(),
            Function::Sqrt => x.sqrt(),
            Function::Abs => x.abs(),
            Function::Tanh => x.tanh(),
        }
    }

    /// `f'(x)` (for `abs` at 0, the slope on the right).
    pub(super) fn slope(self, x: f64) -> f64 {
        match self {
            Function::Sin => x.cos(),
            Function::Cos => -x.sin(),
            Function::Tan => 1.0 / (x.cos() * x.cos()),
            Function::Exp => x.exp(),
            Function::Ln => 1.0 / x,
            Function::Sqrt => 0.5 / x.sqrt(),
            Function::Abs => {
                if x < 0.0 {
                    -1.0
                } else {
                    1.0
                }
            }
            Function::Tanh => 1.0 - x.tanh() * x.tanh(),
        }
    }
}
