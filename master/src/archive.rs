//! Safe extraction of zip archives (`.fmu`, FMI 2.0.2 section 2.3; `.ssp`, SSP 1.0 section 8).
//!
//! An archive written by someone else is untrusted input. Every entry is checked before a
//! byte is written: its name must be a relative path that stays inside the extraction
//! folder (no absolute path, no drive letter, no `..` component, no NUL, no backslash
//! tricks), it must be a regular file or a folder (no symbolic links), and the sizes must
//! stay within [`ExtractLimits`]. Sizes are enforced on the bytes actually decompressed, not on
//! the sizes the archive claims, so a "zip bomb" with lying headers is stopped as well.
//! Two entries with the same path (after dropping `.` components) are refused: the second
//! would silently replace the first.

use std::fs;
use std::io::{Read, Write};
use std::path::{Component, Path, PathBuf};

/// Limits on what an archive may unpack to.
///
/// The defaults (4096 entries, 1 GiB per entry, 4 GiB in total, archive file at most 2 GiB)
/// are far above any FMU of this project (a few MiB) and far below what would fill a disk.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExtractLimits {
    /// Largest archive file accepted \[bytes\].
    pub max_archive_bytes: u64,
    /// Most entries (files and folders) accepted.
    pub max_entries: usize,
    /// Largest uncompressed size of one entry \[bytes\].
    pub max_entry_bytes: u64,
    /// Largest uncompressed size of all entries together \[bytes\].
    pub max_total_bytes: u64,
}

impl Default for ExtractLimits {
    fn default() -> Self {
        ExtractLimits {
            max_archive_bytes: 2 << 30,
            max_entries: 4096,
            max_entry_bytes: 1 << 30,
            max_total_bytes: 4 << 30,
        }
    }
}

/// Why an archive was refused.
#[derive(Debug, thiserror::Error)]
pub enum ArchiveError {
    /// Reading the archive or writing the extracted files failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder the failed operation was on.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Writing an extracted entry failed (for example a file and a folder of the same name).
    #[error("{archive}: cannot unpack entry {entry:?} to {path}: {source}")]
    Write {
        /// The archive being unpacked.
        archive: PathBuf,
        /// The entry's name in the archive.
        entry: String,
        /// Where it was to be written.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not a readable zip archive.
    #[error("{archive}: not a readable zip archive: {why}")]
    Zip {
        /// The archive being unpacked.
        archive: PathBuf,
        /// The zip reader's message.
        why: String,
    },
    /// An entry whose name or kind could write outside the extraction folder.
    #[error("{archive}: entry {entry:?} is refused: {why}")]
    UnsafeEntry {
        /// The archive being unpacked.
        archive: PathBuf,
        /// The entry's name in the archive.
        entry: String,
        /// What makes it unsafe (absolute path, `..`, symbolic link, ...).
        why: &'static str,
    },
    /// The archive, an entry or the total is larger than the limits allow.
    #[error("{archive}: {what} is {size} bytes, more than the limit of {limit} bytes")]
    TooLarge {
        /// The archive being unpacked.
        archive: PathBuf,
        /// What is too large: the archive file, the number of entries, an entry, the total.
        what: String,
        /// Its size \[bytes\] (for the number of entries, the count).
        size: u64,
        /// The limit of [`ExtractLimits`] it exceeds, in the same unit.
        limit: u64,
    },
}

/// Checks one entry name: a relative path of normal components only. Returns the relative
/// path to create, or why the name is refused.
pub fn safe_entry_path(name: &str) -> Result<PathBuf, &'static str> {
    if name.is_empty() {
        return Err("empty name");
    }
    if name.contains('\0') {
        return Err("the name contains a NUL byte");
    }
    if name.contains('\\') {
        return Err("the name contains a backslash (zip names use forward slashes; a backslash may be a Windows path separator)");
    }
    if name.starts_with('/') {
        return Err("absolute path");
    }
    if name.len() >= 2 && name.as_bytes()[1] == b':' {
        return Err("the name starts with a drive letter");
    }
    let mut out = PathBuf::new();
    for part in Path::new(name).components() {
        match part {
            Component::Normal(p) => out.push(p),
            Component::CurDir => {}
            Component::ParentDir => {
                return Err("the path contains `..`, which could leave the extraction folder")
            }
            Component::RootDir | Component::Prefix(_) => return Err("absolute path"),
        }
    }
    if out.as_os_str().is_empty() {
        return Err("the name has no file component");
    }
    Ok(out)
}

/// The entry count of the end-of-central-directory record (APPNOTE 4.3.16), when the
/// archive has a plain (not ZIP64) one; the zip reader merges entries of the same name, so
/// this is how duplicates are seen.
fn listed_entries(archive: &Path) -> Option<u64> {
    use std::io::{Seek, SeekFrom};
    let mut f = fs::File::open(archive).ok()?;
    let len = f.metadata().ok()?.len();
    // The record is 22 bytes plus a comment of at most 65535 bytes.
    let tail = len.min(22 + 65535);
    f.seek(SeekFrom::Start(len - tail)).ok()?;
    let mut buf = Vec::with_capacity(tail as usize);
    f.take(tail).read_to_end(&mut buf).ok()?;
    let at = buf.windows(4).rposition(|w| w == b"PK\x05\x06")?;
    let rec = buf.get(at..at + 22)?;
    let total = u16::from_le_bytes([rec[10], rec[11]]);
    // 0xFFFF means the count is in a ZIP64 record: leave that to the zip reader.
    (total != 0xFFFF).then_some(total as u64)
}

