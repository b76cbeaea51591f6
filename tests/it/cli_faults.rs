//! Files, signals and hostile environments (issue 18), in one table.
//!
//! Each row runs the real binary (through `sh -c`, so that a row can set `ulimit -f` or close
//! stdout) in a fresh temporary directory holding good inputs and an old `out.json` and
//! `out.svg`, with the row's special files planted: FIFOs (made with `mkfifo`), symlinks, a
//! 254-byte name. Nothing touches the machine's real `/dev` (`/dev/zero` is only read). Each
//! row asserts: the exit code (or the signal), stderr one line naming the file and the cause
//! (when the row fails), every input byte-identical, no temporary file left, and each output
//! either its old bytes or a whole new record / picture.
//!
//! The test hooks `KINOPLAN_TEST_PAUSE_BEFORE_RENAME` and `KINOPLAN_TEST_FAIL_RENAME` are
//! test-only (src/bin/kinoplan/common.rs). `KINOPLAN_FAULTS_BIN` runs another binary (to show
//! that the rows fail on an older build).

use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use std::os::unix::fs::FileTypeExt as _;
use std::os::unix::process::ExitStatusExt as _;

const TIMEOUT: Duration = Duration::from_secs(30);

const AMR: &str = include_str!("../../maps/robots/turtlebot3-burger.toml");
const CAR: &str = include_str!("../../maps/robots/compact-car.toml");
const OLD_JSON: &[u8] = b"{\"old\": true}\n";
const OLD_SVG: &[u8] = b"<svg old/>\n";

fn bin() -> PathBuf {
    std::env::var_os("KINOPLAN_FAULTS_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_kinoplan")))
}

/// A 40 x 40 P5 image (0.25 m cells) with a one-cell wall around it.
fn room_pgm() -> Vec<u8> {
    let mut v = b"P5\n40 40\n255\n".to_vec();
    for r in 0..40 {
        for c in 0..40 {
            let wall = r == 0 || c == 0 || r == 39 || c == 39;
            v.push(if wall { 0 } else { 254 });
        }
    }
    v
}

fn yaml(image: &str) -> String {
    format!(
        "image: {image}\nresolution: 0.25\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.25\n"
    )
}

const SCEN: &str =
    "map = \"map.yaml\"\nrobot = \"robot.toml\"\nstart = [2.0, 2.0, 0.0]\ngoal = [4.0, 2.0, 0.0]\n";

/// The good inputs and old outputs every row starts from.
fn base(dir: &Path) {
    let files: Vec<(&str, Vec<u8>)> = vec![
        ("robot.toml", AMR.into()),
        ("map.pgm", room_pgm()),
        ("map.yaml", yaml("map.pgm").into()),
        ("s.toml", SCEN.into()),
        ("out.json", OLD_JSON.into()),
        ("out.svg", OLD_SVG.into()),
        ("victim.txt", b"victim\n".to_vec()),
        (
            "car.toml",
            CAR.replace(
                &CAR.lines()
                    .find(|l| l.starts_with("max_steer_rad"))
                    .expect("the car has max_steer_rad")
                    .to_string(),
                "max_steer_rad = 1.5707963",
            )
            .into(),
        ),
        (
            "car-s.toml",
            SCEN.replace("robot.toml", "car.toml").into_bytes(),
        ),
        ("fifo.yaml", yaml("image.fifo").into()),
        ("zero.yaml", yaml("/dev/zero").into()),
    ];
    for (name, bytes) in files {
        std::fs::write(dir.join(name), bytes).expect("write a base file");
    }
    for fifo in ["in.fifo", "image.fifo", "out.fifo"] {
        let ok = Command::new("mkfifo")
            .arg(dir.join(fifo))
            .status()
            .expect("mkfifo runs");
        assert!(ok.success(), "mkfifo {fifo}");
    }
}

/// What happens to an output.
#[derive(Clone, Copy, PartialEq, Debug)]
enum After {
    /// Its old bytes.
    Old,
    /// A whole new record (JSON with a status) or picture (an SVG document).
    New,
    /// Old or whole new (a failure between two renames may leave either).
    OldOrNew,
}

/// How a row must end.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Ends {
    Code(i32),
    Signal(i32),
}

