//! Archives with an entry listed twice (docs/design.md section 11): copies with byte-identical
//! contents, as the Modelica Reference FMUs' build writes its `extra/` files, are accepted
//! with a warning that names the entry, and the FMU runs as without the copy; copies whose
//! contents differ are refused, since one would silently replace the other. The same holds
//! for an `.ssp` archive.

use crate::common;

use master::archive::{extract_reporting, ArchiveError, ExtractLimits};
use master::{Fmu, ImportError, System};
use std::path::{Path, PathBuf};
use std::process::Command;

/// `gain.fmu` with `extra/readme.txt` twice: the second copy holds `second`. The copies are
/// written under two names of one length and the second renamed in the archive's bytes
/// (the zip writer refuses a duplicate name).
fn with_duplicate(dir: &Path, file: &str, second: &[u8]) -> PathBuf {
    let p = common::crafted(dir, "gain", file, |e| {
        e.push((
            "extra/readme.txt".into(),
            b"layered standard files\n".to_vec(),
        ));
        e.push(("extra/readme.tx2".into(), second.to_vec()));
    });
    let mut bytes = std::fs::read(&p).unwrap();
    // Local header and central-directory record.
    assert_eq!(
        common::replace_bytes(&mut bytes, b"extra/readme.tx2", b"extra/readme.txt"),
        2
    );
    std::fs::write(&p, bytes).unwrap();
    p
}

#[test]
fn byte_identical_duplicates_are_unpacked_once_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = with_duplicate(dir.path(), "dup.fmu", b"layered standard files\n");
    let dest = tempfile::tempdir().unwrap();
    let got = extract_reporting(&fmu, dest.path(), &ExtractLimits::default()).unwrap();
    assert_eq!(got.warnings.len(), 1, "{:?}", got.warnings);
    let w = &got.warnings[0];
    assert!(
        w.contains("\"extra/readme.txt\"") && w.contains("2 times") && w.contains("dup.fmu"),
        "{w}"
    );
    assert_eq!(
        std::fs::read(dest.path().join("extra/readme.txt")).unwrap(),
        b"layered standard files\n"
    );
    // The FMU loads, says so, and runs like the original.
    let loaded = Fmu::load(&fmu).unwrap();
    assert_eq!(loaded.warnings(), got.warnings.as_slice());
    let original = System::load(&common::fmu("gain"))
        .unwrap()
        .run(&Default::default());
    let copy = System::load(&fmu).unwrap();
    assert_eq!(copy.warnings(), got.warnings);
    assert_eq!(
        copy.run(&Default::default()).unwrap().time,
        original.unwrap().time
    );
    // The CLI runs it (status 0) and prints the warning.
    let out = Command::new(env!("CARGO_BIN_EXE_master"))
        .arg("run")
        .arg(&fmu)
        .args(["--stop", "1", "--step", "0.5", "--quiet", "--no-figures"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning:") && stderr.contains("extra/readme.txt"),
        "{stderr}"
    );
}

#[test]
fn duplicates_that_differ_are_refused_naming_the_entry() {
    let dir = tempfile::tempdir().unwrap();
    // Same length, other bytes: only the contents tell the copies apart.
    let fmu = with_duplicate(dir.path(), "dup.fmu", b"LAYERED STANDARD FILES\n");
    let dest = tempfile::tempdir().unwrap();
    let e = extract_reporting(&fmu, dest.path(), &ExtractLimits::default()).unwrap_err();
    match &e {
        ArchiveError::DuplicateEntry { entry, why, .. } => {
            assert_eq!(entry, "extra/readme.txt");
            assert!(why.contains("differ"), "{why}");
        }
        other => panic!("expected DuplicateEntry, got {other:?}"),
    }
    assert!(
        std::fs::read_dir(dest.path()).unwrap().next().is_none(),
        "a refused archive writes nothing"
    );
    let text = match Fmu::load(&fmu) {
        Err(ImportError::Archive(a)) => a.to_string(),
        other => panic!("expected an archive error, got {other:?}"),
    };
    assert!(
        text.contains("extra/readme.txt") && text.contains("silently replace"),
        "{text}"
    );
}

#[test]
fn an_ssp_archive_with_identical_duplicates_runs_with_the_warning() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = dir.path().join("gain.ssp");
    let ssd = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="one"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription">
  <ssd:System name="one">
    <ssd:Elements>
      <ssd:Component name="g" source="resources/gain.fmu"/>
    </ssd:Elements>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
"#;
    let entries = vec![
        ("SystemStructure.ssd".to_string(), ssd.as_bytes().to_vec()),
        (
            "resources/gain.fmu".to_string(),
            std::fs::read(common::fmu("gain")).unwrap(),
        ),
        ("extra/notes.txt".to_string(), b"same\n".to_vec()),
        ("extra/notes.tx2".to_string(), b"same\n".to_vec()),
    ];
    common::write_zip(&ssp, &entries);
    let mut bytes = std::fs::read(&ssp).unwrap();
    common::replace_bytes(&mut bytes, b"extra/notes.tx2", b"extra/notes.txt");
    std::fs::write(&ssp, bytes).unwrap();
    let sys = System::load(&ssp).unwrap();
    let w = sys.warnings();
    assert!(
        w.len() == 1 && w[0].contains("extra/notes.txt") && w[0].contains("gain.ssp"),
        "{w:?}"
    );
    assert_eq!(
        sys.run(&Default::default()).unwrap().time.last(),
        Some(&1.0)
    );
}
