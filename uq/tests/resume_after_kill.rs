//! Killing a study mid-run and starting it again loses no finished run and repeats none.

use std::collections::HashSet;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

const STUDY: &str = r#"
seed = 3
inputs = []
qois = []
percentile_samples = 2000
[ground_truth]
sobol_runs = 64
kriging_runs = 0
[monte_carlo]
runs = [16, 32]
[nipc]
orders = [1, 2]
[kriging]
runs = [12]
n_start = 2
[udr]
nodes = [3]
[gudr]
nodes = [3]
"#;

fn records(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    // Complete lines only (a torn last line has no newline yet), header excluded.
    let complete = match text.rfind('\n') {
        Some(i) => &text[..=i],
        None => "",
    };
    complete
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(str::to_string)
        .collect()
}

fn key(line: &str) -> String {
    let v: serde_json::Value = serde_json::from_str(line).expect("complete records are valid JSON");
    v["key"].as_str().expect("record has a key").to_string()
}

fn study(dir: &Path, model: &str) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gust-uq"));
    c.arg("study")
        .arg(dir.join("study.toml"))
        .arg("--model")
        .arg(model)
        .arg("--out")
        .arg(dir.join("out"))
        .arg("--threads")
        .arg("2")
        // FMUs are unpacked under TMPDIR: what a killed process leaves stays in the test's folder.
        .env("TMPDIR", dir);
    c.stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null());
    c
}

#[test]
fn killed_study_resumes_without_loss_or_repetition() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    std::fs::write(dir.join("study.toml"), STUDY).unwrap();
    let runs = dir.join("out").join("runs.jsonl");

    // 1. Start on a slow model (20 ms per run) and kill it once some runs are on disk.
    let mut child = study(dir, "analytic:ishigami@delay_ms=20").spawn().unwrap();
    let t0 = Instant::now();
    while records(&runs).len() < 25 {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "study wrote no runs"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "study finished before it could be killed"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before = records(&runs);
    assert!(before.len() >= 25);

    // 2. Start again to completion.
    let status = study(dir, "analytic:ishigami@delay_ms=20")
        .status()
        .unwrap();
    assert!(status.success());
    let after = records(&runs);
    let keys: Vec<String> = after.iter().map(|l| key(l)).collect();
    let unique: HashSet<&String> = keys.iter().collect();
    assert_eq!(unique.len(), keys.len(), "a run was repeated");
    for line in &before {
        assert!(after.contains(line), "finished run lost: {line}");
    }
    let results: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("out").join("results.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        results["counts"]["resumed"].as_u64().unwrap() as usize,
        before.len()
    );

    // 3. The same study uninterrupted needs exactly the same set of runs.
    let clean = tempfile::tempdir().unwrap();
    std::fs::write(clean.path().join("study.toml"), STUDY).unwrap();
    assert!(study(clean.path(), "analytic:ishigami")
        .status()
        .unwrap()
        .success());
    let clean_keys: HashSet<String> = records(&clean.path().join("out").join("runs.jsonl"))
        .iter()
        .map(|l| key(l))
        .collect();
    let keys: HashSet<String> = keys.into_iter().collect();
    assert_eq!(keys, clean_keys);
    println!(
        "killed after {} runs; {} runs in total, none repeated, none lost",
        before.len(),
        keys.len()
    );
}
