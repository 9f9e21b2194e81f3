//! An error about a file inside a packed `.ssp` names it `ARCHIVE.ssp!/entry`, as the archive
//! holds it, never by the temporary folder the master unpacked it to (gone after the run,
//! meaningless to the reader): a parameter file that does not parse, a parameter it sets that
//! the FMU does not have, an FMU that cannot be imported, and the FMU's own messages.

use crate::common;

use common::*;
use master::System;
use std::path::{Path, PathBuf};

/// `chain.ssp` in `dir`: tests/data/chain.ssd as `SystemStructure.ssd` with its fixtures and
/// `gain.ssv` under `resources/`, after `edit`.
fn chain_ssp(dir: &Path, edit: impl FnOnce(&mut Vec<(String, Vec<u8>)>)) -> PathBuf {
    let mut e = vec![(
        "SystemStructure.ssd".to_string(),
        std::fs::read(data("chain.ssd")).unwrap(),
    )];
    for id in ["sink", "gain", "source"] {
        e.push((
            format!("resources/{id}.fmu"),
            std::fs::read(fmu(id)).unwrap(),
        ));
    }
    e.push((
        "resources/gain.ssv".to_string(),
        std::fs::read(data("gain.ssv")).unwrap(),
    ));
    edit(&mut e);
    let p = dir.join("chain.ssp");
    write_zip(&p, &e);
    p
}

/// The bytes of entry `name`.
fn entry<'a>(e: &'a mut [(String, Vec<u8>)], name: &str) -> &'a mut Vec<u8> {
    &mut e.iter_mut().find(|(n, _)| n == name).unwrap().1
}

/// The message of loading `ssp`, which must fail; it must not name the unpack folder.
fn refusal(ssp: &Path) -> String {
    let msg = System::load(ssp).unwrap_err().to_string();
    assert!(
        !msg.contains("gust-ssp-") && !msg.contains("gust-fmu-"),
        "names a temporary folder: {msg}"
    );
    msg
}

#[test]
fn the_unmodified_archive_runs() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path(), |_| {});
    let system = System::load(&ssp).unwrap();
    system.run(&Default::default()).unwrap();
}

#[test]
fn a_parameter_file_inside_the_archive_is_named_archive_bang_entry() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path(), |e| {
        entry(e, "resources/gain.ssv").truncate(60);
    });
    let msg = refusal(&ssp);
    let shown = format!("{}!/resources/gain.ssv", ssp.display());
    assert!(msg.contains(&shown), "{msg}");

    // A parameter the FMU does not have: the value's origin is the file and line.
    let ssp = chain_ssp(dir.path(), |e| {
        let ssv = String::from_utf8(entry(e, "resources/gain.ssv").clone()).unwrap();
        *entry(e, "resources/gain.ssv") = ssv.replace("name=\"k\"", "name=\"q\"").into_bytes();
    });
    let msg = refusal(&ssp);
    assert!(
        msg.contains(&format!("{shown}:4")) && msg.contains('q'),
        "{msg}"
    );
}

#[test]
fn an_fmu_inside_the_archive_is_named_archive_bang_entry() {
    let dir = tempfile::tempdir().unwrap();
    let broken = crafted(dir.path(), "gain", "broken.fmu", |e| {
        // An input with variability fixed: case (d) of the causality table.
        let md = entry(e, "modelDescription.xml");
        let text = String::from_utf8(md.clone()).unwrap();
        let i = text.find("name=\"u\"").unwrap();
        *md = format!(
            "{}{}",
            &text[..i],
            text[i..].replacen("variability=\"continuous\"", "variability=\"fixed\"", 1)
        )
        .into_bytes();
    });
    let ssp = chain_ssp(dir.path(), |e| {
        *entry(e, "resources/gain.fmu") = std::fs::read(&broken).unwrap();
    });
    let msg = refusal(&ssp);
    let shown = format!("{}!/resources/gain.fmu", ssp.display());
    assert!(
        msg.contains(&format!("({shown})"))
            && msg.contains(&format!("{shown}: modelDescription.xml")),
        "{msg}"
    );

    // Not a zip: the archive reader's own error names the entry too.
    let ssp = chain_ssp(dir.path(), |e| {
        *entry(e, "resources/gain.fmu") = b"not a zip".to_vec();
    });
    let msg = refusal(&ssp);
    assert!(
        msg.contains(&format!("{shown}: not a readable zip archive")),
        "{msg}"
    );
}

#[test]
fn a_loaded_fmu_of_the_archive_is_named_archive_bang_entry() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path(), |_| {});
    let system = System::load(&ssp).unwrap();
    let archives: Vec<String> = system
        .components
        .iter()
        .map(|c| c.fmu.archive().display().to_string())
        .collect();
    for id in ["sink", "gain", "source"] {
        let shown = format!("{}!/resources/{id}.fmu", ssp.display());
        assert!(archives.contains(&shown), "{shown} not in {archives:?}");
    }
}
