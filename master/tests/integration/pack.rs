//! `master pack`: a system of fixture FMUs packed into an `.ssp` archive runs bit for bit like
//! its `.ssd`; shared sources are packed once, different files of one name do not collide,
//! the inputs are never written; hostile inputs are refused before anything is written.

use crate::common;

use common::*;
use master::ssp::pack::{pack, FileKind, PackError};
use master::{RunOptions, Series, System, Trajectories};
use std::path::{Path, PathBuf};
use std::process::Command;

/// src -> g1 -> g2 -> sink, h = 0.25 s on [0, 1]. `src` is the source fixture saved as
/// `fmus/b/gain.fmu`; g1 and g2 share the gain fixture `fmus/a/gain.fmu` (written two ways)
/// and the parameter file `params/gain.ssv` (k = 3); the system's own binding `system.ssv`
/// sets g2.k = 0.5. So g2.y = 0.5 * 3 * 2 t^2 = 3 t^2, exact at the dyadic times.
const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    version="1.0" name="packed_chain">
  <ssd:System name="packed_chain">
    <ssd:Elements>
      <ssd:Component name="src" source="../fmus/b/gain.fmu">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="source">
                <ssv:Parameters>
                  <ssv:Parameter name="a"><ssv:Real value="2"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="g1" source="../fmus/a/gain.fmu">
        <ssd:ParameterBindings><ssd:ParameterBinding source="../params/gain.ssv"/></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="g2" source="../fmus/a/../a/gain.fmu">
        <ssd:ParameterBindings><ssd:ParameterBinding source="../params/gain.ssv"/></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="sink" source="../fmus/a/sink.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="src" startConnector="y" endElement="g1" endConnector="u"/>
      <ssd:Connection startElement="g1" startConnector="y" endElement="g2" endConnector="u"/>
      <ssd:Connection startElement="g2" startConnector="y" endElement="sink" endConnector="u"/>
    </ssd:Connections>
    <ssd:ParameterBindings><ssd:ParameterBinding source="system.ssv"/></ssd:ParameterBindings>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1">
    <ssd:Annotations>
      <ssc:Annotation type="org.gust-uq.master"><FixedStepMaster stepSize="0.25"/></ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"#;

const SYSTEM_SSV: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="system">
  <ssv:Parameters>
    <ssv:Parameter name="g2.k"><ssv:Real value="0.5"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"#;

/// The fixture laid out in a temporary folder; `case/system.ssd` is the system file.
struct Case {
    dir: tempfile::TempDir,
}

impl Case {
    fn new() -> Case {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path();
        for sub in ["case", "fmus/a", "fmus/b", "params"] {
            std::fs::create_dir_all(root.join(sub)).unwrap();
        }
        std::fs::copy(fmu("gain"), root.join("fmus/a/gain.fmu")).unwrap();
        std::fs::copy(fmu("sink"), root.join("fmus/a/sink.fmu")).unwrap();
        std::fs::copy(fmu("source"), root.join("fmus/b/gain.fmu")).unwrap();
        std::fs::copy(data("gain.ssv"), root.join("params/gain.ssv")).unwrap();
        std::fs::write(root.join("case/system.ssv"), SYSTEM_SSV).unwrap();
        std::fs::write(root.join("case/system.ssd"), SSD).unwrap();
        Case { dir }
    }

    fn path(&self, rel: &str) -> PathBuf {
        self.dir.path().join(rel)
    }

    fn ssd(&self) -> PathBuf {
        self.path("case/system.ssd")
    }

    /// Every input file with its bytes, to show that packing leaves them as they were.
    fn inputs(&self) -> Vec<(PathBuf, Vec<u8>)> {
        [
            "case/system.ssd",
            "case/system.ssv",
            "fmus/a/gain.fmu",
            "fmus/a/sink.fmu",
            "fmus/b/gain.fmu",
            "params/gain.ssv",
        ]
        .iter()
        .map(|rel| (self.path(rel), std::fs::read(self.path(rel)).unwrap()))
        .collect()
    }

