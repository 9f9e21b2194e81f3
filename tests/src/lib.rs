//! Helpers shared by the cross-crate tests: where the workspace, the release libraries and the
//! packaged FMUs are.

use std::path::{Path, PathBuf};

/// The workspace root (the parent of `tests/`), which holds the cargo target folder unless
/// `CARGO_TARGET_DIR` moves it.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// The cargo target folder.
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace().join("target"))
}

/// A release `cdylib` of the workspace, e.g. `release_library("dahlquist")`; panics with the
/// command that builds it when it is missing.
pub fn release_library(lib_name: &str) -> PathBuf {
    let p = target_dir()
        .join("release")
        .join(format!("lib{lib_name}.so"));
    assert!(
        p.exists(),
        "{} is missing: run `cargo xtask package --fixtures` first",
        p.display()
    );
    p
}

/// A packaged unit in `target/fmu`; panics with the command that makes it when it is missing.
pub fn fmu(identifier: &str) -> PathBuf {
    let p = target_dir().join("fmu").join(format!("{identifier}.fmu"));
    assert!(
        p.exists(),
        "{} is missing: run `cargo xtask package --fixtures` first",
        p.display()
    );
    p
}
