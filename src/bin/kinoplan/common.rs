//! Helpers shared by the subcommands: errors, argument parsing, atomic output.

use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};

use kinoplan::Pose2;
use kinoplan::map::RosMapMeta;
use kinoplan::planner::{Planner, TABLE_BYTES_PER_CELL};
use kinoplan::text::{human_bytes, human_count};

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

/// The value parser of `--max-map-cells`: a positive whole number of cells, written as an
/// integer or in exponent form (`200000000`, `2e8`).
pub fn parse_max_cells(text: &str) -> Result<usize, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number of cells"))?;
    if !(v.is_finite() && v >= 1.0 && v.fract() == 0.0 && v <= usize::MAX as f64) {
        return Err(format!("`{text}` must be a whole number of cells >= 1"));
    }
    Ok(v as usize)
}

/// Refuses a planner whose search grid (the heuristic table over the world's bounds at the
/// lattice cell) would have more than `max_cells` cells, before any query builds it. For a
/// grid map the lattice cell is at least a map cell, so only polygon-only worlds (scenario
/// `bounds_m`, TPCAP cases) and tiny `lattice_cell_m` settings can trip this. (The planner
/// itself refuses such a query too, see `Planner::with_max_table_cells`; this names the file.)
pub fn check_search_cells(
    planner: &Planner,
    max_cells: usize,
    source: &Path,
) -> Result<(), CliError> {
    let b = planner.world().bounds_m();
    let cell = planner.heuristic_cell_m();
    let cells = planner.heuristic_table_cells();
    if cells.is_nan() || cells > max_cells as f64 {
        return Err(cli_err!(
            "{}: the search grid over the world's {} m x {} m at lattice cell {cell} m has {} cells and needs about {}; the limit is {max_cells} cells (--max-map-cells)",
            source.display(),
            b[2] - b[0],
            b[3] - b[1],
            human_count(cells),
            human_bytes(cells * TABLE_BYTES_PER_CELL as f64)
        ));
    }
    Ok(())
}

/// `inputs` plus the image file each ROS map YAML among them names (so that an output can
/// never replace a map's picture either).
pub fn with_map_images(inputs: &[&Path]) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = inputs.iter().map(|p| p.to_path_buf()).collect();
    for p in inputs {
        let is_yaml = p
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml"));
        if !is_yaml {
            continue;
        }
        if let Ok(text) = std::fs::read_to_string(p)
            && let Ok(meta) = RosMapMeta::parse(&text, "")
        {
            out.push(p.parent().unwrap_or(Path::new(".")).join(meta.image));
        }
    }
    out
}

/// Where machine output goes: stdout, or a file written atomically.
pub struct Output {
    path: Option<PathBuf>,
}

impl Output {
    /// Output to `path` (or stdout when `None`). Refuses a path that names one of `inputs`.
    pub fn new(path: Option<PathBuf>, inputs: &[&Path]) -> Result<Self, CliError> {
        if let Some(p) = &path {
            for input in with_map_images(inputs) {
                if same_file(p, &input) {
                    return Err(cli_err!(
                        "output {} names an input file; refusing to overwrite it",
                        p.display()
                    ));
                }
            }
            if p.is_dir() {
                return Err(cli_err!("output {} is a directory", p.display()));
            }
            let dir = p
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            if !dir.is_dir() {
                return Err(cli_err!(
                    "output {}: directory {} does not exist",
                    p.display(),
                    dir.display()
                ));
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
                    .map_err(stdout_error)
            }
            Some(p) => write_atomic(p, bytes),
        }
    }
}

/// Writes several outputs as one: every file output is first written in full to its
/// temporary file, and only when all of them are written are they renamed into place (then
/// stdout, if one of them is stdout). A failure leaves none of the files, not some of them.
pub fn write_together(items: &[(&Output, &[u8])]) -> Result<(), CliError> {
    let mut staged: Vec<(PathBuf, &Path)> = Vec::new();
    let discard = |staged: &[(PathBuf, &Path)]| {
        for (tmp, _) in staged {
            let _ = std::fs::remove_file(tmp);
        }
    };
    for (out, bytes) in items {
        if let Some(p) = &out.path {
            match stage(p, bytes) {
                Ok(tmp) => staged.push((tmp, p.as_path())),
                Err(e) => {
                    discard(&staged);
                    return Err(e);
                }
            }
        }
    }
    for (k, (tmp, path)) in staged.iter().enumerate() {
        if let Err(e) = std::fs::rename(tmp, path) {
            discard(&staged[k..]);
            return Err(cli_err!("cannot write {}: {e}", path.display()));
        }
    }
    for (out, bytes) in items {
        if out.path.is_none() {
            out.write(bytes)?;
        }
    }
    Ok(())
}

/// The error of a failed write to stdout (a closed pipe is said so, in one line).
pub fn stdout_error(e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        cli_err!("stdout was closed before all output was written (broken pipe)")
    } else {
        cli_err!("cannot write to stdout: {e}")
    }
}

/// Writes `bytes` to `path` through a temporary file and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let tmp = stage(path, bytes)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        cli_err!("cannot write {}: {e}", path.display())
    })
}

/// Writes `bytes` in full to a temporary file beside `path` (synced) and returns its name;
/// on failure nothing is left.
fn stage(path: &Path, bytes: &[u8]) -> Result<PathBuf, CliError> {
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
        f.sync_all()
    })();
    match result {
        Ok(()) => Ok(tmp),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(cli_err!("cannot write {}: {e}", path.display()))
        }
    }
}

/// True when `a` and `b` name the same file; a path that does not exist yet is compared
/// through its canonical directory and its file name.
fn same_file(a: &Path, b: &Path) -> bool {
    fn canonical(p: &Path) -> Option<PathBuf> {
        if let Ok(c) = std::fs::canonicalize(p) {
            return Some(c);
        }
        let dir = p.parent().filter(|d| !d.as_os_str().is_empty());
        let dir = std::fs::canonicalize(dir.unwrap_or(Path::new("."))).ok()?;
        Some(dir.join(p.file_name()?))
    }
    match (canonical(a), canonical(b)) {
        (Some(x), Some(y)) => x == y,
        _ => false,
    }
}

#[cfg(test)]
mod write_together_tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("kinoplan-wt-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("temp dir");
        d
    }

    #[test]
    fn a_failing_second_output_leaves_neither_file() {
        let (a, b) = (dir("a"), dir("b"));
        let first = Output::new(Some(a.join("plan.json")), &[]).expect("output");
        let second = Output::new(Some(b.join("plan.svg")), &[]).expect("output");
        // The second output's directory disappears after the checks (a full disk, a
        // removed mount): its temporary file cannot be written.
        std::fs::remove_dir_all(&b).expect("remove");
        let err = write_together(&[(&first, b"{}"), (&second, b"<svg/>")]).unwrap_err();
        assert!(err.to_string().contains("plan.svg"), "{err}");
        let left: Vec<_> = std::fs::read_dir(&a).expect("dir").collect();
        assert!(
            left.is_empty(),
            "nothing may be left in {}: {left:?}",
            a.display()
        );
        // Both directories present: both files land, in full.
        std::fs::create_dir_all(&b).expect("dir");
        write_together(&[(&first, b"{}"), (&second, b"<svg/>")]).expect("written");
        assert_eq!(std::fs::read(a.join("plan.json")).expect("json"), b"{}");
        assert_eq!(std::fs::read(b.join("plan.svg")).expect("svg"), b"<svg/>");
        let _ = std::fs::remove_dir_all(&a);
        let _ = std::fs::remove_dir_all(&b);
    }
}
