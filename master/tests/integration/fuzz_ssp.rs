//! Fuzzing the SSP reader: 2000 mutations (fixed seed) of valid `.ssd` and `.ssv` files
//! (bit flips, truncations, deleted and duplicated elements, huge numbers, deep nesting,
//! long values, invalid UTF-8, hostile tokens) must each give `Ok` or a typed
//! [`SspError`](master::ssp::SspError), never a panic or a stack overflow. The committed
//! corpus `tests/fuzz/corpus/ssp/` is replayed: `good_*` files are read, `bad_*` files are
//! refused (by the reader, or when the system is built from them).

use crate::fuzz_mutations as mutations;

use master::ssp::read::{parse_ssd, parse_ssv};
use mutations::{corpus, mutate, runner, xml_mutation};
use proptest::collection::vec;
use std::cell::Cell;
use std::path::Path;

fn data() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data"))
}

/// Seeds: every `.ssd` and `.ssv` of `master/tests/data` and the good corpus files.
fn seeds() -> Vec<(bool, Vec<u8>)> {
    let mut s: Vec<(bool, Vec<u8>)> = std::fs::read_dir(data())
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| matches!(p.extension().and_then(|e| e.to_str()), Some("ssd" | "ssv")))
        .map(|p| (p.extension().unwrap() == "ssv", std::fs::read(&p).unwrap()))
        .collect();
    s.sort();
    s.extend(
        corpus("ssp")
            .into_iter()
            .filter(|(n, _)| n.starts_with("good_"))
            .map(|(n, b)| (n.ends_with(".ssv"), b)),
    );
    s
}

/// Reads `bytes` as an `.ssv` or `.ssd` (the text path; non-UTF-8 is refused by the file
/// reader before parsing, so it is read lossily here to reach the parser). Returns whether
/// it was accepted.
fn exercise(ssv: bool, bytes: &[u8], base: &Path) -> bool {
    let text = String::from_utf8_lossy(bytes);
    let file = Path::new(if ssv { "fuzz.ssv" } else { "fuzz.ssd" });
    let r = if ssv {
        parse_ssv(&text, file).map(|_| ())
    } else {
        parse_ssd(&text, file, base).map(|_| ())
    };
    match r {
        Ok(()) => true,
        Err(e) => {
            let msg = e.to_string();
            // It names the file read (this one, or a parameter file it references).
            assert!(msg.contains(".ss"), "error does not name the file: {msg}");
            false
        }
    }
}

#[test]
fn mutated_ssp_files_never_panic() {
    let seeds = seeds();
    assert!(seeds.len() >= 10);
    let base = tempfile::tempdir().unwrap();
    let strategy = (0..seeds.len(), vec(xml_mutation(), 1..6));
    let (accepted, total) = (Cell::new(0usize), Cell::new(0usize));
    let result = runner(0x55).run(&strategy, |(i, ms)| {
        let (ssv, seed) = &seeds[i];
        total.set(total.get() + 1);
        if exercise(*ssv, &mutate(seed, &ms), base.path()) {
            accepted.set(accepted.get() + 1);
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("fuzzing the SSP reader failed: {e}");
    }
    let (accepted, total) = (accepted.get(), total.get());
    println!(
        "{total} mutated SSP files: {accepted} read, {} refused with typed errors, no panic",
        total - accepted
    );
    assert_eq!(total as u32, mutations::CASES);
    assert!(accepted > 0 && accepted < total);
}

#[test]
fn ssp_corpus_replays_as_labelled() {
    let files = corpus("ssp");
    assert!(files.len() >= 15, "corpus has only {} files", files.len());
    let dir = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fuzz/corpus/ssp"
    ));
    for (name, bytes) in &files {
        let ssv = name.ends_with(".ssv");
        let path = dir.join(name);
        // Through the file readers (UTF-8 and size checks included).
        let read = if ssv {
            parse_ssv(&String::from_utf8_lossy(bytes), &path).map(|_| None)
        } else {
            master::ssp::read::load_ssd(&path).map(Some)
        };
        if name.starts_with("good_") {
            assert!(read.is_ok(), "{name} should be read: {:?}", read.err());
            continue;
        }
        match read {
            Err(e) => assert!(
                e.to_string().contains(name.as_str()),
                "{name}: error does not name the file: {e}"
            ),
            // Read, but the system cannot be built from it (its sources are no FMUs).
            Ok(Some(structure)) => {
                let built = master::System::from_structure(structure);
                assert!(built.is_err(), "{name} should be refused");
            }
            Ok(None) => panic!("{name} should be refused"),
        }
    }
    println!("{} corpus files replayed", files.len());
}
