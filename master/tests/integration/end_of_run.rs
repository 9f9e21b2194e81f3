//! How a run ends (docs/design.md section 7): a component that asks to end the simulation
//! (`fmi2Discard` with `fmi2GetBooleanStatus(fmi2Terminated)` true) ends the run at the last
//! completed communication point with its results and exit status 0; a discarded step that
//! does not end the simulation is an error that names the component, the time and the FMU's
//! message. The Dahlquist fixture does both (`terminate_at`, `fail.discard_at`).

use crate::common;

use master::{Plan, RunControl, RunError, RunOptions, RunStats, System, Trajectories};
use std::process::Command;

/// Runs the Dahlquist fixture from 0 to 1 s in steps of 0.1 s with `settings` (name, value).
/// A failed run comes back as the error's text.
fn run(settings: &[(&str, f64)]) -> Result<(Trajectories, RunStats), String> {
    let sys = System::load(&common::fmu("dahlquist")).unwrap();
    let options = RunOptions {
        stop: Some(1.0),
        step: Some(0.1),
        settings: settings
            .iter()
            .map(|(n, v)| sys.parse_setting(&format!("dahlquist.{n}={v}")).unwrap())
            .collect(),
        ..RunOptions::default()
    };
    let plan = Plan::new(&sys, &options).map_err(|e: RunError| e.to_string())?;
    plan.run_controlled(&[], &mut |_, _| {}, &RunControl::default())
        .map_err(|e| e.to_string())
}

#[test]
fn a_unit_that_ends_the_simulation_ends_the_run_with_its_results() {
    let (full, stats) = run(&[]).unwrap();
    assert_eq!(full.time.len(), 11);
    assert!(stats.ended_by.is_none());

    let (ended, stats) = run(&[("terminate_at", 0.5)]).unwrap();
    let by = stats.ended_by.expect("the run records who ended it");
    assert_eq!(by.component, "dahlquist");
    assert!((by.time - 0.5).abs() < 1e-12, "{by:?}");
    assert_eq!(ended.time.len(), 6, "0, 0.1, ..., 0.5");
    assert_eq!(stats.steps, 5);
    // Up to the end, the same trajectory as the run that goes on.
    let x = |t: &Trajectories| match &t.column("dahlquist.x").unwrap().values {
        master::Series::Real(v) => v.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(x(&ended)[..], x(&full)[..6]);
}

#[test]
fn a_discarded_step_that_does_not_end_the_simulation_is_an_error() {
    let text = run(&[("fail.discard_at", 0.3)]).unwrap_err();
    assert!(
        text.contains("fmi2Discard") && text.contains("dahlquist") && text.contains("0.3"),
        "{text}"
    );
    assert!(text.contains("fmi2Terminated) is false"), "{text}");
}

#[test]
fn the_cli_ends_a_terminated_run_with_status_0_and_names_the_component() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_master"))
        .arg("run")
        .arg(common::fmu("dahlquist"))
        .args(["--stop", "1", "--step", "0.1", "--quiet", "--no-figures"])
        .args(["--set", "dahlquist.terminate_at=0.5", "--out"])
        .arg(&csv)
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("dahlquist") && text.contains("0.5"), "{text}");
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count();
    assert_eq!(rows, 1 + 6, "header and t = 0 ... 0.5");

    let out = Command::new(env!("CARGO_BIN_EXE_master"))
        .arg("run")
        .arg(common::fmu("dahlquist"))
        .args(["--stop", "1", "--step", "0.1", "--quiet", "--no-figures"])
        .args(["--set", "dahlquist.fail.discard_at=0.3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("fmi2Discard"));
}
