//! Fuzzing the safe unzip (`master::archive::extract`, used for `.fmu` and `.ssp`): 2000
//! mutated archives (fixed seed) — random byte damage plus targeted rewrites of the zip
//! header fields (sizes, compression method, CRC, name lengths, file mode bits such as the
//! symbolic-link type, entry counts, offsets) of valid and hostile archives (path
//! traversal, symlinks, duplicate names, zip bombs with honest and lying sizes) — must each
//! give `Ok` or a typed `ArchiveError`, never a panic, and must never write outside the
//! extraction folder, create a symbolic link, or unpack more than the limits. The committed
//! corpus `tests/fuzz/corpus/zip/` is replayed: `good_*` extract, `bad_*` are refused.

#[path = "fuzz_mutations.rs"]
mod mutations;

use master::archive::{extract, ExtractLimits};
use mutations::{byte_mutation, corpus, mutate, runner, Mutation};
use proptest::collection::vec;
use proptest::prelude::*;
use std::cell::Cell;
use std::io::Write;

/// Small limits, so a bomb is stopped after 256 KiB (and 2000 cases write little to disk).
const LIMITS: ExtractLimits = ExtractLimits {
    max_archive_bytes: 16 << 20,
    max_entries: 64,
    max_entry_bytes: 256 << 10,
    max_total_bytes: 1 << 20,
};

/// A valid FMU-like archive written with the zip crate (deflated and stored entries,
/// folders).
fn fmu_like() -> Vec<u8> {
    let mut w = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let deflate = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    w.start_file("modelDescription.xml", deflate).unwrap();
    w.write_all(include_bytes!(
        "../../modelDescription/tests/data/dahlquist.xml"
    ))
    .unwrap();
    w.add_directory("binaries/linux64/", stored).unwrap();
    w.start_file("binaries/linux64/dahlquist.so", stored)
        .unwrap();
    w.write_all(&[0x7f, b'E', b'L', b'F', 2, 1, 1, 0]).unwrap();
    w.start_file("resources/table.csv", deflate).unwrap();
    w.write_all("t,x\n0,1\n1,2\n".repeat(50).as_bytes())
        .unwrap();
    w.finish().unwrap().into_inner()
}

/// Offsets of the little-endian fields worth rewriting: (signature, offset, width).
const FIELDS: &[(&[u8; 4], usize, usize)] = &[
    (b"PK\x03\x04", 8, 2),  // local: compression method
    (b"PK\x03\x04", 14, 4), // local: CRC-32
    (b"PK\x03\x04", 18, 4), // local: compressed size
    (b"PK\x03\x04", 22, 4), // local: uncompressed size
    (b"PK\x03\x04", 26, 2), // local: name length
    (b"PK\x03\x04", 28, 2), // local: extra length
    (b"PK\x01\x02", 10, 2), // central: compression method
    (b"PK\x01\x02", 20, 4), // central: compressed size
    (b"PK\x01\x02", 24, 4), // central: uncompressed size
    (b"PK\x01\x02", 28, 2), // central: name length
    (b"PK\x01\x02", 30, 2), // central: extra length
    (b"PK\x01\x02", 38, 4), // central: external attributes (file type and mode)
    (b"PK\x01\x02", 42, 4), // central: local header offset
    (b"PK\x05\x06", 8, 2),  // end record: entries on this disk
    (b"PK\x05\x06", 10, 2), // end record: entries in total
    (b"PK\x05\x06", 12, 4), // end record: central directory size
    (b"PK\x05\x06", 16, 4), // end record: central directory offset
];

/// Values that break readers.
const VALUES: &[u32] = &[
    0,
    1,
    0xFFFF,
    0xFFFF_FFFF,
    0x7FFF_FFFF,
    0x8000_0000,
    0xA1FF_0000, /* symlink 0o120777 << 16 */
    0x41ED_0000, /* dir */
    8,
    12,
    14,
    99,
];

#[derive(Clone, Debug)]
enum ZipMutation {
    Bytes(Mutation),
    /// Rewrite field `field` of the `nth` header of its kind with `value` (or a random one).
    Field {
        field: usize,
        nth: usize,
        value: Result<usize, u32>,
    },
    /// Rewrite the `nth` entry name (in the central directory) with a hostile name of the same
    /// length where possible.
    Name {
        nth: usize,
        which: usize,
    },
}

const NAMES: &[&str] = &["../", "/", "..\\", "C:", "./../", "a/../..", "\0", "//"];

fn zip_mutation() -> impl Strategy<Value = ZipMutation> {
    prop_oneof![
        2 => byte_mutation().prop_map(ZipMutation::Bytes),
        3 => (0..FIELDS.len(), 0usize..4, prop_oneof![(0..VALUES.len()).prop_map(Ok), any::<u32>().prop_map(Err)]).prop_map(|(field, nth, value)| ZipMutation::Field { field, nth, value }),
        1 => (0usize..4, 0..NAMES.len()).prop_map(|(nth, which)| ZipMutation::Name { nth, which }),
    ]
}

