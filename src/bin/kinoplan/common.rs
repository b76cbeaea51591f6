//! Helpers shared by the subcommands: errors, argument parsing, atomic output.

use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};

use kinoplan::Pose2;

/// A bad input or usage (exit code 2), as one sentence.
#[derive(Debug)]
pub struct CliError(pub String);

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl<E: std::error::Error> From<E> for CliError {
    fn from(e: E) -> Self {
        CliError(e.to_string())
    }
}

/// Builds a [`CliError`] from a format string.
#[macro_export]
macro_rules! cli_err {
    ($($t:tt)*) => { $crate::common::CliError(format!($($t)*)) };
}

/// Reads a UTF-8 text file; the error names the file.
pub fn read_text(path: &Path, what: &str) -> Result<String, CliError> {
    if path.is_dir() {
        return Err(cli_err!(
            "{what} {} is a directory, not a file",
            path.display()
        ));
    }
    let bytes =
        std::fs::read(path).map_err(|e| cli_err!("cannot read {what} {}: {e}", path.display()))?;
    String::from_utf8(bytes).map_err(|e| {
        cli_err!(
            "{what} {} is not valid UTF-8 (byte {})",
            path.display(),
            e.utf8_error().valid_up_to()
        )
    })
}

/// Parses `x,y,theta` (metres, metres, radians) from a flag value.
pub fn parse_pose(flag: &str, text: &str) -> Result<Pose2, CliError> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(cli_err!(
            "{flag} `{text}`: expected x_m,y_m,theta_rad (three comma-separated numbers)"
        ));
    }
    let mut v = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        v[k] = p
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| cli_err!("{flag} `{text}`: `{p}` is not a finite number"))?;
    }
    Ok(Pose2::new(v[0], v[1], v[2]))
}

/// Where machine output goes: stdout, or a file written atomically.
pub struct Output {
    path: Option<PathBuf>,
}

impl Output {
    /// Output to `path` (or stdout when `None`). Refuses a path that names one of `inputs`.
    pub fn new(path: Option<PathBuf>, inputs: &[&Path]) -> Result<Self, CliError> {
        if let Some(p) = &path {
            for input in inputs {
                if same_file(p, input) {
                    return Err(cli_err!(
                        "--out {} names an input file; refusing to overwrite it",
                        p.display()
                    ));
                }
            }
            if p.is_dir() {
                return Err(cli_err!("--out {} is a directory", p.display()));
            }
        }
        Ok(Self { path })
    }

    /// Writes `bytes` in full: to stdout, or to a temporary file beside the target that is
    /// then renamed over it, so that no half-written file is ever left.
    pub fn write(&self, bytes: &[u8]) -> Result<(), CliError> {
        match &self.path {
            None => {
                let mut out = std::io::stdout().lock();
                out.write_all(bytes)
                    .and_then(|_| out.flush())
                    .map_err(|e| cli_err!("cannot write to stdout: {e}"))
            }
            Some(p) => write_atomic(p, bytes),
        }
    }
}

/// Writes `bytes` to `path` through a temporary file and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| cli_err!("output path {} has no file name", path.display()))?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        cli_err!("cannot write {}: {e}", path.display())
    })
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}