    fn assert_inputs_untouched(&self, before: &[(PathBuf, Vec<u8>)]) {
        for (path, bytes) in before {
            assert_eq!(
                &std::fs::read(path).unwrap(),
                bytes,
                "{} changed",
                path.display()
            );
        }
    }
}

fn bits(t: &Trajectories) -> Vec<(String, Vec<u64>)> {
    let mut out = vec![("time".into(), t.time.iter().map(|x| x.to_bits()).collect())];
    for c in &t.columns {
        let v = match &c.values {
            Series::Real(v) => v.iter().map(|x| x.to_bits()).collect(),
            Series::Integer(v) => v.iter().map(|&x| x as u64).collect(),
            Series::Boolean(v) => v.iter().map(|&x| x as u64).collect(),
            Series::String(_) => panic!("no String outputs in this system"),
        };
        out.push((c.name.clone(), v));
    }
    out
}

#[test]
fn a_packed_system_runs_bit_for_bit_like_its_ssd() {
    let case = Case::new();
    let before = case.inputs();
    let out = case.path("out/chain.ssp");
    let packed = pack(&case.ssd(), &out).unwrap();
    case.assert_inputs_untouched(&before);

    // One entry per distinct file, in the order the SSD names them: the two files called
    // gain.fmu keep apart, g1 and g2 share one FMU and one parameter file.
    let listed: Vec<(&str, FileKind, Vec<&str>)> = packed
        .files
        .iter()
        .map(|f| {
            let users = f.used_by.iter().map(String::as_str).collect();
            (f.entry.as_str(), f.kind, users)
        })
        .collect();
    use FileKind::{Fmu, ParameterSet};
    assert_eq!(
        listed,
        [
            ("resources/gain.fmu", Fmu, vec!["src"]),
            ("resources/gain_2.fmu", Fmu, vec!["g1", "g2"]),
            ("resources/gain.ssv", ParameterSet, vec!["g1", "g2"]),
            ("resources/sink.fmu", Fmu, vec!["sink"]),
            ("resources/system.ssv", ParameterSet, vec!["packed_chain"]),
        ]
    );
    let stored = entries(&out);
    let names: Vec<&str> = stored.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "SystemStructure.ssd",
            "resources/",
            "resources/gain.fmu",
            "resources/gain_2.fmu",
            "resources/gain.ssv",
            "resources/sink.fmu",
            "resources/system.ssv",
        ]
    );
    let bytes = |name: &str| &stored.iter().find(|(n, _)| n == name).unwrap().1;
    assert_eq!(bytes("resources/gain.fmu"), &before[4].1, "the source FMU");
    assert_eq!(bytes("resources/gain_2.fmu"), &before[2].1, "the gain FMU");
    assert_eq!(bytes("resources/gain.ssv"), &before[5].1);
    // The archive's SSD is the original with only the sources rewritten.
    let rewritten = SSD
        .replace("../fmus/b/gain.fmu", "resources/gain.fmu")
        .replace("../fmus/a/../a/gain.fmu", "resources/gain_2.fmu")
        .replace("../fmus/a/gain.fmu", "resources/gain_2.fmu")
        .replace("../fmus/a/sink.fmu", "resources/sink.fmu")
        .replace("../params/gain.ssv", "resources/gain.ssv")
        .replace("\"system.ssv\"", "\"resources/system.ssv\"");
    assert_eq!(
        String::from_utf8_lossy(bytes("SystemStructure.ssd")),
        rewritten
    );

    let from_ssd = System::load(&case.ssd())
        .unwrap()
        .run(&RunOptions::default())
        .unwrap();
    let from_ssp = System::load(&out)
        .unwrap()
        .run(&RunOptions::default())
        .unwrap();
    assert_eq!(bits(&from_ssp), bits(&from_ssd));
    // The parameter files reached the archive's run: g2.y = 3 t^2 (k = 3 from gain.ssv for
    // g1, 0.5 from system.ssv for g2).
    let want: Vec<f64> = from_ssp.time.iter().map(|t| 3.0 * t * t).collect();
    assert_eq!(from_ssp.real("g2.y").unwrap(), want);
    assert_eq!(from_ssp.time.len(), 5);
}

