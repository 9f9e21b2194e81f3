//! Size, count and depth limits on untrusted input: each is refused with an error naming
//! the file and the limit, before the input is built in memory.
//! * archives (`ExtractLimits`, defaults 2 GiB file, 4096 entries, 1 GiB per entry, 4 GiB
//!   total; decompressed bytes are counted, so lying headers do not help),
//! * `modelDescription.xml`: 64 MiB, 1 000 000 variables, 64 levels, 1 MiB attributes,
//! * SSP files: 64 MiB, 1 000 000 elements, 64 levels, 1 MiB attributes.

use master::archive::{extract, ArchiveError, ExtractLimits};
use master::ImportError;
use model_description::ModelDescription;
use std::io::Write;
use std::path::{Path, PathBuf};

fn zip_of(entries: &[(&str, Vec<u8>)]) -> Vec<u8> {
    let mut w = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let o = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for (name, data) in entries {
        w.start_file(*name, o).unwrap();
        w.write_all(data).unwrap();
    }
    w.finish().unwrap().into_inner()
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn too_large(r: Result<Vec<PathBuf>, ArchiveError>) -> (String, u64, u64) {
    match r {
        Err(ArchiveError::TooLarge {
            what, size, limit, ..
        }) => (what, size, limit),
        other => panic!("expected TooLarge, got {other:?}"),
    }
}

fn dir_bytes(d: &Path) -> u64 {
    let mut total = 0;
    for e in std::fs::read_dir(d).unwrap().flatten() {
        let m = e.metadata().unwrap();
        total += if m.is_dir() {
            dir_bytes(&e.path())
        } else {
            m.len()
        };
    }
    total
}

#[test]
fn archive_limits_are_enforced_and_named() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let dest = tempfile::tempdir().unwrap();
    let defaults = ExtractLimits::default();
    assert_eq!(
        (
            defaults.max_archive_bytes,
            defaults.max_entries,
            defaults.max_entry_bytes,
            defaults.max_total_bytes
        ),
        (2 << 30, 4096, 1 << 30, 4 << 30)
    );

    // The archive file: a sparse 2 GiB + 1 byte file is refused from its size alone.
    let big = d.join("big.fmu");
    std::fs::File::create(&big)
        .unwrap()
        .set_len((2u64 << 30) + 1)
        .unwrap();
    let err = extract(&big, dest.path(), &defaults).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("big.fmu")
            && msg.contains("the archive file")
            && msg.contains("limit of 2147483648 bytes"),
        "{msg}"
    );

    // Entries: 4097 tiny entries against the default 4096.
    let many: Vec<(String, Vec<u8>)> = (0..4097).map(|i| (format!("f{i}"), vec![b'x'])).collect();
    let many_ref: Vec<(&str, Vec<u8>)> =
        many.iter().map(|(n, b)| (n.as_str(), b.clone())).collect();
    let p = write(d, "many.fmu", &zip_of(&many_ref));
    let (what, size, limit) = too_large(extract(&p, dest.path(), &defaults));
    assert_eq!(
        (what.as_str(), size, limit),
        ("the number of entries", 4097, 4096)
    );

    // One entry (declared size) and the total, with small limits.
    let small = ExtractLimits {
        max_archive_bytes: 1 << 30,
        max_entries: 64,
        max_entry_bytes: 1 << 20,
        max_total_bytes: 3 << 20,
    };
    let p = write(
        d,
        "entry.fmu",
        &zip_of(&[("resources/big.bin", vec![7u8; (1 << 20) + 1])]),
    );
    let (what, size, limit) = too_large(extract(&p, dest.path(), &small));
    assert_eq!(
        (what.as_str(), size, limit),
        ("entry \"resources/big.bin\"", (1 << 20) + 1, 1 << 20)
    );
    let four: Vec<(String, Vec<u8>)> = (0..4)
        .map(|i| (format!("part{i}.bin"), vec![1u8; 1 << 20]))
        .collect();
    let four_ref: Vec<(&str, Vec<u8>)> =
        four.iter().map(|(n, b)| (n.as_str(), b.clone())).collect();
    let p = write(d, "total.fmu", &zip_of(&four_ref));
    let (what, size, limit) = too_large(extract(&p, dest.path(), &small));
    assert_eq!(
        (what.as_str(), size, limit),
        ("the unpacked archive", 4 << 20, 3 << 20)
    );
}