struct Row {
    name: &'static str,
    /// The command line after `kinoplan`, for `sh -c` (`$K` is the binary).
    cmd: String,
    env: Vec<(&'static str, String)>,
    /// Extra set-up in the row's directory before the run.
    plant: fn(&Path),
    /// A signal sent once a temporary file exists.
    signal: Option<i32>,
    /// A thread reads this FIFO while the command runs; its bytes must be a whole record.
    read_fifo: Option<&'static str>,
    ends: Ends,
    /// Substrings of the one stderr line (failing rows); the first names the file.
    says: Vec<&'static str>,
    /// The outputs and what must become of them.
    outputs: Vec<(&'static str, After)>,
    /// stdout must be a whole record.
    stdout_record: bool,
}

fn nothing(_: &Path) {}

fn row(name: &'static str, cmd: &str, ends: Ends) -> Row {
    Row {
        name,
        cmd: cmd.to_string(),
        env: Vec::new(),
        plant: nothing,
        signal: None,
        read_fifo: None,
        ends,
        says: Vec::new(),
        outputs: vec![("out.json", After::Old), ("out.svg", After::Old)],
        stdout_record: false,
    }
}

fn is_record(bytes: &[u8]) -> bool {
    serde_json::from_slice::<serde_json::Value>(bytes)
        .ok()
        .is_some_and(|v| v.get("status").is_some())
}

fn is_picture(bytes: &[u8]) -> bool {
    (bytes.starts_with(b"<svg") || bytes.starts_with(b"<?xml")) && bytes.ends_with(b"</svg>\n")
}

/// Every file under `dir` (not following symlinks) with its bytes, or its link target.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).expect("read dir").flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let t = e.file_type().expect("file type");
        let bytes = if t.is_symlink() {
            let mut b = b"-> ".to_vec();
            b.extend(
                std::fs::read_link(e.path())
                    .expect("link")
                    .to_string_lossy()
                    .as_bytes(),
            );
            b
        } else if t.is_fifo() {
            b"(fifo)".to_vec()
        } else {
            std::fs::read(e.path()).expect("read")
        };
        out.push((name, bytes));
    }
    out.sort();
    out
}

