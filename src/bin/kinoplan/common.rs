//! Helpers shared by the subcommands: errors, argument parsing, atomic output.

use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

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
    let bytes = kinoplan::text::read_input_file(path, kinoplan::text::MAX_INPUT_FILE_BYTES)
        .map_err(|e| cli_err!("cannot read {what} {}: {e}", path.display()))?;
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
        if let Ok(bytes) = kinoplan::text::read_input_file(p, 1 << 20)
            && let Ok(text) = String::from_utf8(bytes)
            && let Ok(meta) = RosMapMeta::parse(&text, "")
        {
            out.push(p.parent().unwrap_or(Path::new(".")).join(meta.image));
        }
    }
    out
}

/// Where one output goes.
#[derive(Debug)]
enum Sink {
    /// Standard output (no path, or the path `-`).
    Stdout,
    /// A character device or a FIFO (`/dev/null`, a named pipe, `/dev/stdout` on a terminal
    /// or a pipe): opened and written to directly, never renamed over.
    Direct(PathBuf),
    /// A regular file, or a new one: written to an exclusive temporary file in the directory
    /// of `target` and renamed over `target`. `target` is `shown` with its symlinks followed
    /// (a symlink's target is replaced; the symlink stays).
    File {
        /// The path as given, for messages.
        shown: PathBuf,
        /// The file that is replaced.
        target: PathBuf,
    },
}

/// Where machine output goes: stdout, a device or FIFO written directly, or a regular file
/// replaced atomically (README, "Outputs").
#[derive(Debug)]
pub struct Output {
    sink: Sink,
}

