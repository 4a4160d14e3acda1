//! The parser: text to [`Node`], by recursive descent, one function per rule of the grammar (in
//! [`super`]'s documentation). Refuses nesting deeper than [`MAX_DEPTH`] levels.

use super::ast::{Node, Op, Unit};
use super::cursor::Cursor;
use super::function::Function;
use super::quote::quote;

/// Deepest nesting of parentheses, signs, powers and calls, levels.
pub const MAX_DEPTH: usize = 100;

/// The tree of `text`; the error says what was expected where.
pub(super) fn parse(text: &str) -> Result<Node, String> {
    let mut p = Parser { cur: Cursor::new(text), text, depth: 0 };
    let mut root = p.expr()?;
    if let Some(word) = p.cur.word() {
        let Some(unit) = Unit::named(&word.to_lowercase()) else {
            return Err(format!("unknown unit `{}` in \"{}\" (use deg, rad or rpm)", quote(&word), quote(text)));
        };
        root = Node::Scaled(Box::new(root), unit);
    }
    if let Some(rest) = p.cur.rest() {
        return Err(format!("unexpected `{}` in \"{}\"", quote(&rest), quote(text)));
    }
    Ok(root)
}

/// What a name stands for.
#[derive(Clone, Copy)]
enum Name {
    Time,
    Pi,
    Tau,
    Function(Function),
    Min,
    Max,
}

impl Name {
    /// The name `word` (any case), if it is one.
    fn of(word: &str) -> Option<Name> {
        let word = word.to_lowercase();
        Some(match word.as_str() {
            "t" => Name::Time,
            "pi" | "π" => Name::Pi,
            "tau" => Name::Tau,
            "min" => Name::Min,
            "max" => Name::Max,
            other => Name::Function(Function::named(other)?),
        })
    }
}

/// The names, as messages list them.
fn known_names() -> String {
    let functions: Vec<&str> = Function::ALL.iter().map(|f| f.name()).collect();
    format!("t, pi, tau, {}, min, max", functions.join(", "))
}

/// `first` followed by `rest`, or `first` alone when there is no rest.
fn chain(first: Node, rest: Vec<(Op, Node)>) -> Node {
    if rest.is_empty() { first } else { Node::Chain(Box::new(first), rest) }
}

struct Parser<'a> {
    cur: Cursor,
    text: &'a str,
    /// Current nesting of parentheses, signs, powers and calls.
    depth: usize,
}

impl Parser<'_> {
    /// Runs `inner` one nesting level deeper, refusing past [`MAX_DEPTH`].
    fn nested(&mut self, inner: impl FnOnce(&mut Self) -> Result<Node, String>) -> Result<Node, String> {
        if self.depth >= MAX_DEPTH {
            return Err(format!("expression nested deeper than {MAX_DEPTH} levels"));
        }
        self.depth += 1;
        let v = inner(self);
        self.depth -= 1;
        v
    }

    /// `expr = term (("+" | "-") term)*`
    fn expr(&mut self) -> Result<Node, String> {
        let first = self.term()?;
        let mut rest = Vec::new();
        loop {
            if self.cur.eat('+') {
                rest.push((Op::Add, self.term()?));
            } else if self.cur.eat('-') {
                rest.push((Op::Sub, self.term()?));
            } else {
                return Ok(chain(first, rest));
            }
        }
    }

    /// `term = unary (("*" | "/") unary)*`
    fn term(&mut self) -> Result<Node, String> {
        let first = self.unary()?;
        let mut rest = Vec::new();
        loop {
            if self.cur.eat('*') {
                rest.push((Op::Mul, self.unary()?));
            } else if self.cur.eat('/') {
                rest.push((Op::Div, self.unary()?));
            } else {
                return Ok(chain(first, rest));
            }
        }
    }

    /// `unary = ("-" | "+") unary | power`
    fn unary(&mut self) -> Result<Node, String> {
        if self.cur.eat('-') {
            return self.nested(|p| Ok(Node::Neg(Box::new(p.unary()?))));
        }
        if self.cur.eat('+') {
            return self.nested(Self::unary);
        }
        self.power()
    }

    /// `power = primary ["^" unary]`
    fn power(&mut self) -> Result<Node, String> {
        let base = self.primary()?;
        if self.cur.eat('^') {
            return self.nested(|p| Ok(Node::Pow(Box::new(base), Box::new(p.unary()?))));
        }
        Ok(base)
    }

    /// `primary = number [name] | name | "(" expr ")"`; a word after a number that is a unit or
    /// no name is left for what follows (the unit at the end).
    fn primary(&mut self) -> Result<Node, String> {
        if self.cur.eat('(') {
            return self.nested(|p| {
                let v = p.expr()?;
                p.close()?;
                Ok(v)
            });
        }
        if let Some(x) = self.cur.number()? {
            let mark = self.cur.mark();
            if let Some(name) = self.cur.word().and_then(|w| Name::of(&w)) {
                return Ok(chain(Node::Number(x), vec![(Op::Mul, self.named(name)?)]));
            }
            self.cur.back_to(mark);
            return Ok(Node::Number(x));
        }
        match self.cur.word() {
            Some(word) => match Name::of(&word) {
                Some(name) => self.named(name),
                None => Err(format!(
                    "unknown name `{}` in \"{}\" (an expression may use {})",
                    quote(&word),
                    quote(self.text),
                    known_names()
                )),
            },
            None => Err(format!("expected a number, a name or `(` in \"{}\"", quote(self.text))),
        }
    }

    /// What a name stands for: `t`, a constant, or a call with its arguments,
    /// `name "(" expr ("," expr)* ")"`.
    fn named(&mut self, name: Name) -> Result<Node, String> {
        let called = match name {
            Name::Time => return Ok(Node::Time),
            Name::Pi => return Ok(Node::Pi),
            Name::Tau => return Ok(Node::Tau),
            Name::Function(f) => f.name(),
            Name::Min => "min",
            Name::Max => "max",
        };
        if !self.cur.eat('(') {
            return Err(format!("`{called}` needs its arguments in parentheses"));
        }
        self.nested(|p| {
            let mut args = vec![p.expr()?];
            while p.cur.eat(',') {
                args.push(p.expr()?);
            }
            p.close()?;
            match name {
                Name::Function(f) if args.len() == 1 => Ok(Node::Call(f, Box::new(args.remove(0)))),
                Name::Function(f) => Err(format!("`{}` takes one argument, got {}", f.name(), args.len())),
                Name::Min if args.len() >= 2 => Ok(Node::Min(args)),
                Name::Max if args.len() >= 2 => Ok(Node::Max(args)),
                _ => Err(format!("`{called}` takes two or more arguments")),
            }
        })
    }

    /// The `)` that closes a parenthesis or a call.
    fn close(&mut self) -> Result<(), String> {
        if self.cur.eat(')') { Ok(()) } else { Err("missing `)`".into()) }
    }
}
