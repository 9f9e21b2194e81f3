//! The workspace's unit crates: every package with a `cdylib` target, from `cargo metadata`.
//! Those below `tests/` are test fixtures; the others are the products.

use crate::{cargo, PackageError};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Whether a unit is one of the study's or a test fixture.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnitKind {
    /// A unit of the study (aerodynamic, structural).
    Product,
    /// A fixture of the test suite (below `tests/`).
    Fixture,
}

/// A workspace crate that builds a unit `cdylib`.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitCrate {
    /// Cargo package name, e.g. `fmu-aero`.
    pub package: String,
    /// The package folder (its `resources/` subfolder, if any, goes into the FMU).
    pub dir: PathBuf,
    /// Library target name, e.g. `fmu_aero` (the built file is `lib<name>.so`).
    pub lib_name: String,
    /// Product or fixture.
    pub kind: UnitKind,
}

/// The workspace's unit crates: every package with a `cdylib` target, from `cargo metadata`.
pub fn discover_units(workspace: &Path) -> Result<Vec<UnitCrate>, PackageError> {
    // cargo reports absolute manifest paths: compare them with the absolute workspace root.
    let root = workspace
        .canonicalize()
        .unwrap_or_else(|_| workspace.to_path_buf());
    let meta = metadata(workspace)?;
    let mut units = Vec::new();
    for pkg in meta["packages"].as_array().into_iter().flatten() {
        for target in pkg["targets"].as_array().into_iter().flatten() {
            let is_cdylib = target["crate_types"]
                .as_array()
                .is_some_and(|k| k.iter().any(|k| k == "cdylib"));
            if is_cdylib {
                let manifest = PathBuf::from(pkg["manifest_path"].as_str().unwrap_or_default());
                let fixture = manifest
                    .strip_prefix(&root)
                    .map(|rel| rel.starts_with("tests"))
                    .unwrap_or(false);
                units.push(UnitCrate {
                    kind: if fixture {
                        UnitKind::Fixture
                    } else {
                        UnitKind::Product
                    },
                    package: pkg["name"].as_str().unwrap_or_default().to_string(),
                    dir: manifest.parent().map(Path::to_path_buf).unwrap_or_default(),
                    lib_name: target["name"]
                        .as_str()
                        .unwrap_or_default()
                        .replace('-', "_"),
                });
            }
        }
    }
    units.sort_by(|a, b| a.package.cmp(&b.package));
    Ok(units)
}

/// Every file the `units` are built from: the `Cargo.toml`, `src/` and `resources/` of each
/// unit and of each workspace package it depends on (its path dependencies, followed
/// through `cargo metadata --no-deps`; development dependencies left out), and the
/// workspace's `Cargo.toml` and `Cargo.lock`.
pub fn source_files(workspace: &Path, units: &[UnitCrate]) -> Result<Vec<PathBuf>, PackageError> {
    let meta = metadata(workspace)?;
    let packages = meta["packages"].as_array().cloned().unwrap_or_default();
    let dir_of = |p: &serde_json::Value| {
        PathBuf::from(p["manifest_path"].as_str().unwrap_or_default())
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
    };
    let mut todo: Vec<PathBuf> = units.iter().map(|u| u.dir.clone()).collect();
    let mut seen = std::collections::HashSet::new();
    let mut files = vec![workspace.join("Cargo.toml"), workspace.join("Cargo.lock")];
    while let Some(dir) = todo.pop() {
        if !seen.insert(dir.clone()) {
            continue;
        }
        files.push(dir.join("Cargo.toml"));
        for sub in ["src", "resources"] {
            let mut stack = vec![dir.join(sub)];
            while let Some(d) = stack.pop() {
                let Ok(entries) = std::fs::read_dir(&d) else {
                    continue;
                };
                for e in entries.flatten() {
                    let path = e.path();
                    if path.is_dir() {
                        stack.push(path);
                    } else {
                        files.push(path);
                    }
                }
            }
        }
        if let Some(pkg) = packages.iter().find(|p| dir_of(p) == dir) {
            for d in pkg["dependencies"].as_array().into_iter().flatten() {
                if let (Some(path), false) = (d["path"].as_str(), d["kind"] == "dev") {
                    todo.push(PathBuf::from(path));
                }
            }
        }
    }
    Ok(files)
}

/// `cargo metadata --no-deps` of the workspace (the workspace's own packages; offline).
fn metadata(workspace: &Path) -> Result<serde_json::Value, PackageError> {
    let args = [
        "metadata",
        "--format-version",
        "1",
        "--no-deps",
        "--offline",
    ];
    let out = Command::new(cargo())
        .args(args)
        .current_dir(workspace)
        .output()
        .map_err(|e| PackageError::Cargo {
            args: args.join(" "),
            why: e.to_string(),
        })?;
    if !out.status.success() {
        return Err(PackageError::Cargo {
            args: args.join(" "),
            why: String::from_utf8_lossy(&out.stderr).into_owned(),
        });
    }
    serde_json::from_slice(&out.stdout).map_err(|e| PackageError::Cargo {
        args: args.join(" "),
        why: format!("unreadable output: {e}"),
    })
}
