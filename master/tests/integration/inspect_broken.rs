//! `master inspect` of an FMU whose description breaks a rule of the standard: the summary
//! and the variable table of the description as written, then the broken rules (exit 1),
//! for FMI 2.0 and 3.0. A sound FMU still inspects with exit 0 and no error.

use crate::common;

use common::*;
use std::path::{Path, PathBuf};

/// `master ARGS`: (success, stdout, stderr).
fn master(args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_master"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A copy of fixture `id` whose input `u` has variability fixed (an input is discrete or
/// continuous: case (d) of the FMI 2.0 causality table, and the FMI 3.0 rule alike).
fn fixed_input(dir: &Path, id: &str) -> PathBuf {
    crafted(dir, id, &format!("{id}.broken.fmu"), |e| {
        let md = &mut e
            .iter_mut()
            .find(|(n, _)| n == "modelDescription.xml")
            .unwrap()
            .1;
        let text = String::from_utf8(md.clone()).unwrap();
        let i = text.find("name=\"u\"").unwrap();
        *md = format!(
            "{}{}",
            &text[..i],
            text[i..].replacen("variability=\"continuous\"", "variability=\"fixed\"", 1)
        )
        .into_bytes();
    })
}

/// The variable table lists k, u and y with the causalities in the standard's spelling.
fn assert_table(out: &str) {
    assert!(
        out.contains("Model Info") && out.contains("Variables ("),
        "{out}"
    );
    for (name, causality) in [("k", "parameter"), ("u", "input"), ("y", "output")] {
        assert!(
            out.lines().any(|l| {
                let cols: Vec<&str> = l.split_whitespace().collect();
                cols.first() == Some(&name) && cols.contains(&causality)
            }),
            "no row `{name} .. {causality}` in\n{out}"
        );
    }
}

#[test]
fn a_broken_fmi2_description_shows_its_variables_and_its_problems() {
    let dir = tempfile::tempdir().unwrap();
    let bad = fixed_input(dir.path(), "gain");
    let (ok, out, err) = master(&["inspect", bad.to_str().unwrap()]);
    assert!(!ok, "exit 1 for a broken description\n{out}\n{err}");
    assert_table(&out);
    assert!(
        out.contains("binary not loaded: the description breaks the rules"),
        "{out}"
    );
    // The fixed input is shown as written.
    assert!(
        out.lines()
            .any(|l| l.starts_with("  u ") && l.contains("fixed")),
        "{out}"
    );
    assert!(
        err.contains("error: ")
            && err.contains("gain.broken.fmu")
            && err.contains("breaks a rule of FMI 2.0")
            && err.contains("`u`"),
        "{err}"
    );
}

#[test]
fn a_broken_fmi3_description_shows_its_variables_and_its_problems() {
    let dir = tempfile::tempdir().unwrap();
    let bad = fixed_input(dir.path(), "gain.fmi3");
    let (ok, out, err) = master(&["inspect", bad.to_str().unwrap()]);
    assert!(!ok, "exit 1 for a broken description\n{out}\n{err}");
    assert_table(&out);
    assert!(out.contains("3.0 (binary not loaded"), "{out}");
    assert!(
        err.contains("gain.fmi3.broken.fmu")
            && err.contains("breaks a rule of FMI 3.0")
            && err.contains('u'),
        "{err}"
    );
}

#[test]
fn a_sound_fmu_inspects_without_error() {
    for id in ["gain", "gain.fmi3"] {
        let fmu = fmu(id);
        let (ok, out, err) = master(&["inspect", fmu.to_str().unwrap()]);
        assert!(ok && !err.contains("error"), "{id}: {err}");
        assert_table(&out);
        assert!(out.contains("binary reports"), "{out}");
    }
}

#[test]
fn an_archive_that_is_no_zip_is_still_only_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.fmu");
    std::fs::write(&bad, b"not a zip").unwrap();
    let (ok, out, err) = master(&["inspect", bad.to_str().unwrap()]);
    assert!(!ok && out.is_empty(), "{out}");
    assert!(
        err.contains("bad.fmu") && err.contains("not a readable zip"),
        "{err}"
    );
}