fn find_all(b: &[u8], sig: &[u8]) -> Vec<usize> {
    b.windows(sig.len())
        .enumerate()
        .filter(|(_, w)| *w == sig)
        .map(|(i, _)| i)
        .collect()
}

fn apply(b: &mut Vec<u8>, m: &ZipMutation) {
    match m {
        ZipMutation::Bytes(m) => mutations::apply(b, m),
        ZipMutation::Field { field, nth, value } => {
            let (sig, off, width) = FIELDS[*field];
            let at = find_all(b, sig);
            if at.is_empty() {
                return;
            }
            let p = at[nth % at.len()] + off;
            let v = match value {
                Ok(i) => VALUES[*i],
                Err(v) => *v,
            };
            if p + width <= b.len() {
                b[p..p + width].copy_from_slice(&v.to_le_bytes()[..width]);
            }
        }
        ZipMutation::Name { nth, which } => {
            let at = find_all(b, b"PK\x01\x02");
            if at.is_empty() {
                return;
            }
            let h = at[nth % at.len()];
            if h + 46 > b.len() {
                return;
            }
            let len = u16::from_le_bytes([b[h + 28], b[h + 29]]) as usize;
            let name = NAMES[*which].as_bytes();
            let n = len.min(name.len()).min(b.len().saturating_sub(h + 46));
            b[h + 46..h + 46 + n].copy_from_slice(&name[..n]);
        }
    }
}

/// Extracts `bytes` in a fresh sandbox and checks the safety properties whatever the
/// outcome. Returns whether the archive was accepted.
fn exercise(bytes: &[u8]) -> Result<bool, String> {
    let sandbox = tempfile::tempdir().map_err(|e| e.to_string())?;
    let archive = sandbox.path().join("in.zip");
    std::fs::write(&archive, bytes).map_err(|e| e.to_string())?;
    let dest = sandbox.path().join("dest");
    std::fs::create_dir(&dest).map_err(|e| e.to_string())?;
    let r = extract(&archive, &dest, &LIMITS);
    // Nothing but in.zip and dest/ in the sandbox; no links; at most the total limit.
    let mut top: Vec<String> = std::fs::read_dir(sandbox.path())
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    top.sort();
    if top != ["dest", "in.zip"] {
        return Err(format!("extraction wrote outside its folder: {top:?}"));
    }
    let mut total = 0u64;
    let mut stack = vec![dest.clone()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let meta = std::fs::symlink_metadata(e.path()).unwrap();
            if meta.file_type().is_symlink() {
                return Err(format!(
                    "a symbolic link was created: {}",
                    e.path().display()
                ));
            }
            if meta.is_dir() {
                stack.push(e.path());
            } else {
                total += meta.len();
            }
        }
    }
    if total > LIMITS.max_total_bytes {
        return Err(format!("{total} bytes unpacked, more than the limit"));
    }
    match r {
        Ok(files) => {
            for f in &files {
                if !dest.join(f).is_file() {
                    return Err(format!("reported file {} is missing", f.display()));
                }
            }
            Ok(true)
        }
        Err(e) => {
            let msg = e.to_string();
            if !msg.contains("in.zip") {
                return Err(format!("error does not name the archive: {msg}"));
            }
            Ok(false)
        }
    }
}

#[test]
fn mutated_archives_never_panic_or_escape() {
    let mut seeds = vec![fmu_like()];
    seeds.extend(corpus("zip").into_iter().map(|(_, b)| b));
    // Half the cases damage the valid archive, half any corpus archive.
    let strategy = (
        prop_oneof![Just(0usize), 0..seeds.len()],
        vec(zip_mutation(), 1..5),
    );
    let (accepted, total) = (Cell::new(0usize), Cell::new(0usize));
    let result = runner(0x5a).run(&strategy, |(i, ms)| {
        let mut b = seeds[i].clone();
        for m in &ms {
            apply(&mut b, m);
        }
        total.set(total.get() + 1);
        match exercise(&b) {
            Ok(true) => accepted.set(accepted.get() + 1),
            Ok(false) => {}
            Err(why) => return Err(TestCaseError::fail(why)),
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("fuzzing the archive extraction failed: {e}");
    }
    let (accepted, total) = (accepted.get(), total.get());
    println!("{total} mutated archives: {accepted} extracted within the limits, {} refused with typed errors; nothing escaped, no link, no panic", total - accepted);
    assert_eq!(total as u32, mutations::CASES);
    assert!(accepted > 0 && accepted < total);
}

#[test]
fn zip_corpus_replays_as_labelled() {
    let files = corpus("zip");
    assert!(files.len() >= 15);
    for (name, bytes) in &files {
        let ok = exercise(bytes).unwrap_or_else(|why| panic!("{name}: {why}"));
        assert_eq!(ok, name.starts_with("good_"), "{name}: accepted = {ok}");
    }
    // The seed archive of the fuzz target is itself accepted.
    assert_eq!(exercise(&fmu_like()), Ok(true));
    // Untouched mutations of it change nothing.
    assert_eq!(mutate(&fmu_like(), &[]), fmu_like());
    println!("{} corpus archives replayed", files.len());
}
