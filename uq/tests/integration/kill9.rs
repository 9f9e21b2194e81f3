//! `kill -9` (SIGKILL: no handler, no flush, no cleanup) during a study, twice, and a
//! restart: the results file stays readable, no finished run is lost, none is repeated,
//! and the final set of runs and their values equal an uninterrupted study bit for bit.
//! The same with `--isolate`, where after every kill the killed study's worker processes
//! are seen to exit by themselves.

use std::collections::{HashMap, HashSet};
use std::path::Path;
use std::process::{Child, Command};
use std::time::{Duration, Instant};

const STUDY: &str = r#"
seed = 5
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
[udr]
nodes = [3]
"#;

/// Complete records (lines ending in a newline), header excluded.
fn records(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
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

/// key -> (values bits or error) of every record.
fn table(lines: &[String]) -> HashMap<String, String> {
    lines
        .iter()
        .map(|l| {
            let v: serde_json::Value =
                serde_json::from_str(l).unwrap_or_else(|e| panic!("corrupt record {l:?}: {e}"));
            let vals = match v["values"].as_array() {
                Some(a) => a
                    .iter()
                    .map(|x| format!("{:016x}", x.as_f64().unwrap().to_bits()))
                    .collect::<Vec<_>>()
                    .join(","),
                None => format!("error: {}", v["error"]),
            };
            (v["key"].as_str().unwrap().to_string(), vals)
        })
        .collect()
}

fn study(dir: &Path, model: &str, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gust-uq"));
    c.arg("study")
        .arg(dir.join("study.toml"))
        .arg("--model")
        .arg(model)
        .arg("--out")
        .arg(dir.join("out"))
        .arg("--threads")
        .arg("2")
        .args(extra)
        // FMUs are unpacked under TMPDIR: what a killed process leaves stays in the test's folder.
        .env("TMPDIR", dir);
    c.stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null());
    c
}

fn kill9(child: &mut Child) {
    let st = Command::new("kill")
        .arg("-9")
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(st.success());
    let status = child.wait().unwrap();
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(
        status.signal(),
        Some(9),
        "the study was not killed by SIGKILL: {status:?}"
    );
}

/// The command-line marker of the workers of the study in `dir` with `model` (they carry
/// `worker --model SPEC --study PATH`).
fn worker_marker(dir: &Path, model: &str) -> String {
    format!(
        "worker\0--model\0{model}\0--study\0{}",
        dir.join("study.toml").display()
    )
}

