//! The ground truth of the paper's study (`Study::paper()`: 4096 scrambled-Sobol runs of the
//! paper case in 16 scramblings, without the methods) run twice side by side on this
//! machine: locally on the engine's threads and through a one-node Slurm started here
//! (`--executor slurm`, the default shard size), with the ratio of the wall times, a check
//! that both give the same runs bit for bit, and the overhead per array task:
//!
//! * submission: the `sbatch` call, as the coordinator reports it;
//! * startup: a task's process and its isolated worker saying hello, from the task logs,
//!   and the first run of a task, in which the units set themselves up;
//! * per run: a model that costs nothing (`analytic:sum`, as many runs) locally and through
//!   Slurm, whose difference is the worker's pipe, the task's results file and the
//!   read-back.
//!
//! The default shard size (one task per CPU of the partition) is used: each task pays the
//! units' set-up once.
//!
//! ```text
//! cargo build --release -p gust-uq && cargo xtask package --out target/fmu
//! cargo run --release -p gust-uq --example bench_slurm [-- RUNS]
//! ```
//! Needs root and Slurm's packages, like the Slurm tests.

#[path = "../tests/integration/slurm_support/mod.rs"]
mod slurm_support;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

fn gust_uq() -> PathBuf {
    let exe = std::env::current_exe().expect("own path");
    let bin = exe
        .parent()
        .and_then(Path::parent)
        .map(|d| d.join("gust-uq"))
        .expect("target folder");
    assert!(
        bin.is_file(),
        "{} is missing: run `cargo build --release -p gust-uq` first",
        bin.display()
    );
    bin
}

fn workspace() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).to_path_buf()
}

/// Runs a study and returns its wall time (s) and standard error.
fn timed_study(
    cluster: &slurm_support::Cluster,
    study: &Path,
    model: &str,
    out: &Path,
    slurm: bool,
) -> (f64, String) {
    let mut c = Command::new(gust_uq());
    c.arg("study")
        .arg(study)
        .args(["--model", model, "--no-package", "--threads", "0"])
        .arg("--out")
        .arg(out)
        .current_dir(workspace());
    if slurm {
        c.args(["--executor", "slurm"]);
        cluster.configure(&mut c);
    }
    let t0 = Instant::now();
    let o = c.output().expect("gust-uq runs");
    let secs = t0.elapsed().as_secs_f64();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{model} study failed:\n{err}");
    (secs, err)
}

/// Every run's values by key.
fn runs(out: &Path) -> BTreeMap<String, String> {
    std::fs::read_to_string(out.join("runs.jsonl"))
        .expect("runs.jsonl")
        .lines()
        .skip(1)
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).expect("record");
            (
                v["key"].as_str().unwrap().to_string(),
                format!("{} {}", v["values"], v["error"]),
            )
        })
        .collect()
}

/// The number after `what` in `text`.
fn number_after(text: &str, what: &str) -> Option<f64> {
    let rest = &text[text.find(what)? + what.len()..];
    rest.split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .find(|s| !s.is_empty())?
        .parse()
        .ok()
}

