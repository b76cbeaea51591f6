//! Helpers for the CLI tests: run the real binary, write temporary inputs.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `kinoplan` with `args` in `cwd` (the repository root when `None`).
pub fn kinoplan(args: &[&str], cwd: Option<&Path>) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kinoplan"))
        .args(args)
        .current_dir(cwd.map(Path::to_path_buf).unwrap_or_else(root))
        .output()
        .expect("the kinoplan binary runs")
}

/// The exit code, with a panic (101) or a signal reported clearly.
pub fn code(out: &Output) -> i32 {
    let c = out.status.code().expect("terminated by a signal");
    assert_ne!(
        c,
        101,
        "kinoplan panicked: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    c
}

/// stderr as text.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// stdout as text.
pub fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The shared data folder (`KINOPLAN_SHARED_DIR`, default `../shared` beside the repository).
/// Panics when it is missing: the shared-data suite fails rather than skips.
pub fn shared_dir() -> PathBuf {
    let dir = std::env::var_os("KINOPLAN_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("../shared"));
    assert!(
        dir.join("maps").is_dir(),
        "the shared-data suite needs the shared data folder, but {} has no maps/ \
         (set KINOPLAN_SHARED_DIR or put shared/ beside the repository)",
        dir.display()
    );
    dir
}
