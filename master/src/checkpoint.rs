//! Checkpoints of a run: everything needed to continue it in another process as if it had
//! not stopped (`master run --checkpoint FILE --checkpoint-every T`, `master run --resume
//! FILE`).
//!
//! A checkpoint taken at communication point `t_n` holds each component's serialized FMU
//! state (`fmi2SerializeFMUstate`, FMI 2.0.2 section 2.1.8), each component's output values
//! the master exchanges (the inputs of the next step are set from them), and the
//! trajectories recorded up to `t_n`. A resumed run restores the states into fresh
//! instances, continues with step `n + 1` and returns the whole trajectories, bit for bit
//! those of the uninterrupted run (the FMUs are deterministic and every value is stored
//! with its exact bits).
//!
//! # File format
//! `MAGIC` (8 bytes) | format version (u32, little endian) | [`Checkpoint`] in postcard
//! encoding. The file is written to `FILE.tmp`, synced and renamed over `FILE`, so a
//! process killed while writing leaves the previous checkpoint intact.

use crate::record::Trajectories;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

/// First bytes of a checkpoint file.
pub const MAGIC: [u8; 8] = *b"gustCKPT";

/// Version of the file format written now; other versions are refused.
pub const FORMAT_VERSION: u32 = 1;

/// Why a checkpoint could not be written, read or used.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// Reading or writing the file failed.
    #[error("checkpoint {path}: {source}")]
    Io {
        /// The checkpoint file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not a checkpoint of this format version, or it is damaged.
    #[error("checkpoint {path}: {why}")]
    Format {
        /// The checkpoint file.
        path: PathBuf,
        /// What is wrong with it.
        why: String,
    },
    /// The checkpoint was taken of another system or another run set-up.
    #[error("the checkpoint does not belong to this run: {why}")]
    Mismatch {
        /// What differs (component, GUID, times or recorded columns).
        why: String,
    },
}

/// The values of one component's exchanged outputs, per base type, in the master's order.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct OutputValues {
    /// Real outputs.
    pub real: Vec<f64>,
    /// Integer outputs.
    pub integer: Vec<i32>,
    /// Boolean outputs.
    pub boolean: Vec<bool>,
    /// String outputs.
    pub string: Vec<String>,
}

/// One component at the checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComponentCheckpoint {
    /// The component's name in the system.
    pub name: String,
    /// Its FMU's GUID.
    pub guid: String,
    /// Its serialized FMU state.
    pub state: Vec<u8>,
    /// Its output values (and recorded variables) at the checkpoint.
    pub outputs: OutputValues,
}

/// A run stopped at communication point `step` (time `time`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The system's name.
    pub system: String,
    /// Start time of the run \[s\].
    pub start: f64,
    /// Stop time of the run \[s\].
    pub stop: f64,
    /// Number of communication points of the run (start and stop included).
    pub points: usize,
    /// Index of the communication point reached.
    pub step: usize,
    /// Its time \[s\].
    pub time: f64,
    /// The components, in the system's order.
    pub components: Vec<ComponentCheckpoint>,
    /// The trajectories recorded up to `time`.
    pub trajectories: Trajectories,
}

impl Checkpoint {
    /// Writes the checkpoint to `path` atomically (module docs).
    pub fn write(&self, path: &Path) -> Result<(), CheckpointError> {
        let io = |source| CheckpointError::Io {
            path: path.to_path_buf(),
            source,
        };
        let body = postcard::to_stdvec(self).map_err(|e| CheckpointError::Format {
            path: path.to_path_buf(),
            why: format!("cannot encode: {e}"),
        })?;
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".tmp");
        let tmp = PathBuf::from(tmp);
        {
            let mut f = std::fs::File::create(&tmp).map_err(io)?;
            f.write_all(&MAGIC).map_err(io)?;
            f.write_all(&FORMAT_VERSION.to_le_bytes()).map_err(io)?;
            f.write_all(&body).map_err(io)?;
            f.sync_all().map_err(io)?;
        }
        std::fs::rename(&tmp, path).map_err(io)
    }

    /// Reads a checkpoint written by [`Checkpoint::write`].
    pub fn read(path: &Path) -> Result<Checkpoint, CheckpointError> {
        let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let format = |why: String| CheckpointError::Format {
            path: path.to_path_buf(),
            why,
        };
        if bytes.len() < 12 || bytes[..8] != MAGIC {
            return Err(format(
                "not a checkpoint of this master (wrong magic bytes)".into(),
            ));
        }
        let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
        if version != FORMAT_VERSION {
            return Err(format(format!(
                "written in format version {version}; this master reads version {FORMAT_VERSION}"
            )));
        }
        postcard::from_bytes(&bytes[12..]).map_err(|e| format(format!("damaged: {e}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{Column, Series};

    #[test]
    fn a_checkpoint_file_reads_back_exactly_and_damage_is_refused() {
        let cp = Checkpoint {
            system: "chain".into(),
            start: 0.0,
            stop: 1.0,
            points: 11,
            step: 3,
            time: 0.30000000000000004,
            components: vec![ComponentCheckpoint {
                name: "gain".into(),
                guid: "{1}".into(),
                state: vec![7; 40],
                outputs: OutputValues {
                    real: vec![-0.0, 1e-310],
                    ..Default::default()
                },
            }],
            trajectories: Trajectories {
                time: vec![0.0, 0.1],
                columns: vec![Column {
                    name: "gain.y".into(),
                    unit: None,
                    values: Series::Real(vec![0.1, f64::MAX]),
                }],
            },
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.ckpt");
        cp.write(&path).unwrap();
        assert_eq!(Checkpoint::read(&path).unwrap(), cp);
        let mut bytes = std::fs::read(&path).unwrap();
        bytes.truncate(bytes.len() - 5);
        std::fs::write(&path, &bytes).unwrap();
        assert!(matches!(
            Checkpoint::read(&path),
            Err(CheckpointError::Format { .. })
        ));
        bytes[8] = 9;
        std::fs::write(&path, &bytes).unwrap();
        let e = Checkpoint::read(&path).unwrap_err().to_string();
        assert!(e.contains("format version 9"), "{e}");
    }
}