#[test]
fn a_zip_bomb_with_lying_sizes_is_stopped_at_the_limit() {
    // 8 MiB of zeros whose headers claim 100 bytes (tests/fuzz/corpus/zip/bad_bomb_lying_sizes.zip).
    let bomb = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/fuzz/corpus/zip/bad_bomb_lying_sizes.zip");
    let compressed = std::fs::metadata(&bomb).unwrap().len();
    let dest = tempfile::tempdir().unwrap();
    let limits = ExtractLimits {
        max_archive_bytes: 1 << 30,
        max_entries: 64,
        max_entry_bytes: 1 << 20,
        max_total_bytes: 4 << 20,
    };
    let r = extract(&bomb, dest.path(), &limits);
    let written = dir_bytes(dest.path());
    let msg = match r {
        // Either the zip reader notices the lie, or the byte count stops it at the limit.
        Err(ArchiveError::TooLarge {
            ref what, limit, ..
        }) => {
            assert!(what.contains("decompressed") && limit == 1 << 20, "{what}");
            r.unwrap_err().to_string()
        }
        Err(e @ ArchiveError::Zip { .. }) => e.to_string(),
        other => panic!("the bomb was not stopped: {other:?}"),
    };
    assert!(msg.contains("bad_bomb_lying_sizes.zip"), "{msg}");
    assert!(
        written <= (1 << 20) + (64 << 10),
        "{written} bytes written before stopping"
    );
    println!(
        "bomb of {compressed} bytes (8 MiB inflated) stopped after {written} bytes on disk: {msg}"
    );
}

/// A copy of the dahlquist FMU whose modelDescription.xml is `xml`.
fn fmu_with_description(dir: &Path, xml: &str) -> PathBuf {
    let fmu = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fmu/dahlquist.fmu");
    assert!(fmu.is_file(), "run `cargo xtask package --fixtures` first");
    let mut src = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
    let mut entries = Vec::new();
    for i in 0..src.len() {
        let mut e = src.by_index(i).unwrap();
        if e.is_dir() {
            continue;
        }
        let mut data = Vec::new();
        std::io::Read::read_to_end(&mut e, &mut data).unwrap();
        let name = e.name().to_string();
        entries.push((
            name.clone(),
            if name == "modelDescription.xml" {
                xml.as_bytes().to_vec()
            } else {
                data
            },
        ));
    }
    let refs: Vec<(&str, Vec<u8>)> = entries
        .iter()
        .map(|(n, b)| (n.as_str(), b.clone()))
        .collect();
    write(dir, "hostile.fmu", &zip_of(&refs))
}

fn dahlquist_xml() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/tests/data/dahlquist.xml"),
    )
    .unwrap()
}

fn with_vendor_nesting(depth: usize) -> String {
    dahlquist_xml().replacen(
        "<ModelVariables>",
        &format!(
            "<VendorAnnotations><Tool name=\"t\">{}{}</Tool></VendorAnnotations><ModelVariables>",
            "<d>".repeat(depth),
            "</d>".repeat(depth)
        ),
        1,
    )
}

