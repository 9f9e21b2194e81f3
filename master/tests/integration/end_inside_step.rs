//! A unit that ends the simulation between communication points (the `stair` fixture: its
//! counter reaches 10 at t = 9 s, its last successful time; docs/design.md section 7): the
//! run ends with one more row at that time holding the unit's outputs there, as
//! `fmpy.simulate_fmu` records it (`tests/interop/test_end_inside_step.py` compares the two),
//! for the FMI 2.0 (`fmi2GetRealStatus(fmi2LastSuccessfulTime)`) and the FMI 3.0
//! (`lastSuccessfulTime` of `fmi3DoStep`) archive alike. Another component of the system keeps
//! its values of the last communication point in that row.

use crate::common;

use master::{Plan, RunControl, RunOptions, RunStats, Series, System, Trajectories};
use std::path::Path;

/// The `stair` fixture (or a system) run from 0 to 10 s in steps of `h`.
fn run(system: &Path, h: f64) -> (Trajectories, RunStats) {
    let sys = System::load(system).unwrap();
    let options = RunOptions {
        stop: Some(10.0),
        step: Some(h),
        ..RunOptions::default()
    };
    Plan::new(&sys, &options)
        .unwrap()
        .run_controlled(&[], &mut |_, _| {}, &RunControl::default())
        .unwrap()
}

fn real(t: &Trajectories, name: &str) -> Vec<f64> {
    t.real(name).unwrap_or_else(|| panic!("{name}")).to_vec()
}

fn counter(t: &Trajectories) -> Vec<i32> {
    match &t.column("stair.counter").unwrap().values {
        Series::Integer(v) => v.clone(),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_run_ends_with_the_outputs_at_the_last_successful_time() {
    let stair2 = common::fmu("stair");
    let stair3 = stair2.with_file_name("stair.fmi3.fmu");
    for fmu in [&stair2, &stair3] {
        let (t, stats) = run(fmu, 0.4);
        let n = t.time.len();
        // 0, 0.4, ..., 8.8 (23 points), then 9.0 inside the step from 8.8.
        assert_eq!(n, 24, "{}", fmu.display());
        assert_eq!(t.time[n - 1], 9.0);
        assert!((t.time[n - 2] - 8.8).abs() < 1e-12);
        assert_eq!(counter(&t)[n - 1], 10);
        assert_eq!(counter(&t)[n - 2], 9);
        assert_eq!(real(&t, "stair.elapsed")[n - 1], 9.0);
        let by = stats.ended_by.expect("the run records who ended it");
        assert_eq!((by.component.as_str(), by.reached), ("stair", 9.0));
        assert!((by.time - 8.8).abs() < 1e-12, "{by:?}");
        assert_eq!(
            stats.steps, 22,
            "completed steps; the row at 9 s is not one"
        );
    }
    // On a grid that contains 9 s, the step to 9 s is the one that ends: no extra row.
    let (t, stats) = run(&stair2, 0.5);
    assert_eq!(t.time.len(), 19);
    assert_eq!(*t.time.last().unwrap(), 9.0);
    assert_eq!(counter(&t).last(), Some(&10));
    let by = stats.ended_by.unwrap();
    assert_eq!((by.time, by.reached), (8.5, 9.0));
}

#[test]
fn the_other_components_hold_their_values_of_the_last_point_in_that_row() {
    // stair next to the Dahlquist fixture (no connections): dahlquist steps first or after,
    // its column in the last row repeats the row at 8.8 s.
    let dir = tempfile::tempdir().unwrap();
    for id in ["stair", "dahlquist"] {
        std::fs::copy(common::fmu(id), dir.path().join(format!("{id}.fmu"))).unwrap();
    }
    let ssd = dir.path().join("two.ssd");
    std::fs::write(
        &ssd,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="two"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription">
  <ssd:System name="two">
    <ssd:Elements>
      <ssd:Component name="dahlquist" source="dahlquist.fmu"/>
      <ssd:Component name="stair" source="stair.fmu"/>
    </ssd:Elements>
  </ssd:System>
</ssd:SystemStructureDescription>
"#,
    )
    .unwrap();
    let (t, _) = run(&ssd, 0.4);
    let n = t.time.len();
    assert_eq!((n, t.time[n - 1]), (24, 9.0));
    let x = real(&t, "dahlquist.x");
    assert_eq!(x[n - 1], x[n - 2]);
    assert!((x[n - 2] - (-8.8f64).exp()).abs() < 1e-12, "{}", x[n - 2]);
    assert_eq!(counter(&t)[n - 1], 10);
}
