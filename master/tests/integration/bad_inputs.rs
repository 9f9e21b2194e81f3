//! Each bad input gets a clear, typed error naming the file and the thing (entry, symbol,
//! variable, component), and nothing panics. The bad FMUs are crafted here, in temporary
//! folders, from the good packaged fixtures; the bad systems are in `tests/data/`.

use crate::common;

use common::*;
use master::archive::{ArchiveError, ExtractLimits};
use master::{
    FmiError, Fmu, ImportError, InstanceOptions, RunError, RunOptions, System, SystemError,
};

fn quiet() -> InstanceOptions {
    InstanceOptions {
        logging_on: false,
        print_warnings: false,
    }
}

#[test]
fn a_zip_entry_with_dot_dot_is_refused_and_nothing_is_written_outside() {
    let dir = tempfile::tempdir().unwrap();
    let bad = crafted(dir.path(), "gain", "evil.fmu", |e| {
        e.insert(0, ("../evil.txt".into(), b"owned".to_vec()))
    });
    let err = Fmu::load(&bad).unwrap_err();
    assert!(
        matches!(&err, ImportError::Archive(ArchiveError::UnsafeEntry { entry, .. }) if entry == "../evil.txt"),
        "{err:?}"
    );
    let msg = err.to_string();
    assert!(
        msg.contains("evil.fmu") && msg.contains("../evil.txt") && msg.contains(".."),
        "{msg}"
    );
    assert!(!dir.path().join("evil.txt").exists());
    assert!(!std::env::temp_dir().join("evil.txt").exists());
}

#[test]
fn absolute_paths_and_symlinks_in_a_zip_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let abs = crafted(dir.path(), "gain", "abs.fmu", |e| {
        e.push(("/tmp/gust-abs.txt".into(), b"x".to_vec()))
    });
    let msg = Fmu::load(&abs).unwrap_err().to_string();
    assert!(
        msg.contains("abs.fmu") && msg.contains("/tmp/gust-abs.txt") && msg.contains("absolute"),
        "{msg}"
    );

    let link = dir.path().join("link.fmu");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&link).unwrap());
    let o = zip::write::SimpleFileOptions::default();
    for (name, bytes) in entries(&fmu("gain")) {
        if !name.ends_with('/') {
            z.start_file(name.as_str(), o).unwrap();
            std::io::Write::write_all(&mut z, &bytes).unwrap();
        }
    }
    z.add_symlink("resources/passwd", "/etc/passwd", o).unwrap();
    z.finish().unwrap();
    let msg = Fmu::load(&link).unwrap_err().to_string();
    assert!(
        msg.contains("link.fmu")
            && msg.contains("resources/passwd")
            && msg.contains("symbolic link"),
        "{msg}"
    );
}

#[test]
fn oversized_entries_are_refused_by_the_limits() {
    let limits = ExtractLimits {
        max_entry_bytes: 1000,
        ..Default::default()
    };
    let err = Fmu::load_with_limits(&fmu("gain"), &limits).unwrap_err();
    assert!(
        matches!(
            err,
            ImportError::Archive(ArchiveError::TooLarge { limit: 1000, .. })
        ),
        "{err:?}"
    );
    let limits = ExtractLimits {
        max_entries: 2,
        ..Default::default()
    };
    let msg = Fmu::load_with_limits(&fmu("gain"), &limits)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("gain.fmu") && msg.contains("number of entries"),
        "{msg}"
    );
}

#[test]
fn a_missing_shared_object_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let bad = crafted(dir.path(), "gain", "nobinary.fmu", |e| {
        e.retain(|(n, _)| !n.ends_with(".so"))
    });
    let err = Fmu::load(&bad).unwrap_err();
    assert!(
        matches!(&err, ImportError::MissingEntry { entry, .. } if entry == "binaries/linux64/gain.so"),
        "{err:?}"
    );
    assert!(err.to_string().contains("nobinary.fmu"), "{err}");
}

#[test]
fn a_binary_missing_one_symbol_is_refused_before_any_call() {
    let dir = tempfile::tempdir().unwrap();
    let bad = crafted(dir.path(), "gain", "nosymbol.fmu", |e| {
        let so = e.iter_mut().find(|(n, _)| n.ends_with(".so")).unwrap();
        // Rename the exported symbol (same length, so the ELF stays consistent).
        assert!(replace_bytes(&mut so.1, b"fmi2CancelStep\0", b"fmi2CancelStop\0") >= 1);
    });
    let err = Fmu::load(&bad).unwrap_err();
    match &err {
        ImportError::MissingSymbols {
            symbols, binary, ..
        } => {
            assert_eq!(symbols, &["fmi2CancelStep".to_string()]);
            assert_eq!(binary, "binaries/linux64/gain.so");
        }
        other => panic!("expected MissingSymbols, got {other:?}"),
    }
    assert!(
        err.to_string().contains("nosymbol.fmu") && err.to_string().contains("fmi2CancelStep"),
        "{err}"
    );
}

