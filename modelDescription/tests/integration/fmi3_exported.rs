//! The FMI 3.0 descriptions the workspace's own units export (`fmi-export`, packaged by
//! `cargo xtask package --fixtures --out target/fmu` as `target/fmu/*.fmi3.fmu`) are read
//! out of their archives and must be valid; each is compared with the 2.0 description of
//! the same unit, read by the 2.0 reader: the same model, units and number of scalar values.

use std::io::Read;
use std::path::PathBuf;

use model_description::*;

fn fmu_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target"));
    target.join("fmu")
}

fn description(archive: &std::path::Path) -> String {
    let file =
        std::fs::File::open(archive).unwrap_or_else(|e| panic!("{}: {e}", archive.display()));
    let mut zip =
        zip::ZipArchive::new(file).unwrap_or_else(|e| panic!("{}: {e}", archive.display()));
    let mut entry = zip
        .by_name("modelDescription.xml")
        .unwrap_or_else(|e| panic!("{}: modelDescription.xml: {e}", archive.display()));
    let mut text = String::new();
    entry.read_to_string(&mut text).unwrap();
    text
}

#[test]
fn the_units_fmi3_descriptions_are_valid_and_match_their_fmi2_twins() {
    let dir = fmu_dir();
    let mut archives: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e}; package the units first: cargo xtask package --fixtures --out target/fmu",
                dir.display()
            )
        })
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".fmi3.fmu"))
        .collect();
    archives.sort();
    assert!(
        !archives.is_empty(),
        "{} holds no *.fmi3.fmu: package the units first: cargo xtask package --fixtures --out target/fmu",
        dir.display()
    );
    for archive in &archives {
        let name = archive.display();
        let xml = description(archive);
        assert_eq!(sniff_fmi_version(&xml).unwrap(), "3.0", "{name}");
        let md = ModelDescription3::from_xml(&xml).unwrap_or_else(|e| panic!("{name}: {e}"));
        if let Err(violations) = md.validate() {
            let list: Vec<String> = violations
                .iter()
                .map(|v| format!("[{}] {v}", v.rule))
                .collect();
            panic!("{name}:\n{}", list.join("\n"));
        }
        let twin = archive.to_string_lossy().replace(".fmi3.fmu", ".fmu");
        let md2 = ModelDescription::from_xml(&description(twin.as_ref()))
            .unwrap_or_else(|e| panic!("{twin}: {e}"));
        assert_eq!(md.model_name, md2.model_name, "{name}");
        assert_eq!(md.unit_definitions, md2.unit_definitions, "{name}");
        let values: u64 = md
            .model_variables
            .iter()
            .filter(|v| v.causality != Causality3::Independent)
            .map(|v| md.shape(v).unwrap().iter().product::<u64>())
            .sum();
        assert_eq!(
            values,
            md2.model_variables.len() as u64,
            "{name}: scalar values"
        );
        let outputs2 = md2
            .model_variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count() as u64;
        let outputs3: u64 = md
            .model_structure
            .outputs
            .iter()
            .map(|u| {
                md.shape(md.variable_by_ref(u.value_reference).unwrap())
                    .unwrap()
                    .iter()
                    .product::<u64>()
            })
            .sum();
        assert_eq!(outputs3, outputs2, "{name}: output values");
    }
    eprintln!("{} FMI 3.0 descriptions valid", archives.len());
}
