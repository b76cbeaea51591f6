//! Helpers of the integration tests, one submodule per kind of suite.

pub mod campaign;
pub mod check;
pub mod cli;
pub mod fuzz;
pub mod path_pieces;
pub mod profile;
