//! Shared helpers of the master's integration tests: the packaged fixture FMUs, temporary
//! system folders, and rewriting zip archives to craft bad inputs from good ones.
#![allow(dead_code)]

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// The command that packages the fixture FMUs.
pub const PACKAGE: &str = "cargo xtask package --fixtures";

/// The workspace root (the parent of `master/`): the packaged fixtures are in its `target/fmu`
/// unless `GUST_UQ_FMU_DIR` names another folder.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// `target/fmu/<id>.fmu`; panics with the packaging command when it is missing.
pub fn fmu(id: &str) -> PathBuf {
    let dir = std::env::var_os("GUST_UQ_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace().join("target").join("fmu"));
    let p = dir.join(format!("{id}.fmu"));
    assert!(
        p.is_file(),
        "{} is missing: run `{PACKAGE}` (from {}) before `cargo test --release -p master`",
        p.display(),
        workspace().display()
    );
    p
}

/// A crafted input from `master/tests/data/`.
pub fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("data")
        .join(name)
}

/// A temporary folder holding `ssd` (from tests/data) and, in `resources/`, the named
/// fixture FMUs and `gain.ssv`. Returns the folder and the path of the copied `.ssd`.
pub fn system_dir(ssd: &str, fmus: &[&str]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let res = dir.path().join("resources");
    std::fs::create_dir_all(&res).unwrap();
    for id in fmus {
        std::fs::copy(fmu(id), res.join(format!("{id}.fmu"))).unwrap();
    }
    std::fs::copy(data("gain.ssv"), res.join("gain.ssv")).unwrap();
    let target = dir.path().join(ssd);
    std::fs::copy(data(ssd), &target).unwrap();
    (dir, target)
}

/// Every entry of a zip archive: (name, bytes, is a folder).
pub fn entries(path: &Path) -> Vec<(String, Vec<u8>)> {
    let mut z = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    (0..z.len())
        .map(|i| {
            let mut e = z.by_index(i).unwrap();
            let mut b = Vec::new();
            e.read_to_end(&mut b).unwrap();
            (e.name().to_string(), b)
        })
        .collect()
}

/// Writes a zip archive with the given entries (a name ending in `/` is a folder).
pub fn write_zip(path: &Path, entries: &[(String, Vec<u8>)]) {
    let mut z = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    let o = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in entries {
        if name.ends_with('/') {
            z.add_directory(name.as_str(), o).unwrap();
        } else {
            z.start_file(name.as_str(), o).unwrap();
            z.write_all(bytes).unwrap();
        }
    }
    z.finish().unwrap();
}

/// A copy of fixture `id` at `dir/<file>` with `edit` applied to its entries.
pub fn crafted(
    dir: &Path,
    id: &str,
    file: &str,
    edit: impl FnOnce(&mut Vec<(String, Vec<u8>)>),
) -> PathBuf {
    let mut e = entries(&fmu(id));
    edit(&mut e);
    let p = dir.join(file);
    write_zip(&p, &e);
    p
}

/// Replaces every occurrence of `from` by `to` (same length) in `bytes`; returns how many.
pub fn replace_bytes(bytes: &mut [u8], from: &[u8], to: &[u8]) -> usize {
    assert_eq!(from.len(), to.len());
    let mut n = 0;
    let mut i = 0;
    while i + from.len() <= bytes.len() {
        if &bytes[i..i + from.len()] == from {
            bytes[i..i + from.len()].copy_from_slice(to);
            n += 1;
            i += from.len();
        } else {
            i += 1;
        }
    }
    n
}
