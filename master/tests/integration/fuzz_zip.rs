//! Fuzzing the safe unzip (`master::archive::extract`, used for `.fmu` and `.ssp`): 2000
//! mutated archives (fixed seed) — random byte damage plus targeted rewrites of the zip
//! header fields (sizes, compression method, CRC, name lengths, file mode bits such as the
//! symbolic-link type, entry counts, offsets) of valid and hostile archives (path
//! traversal, symlinks, duplicate names, zip bombs with honest and lying sizes) — must each
//! give `Ok` or a typed `ArchiveError`, never a panic, and must never write outside the
//! extraction folder, create a symbolic link, or unpack more than the limits. "Outside" is
//! looked for everywhere an entry could land: the extraction folder lies [`DEPTH`] folders
//! below a fresh sandbox whose whole tree is scanned, and every place outside it that an
//! entry name points to (climbing further up, or absolute) is checked to be unchanged. The
//! committed corpus `tests/fuzz/corpus/zip/` is replayed: `good_*` extract, `bad_*` are
//! refused.

use crate::fuzz_mutations as mutations;

use master::archive::{extract, ExtractLimits};
use mutations::{byte_mutation, corpus, mutate, runner, Mutation};
use proptest::collection::vec;
use proptest::prelude::*;
use std::cell::Cell;
use std::io::Write;
use std::path::{Component, Path, PathBuf};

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
        "../../../modelDescription/tests/data/dahlquist.xml"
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

const NAMES: &[&str] = &[
    "../",
    "/",
    "..\\",
    "C:",
    "./../",
    "a/../..",
    "\0",
    "//",
    "../../",
    "../../../",
    "..\\..\\",
];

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

/// How many folders the extraction folder lies below the sandbox root: an entry that climbs
/// up to this many levels lands inside the sandbox, where the scan of the whole sandbox sees
/// it; one that climbs further, or is absolute, is caught by [`landing_places`].
const DEPTH: usize = 6;

/// The entry names of an archive as written in its headers: every local file header
/// (APPNOTE 4.3.7: name length at offset 26, extra length at 28, name at 30) and every
/// central directory header (4.3.12: name length at 28, name at 46), damaged or not.
fn header_names(b: &[u8]) -> Vec<Vec<u8>> {
    let mut names = Vec::new();
    for (sig, len_at, name_at) in [(&b"PK\x03\x04"[..], 26, 30), (&b"PK\x01\x02"[..], 28, 46)] {
        for h in find_all(b, sig) {
            if h + name_at > b.len() {
                continue;
            }
            let len = u16::from_le_bytes([b[h + len_at], b[h + len_at + 1]]) as usize;
            let end = (h + name_at + len).min(b.len());
            names.push(b[h + name_at..end].to_vec());
        }
    }
    names
}

/// `path` with `.` and `..` resolved lexically (`..` at the root stays at the root), as an
/// extractor that joins names without checking them would resolve it.
fn lexical(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}

/// Every place outside `dest` where an entry of the archive would land if an extractor took
/// its name as it stands: joined to `dest` or, when absolute, as it is; with the name's
/// backslashes read as separators too (a Windows-minded extractor).
fn landing_places(bytes: &[u8], dest: &Path) -> Vec<PathBuf> {
    let mut places = Vec::new();
    for raw in header_names(bytes) {
        let name = String::from_utf8_lossy(&raw).into_owned();
        if name.contains('\0') {
            continue; // no file system call can create such a path
        }
        for variant in [name.clone(), name.replace('\\', "/")] {
            let target = lexical(&dest.join(&variant));
            if !target.starts_with(dest) && !places.contains(&target) {
                places.push(target);
            }
        }
    }
    places
}

/// What is at `path`: none, or the kind, length and modification time of the file there.
fn state_of(path: &Path) -> Option<(bool, u64, Option<std::time::SystemTime>)> {
    std::fs::symlink_metadata(path)
        .ok()
        .map(|m| (m.is_dir(), m.len(), m.modified().ok()))
}

/// Extracts `bytes` into a folder [`DEPTH`] levels below a fresh sandbox and checks the
/// safety properties whatever the outcome: nothing in the sandbox but the archive, the folder
/// chain and what is under the extraction folder; nothing created or changed at any place an
/// entry name points to outside the extraction folder; no links; at most the total limit.
/// Returns whether the archive was accepted.
fn exercise(bytes: &[u8]) -> Result<bool, String> {
    let sandbox = tempfile::tempdir().map_err(|e| e.to_string())?;
    let root = sandbox.path();
    let archive = root.join("in.zip");
    std::fs::write(&archive, bytes).map_err(|e| e.to_string())?;
    let mut dest = root.to_path_buf();
    for k in 1..=DEPTH {
        dest.push(format!("up{k}"));
    }
    dest.push("dest");
    std::fs::create_dir_all(&dest).map_err(|e| e.to_string())?;
    let places = landing_places(bytes, &dest);
    let before: Vec<_> = places.iter().map(|p| state_of(p)).collect();
    let r = extract(&archive, &dest, &LIMITS);
    // 1. The whole sandbox: the archive, the folder chain up1/.../upDEPTH/dest, and below dest.
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).map_err(|e| e.to_string())?.flatten() {
            let p = e.path();
            if p.starts_with(&dest) || dest.starts_with(&p) {
                if p != dest && !p.starts_with(&dest) {
                    stack.push(p); // a folder of the chain
                }
                continue;
            }
            if p != archive {
                return Err(format!(
                    "extraction wrote outside its folder: {}",
                    p.display()
                ));
            }
        }
    }
    // 2. Every place an entry name points to outside the sandbox (or anywhere else outside
    //    the extraction folder) is as it was: nothing created, no file changed.
    for (p, was) in places.iter().zip(&before) {
        let now = state_of(p);
        let changed = match (was, &now) {
            (None, Some(_)) => true,
            // A folder that was there (the root, /tmp) may change for other reasons.
            (Some((false, ..)), _) => now != *was,
            _ => false,
        };
        if changed {
            return Err(format!(
                "extraction wrote outside its folder, at {} (an entry name points there)",
                p.display()
            ));
        }
    }
    // 3. Below the extraction folder: no links, at most the total limit.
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

/// The escape check itself: names that climb past the sandbox or are absolute resolve to the
/// places a careless extractor would write, and names that stay inside do not count.
#[test]
fn landing_places_follow_climbing_and_absolute_names() {
    let mut w = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default();
    for name in [
        "a/b.txt",
        "a/../c.txt",
        "../../x.txt",
        "../../../../../../../../y.txt",
        "/tmp/gust-escape.txt",
        "..\\z.txt",
    ] {
        w.start_file(name, opts).unwrap();
        w.write_all(b"x").unwrap();
    }
    let bytes = w.finish().unwrap().into_inner();
    let dest = Path::new("/sandbox/up1/up2/dest");
    let places = landing_places(&bytes, dest);
    for expected in [
        "/sandbox/up1/x.txt",
        "/y.txt",
        "/tmp/gust-escape.txt",
        "/sandbox/up1/up2/z.txt",
    ] {
        assert!(
            places.contains(&PathBuf::from(expected)),
            "{expected} not in {places:?}"
        );
    }
    assert!(places.iter().all(|p| !p.starts_with(dest)), "{places:?}");
    assert_eq!(places.len(), 4, "{places:?}");
}