/// Waits up to 10 s for the workers of the study in `dir` to exit; returns how many there
/// were just after the kill.
fn workers_exit(dir: &Path, model: &str) -> usize {
    let marker = worker_marker(dir, model);
    let at_kill = processes_with(&marker);
    let t0 = Instant::now();
    while processes_with(&marker) > 0 {
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "{} worker(s) of the killed study still running",
            processes_with(&marker)
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    at_kill
}

/// Starts the study and SIGKILLs it once `at` records are on disk; returns the records then.
/// With `--isolate` among `extra`, the study's workers must be running before the kill and
/// gone within 10 s after it.
fn run_and_kill(dir: &Path, model: &str, extra: &[&str], at: usize) -> Vec<String> {
    let runs = dir.join("out").join("runs.jsonl");
    let mut child = study(dir, model, extra).spawn().unwrap();
    let t0 = Instant::now();
    while records(&runs).len() < at {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "study wrote no runs"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "study finished before it could be killed"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    let isolated = extra.contains(&"--isolate");
    if isolated {
        assert!(
            processes_with(&worker_marker(dir, model)) > 0,
            "no worker running before the kill"
        );
    }
    kill9(&mut child);
    if isolated {
        workers_exit(dir, model);
    }
    records(&runs)
}

fn check_kill_and_resume(model: &str, extra: &[&str]) -> (usize, usize, usize) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    std::fs::write(dir.join("study.toml"), STUDY).unwrap();
    let runs = dir.join("out").join("runs.jsonl");

    let first = run_and_kill(dir, model, extra, 15);
    table(&first); // every complete line is a valid record
    let second = run_and_kill(dir, model, extra, first.len() + 20);
    for line in &first {
        assert!(
            second.contains(line),
            "run lost by the second start: {line}"
        );
    }
    assert!(study(dir, model, extra).status().unwrap().success());
    let after = records(&runs);
    // The whole file, torn tails included, is valid now.
    let text = std::fs::read_to_string(&runs).unwrap();
    assert!(text.ends_with('\n'));
    let keys: Vec<String> = after
        .iter()
        .map(|l| {
            serde_json::from_str::<serde_json::Value>(l).unwrap()["key"]
                .as_str()
                .unwrap()
                .to_string()
        })
        .collect();
    assert_eq!(
        keys.iter().collect::<HashSet<_>>().len(),
        keys.len(),
        "a run was repeated"
    );
    for line in &second {
        assert!(after.contains(line), "finished run lost: {line}");
    }
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/results.json")).unwrap())
            .unwrap();
    assert_eq!(
        results["counts"]["resumed"].as_u64().unwrap() as usize,
        second.len()
    );
    assert_eq!(
        results["counts"]["executed"].as_u64().unwrap() as usize,
        after.len() - second.len()
    );

    // Uninterrupted: the same runs with the same values, bit for bit.
    let clean = tempfile::tempdir().unwrap();
    std::fs::write(clean.path().join("study.toml"), STUDY).unwrap();
    assert!(study(clean.path(), model, extra)
        .status()
        .unwrap()
        .success());
    assert_eq!(
        table(&after),
        table(&records(&clean.path().join("out").join("runs.jsonl")))
    );
    (first.len(), second.len(), after.len())
}

#[test]
fn sigkill_twice_then_resume_loses_and_repeats_nothing() {
    let (a, b, n) = check_kill_and_resume("analytic:ishigami@delay_ms=15", &[]);
    println!("killed (SIGKILL) at {a} and {b} runs; {n} runs in total, none repeated, none lost, values equal to an uninterrupted study");
}

/// The same with `--isolate`; after each kill the study's workers exit by themselves
/// (`run_and_kill`).
#[test]
fn sigkill_of_an_isolated_study_leaves_no_worker_and_resumes() {
    let (a, b, n) = check_kill_and_resume(
        "analytic:ishigami@delay_ms=15",
        &["--isolate", "--run-timeout", "30"],
    );
    println!("isolated: killed (SIGKILL) at {a} and {b} runs; {n} runs in total");
}

/// Processes whose command line contains `needle`.
fn processes_with(needle: &str) -> usize {
    std::fs::read_dir("/proc")
        .unwrap()
        .flatten()
        .filter(|e| {
            std::fs::read(e.path().join("cmdline"))
                .map(|c| String::from_utf8_lossy(&c).contains(needle))
                .unwrap_or(false)
        })
        .count()
}

#[test]
fn workers_of_a_killed_study_exit() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    std::fs::write(dir.join("study.toml"), STUDY).unwrap();
    // Workers carry `worker --model SPEC --study PATH` on their command line.
    let marker = worker_marker(dir, "analytic:ishigami@delay_ms=15");
    let runs = dir.join("out").join("runs.jsonl");
    let mut child = study(dir, "analytic:ishigami@delay_ms=15", &["--isolate"])
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while records(&runs).len() < 5 {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "study wrote no runs"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    let before = processes_with(&marker);
    assert_eq!(before, 2, "expected 2 workers for 2 threads");
    kill9(&mut child);
    // The workers see their stdin close and exit by themselves.
    let t0 = Instant::now();
    while processes_with(&marker) > 0 {
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "{} worker(s) of the killed study still running",
            processes_with(&marker)
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    println!(
        "{before} workers running before the SIGKILL, all gone {:.0} ms after it",
        t0.elapsed().as_secs_f64() * 1e3
    );
}
