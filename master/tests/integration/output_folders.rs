//! `master run` creates the missing folders of `--out` and `--checkpoint`, so README's
//! commands (`--out out/paper/trajectories.csv` on a fresh clone) run as written; a folder
//! that cannot be created is an error naming it, before any step is taken.

use crate::common;

use std::process::Command;

#[test]
fn run_creates_the_folders_of_out_and_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_master"))
        .current_dir(dir.path())
        .arg("run")
        .arg(common::fmu("dahlquist"))
        .args(["--stop", "1", "--step", "0.1", "--quiet", "--no-figures"])
        .args(["--out", "out/a/b/run.csv"])
        .args([
            "--checkpoint",
            "ckpt/c/run.ckpt",
            "--checkpoint-every",
            "0.3",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let csv = std::fs::read_to_string(dir.path().join("out/a/b/run.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 11, "{csv}");
    assert!(dir.path().join("ckpt/c/run.ckpt").is_file());
}

#[test]
fn a_folder_that_cannot_be_created_is_named() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("blocker"), b"a file, not a folder").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_master"))
        .current_dir(dir.path())
        .arg("run")
        .arg(common::fmu("dahlquist"))
        .args(["--stop", "1", "--step", "0.1", "--quiet", "--no-figures"])
        .args(["--out", "blocker/sub/run.csv"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("--out blocker/sub/run.csv")
            && stderr.contains("cannot create the folder blocker/sub"),
        "{stderr}"
    );
}
