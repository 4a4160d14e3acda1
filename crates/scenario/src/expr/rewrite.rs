//! Rewriting an expression's text token by token, with the parser's own tokens: what is a name
//! here is exactly what [`super::parse`] reads as one.

use super::cursor::Cursor;

/// `text` with every name `t` (in any case) replaced by `by`, a parenthesised expression. After a
/// number the two become one parenthesised product, `2t` → `(2*by)`: a number followed by a name
/// is one primary (`2t^2` is `(2t)²`), and a number followed by `(` would not parse. Everything
/// else is kept as written, spaces and errors included.
pub(super) fn replace_time(text: &str, by: &str) -> String {
    let mut cur = Cursor::new(text);
    let mut out = String::with_capacity(text.len() + 4 * by.len());
    // Where in `out` the number just before begins, if the last token was one.
    let mut number_at: Option<usize> = None;
    loop {
        let mark = cur.mark();
        if !matches!(cur.number(), Ok(None)) {
            // A literal (its `e` is not a name), or what the parser refuses as one.
            let read = cur.since(mark);
            number_at = Some(out.len() + read.len() - read.trim_start().len());
            out.push_str(&read);
            continue;
        }
        if let Some(word) = cur.word() {
            let read = cur.since(mark);
            match (word.to_lowercase() == "t", number_at) {
                (true, Some(at)) => {
                    out.insert(at, '(');
                    out.push('*');
                    out.push_str(by);
                    out.push(')');
                }
                (true, None) => {
                    out.push_str(&read[..read.len() - word.len()]);
                    out.push_str(by);
                }
                (false, _) => out.push_str(&read),
            }
        } else {
            cur.back_to(mark);
            let Some(c) = cur.bump() else { return out };
            out.push(c);
        }
        number_at = None;
    }
}
