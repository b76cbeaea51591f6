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

/// The most bytes an input file other than a map (a robot, scenario, path, panel, record or
/// commands file) may have: 256 MiB. Maps have their own cap, from their cell limit.
pub const MAX_INPUT_FILE_BYTES: u64 = 256 << 20;

/// Reads an input file of at most `max_bytes` bytes. Only a regular file is read (a FIFO, a
/// device, a socket or a directory is refused without blocking: it is opened non-blocking and
/// told by `fstat`), and at most `max_bytes` bytes are read whatever size it claims, so
/// neither a named pipe nor `/dev/zero` hangs a loader or fills memory. The error says the
/// cause in words (the caller names the file).
pub fn read_input_file(path: &std::path::Path, max_bytes: u64) -> std::io::Result<Vec<u8>> {
    use std::io::{Error, ErrorKind, Read as _};
    use std::os::unix::fs::{FileTypeExt as _, OpenOptionsExt as _};
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)?;
    let meta = file.metadata()?;
    let kind = meta.file_type();
    let what = if kind.is_dir() {
        Some("a directory")
    } else if kind.is_fifo() {
        Some("a FIFO (named pipe)")
    } else if kind.is_char_device() {
        Some("a character device")
    } else if kind.is_block_device() {
        Some("a block device")
    } else if kind.is_socket() {
        Some("a socket")
    } else {
        None
    };
    if let Some(what) = what {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!("it is {what}, not a regular file"),
        ));
    }
    let too_big = |n: &str| {
        Error::new(
            ErrorKind::InvalidInput,
            format!("the file has {n} bytes, the most an input may have is {max_bytes}"),
        )
    };
    if meta.len() > max_bytes {
        return Err(too_big(&meta.len().to_string()));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_big(&format!("more than {max_bytes}")));
    }
    Ok(bytes)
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