/// Extracts `archive` into the existing folder `dest`, refusing unsafe entries and
/// anything beyond `limits`. Nothing outside `dest` is ever written. Returns the relative
/// paths of the files written.
pub fn extract(
    archive: &Path,
    dest: &Path,
    limits: &ExtractLimits,
) -> Result<Vec<PathBuf>, ArchiveError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| ArchiveError::Io { path, source }
    };
    let meta = fs::metadata(archive).map_err(io(archive))?;
    if meta.len() > limits.max_archive_bytes {
        return Err(ArchiveError::TooLarge {
            archive: archive.into(),
            what: "the archive file".into(),
            size: meta.len(),
            limit: limits.max_archive_bytes,
        });
    }
    let file = fs::File::open(archive).map_err(io(archive))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| ArchiveError::Zip {
        archive: archive.into(),
        why: e.to_string(),
    })?;
    if let Some(listed) = listed_entries(archive) {
        if listed != zip.len() as u64 {
            return Err(ArchiveError::Zip {
                archive: archive.into(),
                why: format!("the central directory lists {listed} entries but only {} distinct names: duplicate entry names are refused (one would silently replace another)", zip.len()),
            });
        }
    }
    if zip.len() > limits.max_entries {
        return Err(ArchiveError::TooLarge {
            archive: archive.into(),
            what: "the number of entries".into(),
            size: zip.len() as u64,
            limit: limits.max_entries as u64,
        });
    }
    // First pass: names, kinds and declared sizes, so a bad archive writes nothing at all.
    let mut plan = Vec::with_capacity(zip.len());
    let mut declared_total = 0u64;
    let mut seen = std::collections::HashSet::new();
    for i in 0..zip.len() {
        let entry = zip.by_index_raw(i).map_err(|e| ArchiveError::Zip {
            archive: archive.into(),
            why: e.to_string(),
        })?;
        let name = entry.name().to_string();
        let rel = safe_entry_path(&name).map_err(|why| ArchiveError::UnsafeEntry {
            archive: archive.into(),
            entry: name.clone(),
            why,
        })?;
        if entry.is_symlink() {
            return Err(ArchiveError::UnsafeEntry {
                archive: archive.into(),
                entry: name,
                why: "symbolic links are not extracted",
            });
        }
        if entry.size() > limits.max_entry_bytes {
            return Err(ArchiveError::TooLarge {
                archive: archive.into(),
                what: format!("entry {name:?}"),
                size: entry.size(),
                limit: limits.max_entry_bytes,
            });
        }
        declared_total = declared_total.saturating_add(entry.size());
        if declared_total > limits.max_total_bytes {
            return Err(ArchiveError::TooLarge {
                archive: archive.into(),
                what: "the unpacked archive".into(),
                size: declared_total,
                limit: limits.max_total_bytes,
            });
        }
        if !seen.insert(rel.clone()) {
            return Err(ArchiveError::UnsafeEntry {
                archive: archive.into(),
                entry: name,
                why: "a second entry with the same path (it would overwrite the first)",
            });
        }
        plan.push((rel, entry.is_dir()));
    }
    // Second pass: write, counting the bytes really decompressed.
    let mut total = 0u64;
    let mut written = Vec::new();
    for (i, (rel, is_dir)) in plan.into_iter().enumerate() {
        let target = dest.join(&rel);
        let write = |path: &Path, source: std::io::Error| ArchiveError::Write {
            archive: archive.into(),
            entry: rel.display().to_string(),
            path: path.into(),
            source,
        };
        if is_dir {
            fs::create_dir_all(&target).map_err(|e| write(&target, e))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            fs::create_dir_all(parent).map_err(|e| write(parent, e))?;
        }
        let mut entry = zip.by_index(i).map_err(|e| ArchiveError::Zip {
            archive: archive.into(),
            why: e.to_string(),
        })?;
        let name = entry.name().to_string();
        let mut out = fs::File::create(&target).map_err(|e| write(&target, e))?;
        let mut limited = (&mut entry).take(limits.max_entry_bytes + 1);
        let mut buf = [0u8; 64 * 1024];
        let mut size = 0u64;
        loop {
            let n = limited.read(&mut buf).map_err(|e| ArchiveError::Zip {
                archive: archive.into(),
                why: format!("entry {name:?}: {e}"),
            })?;
            if n == 0 {
                break;
            }
            size += n as u64;
            total += n as u64;
            if size > limits.max_entry_bytes {
                return Err(ArchiveError::TooLarge {
                    archive: archive.into(),
                    what: format!("entry {name:?} (decompressed)"),
                    size,
                    limit: limits.max_entry_bytes,
                });
            }
            if total > limits.max_total_bytes {
                return Err(ArchiveError::TooLarge {
                    archive: archive.into(),
                    what: "the unpacked archive (decompressed)".into(),
                    size: total,
                    limit: limits.max_total_bytes,
                });
            }
            out.write_all(&buf[..n]).map_err(|e| write(&target, e))?;
        }
        written.push(rel);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_names_that_could_escape_are_refused() {
        for bad in [
            "../x",
            "a/../../x",
            "/etc/passwd",
            "C:/x",
            "a\\..\\x",
            "",
            "a/\0b",
            "./..",
        ] {
            assert!(safe_entry_path(bad).is_err(), "{bad:?}");
        }
        assert_eq!(
            safe_entry_path("binaries/linux64/a.so").unwrap(),
            PathBuf::from("binaries/linux64/a.so")
        );
        assert_eq!(
            safe_entry_path("./resources/t.txt").unwrap(),
            PathBuf::from("resources/t.txt")
        );
        assert_eq!(
            safe_entry_path("resources/").unwrap(),
            PathBuf::from("resources")
        );
    }
}
