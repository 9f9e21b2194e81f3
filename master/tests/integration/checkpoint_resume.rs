//! Checkpoint and resume in the library (`Plan::run_controlled`): the Dahlquist fixture (the
//! one fixture that can serialise its state) checkpointed every 0.5 s; the checkpoint taken
//! at 0.5 s, resumed, ends with the uninterrupted run's trajectories bit for bit, its saved
//! outputs put back (a count that differs from the run's is refused, see
//! `master/src/cosim/exchange.rs`).

use crate::common;

use master::{Checkpoint, CheckpointEvery, Plan, RunControl, RunOptions, System};

#[test]
fn a_run_resumed_from_its_checkpoint_ends_as_the_uninterrupted_run() {
    let sys = System::load(&common::fmu("dahlquist")).unwrap();
    let options = RunOptions {
        stop: Some(1.0),
        step: Some(0.1),
        ..RunOptions::default()
    };
    let plan = Plan::new(&sys, &options).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (cp, mid) = (dir.path().join("run.cp"), dir.path().join("mid.cp"));
    let control = RunControl {
        checkpoint: Some(CheckpointEvery {
            path: cp.clone(),
            interval: 0.5,
        }),
        resume: None,
    };
    // Keep the checkpoint of 0.5 s, which the one of 1.0 s overwrites.
    let mut progress = |done: usize, _total: usize| {
        if done == 7 {
            std::fs::copy(&cp, &mid).unwrap();
        }
    };
    let (full, _) = plan.run_controlled(&[], &mut progress, &control).unwrap();
    let checkpoint = Checkpoint::read(&mid).unwrap();
    assert!((checkpoint.time - 0.5).abs() < 1e-12, "{}", checkpoint.time);
    assert_eq!(checkpoint.components.len(), 1);
    assert_eq!(checkpoint.components[0].outputs.real.len(), 2, "x, der_x");
    let resumed = RunControl {
        checkpoint: None,
        resume: Some(checkpoint),
    };
    let (again, _) = plan.run_controlled(&[], &mut |_, _| {}, &resumed).unwrap();
    assert_eq!(again, full);
    assert_eq!(full.time.len(), 11);
    let x = full.real("dahlquist.x").or_else(|| full.real("x")).unwrap();
    assert!((x[10] - (-1.0f64).exp()).abs() < 1e-12, "{}", x[10]);
}