#[test]
fn packing_the_same_inputs_twice_gives_the_same_bytes() {
    let case = Case::new();
    let (a, b) = (case.path("a.ssp"), case.path("b.ssp"));
    pack(&case.ssd(), &a).unwrap();
    pack(&case.ssd(), &b).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    // Packing again over an existing archive replaces it.
    std::fs::write(&a, b"an older archive").unwrap();
    pack(&case.ssd(), &a).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

fn master(args: &[&std::ffi::OsStr]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_master"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_cli_packs_and_runs_the_archive_to_the_same_csv() {
    let case = Case::new();
    let ssp = case.path("chain.ssp");
    let (ok, stdout, stderr) = master(&[
        "pack".as_ref(),
        case.ssd().as_os_str(),
        "--out".as_ref(),
        ssp.as_os_str(),
    ]);
    assert!(ok, "{stdout}{stderr}");
    assert!(
        stdout.contains("resources/gain_2.fmu") && stdout.contains("used by g1, g2"),
        "{stdout}"
    );
    assert!(
        stdout.contains("master run"),
        "says how to run it: {stdout}"
    );
    let mut csv = Vec::new();
    for (system, name) in [(case.ssd(), "ssd.csv"), (ssp, "ssp.csv")] {
        let out = case.path(name);
        let (ok, stdout, stderr) = master(&[
            "run".as_ref(),
            system.as_os_str(),
            "--quiet".as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
        ]);
        assert!(ok, "{stdout}{stderr}");
        csv.push(std::fs::read_to_string(out).unwrap());
    }
    assert_eq!(csv[0], csv[1]);
    assert_eq!(csv[0].lines().count(), 6, "{}", csv[0]);
}

/// Packs `ssd` to `out`, expecting a refusal; the inputs and an existing `out` stay as they were.
fn refused(case: &Case, ssd: &Path, out: &Path) -> PackError {
    let before = case.inputs();
    let previous = std::fs::read(out).ok();
    let e = pack(ssd, out).unwrap_err();
    case.assert_inputs_untouched(&before);
    assert_eq!(std::fs::read(out).ok(), previous, "{}: {e}", out.display());
    e
}

/// `case/system.ssd` with `from` replaced by `to`, saved as `case/<name>`.
fn variant(case: &Case, name: &str, from: &str, to: &str) -> PathBuf {
    assert!(SSD.contains(from), "{from}");
    let p = case.path(&format!("case/{name}"));
    std::fs::write(&p, SSD.replacen(from, to, 1)).unwrap();
    p
}

#[test]
fn missing_or_wrong_sources_are_refused_before_anything_is_written() {
    let case = Case::new();
    let out = case.path("out.ssp");
    std::fs::write(&out, b"an older archive").unwrap();

    let ssd = variant(
        &case,
        "missing.ssd",
        "../fmus/a/sink.fmu",
        "../fmus/a/nope.fmu",
    );
    let e = refused(&case, &ssd, &out).to_string();
    assert!(
        e.contains("missing.ssd:27")
            && e.contains("component `sink`")
            && e.contains("nope.fmu")
            && e.contains("does not exist"),
        "{e}"
    );

    let ssd = variant(&case, "folder.ssd", "../fmus/a/sink.fmu", "../fmus/a");
    let e = refused(&case, &ssd, &out).to_string();
    assert!(
        e.contains("component `sink`") && e.contains("is a folder"),
        "{e}"
    );

    let ssd = variant(&case, "text.ssd", "../fmus/a/sink.fmu", "system.ssv");
    let e = refused(&case, &ssd, &out).to_string();
    assert!(e.contains("is not an FMU"), "{e}");

    let no_md = case.path("fmus/a/empty.fmu");
    write_zip(&no_md, &[("resources/x.txt".into(), b"x".to_vec())]);
    let ssd = variant(
        &case,
        "nomd.ssd",
        "../fmus/a/sink.fmu",
        "../fmus/a/empty.fmu",
    );
    let e = refused(&case, &ssd, &out).to_string();
    assert!(e.contains("no modelDescription.xml"), "{e}");

    // A missing parameter file: the reader's own error, naming the binding's line.
    let ssd = variant(&case, "nossv.ssd", "\"system.ssv\"", "\"absent.ssv\"");
    let e = refused(&case, &ssd, &out);
    assert!(matches!(e, PackError::System { .. }), "{e:?}");
    let e = e.to_string();
    assert!(
        e.contains("absent.ssv") && e.contains("nossv.ssd:34"),
        "{e}"
    );

    let ssd = variant(
        &case,
        "remote.ssd",
        "../fmus/a/sink.fmu",
        "https://example.org/sink.fmu",
    );
    let e = refused(&case, &ssd, &out).to_string();
    assert!(e.contains("only local files"), "{e}");
}

#[test]
fn a_system_file_that_does_not_parse_is_refused() {
    let case = Case::new();
    let out = case.path("out.ssp");
    for (name, from, to) in [
        ("unclosed.ssd", "</ssd:Elements>", ""),
        ("twice.ssd", "name=\"g2\"", "name=\"g1\""),
        (
            "wrongroot.ssd",
            "ssd:SystemStructureDescription ",
            "ssd:Other ",
        ),
    ] {
        let ssd = variant(&case, name, from, to);
        let e = refused(&case, &ssd, &out);
        assert!(matches!(e, PackError::System { .. }), "{name}: {e:?}");
        assert!(e.to_string().contains(name), "{e}");
        assert!(!out.exists(), "{name}");
    }
    let e = refused(&case, &case.path("case/none.ssd"), &out).to_string();
    assert!(e.contains("none.ssd"), "{e}");
    // An archive is not a system file to pack.
    let ssp = case.path("packed.ssp");
    pack(&case.ssd(), &ssp).unwrap();
    let e = refused(&case, &ssp, &out);
    assert!(matches!(e, PackError::NotAnSsd { .. }), "{e:?}");
    assert!(e.to_string().contains("already an SSP archive"), "{e}");
}

#[test]
fn an_output_path_that_is_an_input_is_refused() {
    let case = Case::new();
    let ssd = case.ssd();
    for (out, input) in [
        (ssd.clone(), "system.ssd"),
        (case.path("case/../params/gain.ssv"), "gain.ssv"),
        (case.path("fmus/a/gain.fmu"), "gain.fmu"),
    ] {
        let e = refused(&case, &ssd, &out);
        assert!(matches!(e, PackError::OutputIsInput { .. }), "{e:?}");
        assert!(
            e.to_string().contains(input) && e.to_string().contains("overwrite"),
            "{e}"
        );
    }
    // Another name for an input: a symbolic link and a hard link ending in .ssp.
    let link = case.path("case/link.ssp");
    std::os::unix::fs::symlink(case.path("fmus/a/sink.fmu"), &link).unwrap();
    let e = refused(&case, &ssd, &link);
    assert!(matches!(e, PackError::OutputIsInput { .. }), "{e:?}");
    let hard = case.path("case/hard.ssp");
    std::fs::hard_link(case.path("case/system.ssv"), &hard).unwrap();
    let e = refused(&case, &ssd, &hard);
    assert!(matches!(e, PackError::OutputIsInput { .. }), "{e:?}");
    // Not an .ssp name, or a folder.
    let e = refused(&case, &ssd, &case.path("chain.zip")).to_string();
    assert!(e.contains(".ssp"), "{e}");
    std::fs::create_dir(case.path("folder.ssp")).unwrap();
    let e = refused(&case, &ssd, &case.path("folder.ssp")).to_string();
    assert!(e.contains("folder"), "{e}");
}

#[test]
fn the_cli_refusal_exits_with_an_error_and_the_reason() {
    let case = Case::new();
    let ssd = case.ssd();
    let (ok, _, stderr) = master(&[
        "pack".as_ref(),
        ssd.as_os_str(),
        "--out".as_ref(),
        ssd.as_os_str(),
    ]);
    assert!(!ok);
    assert!(
        stderr.starts_with("error: ") && stderr.contains("would overwrite"),
        "{stderr}"
    );
}
