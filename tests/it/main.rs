//! The integration tests: one binary (`cargo test --test it`), one module per suite, named
//! `<area>_<what>` (`cli_*` run the real `kinoplan` binary), and their helpers in `common`.
//! One binary links once, so a cold `cargo test` is quick. Run one suite with a filter, for
//! example `cargo test --test it cli_plan::` or `cargo test --test it fuzz_`. The shared-data
//! suite (feature `shared-data`) is its own binaries: `tests/shared/` and
//! `tests/soundness_shared.rs`.

mod common;

#[cfg(feature = "capi")]
mod capi_header;
mod check_input;
mod check_perturb;
mod check_props;
mod check_table;
mod cli_bad_inputs;
mod cli_bench;
mod cli_check;
mod cli_faults;
mod cli_plan;
mod cli_plan_files;
mod cli_profile;
mod cli_render;
mod cli_robot_files;
mod cli_rollout;
mod cli_steer;
mod collision;
mod curves_dubins_paths;
mod curves_edge;
mod curves_props;
mod curves_words;
mod evidence;
mod fuzz_checker;
mod fuzz_parsers;
mod kinematics;
mod map;
mod map_own;
mod map_update;
mod numerics;
mod path;
mod planner;
mod planner_heuristic;
mod profile;
mod profile_toppra;
mod ros_import;
mod scenarios;
mod schema;
mod soundness;