fn temp_files(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .expect("read dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

/// Reads a FIFO without blocking on its open (so that a writer that never comes cannot hang
/// the test): until end of file after some bytes, or until the command has ended.
fn read_fifo(path: &Path, done: &AtomicBool) -> Vec<u8> {
    use std::os::unix::fs::OpenOptionsExt as _;
    let mut f = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
        .expect("open the FIFO");
    let (mut got, mut buf) = (Vec::new(), [0u8; 65536]);
    let t0 = Instant::now();
    loop {
        match f.read(&mut buf) {
            Ok(0) if !got.is_empty() || done.load(Ordering::Relaxed) || t0.elapsed() > TIMEOUT => {
                return got;
            }
            Ok(0) => std::thread::sleep(Duration::from_millis(5)),
            Ok(n) => got.extend_from_slice(&buf[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                std::thread::sleep(Duration::from_millis(5))
            }
            Err(e) => panic!("reading the FIFO: {e}"),
        }
    }
}

fn wait(child: &mut std::process::Child, name: &str) -> ExitStatus {
    let t0 = Instant::now();
    loop {
        if let Some(s) = child.try_wait().expect("wait") {
            return s;
        }
        if t0.elapsed() > TIMEOUT {
            let _ = child.kill();
            panic!("{name}: still running after {TIMEOUT:?} (a hang)");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn run(r: &Row) {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    base(d);
    (r.plant)(d);
    let outputs: Vec<&str> = r.outputs.iter().map(|(n, _)| *n).collect();
    // Planted `.tmp` links are not inputs (the row's command removes them).
    let before: Vec<(String, Vec<u8>)> = snapshot(d)
        .into_iter()
        .filter(|(n, _)| !outputs.contains(&n.as_str()) && !n.ends_with(".tmp"))
        .collect();
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg(&r.cmd)
        .env("K", bin())
        .current_dir(d)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    for (k, v) in &r.env {
        cmd.env(k, v);
    }
    let done = Arc::new(AtomicBool::new(false));
    let reader = r.read_fifo.map(|f| {
        let (p, done) = (d.join(f), done.clone());
        std::thread::spawn(move || read_fifo(&p, &done))
    });
    let mut child = cmd.spawn().expect("sh runs");
    let mut out_pipe = child.stdout.take().expect("stdout");
    let mut err_pipe = child.stderr.take().expect("stderr");
    let out_thread = std::thread::spawn(move || {
        let mut b = Vec::new();
        let _ = out_pipe.read_to_end(&mut b);
        b
    });
    let err_thread = std::thread::spawn(move || {
        let mut b = Vec::new();
        let _ = err_pipe.read_to_end(&mut b);
        b
    });
    if let Some(sig) = r.signal {
        let t0 = Instant::now();
        while temp_files(d).is_empty() {
            assert!(
                t0.elapsed() < TIMEOUT && child.try_wait().expect("wait").is_none(),
                "{}: no temporary file appeared",
                r.name
            );
            std::thread::sleep(Duration::from_millis(5));
        }
        let ok = Command::new("kill")
            .arg(format!("-{sig}"))
            .arg(child.id().to_string())
            .status()
            .expect("kill runs");
        assert!(ok.success(), "{}: kill", r.name);
    }
    let status = wait(&mut child, r.name);
    done.store(true, Ordering::Relaxed);
    let stdout = out_thread.join().expect("stdout thread");
    let stderr = String::from_utf8_lossy(&err_thread.join().expect("stderr thread")).into_owned();
    let name = r.name;
    match r.ends {
        Ends::Code(c) => assert_eq!(
            status.code(),
            Some(c),
            "{name}: exit status {status:?}, stderr: {stderr}"
        ),
        Ends::Signal(s) => assert_eq!(
            status.signal(),
            Some(s),
            "{name}: exit status {status:?}, stderr: {stderr}"
        ),
    }
    if r.ends != Ends::Code(0) && !r.says.is_empty() {
        assert_eq!(stderr.lines().count(), 1, "{name}: one line: {stderr:?}");
        for s in &r.says {
            assert!(stderr.contains(s), "{name}: {stderr:?} should say {s:?}");
        }
    }
    if r.stdout_record {
        assert!(is_record(&stdout), "{name}: stdout is not a whole record");
    }
    if let Some(t) = reader {
        let bytes = t.join().expect("FIFO reader");
        assert!(is_record(&bytes), "{name}: the FIFO got no whole record");
    }
    assert_eq!(
        temp_files(d),
        Vec::<String>::new(),
        "{name}: temporary files left"
    );
    let after: Vec<(String, Vec<u8>)> = snapshot(d)
        .into_iter()
        .filter(|(n, _)| !outputs.contains(&n.as_str()))
        .collect();
    for (n, b) in &before {
        let now = after.iter().find(|(m, _)| m == n).map(|(_, b)| b);
        assert_eq!(now, Some(b), "{name}: input {n} changed or vanished");
    }
    for (n, want) in &r.outputs {
        let p = d.join(n);
        let bytes = std::fs::read(&p).unwrap_or_default();
        let old = if n.ends_with(".svg") {
            OLD_SVG
        } else {
            OLD_JSON
        };
        let new = if n.ends_with(".svg") {
            is_picture(&bytes)
        } else {
            is_record(&bytes)
        };
        let is_old = bytes == old;
        let ok = match want {
            After::Old => is_old,
            After::New => new,
            After::OldOrNew => is_old || new,
        };
        assert!(
            ok,
            "{name}: output {n} should be {want:?}: {:?}",
            String::from_utf8_lossy(&bytes[..bytes.len().min(80)])
        );
        assert!(
            std::fs::symlink_metadata(&p).is_ok_and(|m| m.is_file()),
            "{name}: output {n} is no longer a regular file"
        );
    }
}

/// Symlinks to `victim.txt` at the temporary names the old writer used (`.NAME.PID.tmp`), for
/// the next PIDs; the row's command removes them afterwards.
fn plant_temp_links(d: &Path) {
    let last: u32 = std::fs::read_to_string("/proc/sys/kernel/ns_last_pid")
        .ok()
        .and_then(|t| t.trim().parse().ok())
        .unwrap_or(1);
    for pid in last + 1..last + 200 {
        std::os::unix::fs::symlink("victim.txt", d.join(format!(".out.json.{pid}.tmp")))
            .expect("symlink");
    }
}

fn plant_symlink_out(d: &Path) {
    std::fs::write(d.join("real.json"), OLD_JSON).expect("write");
    std::os::unix::fs::symlink("real.json", d.join("link.json")).expect("symlink");
}

fn plant_dangling(d: &Path) {
    std::os::unix::fs::symlink("missing/nothing.json", d.join("dangling.json")).expect("symlink");
}

fn long_name() -> String {
    format!("{}.json", "n".repeat(249))
}

fn rows() -> Vec<Row> {
    use After::*;
    use Ends::*;
    let plan = "exec $K plan s.toml";
    vec![
        Row {
            stdout_record: true,
            ..row("out_dash_is_stdout", &format!("{plan} --out -"), Code(0))
        },
        Row {
            read_fifo: Some("out.fifo"),
            ..row(
                "out_fifo_is_written_directly",
                &format!("{plan} --out out.fifo"),
                Code(0),
            )
        },
        Row {
            plant: plant_symlink_out,
            outputs: vec![("real.json", New), ("out.json", Old)],
            ..row(
                "out_symlink_replaces_its_target",
                &format!("{plan} --out link.json"),
                Code(0),
            )
        },
        Row {
            plant: plant_dangling,
            says: vec!["dangling.json", "dangling symlink"],
            ..row(
                "out_dangling_symlink_is_refused",
                &format!("{plan} --out dangling.json"),
                Code(2),
            )
        },
        Row {
            plant: plant_temp_links,
            outputs: vec![("out.json", New), ("out.svg", Old)],
            ..row(
                "planted_temp_symlinks_are_not_written_through",
                // Not `exec`: the shell removes the planted links after the run.
                "$K plan s.toml --out out.json; c=$?; rm -f .out.json.*.tmp; exit $c",
                Code(0),
            )
        },
        Row {
            outputs: vec![("out.json", Old), ("out.svg", Old)],
            ..row(
                "a_254_byte_output_name_works",
                &format!(
                    "{plan} --out {n} && test -f {n} && head -c 1 {n} | grep -q '{{' && rm {n}",
                    n = long_name()
                ),
                Code(0),
            )
        },
        Row {
            says: vec!["out.json", "File too large"],
            ..row(
                "ulimit_f_plan_reports_efbig",
                &format!("ulimit -f 1; {plan} --out out.json"),
                Code(2),
            )
        },
        Row {
            says: vec!["out.json", "File too large"],
            ..row(
                "ulimit_f_bench_reports_efbig",
                "ulimit -f 0; exec $K bench s.toml --json out.json --max-expansions 20000",
                Code(2),
            )
        },
        Row {
            env: vec![("KINOPLAN_TEST_PAUSE_BEFORE_RENAME", "5000".into())],
            signal: Some(15),
            ..row(
                "sigterm_before_the_rename_leaves_no_temp_file",
                &format!("{plan} --out out.json --svg out.svg"),
                Signal(15),
            )
        },
        Row {
            env: vec![("KINOPLAN_TEST_PAUSE_BEFORE_RENAME", "5000".into())],
            signal: Some(2),
            ..row(
                "sigint_before_the_rename_leaves_no_temp_file",
                &format!("{plan} --out out.json"),
                Signal(2),
            )
        },
        Row {
            says: vec!["stdout", "closed"],
            ..row("closed_stdout_is_an_error", &format!("{plan} >&-"), Code(2))
        },
        Row {
            env: vec![("KINOPLAN_TEST_FAIL_RENAME", "out.json".into())],
            says: vec!["out.json", "Input/output error"],
            // The picture lands first; the record (the commit point) stays old.
            outputs: vec![("out.json", Old), ("out.svg", OldOrNew)],
            ..row(
                "eio_on_the_record_rename_keeps_the_old_record",
                &format!("{plan} --out out.json --svg out.svg"),
                Code(2),
            )
        },
        Row {
            env: vec![("KINOPLAN_TEST_FAIL_RENAME", "out.svg".into())],
            says: vec!["out.svg", "Input/output error"],
            ..row(
                "eio_on_the_picture_rename_keeps_both_old",
                &format!("{plan} --out out.json --svg out.svg"),
                Code(2),
            )
        },
        Row {
            says: vec!["in.fifo", "FIFO"],
            ..row(
                "fifo_scenario_is_refused_not_waited_for",
                "exec $K plan in.fifo --out out.json",
                Code(2),
            )
        },
        Row {
            says: vec!["image.fifo", "FIFO"],
            ..row(
                "fifo_map_image_is_refused_not_waited_for",
                "exec $K plan --map fifo.yaml --robot robot.toml --start 2,2,0 --goal 4,2,0 --out out.json",
                Code(2),
            )
        },
        Row {
            says: vec!["/dev/zero", "character device"],
            ..row(
                "dev_zero_map_image_is_refused",
                "exec $K plan --map zero.yaml --robot robot.toml --start 2,2,0 --goal 4,2,0 --out out.json",
                Code(2),
            )
        },
        Row {
            says: vec!["/dev/zero", "character device"],
            ..row(
                "dev_zero_robot_is_refused",
                "exec $K plan --map map.yaml --robot /dev/zero --start 2,2,0 --goal 4,2,0 --out out.json",
                Code(2),
            )
        },
        Row {
            says: vec!["car.toml", "max_steer_rad", "R_min"],
            ..row(
                "car_radius_below_the_numerics_is_refused",
                "exec $K plan car-s.toml --out out.json",
                Code(2),
            )
        },
    ]
}

#[test]
fn every_fault_row_holds() {
    let rows = rows();
    let mut failures = Vec::new();
    for r in &rows {
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(r)));
        if let Err(e) = result {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failures.push(format!("{}: {msg}", r.name));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} rows failed:\n{}",
        failures.len(),
        rows.len(),
        failures.join("\n")
    );
}