/// What the tasks of a study's array spent: their number, the mean start-up of a task's
/// process and worker (s, from the task logs), the mean first run of a task (s; the units'
/// set-up happens in it) and the median later run (s), from the task results.
fn task_times(out: &Path) -> (usize, f64, f64, f64) {
    let dir = out.join("slurm/array-1");
    let (mut startups, mut firsts, mut later) = (Vec::new(), Vec::new(), Vec::new());
    for e in std::fs::read_dir(&dir).expect("array folder").flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(e.path()).unwrap_or_default();
        if name.starts_with("task-") && name.ends_with(".log") {
            startups.extend(number_after(&text, "startup "));
        } else if name.starts_with("result-") {
            let secs: Vec<f64> = text
                .lines()
                .skip(1)
                .filter_map(|l| {
                    serde_json::from_str::<serde_json::Value>(l).ok()?["seconds"].as_f64()
                })
                .collect();
            if let Some((first, rest)) = secs.split_first() {
                firsts.push(*first);
                later.extend_from_slice(rest);
            }
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    later.sort_by(f64::total_cmp);
    let median = later.get(later.len() / 2).copied().unwrap_or(f64::NAN);
    (startups.len(), mean(&startups), mean(&firsts), median)
}

fn main() {
    let runs_wanted: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("RUNS is a number"))
        .unwrap_or(4096);
    let mut s = uq::study::Study::paper();
    s.ground_truth.sobol_runs = runs_wanted;
    s.ground_truth.kriging_runs = 0;
    s.monte_carlo = None;
    s.nipc = None;
    s.kriging = None;
    s.udr = None;
    s.gudr = None;
    s.reproduction = None;
    let dir = tempfile::tempdir().expect("temporary folder");
    let study = dir.path().join("study.toml");
    std::fs::write(&study, s.to_toml()).expect("study file");
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());

    let cluster = slurm_support::Cluster::start();
    eprintln!("one-node Slurm up; {runs_wanted} paper-case runs on {cores} cores, local first");
    let local = dir.path().join("local");
    let (t_local, _) = timed_study(&cluster, &study, "cosim", &local, false);
    let slurm = dir.path().join("slurm");
    let (t_slurm, err) = timed_study(&cluster, &study, "cosim", &slurm, true);
    let identical = runs(&local) == runs(&slurm);
    let submission = err
        .find("submitted Slurm array job")
        .and_then(|i| number_after(&err[i..], " in "))
        .unwrap_or(f64::NAN);
    let (tasks, startup, first_run, later_run) = task_times(&slurm);

    // The same study over a model that costs nothing, locally and through Slurm: the
    // difference is what the cluster path adds (per-task costs, and per run the worker's
    // pipe and the second results file).
    let sum_study = study_for_sum(dir.path(), runs_wanted);
    let (t_empty_local, _) = timed_study(
        &cluster,
        &sum_study,
        "analytic:sum",
        &dir.path().join("empty-local"),
        false,
    );
    let empty = dir.path().join("empty");
    let (t_empty, _) = timed_study(&cluster, &sum_study, "analytic:sum", &empty, true);
    let (empty_tasks, empty_startup, ..) = task_times(&empty);
    let added = t_empty - t_empty_local;
    let per_run_ms = added * cores as f64 / runs_wanted as f64 * 1e3;

    println!("ground truth of the paper's study, {runs_wanted} Sobol runs of the paper case, {cores} cores");
    println!("  local threads        {t_local:8.1} s");
    println!(
        "  one-node Slurm       {t_slurm:8.1} s   ({tasks} tasks of {} runs)",
        uq::executor::auto_shard_runs(runs_wanted, Some(cores), None)
    );
    println!("  ratio Slurm / local  {:8.3}", t_slurm / t_local);
    println!("  runs identical       {identical}");
    println!("overhead of the cluster path");
    println!("  submission (sbatch, whole array)    {submission:.3} s");
    println!("  task startup (process + worker)     {startup:.3} s");
    println!(
        "  first run of a task (units' set-up) {first_run:.3} s; later runs {later_run:.3} s (median)"
    );
    println!(
        "  zero-cost model, {runs_wanted} runs: local {t_empty_local:.1} s, Slurm {t_empty:.1} s ({empty_tasks} tasks, startup {empty_startup:.3} s)"
    );
    println!(
        "  added by Slurm: {added:.1} s wall, {per_run_ms:.2} ms core time per run (worker pipe, task results file, read-back)"
    );
    assert!(identical, "the Slurm runs differ from the local ones");
}

/// The same ground truth over `analytic:sum` (three uniform inputs, as the paper case).
fn study_for_sum(dir: &Path, runs: usize) -> PathBuf {
    let path = dir.join("sum.toml");
    std::fs::write(
        &path,
        format!(
            "seed = 2024\ninputs = []\nqois = []\npercentile_samples = 2000\n[ground_truth]\nsobol_runs = {runs}\nreplicates = 16\nkriging_runs = 0\n"
        ),
    )
    .expect("study file");
    path
}
