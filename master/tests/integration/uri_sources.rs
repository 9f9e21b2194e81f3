//! A `source` is a URI reference (SSP 1.0 section 5.3.4, RFC 3986): `my%20units/gust%20aero.fmu`
//! names `my units/gust aero.fmu`, and `master run` gives the same CSV for it as for the raw
//! path; `master pack` writes sources that need no decoding (unreserved characters only) and
//! refuses, before writing anything, a system whose connections name variables its FMUs do
//! not have, as `master run` does.

use crate::common;

use common::*;
use master::ssp::pack::{pack, PackError};
use std::path::{Path, PathBuf};
use std::process::Command;

/// chain.ssd (source -> gain -> sink) with its `resources/` folder renamed `my units/` and
/// the FMUs given names with spaces (`gain fmu.fmu` ...), sources written by `spell`.
fn spaced_chain(dir: &Path, spell: impl Fn(&str) -> String) -> PathBuf {
    let folder = dir.join("my units");
    std::fs::create_dir_all(&folder).unwrap();
    let mut text = std::fs::read_to_string(data("chain.ssd")).unwrap();
    for id in ["source", "gain", "sink"] {
        std::fs::copy(fmu(id), folder.join(format!("{id} fmu.fmu"))).unwrap();
        text = text.replace(
            &format!("\"resources/{id}.fmu\""),
            &format!("\"{}\"", spell(&format!("my units/{id} fmu.fmu"))),
        );
    }
    std::fs::copy(data("gain.ssv"), folder.join("gain values.ssv")).unwrap();
    text = text.replace(
        "\"resources/gain.ssv\"",
        &format!("\"{}\"", spell("my units/gain values.ssv")),
    );
    let ssd = dir.join("chain.ssd");
    std::fs::write(&ssd, text).unwrap();
    ssd
}

/// `master run SYSTEM --out CSV`; the CSV's text.
fn run_csv(system: &Path, csv: &Path) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_master"))
        .arg("run")
        .arg(system)
        .args(["--quiet", "--no-figures", "--out"])
        .arg(csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::read_to_string(csv).unwrap()
}

#[test]
fn percent_encoded_sources_run_to_the_same_csv_as_raw_paths() {
    let raw_dir = tempfile::tempdir().unwrap();
    let raw = spaced_chain(raw_dir.path(), |p| p.to_string());
    let enc_dir = tempfile::tempdir().unwrap();
    let encoded = spaced_chain(enc_dir.path(), |p| p.replace(' ', "%20"));
    assert!(std::fs::read_to_string(&encoded)
        .unwrap()
        .contains("source=\"my%20units/gain%20fmu.fmu\""));
    let a = run_csv(&raw, &raw_dir.path().join("a.csv"));
    let b = run_csv(&encoded, &enc_dir.path().join("b.csv"));
    assert!(a.lines().count() == 6 && a.contains("sink.integral"), "{a}");
    assert_eq!(a, b);
}

#[test]
fn a_bad_percent_escape_is_refused_naming_the_source() {
    let dir = tempfile::tempdir().unwrap();
    let ssd = spaced_chain(dir.path(), |p| p.replace(' ', "%2"));
    let err = master::System::load(&ssd).unwrap_err().to_string();
    assert!(
        err.contains("chain.ssd:") && err.contains("%2") && err.contains("%25"),
        "{err}"
    );
}

#[test]
fn pack_writes_unreserved_uris_and_the_archive_runs_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let ssd = spaced_chain(dir.path(), |p| p.replace(' ', "%20"));
    let ssp = dir.path().join("chain.ssp");
    let packed = pack(&ssd, &ssp).unwrap();
    let text = entries(&ssp)
        .into_iter()
        .find(|(n, _)| n == "SystemStructure.ssd")
        .map(|(_, b)| String::from_utf8(b).unwrap())
        .unwrap();
    let sources: Vec<&str> = text
        .split("source=\"")
        .skip(1)
        .map(|s| &s[..s.find('"').unwrap()])
        .collect();
    assert_eq!(sources.len(), 4, "{sources:?}");
    for s in &sources {
        assert!(
            s.starts_with("resources/")
                && s.bytes()
                    .all(|b| b.is_ascii_alphanumeric() || b"-._~/".contains(&b)),
            "{s}: not a URI reference of unreserved characters"
        );
    }
    assert!(packed
        .files
        .iter()
        .any(|f| f.entry == "resources/gain_fmu.fmu"));
    assert_eq!(
        run_csv(&ssp, &dir.path().join("p.csv")),
        run_csv(&ssd, &dir.path().join("s.csv"))
    );
}

#[test]
fn pack_refuses_a_connection_to_a_variable_the_fmu_lacks() {
    let (dir, ssd) = system_dir("unknown_variable.ssd", &["source", "gain"]);
    let out = dir.path().join("bad.ssp");
    let e = pack(&ssd, &out).unwrap_err();
    assert!(matches!(e, PackError::Invalid { .. }), "{e:?}");
    let text = e.to_string();
    assert!(
        text.contains("unknown_variable.ssd:") && text.contains("no variable `q`"),
        "{text}"
    );
    assert!(!out.exists(), "nothing is written");
    // The CLI says the same and exits 1, like `master run` on the same file.
    for args in [vec!["pack", "--out", "bad.ssp"], vec!["run"]] {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_master"));
        cmd.current_dir(dir.path()).arg(args[0]).arg(&ssd);
        cmd.args(&args[1..]);
        let run = cmd.output().unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains("no variable `q`"), "{args:?}: {stderr}");
    }
    assert!(!out.exists());
}
