//! The integration tests of `model-description` as one test binary (one link instead of one per file;
//! issue 25, after ripgrep's `tests/tests.rs`). Each former `tests/<name>.rs` is the module
//! `<name>`, so `cargo test --release -p model-description --test integration <name>::` runs what
//! `--test <name>` ran before.
//!
//! The FMPy checks are ignored by default:
//! `cargo test --release -p model-description --test integration fmpy_interop:: -- --ignored`.

mod causality_table;
mod common;
mod derive;
mod fmi3_exported;
mod fmi3_parse;
mod fmi3_rules;
mod fmpy_interop;
mod fuzz_model_description;
mod malformed;
mod parse_files;
mod roundtrip;
mod rules;