impl Output {
    /// Output to `path` (or stdout when `None` or `-`). Refuses a path that names one of
    /// `inputs`, a directory, a dangling symlink, a block device or socket, and a file in a
    /// missing directory.
    pub fn new(path: Option<PathBuf>, inputs: &[&Path]) -> Result<Self, CliError> {
        let Some(p) = path.filter(|p| p.as_os_str() != "-") else {
            return Ok(Self { sink: Sink::Stdout });
        };
        for input in with_map_images(inputs) {
            if same_file(&p, &input) {
                return Err(cli_err!(
                    "output {} names an input file; refusing to overwrite it",
                    p.display()
                ));
            }
        }
        let shown = p.display();
        let link = std::fs::symlink_metadata(&p);
        let is_link = link.as_ref().is_ok_and(|m| m.file_type().is_symlink());
        let meta = match std::fs::metadata(&p) {
            Ok(m) => Some(m),
            Err(_) if is_link => {
                let to = std::fs::read_link(&p)
                    .map(|t| t.display().to_string())
                    .unwrap_or_default();
                return Err(cli_err!(
                    "output {shown} is a symlink to {to}, which does not exist; refusing to write through a dangling symlink"
                ));
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(cli_err!("output {shown}: {e}")),
        };
        use std::os::unix::fs::FileTypeExt as _;
        let sink = match &meta {
            Some(m) if m.is_dir() => {
                return Err(cli_err!("output {shown} is a directory"));
            }
            Some(m) if m.file_type().is_char_device() || m.file_type().is_fifo() => {
                Sink::Direct(p.clone())
            }
            Some(m) if !m.is_file() => {
                return Err(cli_err!(
                    "output {shown} is a {}, not a regular file, character device or FIFO",
                    if m.file_type().is_block_device() {
                        "block device"
                    } else {
                        "socket"
                    }
                ));
            }
            _ => {
                // A regular file (or none yet): the file behind any symlinks is replaced.
                let target = if is_link {
                    std::fs::canonicalize(&p)
                        .map_err(|e| cli_err!("output {shown}: cannot follow the symlink: {e}"))?
                } else {
                    p.clone()
                };
                let dir = parent_dir(&target);
                if !dir.is_dir() {
                    return Err(cli_err!(
                        "output {shown}: directory {} does not exist",
                        dir.display()
                    ));
                }
                Sink::File {
                    shown: p.clone(),
                    target,
                }
            }
        };
        Ok(Self { sink })
    }

    /// Writes `bytes` in full: to stdout, straight to a device or FIFO, or to a temporary
    /// file beside the target that is then renamed over it, so that no half-written file is
    /// ever left.
    pub fn write(&self, bytes: &[u8]) -> Result<(), CliError> {
        write_together(&[(self, bytes)])
    }
}

/// The directory a file lives in (`.` for a bare name).
fn parent_dir(path: &Path) -> &Path {
    path.parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Writes several outputs as one. Every regular-file output is first written in full to
/// its temporary file; only when all are written are they renamed into place, in the order
/// given, and then the devices, FIFOs and stdout are written, in the order given. Callers list
/// the commit point (the plan record) last: it lands only after everything before it landed.
/// A failure before the renames leaves none of the files; a failed rename leaves the outputs
/// listed before it new, it and those after it old, and no temporary file.
pub fn write_together(items: &[(&Output, &[u8])]) -> Result<(), CliError> {
    let mut staged: Vec<(Staged, &Path)> = Vec::new();
    for (out, bytes) in items {
        if let Sink::File { shown, target } = &out.sink {
            // On an error `staged` is dropped, which removes every temporary file.
            staged.push((stage(shown, target, bytes)?, shown.as_path()));
        }
    }
    for (tmp, shown) in staged {
        tmp.commit(shown)?;
    }
    for (out, bytes) in items {
        match &out.sink {
            Sink::Stdout => write_stdout(bytes)?,
            Sink::Direct(p) => write_direct(p, bytes)?,
            Sink::File { .. } => {}
        }
    }
    Ok(())
}

/// Set when the process started with its standard output closed.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Records whether standard output was closed when the process started (`kinoplan ... >&-`).
/// Rust's runtime reopens a closed descriptor 1 on `/dev/null` (read-write) before `main`, so
/// writes would silently vanish; that descriptor is told from a `>/dev/null` redirection
/// (write-only) by its access mode. Linux (`/proc/self/fd`); elsewhere nothing is detected.
pub fn note_closed_stdout() {
    let is_null = std::fs::read_link("/proc/self/fd/1").is_ok_and(|t| t == Path::new("/dev/null"));
    let read_write = std::fs::read_to_string("/proc/self/fdinfo/1").is_ok_and(|info| {
        info.lines()
            .find_map(|l| l.strip_prefix("flags:"))
            .and_then(|f| u32::from_str_radix(f.trim(), 8).ok())
            .is_some_and(|flags| flags & 0o3 == 0o2)
    });
    STDOUT_CLOSED.store(is_null && read_write, Ordering::Relaxed);
}

/// Writes `bytes` in full to stdout; a closed stdout or a failed write is an error.
pub fn write_stdout(bytes: &[u8]) -> Result<(), CliError> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Err(cli_err!(
            "stdout is closed (the command was started with `>&-`); nothing was written"
        ));
    }
    let mut out = std::io::stdout().lock();
    out.write_all(bytes)
        .and_then(|_| out.flush())
        .map_err(stdout_error)
}

/// Writes `bytes` straight to a character device or FIFO (a FIFO blocks until it has a
/// reader, as a shell redirection does).
fn write_direct(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    std::fs::OpenOptions::new()
        .write(true)
        .open(path)
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.flush()))
        .map_err(|e| write_error(path, &e))
}

/// The error of a failed write to the file `path`, as one line.
fn write_error(path: &Path, e: &std::io::Error) -> CliError {
    if e.raw_os_error() == Some(libc::EFBIG) {
        cli_err!(
            "cannot write {}: {e}: the file size limit (`ulimit -f`) is smaller than the output",
            path.display()
        )
    } else {
        cli_err!("cannot write {}: {e}", path.display())
    }
}

/// The error of a failed write to stdout (a closed pipe is said so, in one line).
fn stdout_error(e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        cli_err!("stdout was closed before all output was written (broken pipe)")
    } else {
        cli_err!("cannot write to stdout: {e}")
    }
}

