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

/// A number for a message: plain when it reads well, in exponent form when it is huge or tiny
/// (so `1e-300` does not print three hundred digits).
pub(crate) fn number(v: f64) -> String {
    if v.is_finite() && v != 0.0 && !(1e-4..1e9).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn numbers_are_short() {
        assert_eq!(super::number(1e-300), "1e-300");
        assert_eq!(super::number(-2.5e12), "-2.5e12");
        assert_eq!(super::number(0.05), "0.05");
        assert_eq!(super::number(f64::NAN), "NaN");
    }

    #[test]
    fn control_characters_are_escaped() {
        assert_eq!(super::one_line("a\r\nb\0"), "a\\r\\nb\\u{0}");
        assert_eq!(super::one_line("x_m, é"), "x_m, é");
    }
}