#[test]
fn a_guid_mismatch_is_reported_with_the_fmus_own_reason() {
    let dir = tempfile::tempdir().unwrap();
    let good = Fmu::load(&fmu("gain")).unwrap();
    let guid = good.description().guid.clone();
    let bad = crafted(dir.path(), "gain", "guid.fmu", |e| {
        let md = e
            .iter_mut()
            .find(|(n, _)| n == "modelDescription.xml")
            .unwrap();
        let text = String::from_utf8(md.1.clone())
            .unwrap()
            .replace(&guid, "{00000000-0000-0000-0000-000000000000}");
        md.1 = text.into_bytes();
    });
    let f = Fmu::load(&bad).unwrap();
    let err = f.instantiate("g", &quiet()).unwrap_err();
    match &err {
        FmiError::Instantiate {
            instance,
            fmu,
            guid: g,
            messages,
            ..
        } => {
            assert_eq!(instance, "g");
            assert!(fmu.ends_with("guid.fmu"));
            assert_eq!(g, "{00000000-0000-0000-0000-000000000000}");
            assert!(
                messages
                    .iter()
                    .any(|m| m.contains("GUID") && m.contains(&guid)),
                "{messages:?}"
            );
        }
        other => panic!("expected Instantiate, got {other:?}"),
    }
    // `validate` reports the same problem.
    let v = master::validate::validate(&bad);
    assert!(
        v.problems.iter().any(|p| p.contains("GUID")),
        "{:?}",
        v.problems
    );
}