/// The temporary files that exist now; a SIGINT or SIGTERM removes them before the process
/// ends ([`install_signal_cleanup`]). Creating, renaming and removing one holds the lock.
static TEMP_FILES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn temp_files() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    TEMP_FILES
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Installs the process-wide signal behaviour of the outputs: SIGXFSZ (a write beyond
/// `ulimit -f`) no longer ends the process, so the write fails with EFBIG and is reported;
/// SIGINT, SIGTERM and SIGHUP remove the temporary files that exist at that moment and then end
/// the process as that signal would have (a thread of `signal-hook` waits for them).
pub fn install_signal_cleanup() -> Result<(), CliError> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM, SIGXFSZ};
    signal_hook::flag::register(SIGXFSZ, Arc::new(AtomicBool::new(false)))
        .map_err(|e| cli_err!("cannot install the SIGXFSZ handler: {e}"))?;
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
        .map_err(|e| cli_err!("cannot install the signal handlers: {e}"))?;
    std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            if let Some(sig) = signals.forever().next() {
                let temps = temp_files();
                for t in temps.iter() {
                    let _ = std::fs::remove_file(t);
                }
                // Ends the process by the signal (the lock stays held: no new temporary file).
                let _ = signal_hook::low_level::emulate_default_handler(sig);
                std::process::exit(128 + sig);
            }
        })
        .map_err(|e| cli_err!("cannot start the signal thread: {e}"))?;
    Ok(())
}

/// A temporary file written in full and synced, not yet renamed into place. Dropping it
/// removes it.
struct Staged {
    path: PathBuf,
    target: PathBuf,
}

impl Drop for Staged {
    fn drop(&mut self) {
        let mut temps = temp_files();
        let _ = std::fs::remove_file(&self.path);
        temps.retain(|t| t != &self.path);
    }
}

impl Staged {
    /// Renames the temporary file over its target (`shown` names it in messages).
    fn commit(self, shown: &Path) -> Result<(), CliError> {
        test_hook_pause();
        let mut temps = temp_files();
        let result = match test_hook_rename_error(&self.target) {
            Some(e) => Err(e),
            None => std::fs::rename(&self.path, &self.target),
        };
        match result {
            Ok(()) => {
                temps.retain(|t| t != &self.path);
                drop(temps);
                std::mem::forget(self);
                Ok(())
            }
            Err(e) => {
                drop(temps);
                Err(write_error(shown, &e))
            }
        }
    }
}

/// Test only (tests/it/cli_faults.rs): `KINOPLAN_TEST_PAUSE_BEFORE_RENAME=MS` sleeps that many
/// milliseconds after a temporary file is written and before it is renamed, so that a test can
/// send a signal at that point.
fn test_hook_pause() {
    if let Some(ms) = std::env::var("KINOPLAN_TEST_PAUSE_BEFORE_RENAME")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
    {
        std::thread::sleep(std::time::Duration::from_millis(ms));
    }
}

/// Test only (tests/it/cli_faults.rs): `KINOPLAN_TEST_FAIL_RENAME=NAME` makes the rename onto a
/// file named `NAME` fail with EIO.
fn test_hook_rename_error(target: &Path) -> Option<std::io::Error> {
    let name = std::env::var_os("KINOPLAN_TEST_FAIL_RENAME")?;
    (target.file_name() == Some(name.as_os_str()))
        .then(|| std::io::Error::from_raw_os_error(libc::EIO))
}

/// Writes `bytes` in full to a new exclusive temporary file (a random name, `O_EXCL`, so a
/// planted file or symlink is never written through; its name does not grow with the
/// target's, so any legal name works) in the directory of `target` (synced), and returns it.
/// On failure nothing is left.
fn stage(shown: &Path, target: &Path, bytes: &[u8]) -> Result<Staged, CliError> {
    use std::os::unix::fs::PermissionsExt as _;
    let dir = parent_dir(target);
    let staged = {
        let mut temps = temp_files();
        let file = tempfile::Builder::new()
            .prefix(".kinoplan-")
            .suffix(".tmp")
            // The mode a new file gets (less the umask), as `File::create` gives.
            .permissions(std::fs::Permissions::from_mode(0o666))
            .tempfile_in(dir)
            .map_err(|e| write_error(shown, &e))?;
        let (file, path) = file.keep().map_err(|e| write_error(shown, &e.error))?;
        temps.push(path.clone());
        (
            file,
            Staged {
                path,
                target: target.to_path_buf(),
            },
        )
    };
    let (mut file, staged) = staged;
    file.write_all(bytes)
        .and_then(|_| file.sync_all())
        .map_err(|e| write_error(shown, &e))?;
    Ok(staged)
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
