//! The expression's tokens, read on demand from a position in its text: spaces, single
//! characters (operators, parentheses, commas), words (names and units) and number literals.

use super::quote::quote;

/// Characters of an expression and how far they have been read.
pub(super) struct Cursor {
    chars: Vec<char>,
    pos: usize,
}

/// Whether `c` may start a word: a letter (`π` is one), `_` or the degree sign.
fn starts_word(c: char) -> bool {
    c.is_alphabetic() || c == '_' || c == '°'
}

/// Whether `c` may go on a word: what starts one, or a digit.
fn continues_word(c: char) -> bool {
    starts_word(c) || c.is_alphanumeric()
}

impl Cursor {
    pub(super) fn new(text: &str) -> Self {
        Self { chars: text.chars().collect(), pos: 0 }
    }

    fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).copied()
    }

    fn skip_space(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.pos += 1;
        }
    }

    /// Skips spaces, then `c` if it comes next.
    pub(super) fn eat(&mut self, c: char) -> bool {
        self.skip_space();
        if self.peek() == Some(c) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    /// What is left after spaces, if anything.
    pub(super) fn rest(&mut self) -> Option<String> {
        self.skip_space();
        (self.pos < self.chars.len()).then(|| self.chars[self.pos..].iter().collect())
    }

    /// After spaces, a word (a name or a unit: `t`, `sin`, `pi`, `π`, `deg`, `°`), as written;
    /// `None`, with only the spaces read, if none starts here.
    pub(super) fn word(&mut self) -> Option<String> {
        self.skip_space();
        let start = self.pos;
        if self.peek().is_some_and(starts_word) {
            self.pos += 1;
            while self.peek().is_some_and(continues_word) {
                self.pos += 1;
            }
        }
        (self.pos > start).then(|| self.chars[start..self.pos].iter().collect())
    }

    /// Where the cursor is, for [`Cursor::back_to`].
    pub(super) fn mark(&self) -> usize {
        self.pos
    }

    /// Goes back to a [`Cursor::mark`], unreading what came after it.
    pub(super) fn back_to(&mut self, mark: usize) {
        self.pos = mark;
    }

    /// The text read since a [`Cursor::mark`], as written.
    pub(super) fn since(&self, mark: usize) -> String {
        self.chars[mark..self.pos].iter().collect()
    }

    /// The next character, whatever it is (a space too), if any.
    pub(super) fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.pos += 1;
        Some(c)
    }

    /// A number literal after spaces (digits, `.`, `_` separators, an exponent such as `1e-3` or
    /// `2.5E+4`), if one starts here.
    pub(super) fn number(&mut self) -> Result<Option<f64>, String> {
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
}
