//! Packaging of the workspace's units (docs/design.md section 2): builds their release
//! `cdylib`s and writes each as a standard `.fmu` ([`fmu`]). The products are the units of
//! the study (`fmu-*/fmu`); the test fixtures (`tests/units/*`) are packaged only when asked
//! for (the test suite does). `cargo xtask package` runs this crate's binary; `gust-uq study`
//! calls [`ensure_units`] so that the main job needs one command.
//!
//! Names: the folder and the library are `pack`; the package is `gust-uq-pack`, so that its
//! binary, which is invoked by package name (`cargo run -p gust-uq-pack`, behind the alias
//! `cargo xtask package`), names the project whose units it packages. "Pack" means FMUs
//! only (docs/design.md section 1.2).

#![warn(missing_docs)]

pub mod discover;
pub mod fmu;

pub use discover::{discover_units, UnitCrate, UnitKind};
pub use fmu::{
    documentation_html, embedded_description, embedded_description_fmi3, package_library,
    package_library_as, FmiVersion,
};

use std::path::{Path, PathBuf};
use std::process::Command;

/// Why packaging failed, with the command or file concerned.
#[derive(Debug, thiserror::Error)]
pub enum PackageError {
    /// A cargo command failed.
    #[error("`cargo {args}` failed: {why}")]
    Cargo {
        /// The arguments after `cargo`, e.g. `build --release -p gust-aero-fmu`.
        args: String,
        /// What it said.
        why: String,
    },
    /// A built library cannot be loaded.
    #[error("{path}: cannot load the library: {why}")]
    Load {
        /// The built unit library (`.so`) that was opened.
        path: PathBuf,
        /// The loader's message.
        why: String,
    },
    /// A library carries no model description.
    #[error("{path}: the library exports no `{symbol}`, so it is not a unit of this project")]
    NoDescription {
        /// The built library that lacks the symbol.
        path: PathBuf,
        /// The symbol looked for.
        symbol: &'static str,
    },
    /// The model description is invalid.
    #[error("{path}: its model description is invalid: {why}")]
    Description {
        /// The built library whose embedded description was read.
        path: PathBuf,
        /// The rules it breaks.
        why: String,
    },
    /// A file operation failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder being read, written or created.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// Writing the archive failed.
    #[error("{path}: writing the archive failed: {source}")]
    Zip {
        /// The `.fmu` being written.
        path: PathBuf,
        /// The zip writer's error.
        source: zip::result::ZipError,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> PackageError + '_ {
    move |source| PackageError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())
}

/// Builds the given unit crates in release mode (cargo's own progress on stderr).
pub fn build_units(workspace: &Path, units: &[UnitCrate]) -> Result<(), PackageError> {
    let mut args = vec!["build".to_string(), "--release".to_string()];
    for u in units {
        args.push("-p".into());
        args.push(u.package.clone());
    }
    let status = Command::new(cargo())
        .args(&args)
        .current_dir(workspace)
        .status()
        .map_err(|e| PackageError::Cargo {
            args: args.join(" "),
            why: e.to_string(),
        })?;
    if !status.success() {
        return Err(PackageError::Cargo {
            args: args.join(" "),
            why: format!("exit status {status}"),
        });
    }
    Ok(())
}

/// The built library of `unit` below the workspace's target folder.
fn library(workspace: &Path, unit: &UnitCrate) -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace.join("target"));
    target
        .join("release")
        .join(format!("lib{}.so", unit.lib_name))
}

/// The unit crates of `kinds` (all of them when `only` is empty, else those packages).
pub fn select(
    workspace: &Path,
    kinds: &[UnitKind],
    only: &[String],
) -> Result<Vec<UnitCrate>, PackageError> {
    let mut units = discover_units(workspace)?;
    if !only.is_empty() {
        if let Some(unknown) = only
            .iter()
            .find(|p| !units.iter().any(|u| &u.package == *p))
        {
            let known = units
                .iter()
                .map(|u| u.package.as_str())
                .collect::<Vec<_>>()
                .join(", ");
            return Err(PackageError::Cargo {
                args: format!("metadata (-p {unknown})"),
                why: format!("no unit package `{unknown}`; units: {known}"),
            });
        }
        units.retain(|u| only.contains(&u.package));
    } else {
        units.retain(|u| kinds.contains(&u.kind));
    }
    Ok(units)
}

/// Both archive versions, in the order they are written.
const VERSIONS: [FmiVersion; 2] = [FmiVersion::Fmi2, FmiVersion::Fmi3];

/// Builds `units` (when `build`) and writes each as `<id>.fmu` (FMI 2.0) and `<id>.fmi3.fmu`
/// (FMI 3.0) into `out_dir`; returns the paths.
pub fn package(
    workspace: &Path,
    units: &[UnitCrate],
    out_dir: &Path,
    build: bool,
) -> Result<Vec<PathBuf>, PackageError> {
    if build {
        build_units(workspace, units)?;
    }
    let mut written = Vec::new();
    for u in units {
        for version in VERSIONS {
            written.push(package_library_as(
                &library(workspace, u),
                Some(&u.dir.join("resources")),
                out_dir,
                version,
            )?);
        }
    }
    Ok(written)
}

/// Makes sure the product units are packaged (both versions) and current in `out_dir`. When every `.fmu`
/// exists and is newer than every source file of the units and of the workspace crates they
/// are built from ([`discover::source_files`]), nothing runs (not even cargo). Otherwise the
/// units are built and an `.fmu` rewritten when it is missing or older than its library.
/// Returns the archives written now (empty when all were current).
pub fn ensure_units(workspace: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, PackageError> {
    let units = select(workspace, &[UnitKind::Product], &[])?;
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let oldest_fmu = units
        .iter()
        .flat_map(|u| VERSIONS.map(|v| out_dir.join(v.file_name(&u.lib_name))))
        .map(|p| modified(&p))
        .min()
        .flatten();
    if let Some(oldest) = oldest_fmu {
        let newest_source = discover::source_files(workspace, &units)?
            .iter()
            .filter_map(|p| modified(p))
            .max();
        if newest_source.is_some_and(|s| s <= oldest) {
            return Ok(Vec::new());
        }
    }
    build_units(workspace, &units)?;
    let mut written = Vec::new();
    for u in &units {
        let lib = library(workspace, u);
        for version in VERSIONS {
            let fmu = out_dir.join(version.file_name(&u.lib_name));
            let current = matches!((modified(&fmu), modified(&lib)), (Some(a), Some(b)) if a >= b);
            if !current {
                written.push(package_library_as(
                    &lib,
                    Some(&u.dir.join("resources")),
                    out_dir,
                    version,
                )?);
            }
        }
    }
    Ok(written)
}

/// The workspace root above `start` that holds this project (its `Cargo.toml` names the
/// `pack` member), if `start` lies in one.
pub fn find_workspace(start: &Path) -> Option<PathBuf> {
    let mut dir = Some(start);
    while let Some(d) = dir {
        let manifest = d.join("Cargo.toml");
        if let Ok(text) = std::fs::read_to_string(&manifest) {
            if text.contains("[workspace]") && text.contains("\"pack\"") {
                return Some(d.to_path_buf());
            }
        }
        dir = d.parent();
    }
    None
}