#[test]
fn invalid_xml_in_the_model_description_is_located() {
    let dir = tempfile::tempdir().unwrap();
    let bad = crafted(dir.path(), "gain", "badxml.fmu", |e| {
        let md = e
            .iter_mut()
            .find(|(n, _)| n == "modelDescription.xml")
            .unwrap();
        let text = String::from_utf8(md.1.clone()).unwrap();
        let cut = text.find("<ModelVariables>").unwrap();
        md.1 = format!("{}<ModelVariables><ScalarVariable name=\"k\"", &text[..cut]).into_bytes();
    });
    let err = Fmu::load(&bad).unwrap_err();
    assert!(matches!(err, ImportError::Description { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(
        msg.contains("badxml.fmu") && msg.contains("modelDescription.xml") && msg.contains("line"),
        "{msg}"
    );
}

#[test]
fn a_description_breaking_the_rules_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let bad = crafted(dir.path(), "gain", "rules.fmu", |e| {
        let md = e
            .iter_mut()
            .find(|(n, _)| n == "modelDescription.xml")
            .unwrap();
        // An input that is a parameter-like "fixed" variable: case (d) of the causality table.
        let text = String::from_utf8(md.1.clone()).unwrap();
        let i = text.find("name=\"u\"").unwrap();
        let fixed = format!(
            "{}{}",
            &text[..i],
            text[i..].replacen("variability=\"continuous\"", "variability=\"fixed\"", 1)
        );
        md.1 = fixed.into_bytes();
    });
    let msg = Fmu::load(&bad).unwrap_err().to_string();
    assert!(
        msg.contains("rules.fmu") && (msg.contains("`u`") || msg.contains("\"u\"")),
        "{msg}"
    );
}

fn system_error(ssd: &str, fmus: &[&str]) -> (SystemError, String) {
    let (_dir, path) = system_dir(ssd, fmus);
    let err = System::load(&path).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains(ssd), "the message names the file: {msg}");
    (err, msg)
}

#[test]
fn a_connection_to_an_unknown_variable_names_file_line_and_variable() {
    let (err, msg) = system_error("unknown_variable.ssd", &["source", "gain"]);
    assert!(
        matches!(&err, SystemError::UnknownVariable { variable, component, line: 10, .. } if variable == "q" && component == "gain"),
        "{err:?}"
    );
    assert!(
        msg.contains("`q`") && msg.contains("src.y -> gain.q") && msg.contains("gain.fmu"),
        "{msg}"
    );
}

#[test]
fn a_type_mismatch_names_both_ends_and_types() {
    let (err, msg) = system_error("type_mismatch.ssd", &["source", "gain"]);
    assert!(
        matches!(
            err,
            SystemError::TypeMismatch {
                start_type: "Integer",
                end_type: "Real",
                ..
            }
        ),
        "{err:?}"
    );
    assert!(msg.contains("src.count") && msg.contains("gain.u"), "{msg}");
}

#[test]
fn a_unit_mismatch_names_both_units() {
    let (err, msg) = system_error("unit_mismatch.ssd", &["source", "alltypes"]);
    assert!(matches!(err, SystemError::UnitMismatch { .. }), "{err:?}");
    assert!(
        msg.contains("src.y")
            && msg.contains("types.u_real")
            && msg.contains("`m`")
            && msg.contains("`N`")
            && msg.contains("different dimensions"),
        "{msg}"
    );
}

#[test]
fn a_cycle_is_reported_with_its_members() {
    let (_dir, path) = system_dir("cycle.ssd", &["gain"]);
    let system = System::load(&path).unwrap();
    let err = system.run(&RunOptions::default()).unwrap_err();
    assert!(
        matches!(&err, RunError::System(SystemError::Cycle { members, .. }) if members == &["g1", "g2", "g1"]),
        "{err:?}"
    );
    let msg = err.to_string();
    assert!(
        msg.contains("cycle.ssd") && msg.contains("g1 -> g2 -> g1") && msg.contains("--jacobi"),
        "{msg}"
    );
}

#[test]
fn a_connection_ending_at_an_output_is_refused() {
    let (err, msg) = system_error("output_to_output.ssd", &["source", "gain"]);
    assert!(matches!(err, SystemError::Causality { .. }), "{err:?}");
    assert!(
        msg.contains("gain.y") && msg.contains("must be an input"),
        "{msg}"
    );
    assert!(
        msg.contains("has causality output") && !msg.contains("Output"),
        "FMI spelling, not Rust debug text: {msg}"
    );
}

#[test]
fn an_unknown_component_and_a_missing_fmu_are_named() {
    let (err, msg) = system_error("unknown_component.ssd", &["source"]);
    assert!(
        matches!(err, SystemError::UnknownComponent { .. }) && msg.contains("`gian`"),
        "{msg}"
    );
    let (err, msg) = system_error("missing_fmu.ssd", &[]);
    assert!(
        matches!(err, SystemError::Import { .. })
            && msg.contains("nowhere.fmu")
            && msg.contains("`src`"),
        "{msg}"
    );
}

#[test]
fn malformed_ssd_xml_is_located() {
    let (err, msg) = system_error("malformed.ssd", &[]);
    assert!(matches!(err, SystemError::Ssp(_)), "{err:?}");
    assert!(
        msg.contains("malformed XML") && msg.contains("malformed.ssd:"),
        "{msg}"
    );
}

#[test]
fn bad_settings_name_the_variable() {
    let (_dir, path) = system_dir("chain.ssd", &["source", "gain", "sink"]);
    let system = System::load(&path).unwrap();
    let msg = system.parse_setting("gain.k=fast").unwrap_err().to_string();
    assert!(msg.contains("gain.k") && msg.contains("\"fast\""), "{msg}");
    let msg = system.parse_setting("gain.nope=1").unwrap_err().to_string();
    assert!(
        msg.contains("gain.nope") && msg.contains("no such variable"),
        "{msg}"
    );
    let msg = system.parse_setting("gain.y=1").unwrap_err().to_string();
    // The causality in the standard's spelling, not Rust's `Output`.
    assert!(
        msg.contains("gain.y") && msg.contains("causality output"),
        "{msg}"
    );
    let msg = system.parse_setting("nobody.k=1").unwrap_err().to_string();
    assert!(msg.contains("nobody.k") && msg.contains("src"), "{msg}");
}

#[test]
fn an_fmu_error_during_the_run_names_component_function_time_and_messages() {
    let system = System::load(&fmu("dahlquist")).unwrap();
    let set = system
        .parse_setting("dahlquist.fail.panic_in_step=true")
        .unwrap();
    let err = system
        .run(&RunOptions {
            stop: Some(1.0),
            step: Some(0.25),
            settings: vec![set],
            instance: quiet(),
            ..Default::default()
        })
        .unwrap_err();
    match &err {
        RunError::Fmi(FmiError::Call {
            instance,
            function,
            time,
            messages,
            ..
        }) => {
            assert_eq!(instance, "dahlquist");
            assert_eq!(*function, "fmi2DoStep");
            assert_eq!(*time, 0.0);
            assert!(messages.iter().any(|m| m.contains("panic")), "{messages:?}");
        }
        other => panic!("expected a call error, got {other:?}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains("fmi2DoStep")
            && msg.contains("fmi2Error")
            && msg.contains("t = 0 s")
            && msg.contains("dahlquist.fmu"),
        "{msg}"
    );
    // A parameter the unit refuses fails in initialisation, with its reason.
    let set = system.parse_setting("dahlquist.k=NaN").unwrap();
    let msg = system
        .run(&RunOptions {
            stop: Some(1.0),
            settings: vec![set],
            instance: quiet(),
            ..Default::default()
        })
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("fmi2SetReal") || msg.contains("Initialization"),
        "{msg}"
    );
}

#[test]
fn not_an_archive_and_a_missing_file_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let junk = dir.path().join("junk.fmu");
    std::fs::write(&junk, b"this is not a zip").unwrap();
    let msg = Fmu::load(&junk).unwrap_err().to_string();
    assert!(msg.contains("junk.fmu") && msg.contains("zip"), "{msg}");
    let msg = Fmu::load(&dir.path().join("absent.fmu"))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("absent.fmu"), "{msg}");
}
