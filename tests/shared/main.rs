//! The suite that reads ../shared (real public maps and their provenance), one binary
//! (`cargo test --features shared-data --test shared`). Built only with `--features
//! shared-data`, which `.ci/run` turns on; missing data is a failure, not a skip. The soundness
//! campaign on the same maps is `tests/soundness_shared.rs` (run in release).
#![cfg(feature = "shared-data")]

#[path = "../it/common/cli.rs"]
mod cli;

mod cli_render_bench;
mod maps;
mod provenance;