#[test]
fn model_description_limits() {
    // Depth: the root, VendorAnnotations and Tool are 3 levels; 61 more reach 64.
    assert!(ModelDescription::from_xml(&with_vendor_nesting(61)).is_ok());
    let e = ModelDescription::from_xml(&with_vendor_nesting(62))
        .unwrap_err()
        .to_string();
    assert!(e.contains("nested deeper than 64 levels"), "{e}");
    // Very deep: refused in linear time, no stack overflow.
    let e = ModelDescription::from_xml(&with_vendor_nesting(200_000))
        .unwrap_err()
        .to_string();
    assert!(e.contains("nested deeper than 64 levels"), "{e}");
    // Through the importer, the error names the FMU.
    let tmp = tempfile::tempdir().unwrap();
    let fmu = fmu_with_description(tmp.path(), &with_vendor_nesting(100));
    let err = master::Fmu::load(&fmu).unwrap_err();
    assert!(matches!(err, ImportError::Description { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(
        msg.contains("hostile.fmu") && msg.contains("64 levels"),
        "{msg}"
    );

    // A 2 MiB attribute value.
    let xml = dahlquist_xml().replacen(
        "modelName=\"",
        &format!("description=\"{}\" modelName=\"", "x".repeat(2 << 20)),
        1,
    );
    let e = ModelDescription::from_xml(&xml).unwrap_err();
    assert_eq!(e.attribute.as_deref(), Some("description"));
    assert!(e.to_string().contains("at most 1 MiB"), "{e}");

    // More than 1 000 000 variables: refused by a scan, before any is built.
    let head = "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\"><CoSimulation modelIdentifier=\"m\"/><ModelVariables>";
    // (without its type child: the count is refused before any variable is read)
    let var = "<ScalarVariable name=\"v\" valueReference=\"0\"/>";
    let mut xml = String::with_capacity(head.len() + var.len() * 1_000_001 + 64);
    xml.push_str(head);
    for _ in 0..1_000_001 {
        xml.push_str(var);
    }
    xml.push_str("</ModelVariables><ModelStructure/></fmiModelDescription>");
    assert!(xml.len() < 64 << 20);
    let e = ModelDescription::from_xml(&xml).unwrap_err().to_string();
    assert!(e.contains("more than 1000000 ScalarVariable"), "{e}");

    // Larger than 64 MiB.
    let mut xml = dahlquist_xml();
    xml.push_str(&" ".repeat((64 << 20) + 1 - xml.len() + 1));
    let e = ModelDescription::from_xml(&xml).unwrap_err().to_string();
    assert!(
        e.contains("more than the limit of 67108864 bytes (64 MiB)"),
        "{e}"
    );
}

fn chain_ssd() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/chain.ssd"))
        .unwrap()
}

#[test]
fn ssp_limits() {
    let tmp = tempfile::tempdir().unwrap();
    let parse = |text: &str| {
        master::ssp::parse_ssd(text, Path::new("hostile.ssd"), tmp.path())
            .map(|_| ())
            .unwrap_err()
            .to_string()
    };
    // Depth: SystemStructureDescription, System, Elements are 3 levels; 62 more exceed 64.
    let nested = |n: usize| {
        chain_ssd().replacen(
            "<ssd:Elements>",
            &format!("<ssd:Elements>{}{}", "<x>".repeat(n), "</x>".repeat(n)),
            1,
        )
    };
    let e = parse(&nested(62));
    assert!(
        e.contains("hostile.ssd") && e.contains("nested deeper than 64 levels"),
        "{e}"
    );
    let e = parse(&nested(200_000));
    assert!(e.contains("nested deeper than 64 levels"), "{e}");
    // A 2 MiB attribute.
    let e = parse(&chain_ssd().replacen(
        "name=\"chain\">",
        &format!("name=\"{}\">", "c".repeat(2 << 20)),
        1,
    ));
    assert!(
        e.contains("hostile.ssd") && e.contains("more than the limit of 1048576 bytes (1 MiB)"),
        "{e}"
    );
    // More than 1 000 000 elements (flat).
    let e = parse(&chain_ssd().replacen(
        "<ssd:Elements>",
        &format!("<ssd:Elements>{}", "<x/>".repeat(1_000_001)),
        1,
    ));
    assert!(e.contains("more than 1000000 elements"), "{e}");
    // A 64 MiB + 1 byte file (sparse) is refused from its size, before it is read.
    let big = tmp.path().join("big.ssd");
    std::fs::File::create(&big)
        .unwrap()
        .set_len((64 << 20) + 1)
        .unwrap();
    let e = master::ssp::load_ssd(&big)
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("big.ssd") && e.contains("more than the limit of 67108864 bytes (64 MiB)"),
        "{e}"
    );
}
