//! The safe unzip at its edges (`master::archive::extract`): every limit is inclusive (an
//! archive exactly at each limit extracts, one byte or entry less refuses it), and a
//! duplicate entry name is seen also in an archive larger than the 64 KiB tail the
//! end-of-central-directory record is searched in.

use crate::common;

use master::archive::{extract, ArchiveError, ExtractLimits};
use std::io::Write;

/// Two files of 1000 and 500 bytes and a folder, deflated.
fn small_archive(path: &std::path::Path) {
    common::write_zip(
        path,
        &[
            ("a.txt".to_string(), vec![b'a'; 1000]),
            ("b/".to_string(), Vec::new()),
            ("b/c.txt".to_string(), vec![b'c'; 500]),
        ],
    );
}

#[test]
fn every_limit_is_inclusive() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("a.zip");
    small_archive(&p);
    let len = std::fs::metadata(&p).unwrap().len();
    let exact = ExtractLimits {
        max_archive_bytes: len,
        max_entries: 3,
        max_entry_bytes: 1000,
        max_total_bytes: 1500,
    };
    let out = tempfile::tempdir().unwrap();
    let mut written = extract(&p, out.path(), &exact).unwrap();
    written.sort();
    assert_eq!(written, [std::path::Path::new("a.txt"), "b/c.txt".as_ref()]);
    assert_eq!(
        std::fs::read(out.path().join("b/c.txt")).unwrap(),
        [b'c'; 500]
    );
    for (what, limits) in [
        (
            "archive bytes",
            ExtractLimits {
                max_archive_bytes: len - 1,
                ..exact
            },
        ),
        (
            "entries",
            ExtractLimits {
                max_entries: 2,
                ..exact
            },
        ),
        (
            "entry bytes",
            ExtractLimits {
                max_entry_bytes: 999,
                ..exact
            },
        ),
        (
            "total bytes",
            ExtractLimits {
                max_total_bytes: 1499,
                ..exact
            },
        ),
    ] {
        let out = tempfile::tempdir().unwrap();
        let r = extract(&p, out.path(), &limits);
        assert!(
            matches!(r, Err(ArchiveError::TooLarge { .. })),
            "{what}: {r:?}"
        );
        assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 0, "{what}");
    }
}

#[test]
fn a_duplicate_name_is_refused_in_an_archive_larger_than_the_searched_tail() {
    // a.txt, 200 KiB of stored incompressible bytes, b.txt; then b.txt renamed a.txt in
    // every header (same length), so the zip reader sees two names for three entries.
    let mut w = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    w.start_file("a.txt", stored).unwrap();
    w.write_all(b"first").unwrap();
    w.start_file("pad.bin", stored).unwrap();
    let mut x = 0x9E37_79B9_7F4A_7C15u64;
    let pad: Vec<u8> = (0..200 * 1024)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x as u8
        })
        .collect();
    w.write_all(&pad).unwrap();
    w.start_file("b.txt", stored).unwrap();
    w.write_all(b"second").unwrap();
    let mut bytes = w.finish().unwrap().into_inner();
    assert!(bytes.len() > 2 * (22 + 65535));
    assert_eq!(common::replace_bytes(&mut bytes, b"b.txt", b"a.txt"), 2);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("dup.zip");
    std::fs::write(&p, &bytes).unwrap();
    let out = tempfile::tempdir().unwrap();
    let r = extract(&p, out.path(), &ExtractLimits::default());
    // Copies whose contents differ are refused naming the entry (byte-identical ones would
    // be accepted with a warning, `duplicate_entries.rs`).
    match r {
        Err(ArchiveError::DuplicateEntry { entry, why, .. }) => {
            assert_eq!(entry, "a.txt");
            assert!(why.contains("differ"), "{why}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 0);
}
