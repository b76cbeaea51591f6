//! The harness of the fuzz suites (`fuzz_parsers.rs`, `fuzz_checker.rs`): the case count, a
//! runner that reports the failing input, the robustness property, and structure-aware
//! mutations of valid seed files.
#![allow(dead_code)]

use std::fmt::{Debug, Display};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};

/// Cases per target when `KINOPLAN_FUZZ_CASES` is not set: keeps both fuzz suites under about a
/// minute in the dev profile on two cores.
pub const DEFAULT_CASES: u32 = 5000;

/// A single call slower than this is reported as a hang (generous: the machine is shared; the
/// inputs are a few hundred bytes and every reader is linear in them).
pub const HANG_LIMIT: Duration = Duration::from_secs(20);

thread_local! {
    /// Calls that returned Ok on this thread (each target runs on its own test thread).
    static ACCEPTED: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// The case count: `KINOPLAN_FUZZ_CASES`, or [`DEFAULT_CASES`].
pub fn cases() -> u32 {
    match std::env::var("KINOPLAN_FUZZ_CASES") {
        Ok(v) => v
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("KINOPLAN_FUZZ_CASES = {v:?} is not a case count")),
        Err(_) => DEFAULT_CASES,
    }
}

/// The seed of every target's generator: `KINOPLAN_FUZZ_SEED` (any u64), or a fixed default so
/// that CI runs the same inputs every time (a campaign varies it; a failure names it).
pub fn seed() -> u64 {
    match std::env::var("KINOPLAN_FUZZ_SEED") {
        Ok(v) => v
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("KINOPLAN_FUZZ_SEED = {v:?} is not a u64")),
        Err(_) => 20_261_213,
    }
}

/// A generator seeded from [`seed`] and the target's name (each target draws its own inputs).
fn rng(name: &str) -> TestRng {
    // FNV-1a of the name, mixed with the seed.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325 ^ seed();
    for b in name.bytes() {
        h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
    }
    let mut bytes = [0u8; 32];
    for (k, chunk) in bytes.chunks_mut(8).enumerate() {
        let v = h.wrapping_add(0x9e37_79b9_7f4a_7c15_u64.wrapping_mul(k as u64 + 1));
        chunk.copy_from_slice(&v.to_le_bytes());
    }
    TestRng::from_seed(RngAlgorithm::ChaCha, &bytes)
}

/// The proptest configuration of every fuzz target (no persistence files: every crash found
/// becomes a named regression test instead).
pub fn config() -> Config {
    Config {
        failure_persistence: None,
        max_shrink_iters: 4096,
        ..Config::with_cases(cases())
    }
}

/// Runs `property` on `cases()` inputs drawn from `strategy`; panics with the target's name and
/// the (shrunk) failing input.
pub fn fuzz<S: Strategy>(
    name: &str,
    strategy: S,
    property: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S::Value: Debug,
{
    let mut runner = TestRunner::new_with_rng(config(), rng(name));
    let calls = std::cell::Cell::new(0u64);
    let t0 = Instant::now();
    let result = runner.run(&strategy, |v| {
        calls.set(calls.get() + 1);
        property(v)
    });
    if let Err(e) = result {
        panic!(
            "fuzz target {name} failed (KINOPLAN_FUZZ_SEED={}, KINOPLAN_FUZZ_CASES={}): {e}",
            seed(),
            cases()
        );
    }
    eprintln!(
        "fuzz target {name}: {} inputs clean in {:.2} s ({} calls returned Ok)",
        calls.get(),
        t0.elapsed().as_secs_f64(),
        ACCEPTED.with(|a| a.replace(0))
    );
}

/// The robustness property of one call: `call` must return (never panic, never take longer than
/// [`HANG_LIMIT`]), and an error must be a non-empty single line. `input` is shown on failure.
pub fn robust<T, E: Display>(
    what: &str,
    input: &dyn Debug,
    call: impl FnOnce() -> Result<T, E>,
) -> Result<Option<T>, TestCaseError> {
    let t0 = Instant::now();
    let out = catch_unwind(AssertUnwindSafe(call));
    let elapsed = t0.elapsed();
    let out = match out {
        Ok(r) => r,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            return Err(TestCaseError::fail(format!(
                "{what} panicked ({msg}) on input {input:?}"
            )));
        }
    };
    if elapsed > HANG_LIMIT {
        return Err(TestCaseError::fail(format!(
            "{what} took {elapsed:?} on input {input:?}"
        )));
    }
    match out {
        Ok(v) => {
            ACCEPTED.with(|a| a.set(a.get() + 1));
            Ok(Some(v))
        }
        Err(e) => {
            let msg = e.to_string();
            if msg.trim().is_empty() || msg.contains('\n') || msg.contains('\r') {
                return Err(TestCaseError::fail(format!(
                    "{what}: error message {msg:?} is not one non-empty line, on input {input:?}"
                )));
            }
            Ok(None)
        }
    }
}

/// Replacement values for number tokens: non-finite, signed zero, extremes, huge integers.
pub const SPECIAL_NUMBERS: &[&str] = &[
    "NaN",
    "nan",
    "inf",
    "-inf",
    "+inf",
    "-0",
    "-0.0",
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e309",
    "5e-324",
    "1e-300",
    "99999999999999999999999",
    "18446744073709551616",
    "4294967297",
    "2147483648",
    "65536",
    "65537",
    "7072",
    "100000",
    "0.5",
];

