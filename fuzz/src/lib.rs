//! Property checks shared by the cargo-fuzz targets (`fuzz_targets/`) and the seeded tests
//! that run the same properties in `cargo test` on stable (`tests/fuzz_*.rs`,
//! `cli/tests/fuzz_*.rs`, which include these files by path).

pub mod gl_calls;
pub mod input;
pub mod parsers;
pub mod pipeline;
