//! Text helpers for error messages.

/// `s` made safe to echo inside a one-line error message: line breaks and other control
/// characters are written as escapes (`\n`, `\r`, `\t`, `\u{..}`); everything else is kept.
pub(crate) fn one_line(s: &str) -> String {
    if !s.chars().any(char::is_control) {
        return s.to_string();
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn control_characters_are_escaped() {
        assert_eq!(super::one_line("a\r\nb\0"), "a\\r\\nb\\u{0}");
        assert_eq!(super::one_line("x_m, é"), "x_m, é");
    }
}
