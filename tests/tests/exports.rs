//! The export layer's binary contract: every unit library exports the 34 FMI 2.0
//! Co-Simulation functions and the model-description symbol, and the descriptions it carries
//! are what its `.fmu` (FMI 2.0) and `.fmi3.fmu` (FMI 3.0) hold.

use fmi_export::abi::{CO_SIMULATION_FUNCTIONS, MODEL_DESCRIPTION_SYMBOL};
use gust_uq_tests::{fmu, release_library};
use std::io::Read;

fn exported(lib: &libloading::Library, name: &str) -> bool {
    // SAFETY: only the address is looked up; nothing is called.
    unsafe { lib.get::<*const ()>(name.as_bytes()).is_ok() }
}

#[test]
fn dahlquist_exports_all_34_functions() {
    let path = release_library("dahlquist");
    // SAFETY: loading the workspace's own test unit.
    let lib = unsafe { libloading::Library::new(&path) }.unwrap();
    assert_eq!(CO_SIMULATION_FUNCTIONS.len(), 34);
    let missing: Vec<_> = CO_SIMULATION_FUNCTIONS
        .iter()
        .filter(|f| !exported(&lib, f))
        .collect();
    assert!(
        missing.is_empty(),
        "{} does not export {missing:?}",
        path.display()
    );
    assert!(exported(&lib, MODEL_DESCRIPTION_SYMBOL));
    // A symbol that is not there is reported as missing (the check can fail).
    assert!(!exported(&lib, "fmi2NoSuchFunction"));
}

/// The `modelDescription.xml` of `archive`, after checking that it holds `entries` and that
/// every entry has forward slashes and a standard compression method.
fn archive_xml(archive: &std::path::Path, entries: &[&str]) -> String {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(archive).unwrap()).unwrap();
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    for name in entries {
        assert!(
            zip.by_name(name).is_ok(),
            "{name} missing in {}",
            archive.display()
        );
    }
    for i in 0..zip.len() {
        let f = zip.by_index(i).unwrap();
        assert!(!f.name().contains('\\'), "backslash in {}", f.name());
        assert!(matches!(
            f.compression(),
            zip::CompressionMethod::Stored | zip::CompressionMethod::Deflated
        ));
    }
    xml
}

#[test]
fn the_fmu_holds_the_description_of_its_binary() {
    let xml = archive_xml(
        &fmu("dahlquist"),
        &[
            "binaries/linux64/dahlquist.so",
            "documentation/index.html",
            "resources/",
        ],
    );
    let embedded = pack::embedded_description(&release_library("dahlquist")).unwrap();
    assert_eq!(xml, embedded);
    let md = model_description::ModelDescription::from_xml(&xml).unwrap();
    md.validate().unwrap();
    // The GUID is the hash of the description written without it.
    let mut blank = md.clone();
    blank.guid = String::new();
    assert_eq!(md.guid, fmi_export::guid_of(&blank.to_xml()));
}

#[test]
fn the_fmi3_fmu_holds_its_binary_and_description_and_the_token_is_its_hash() {
    let archive = fmu("dahlquist.fmi3");
    let xml = archive_xml(
        &archive,
        &[
            "binaries/x86_64-linux/dahlquist.so",
            "documentation/index.html",
            "resources/",
        ],
    );
    let library = release_library("dahlquist");
    assert_eq!(xml, pack::embedded_description_fmi3(&library).unwrap());
    let rest = xml.split("instantiationToken=\"").nth(1).unwrap();
    let token = &rest[..rest.find('"').unwrap()];
    let without = xml.replace(&format!(" instantiationToken=\"{token}\""), "");
    assert_ne!(without, xml);
    assert_eq!(token, fmi_export::guid_of(&without));
    // Another description (the 2.0 one) gives another token.
    let fmi2 = pack::embedded_description(&library).unwrap();
    assert_ne!(token, fmi_export::guid_of(&fmi2));
    let zip = zip::ZipArchive::new(std::fs::File::open(&archive).unwrap()).unwrap();
    assert!(zip
        .index_for_name("binaries/linux64/dahlquist.so")
        .is_none());
}
