//! Fuzzing the model-description reader: 2000 mutations (fixed seed) of valid descriptions
//! (bit flips, truncations, deleted and duplicated elements, huge numbers, deep nesting,
//! long values, invalid UTF-8, hostile tokens) must each give `Ok` or a typed
//! [`ParseError`], never a panic; whatever is read must survive `validate` and a write /
//! re-read. The committed corpus `tests/fuzz/corpus/model_description/` is replayed:
//! `good_*` files are read and valid, `bad_*` files are refused.

#[path = "../../../master/tests/integration/fuzz_mutations.rs"]
mod mutations;

use model_description::ModelDescription;
use mutations::{corpus, mutate, runner, xml_mutation};
use proptest::collection::vec;
use std::cell::Cell;

fn seeds() -> Vec<Vec<u8>> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let mut s: Vec<Vec<u8>> = [
        "dahlquist.xml",
        "full.xml",
        "bouncing_ball.xml",
        "feedthrough.xml",
        "openmodelica_style.xml",
    ]
    .iter()
    .map(|f| std::fs::read(dir.join(f)).unwrap())
    .collect();
    s.extend(
        corpus("model_description")
            .into_iter()
            .filter(|(n, _)| n.starts_with("good_"))
            .map(|(_, b)| b),
    );
    s
}

/// Reads `bytes` the way an importer does; every `Ok` is validated, written and re-read.
/// Returns whether the file was accepted (read and valid).
fn exercise(bytes: &[u8]) -> bool {
    match ModelDescription::from_bytes(bytes) {
        Err(e) => {
            // The error is printable and names a position inside the input.
            let text = e.to_string();
            assert!(!text.is_empty() && e.offset <= bytes.len().max(1), "{text}");
            false
        }
        Ok(md) => {
            let valid = md.validate().is_ok();
            let xml = md.to_xml();
            let again = ModelDescription::from_xml(&xml);
            if valid {
                // A valid description must survive its own writer.
                let again =
                    again.unwrap_or_else(|e| panic!("written description does not read back: {e}"));
                assert_eq!(again.model_variables.len(), md.model_variables.len());
            }
            valid
        }
    }
}

#[test]
fn mutated_descriptions_never_panic() {
    let seeds = seeds();
    let strategy = (0..seeds.len(), vec(xml_mutation(), 1..6));
    let (accepted, total) = (Cell::new(0usize), Cell::new(0usize));
    let result = runner(0x4d).run(&strategy, |(i, ms)| {
        let bytes = mutate(&seeds[i], &ms);
        total.set(total.get() + 1);
        if exercise(&bytes) {
            accepted.set(accepted.get() + 1);
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("fuzzing the model-description reader failed: {e}");
    }
    let (accepted, total) = (accepted.get(), total.get());
    println!("{total} mutated descriptions: {accepted} still valid, {} refused with typed errors, no panic", total - accepted);
    assert_eq!(total as u32, mutations::CASES);
    assert!(
        accepted > 0 && accepted < total,
        "the mutations should break some but not all files"
    );
}

#[test]
fn corpus_replays_as_labelled() {
    let files = corpus("model_description");
    assert!(files.len() >= 20, "corpus has only {} files", files.len());
    for (name, bytes) in &files {
        let ok = exercise(bytes);
        if name.starts_with("good_") {
            assert!(
                ok,
                "{name} should be read and valid: {:?}",
                ModelDescription::from_bytes(bytes).map(|m| m.validate())
            );
        } else {
            assert!(!ok, "{name} should be refused");
        }
    }
    println!("{} corpus files replayed", files.len());
}
