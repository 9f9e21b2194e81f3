//! Process isolation (`gust-uq study --isolate`): a study over the crasher fixture FMU,
//! loaded in-process by worker processes (the `fmu:` model spec, and the `cosim` model on a
//! one-component SSP system), finishes with the runs that
//! segfault, abort or hang recorded as failed with the right reason, and every other run
//! intact (bit for bit the unit's smooth response). Needs the packaged FMU:
//! `cargo xtask package -p crasher`.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;
use uq::isolate::{IsolatedModel, WorkerCommand};
use uq::Model;

/// Inputs on [0, 0.98): the study's preflight run at the median, 0.49, lies outside the
/// misbehaving ranges (a model failing there stops the study before its designs).
const STUDY: &str = r#"
title = "crasher through isolated workers"
seed = 11
qois = ["y"]
gradients = false
percentile_samples = 2000
[[inputs]]
name = "x"
distribution = { kind = "uniform", lower = 0.0, upper = 0.98 }
[ground_truth]
sobol_runs = 32
kriging_runs = 0
[monte_carlo]
runs = [16]
"#;

/// Run time limit of the study (s); the hanging runs are killed after it.
const TIMEOUT_S: f64 = 1.0;

fn crasher_fmu() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fmu/crasher.fmu");
    assert!(
        p.is_file(),
        "{} is missing: run `cargo xtask package -p crasher` first",
        p.display()
    );
    p
}

/// Runs the crasher study with `model` and `study` under `--isolate` and checks every
/// record: the misbehaving ranges failed with the right reason, all others are intact.
fn check_isolated_crasher_study(model: &str, study: &str) -> (usize, usize, usize, usize) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("study.toml"), study).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gust-uq"))
        // FMUs are unpacked under TMPDIR: what a crashed worker leaves stays in the test's folder.
        .env("TMPDIR", dir.path())
        .arg("study")
        .arg(dir.path().join("study.toml"))
        .arg("--model")
        .arg(model)
        .arg("--out")
        .arg(dir.path().join("out"))
        .args([
            "--threads",
            "2",
            "--isolate",
            "--run-timeout",
            &TIMEOUT_S.to_string(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "study failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );

    let text = std::fs::read_to_string(dir.path().join("out/runs.jsonl")).unwrap();
    let (mut segv, mut abort, mut hang, mut ok) = (0, 0, 0, 0);
    for line in text.lines().skip(1) {
        let r: serde_json::Value = serde_json::from_str(line).unwrap();
        let x = r["x"][0].as_f64().unwrap();
        let err = r["error"].as_str().unwrap_or("");
        if crasher::SEGFAULT.contains(&x) {
            assert!(
                err.contains("killed by signal 11 (SIGSEGV)"),
                "x = {x}: {err}"
            );
            segv += 1;
        } else if crasher::ABORT.contains(&x) {
            assert!(
                err.contains("killed by signal 6 (SIGABRT)"),
                "x = {x}: {err}"
            );
            abort += 1;
        } else if crasher::HANG.contains(&x) {
            assert!(
                err.contains("timeout: no answer within 1 s"),
                "x = {x}: {err}"
            );
            let secs = r["seconds"].as_f64().unwrap();
            assert!(
                secs >= TIMEOUT_S,
                "x = {x}: killed after {secs} s, before the limit"
            );
            hang += 1;
        } else {
            assert!(err.is_empty(), "x = {x} should have run: {err}");
            let y = r["values"][0].as_f64().unwrap();
            assert_eq!(
                y.to_bits(),
                crasher::smooth(x).to_bits(),
                "x = {x}: y = {y}, smooth(x) = {}",
                crasher::smooth(x)
            );
            ok += 1;
        }
    }
    // 32 scrambled-Sobol points put one point in each 1/32 of [0, 0.98), cells 0.031 wide:
    // every 0.05-wide misbehaving range holds at least one.
    assert!(
        segv >= 1 && abort >= 1 && hang >= 1,
        "segv {segv} abort {abort} hang {hang}"
    );
    assert!(ok >= 32, "only {ok} intact runs");
    let results: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/results.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        results["counts"]["failed"].as_u64().unwrap() as usize,
        segv + abort + hang
    );
    assert_eq!(
        results["counts"]["executed"].as_u64().unwrap() as usize,
        segv + abort + hang + ok
    );
    (ok, segv, abort, hang)
}

/// The `fmu:` model (one FMU loaded in the worker through `master::Fmu`).
#[test]
fn crashing_and_hanging_fmu_runs_fail_alone() {
    let fmu = crasher_fmu();
    let (ok, segv, abort, hang) =
        check_isolated_crasher_study(&format!("fmu:{}:var=x:out=y", fmu.display()), STUDY);
    println!("fmu: {ok} runs intact, {segv} segfaults, {abort} aborts, {hang} timeouts recorded as failed");
}

/// The `cosim:` model (an SSP system run by the master in the worker) on a one-component
/// system of the crasher.
#[test]
fn crashing_and_hanging_cosim_runs_fail_alone() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(crasher_fmu(), dir.path().join("crasher.fmu")).unwrap();
    let ssd = dir.path().join("crash.ssd");
    std::fs::write(
        &ssd,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="crash">
  <ssd:System name="crash">
    <ssd:Elements>
      <ssd:Component name="c" source="crasher.fmu" type="application/x-fmu-sharedlibrary"/>
    </ssd:Elements>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="0.1"/>
</ssd:SystemStructureDescription>
"#,
    )
    .unwrap();
    let study = format!(
        "{STUDY}[cosim]\nsystem = {:?}\nparameters = [\"c.x\"]\nqois = [{{ name = \"y\", reduction = \"last\", variable = \"c.y\" }}]\nstop_time = 0.1\nstep = 0.05\n",
        ssd.display().to_string()
    );
    let (ok, segv, abort, hang) = check_isolated_crasher_study("cosim", &study);
    println!("cosim: {ok} runs intact, {segv} segfaults, {abort} aborts, {hang} timeouts recorded as failed");
}

