//! Pieces of user text in one-line error messages: control characters escaped, long text cut.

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
