//! Text helpers for messages: one-line echoes of user text, numbers, counts and byte sizes
//! that read well.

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

/// A byte count in human units: `12 GB`, `3.5 TB` (powers of 1000).
pub fn human_bytes(bytes: f64) -> String {
    let units = ["bytes", "kB", "MB", "GB", "TB", "PB", "EB"];
    let mut v = bytes;
    let mut k = 0;
    while v >= 1000.0 && k + 1 < units.len() {
        v /= 1000.0;
        k += 1;
    }
    if k == 0 || v >= 100.0 {
        format!("{v:.0} {}", units[k])
    } else {
        format!("{v:.1} {}", units[k])
    }
}

/// A count for messages: exact below a billion, else in exponent form (`3.60e12`).
pub fn human_count(n: f64) -> String {
    if n.is_finite() && n.abs() < 1e9 {
        format!("{n:.0}")
    } else {
        format!("{n:.2e}")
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