/// A worker that greets properly, then answers garbage: the run fails naming the answer,
/// the worker is replaced, and the replacement serves the next run.
#[test]
fn garbage_answer_costs_one_run_and_the_worker_is_restarted() {
    let dir = tempfile::tempdir().unwrap();
    let hello = r#"{"gust_uq_worker":1,"inputs":[{"name":"a","distribution":{"kind":"uniform","lower":0.0,"upper":1.0}}],"qois":["q"],"gradients":false}"#;
    // First worker: garbage. Later workers (the marker file exists): echo a proper reply.
    let marker = dir.path().join("started-once");
    let script = format!(
        "echo '{hello}'\nif [ -e {m} ]; then while read l; do id=$(echo \"$l\" | sed 's/.*\"id\":\\([0-9]*\\).*/\\1/'); echo \"{{\\\"id\\\":$id,\\\"values\\\":[2.5]}}\"; done; else touch {m}; read l; echo 'this is not json'; sleep 5; fi\n",
        m = marker.display()
    );
    let cmd = WorkerCommand {
        program: "sh".into(),
        args: vec!["-c".into(), script],
    };
    let m = IsolatedModel::spawn(cmd, 1, Some(Duration::from_secs(5))).unwrap();
    assert_eq!(m.qoi_names(), ["q".to_string()]);
    let err = m.evaluate(&[0.5], false).unwrap_err().to_string();
    assert!(
        err.contains("garbage") && err.contains("this is not json"),
        "{err}"
    );
    let e = m.evaluate(&[0.25], false).unwrap();
    assert_eq!(e.values, vec![2.5]);
    let c = m.counts();
    assert_eq!((c.started, c.garbage, c.crashed, c.timed_out), (2, 1, 0, 0));
}

/// The isolated path and the in-process path give bit-identical values on the same
/// analytic model, in parallel threads.
#[test]
fn isolated_values_equal_in_process_values() {
    let cmd = WorkerCommand::gust_uq(
        Path::new(env!("CARGO_BIN_EXE_gust-uq")),
        "analytic:ishigami",
        None,
    );
    let iso = IsolatedModel::spawn(cmd, 2, None).unwrap();
    let direct = uq::analytic::AnalyticModel::from_spec("ishigami").unwrap();
    let pts: Vec<Vec<f64>> = (0..40)
        .map(|i| {
            vec![
                -3.0 + 0.15 * i as f64,
                0.1 * i as f64 - 2.0,
                1.0 / (1.0 + i as f64),
            ]
        })
        .collect();
    std::thread::scope(|s| {
        for half in pts.chunks(20) {
            let (iso, direct) = (&iso, &direct);
            s.spawn(move || {
                for x in half {
                    let a = iso.evaluate(x, true).unwrap();
                    let b = direct.evaluate(x, true).unwrap();
                    assert_eq!(a, b, "x = {x:?}");
                }
            });
        }
    });
    assert!(iso.counts().started <= 2);
}