/// One structure-aware edit of a seed file. Indices are taken modulo the sizes they index.
#[derive(Debug, Clone)]
pub enum Mutation {
    /// XOR one byte with a mask.
    Flip(usize, u8),
    /// Cut the file after this many bytes.
    Truncate(usize),
    /// Duplicate a line.
    DupLine(usize),
    /// Delete a line.
    DelLine(usize),
    /// Replace the k-th number token with a special value.
    Number(usize, usize),
    /// Insert the j-th format-specific snippet (an unknown key, a section, ...) at line k.
    Insert(usize, usize),
    /// Insert raw bytes at a position.
    Splice(usize, Vec<u8>),
}

/// A strategy for one mutation.
pub fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        2 => (any::<usize>(), 1..=255u8).prop_map(|(i, m)| Mutation::Flip(i, m)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
        1 => any::<usize>().prop_map(Mutation::DupLine),
        1 => any::<usize>().prop_map(Mutation::DelLine),
        4 => (any::<usize>(), any::<usize>()).prop_map(|(k, j)| Mutation::Number(k, j)),
        2 => (any::<usize>(), any::<usize>()).prop_map(|(k, j)| Mutation::Insert(k, j)),
        1 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(i, b)| Mutation::Splice(i, b)),
    ]
}

/// Byte spans of number tokens: a digit run (with `.`, exponent, leading sign) not glued to a
/// preceding letter, digit or underscore.
pub fn number_spans(b: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let glued = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        let starts = b[i].is_ascii_digit()
            || (matches!(b[i], b'-' | b'+' | b'.') && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        if glued || !starts {
            i += 1;
            continue;
        }
        let s = i;
        i += 1;
        while i < b.len() {
            let c = b[i];
            let exponent_sign = matches!(c, b'+' | b'-') && matches!(b[i - 1], b'e' | b'E');
            if c.is_ascii_digit() || matches!(c, b'.' | b'e' | b'E') || exponent_sign {
                i += 1;
            } else {
                break;
            }
        }
        spans.push((s, i));
    }
    spans
}

fn line_starts(b: &[u8]) -> Vec<usize> {
    let mut v = vec![0];
    v.extend(
        b.iter()
            .enumerate()
            .filter(|(_, c)| **c == b'\n')
            .map(|(i, _)| i + 1)
            .filter(|&i| i < b.len()),
    );
    v
}

/// Applies `m` to `b`; `inserts` are the format's snippets for [`Mutation::Insert`].
pub fn apply(b: &mut Vec<u8>, m: &Mutation, inserts: &[&str]) {
    match m {
        Mutation::Flip(i, mask) => {
            if !b.is_empty() {
                let n = b.len();
                b[i % n] ^= mask;
            }
        }
        Mutation::Truncate(i) => {
            let n = b.len() + 1;
            b.truncate(i % n);
        }
        Mutation::DupLine(k) | Mutation::DelLine(k) => {
            let starts = line_starts(b);
            let s = starts[k % starts.len()];
            let e = b[s..]
                .iter()
                .position(|&c| c == b'\n')
                .map_or(b.len(), |p| s + p + 1);
            if matches!(m, Mutation::DupLine(_)) {
                let line: Vec<u8> = b[s..e].to_vec();
                let mut line = line;
                if !line.ends_with(b"\n") {
                    line.insert(0, b'\n');
                }
                b.splice(e..e, line);
            } else {
                b.drain(s..e);
            }
        }
        Mutation::Number(k, j) => {
            let spans = number_spans(b);
            if !spans.is_empty() {
                let (s, e) = spans[k % spans.len()];
                let v = SPECIAL_NUMBERS[j % SPECIAL_NUMBERS.len()];
                b.splice(s..e, v.bytes());
            }
        }
        Mutation::Insert(k, j) => {
            if !inserts.is_empty() {
                let starts = line_starts(b);
                let s = starts[k % starts.len()];
                let snippet = inserts[j % inserts.len()];
                b.splice(s..s, snippet.bytes());
            }
        }
        Mutation::Splice(i, bytes) => {
            let n = b.len() + 1;
            let i = i % n;
            b.splice(i..i, bytes.iter().copied());
        }
    }
}

/// Inputs for a reader: arbitrary bytes, or 1..3 mutations of one of `seeds`.
pub fn inputs(
    seeds: Vec<Vec<u8>>,
    inserts: &'static [&'static str],
) -> impl Strategy<Value = Vec<u8>> {
    let mutated = (
        prop::sample::select(seeds),
        prop::collection::vec(mutation(), 1..4),
    )
        .prop_map(move |(mut seed, muts)| {
            for m in &muts {
                apply(&mut seed, m, inserts);
            }
            seed
        });
    prop_oneof![
        1 => prop::collection::vec(any::<u8>(), 0..256),
        1 => "[ -~\n]{0,160}".prop_map(String::into_bytes),
        6 => mutated,
    ]
}

/// [`inputs`] as text (invalid UTF-8 replaced), for readers that take `&str`.
pub fn text_inputs(
    seeds: &[&str],
    inserts: &'static [&'static str],
) -> impl Strategy<Value = String> {
    let seeds = seeds.iter().map(|s| s.as_bytes().to_vec()).collect();
    inputs(seeds, inserts).prop_map(|b| String::from_utf8_lossy(&b).into_owned())
}
