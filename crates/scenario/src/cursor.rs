//! The reading position both expression parsers share (`expr.rs` for numbers with units,
//! `rate_expr.rs` for the pole's rate in t): spaces, single characters, runs of letters, number
//! literals and the nesting limit.

use crate::expr::{MAX_DEPTH, quote};

/// Characters of an expression and how far they have been read.
pub(crate) struct Cursor {
    chars: Vec<char>,
    pos: usize,
    /// Current nesting of parentheses and signs.
    depth: usize,
}

impl Cursor {
    pub(crate) fn new(text: &str) -> Self {
        Self { chars: text.chars().collect(), pos: 0, depth: 0 }
    }

    pub(crate) fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).copied()
    }

    pub(crate) fn skip_space(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.pos += 1;
        }
    }

    /// Skips spaces, then `c` if it comes next.
    pub(crate) fn eat(&mut self, c: char) -> bool {
        self.skip_space();
        if self.peek() == Some(c) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    /// What is left after spaces, if anything.
    pub(crate) fn rest(&mut self) -> Option<String> {
        self.skip_space();
        (self.pos < self.chars.len()).then(|| self.chars[self.pos..].iter().collect())
    }

    /// After spaces, the longest run of characters that `first` accepts as the first and `more`
    /// as the next ones; `None` (with only the spaces read) if there is none.
    pub(crate) fn run(&mut self, first: impl Fn(char) -> bool, more: impl Fn(char) -> bool) -> Option<String> {
        self.skip_space();
        let start = self.pos;
        if self.peek().is_some_and(first) {
            self.pos += 1;
            while self.peek().is_some_and(&more) {
                self.pos += 1;
            }
        }
        (self.pos > start).then(|| self.chars[start..self.pos].iter().collect())
    }

    /// Runs `read`; where it finds nothing, goes back to where it started.
    pub(crate) fn attempt<T>(&mut self, read: impl FnOnce(&mut Self) -> Option<T>) -> Option<T> {
        let save = self.pos;
        let v = read(self);
        if v.is_none() {
            self.pos = save;
        }
        v
    }

    /// A number literal after spaces (digits, `.`, `_` separators, an exponent such as `1e-3` or
    /// `2.5E+4`), if one starts here.
    pub(crate) fn number(&mut self) -> Result<Option<f64>, String> {
        self.skip_space();
        let start = self.pos;
        while self.peek().is_some_and(|c| c.is_ascii_digit() || c == '.' || c == '_') {
            self.pos += 1;
        }
        if self.pos > start && matches!(self.peek(), Some('e' | 'E')) {
            let save = self.pos;
            self.pos += 1;
            if matches!(self.peek(), Some('+' | '-')) {
                self.pos += 1;
            }
            let digits = self.pos;
            while self.peek().is_some_and(|c| c.is_ascii_digit()) {
                self.pos += 1;
            }
            if self.pos == digits {
                self.pos = save;
            }
        }
        if self.pos == start {
            return Ok(None);
        }
        let s: String = self.chars[start..self.pos].iter().filter(|&&c| c != '_').collect();
        s.parse::<f64>().map(Some).map_err(|_| format!("`{}` is not a number", quote(&s)))
    }

    /// One level deeper, refused past [`MAX_DEPTH`]; pair with [`Cursor::leave`].
    pub(crate) fn enter(&mut self) -> Result<(), String> {
        if self.depth >= MAX_DEPTH {
            return Err(format!("expression nested deeper than {MAX_DEPTH} levels"));
        }
        self.depth += 1;
        Ok(())
    }

    pub(crate) fn leave(&mut self) {
        self.depth -= 1;
    }
}
