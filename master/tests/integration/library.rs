//! The library as a UQ layer uses it: load once, instantiate many times (also from several
//! threads at once), several instances of one FMU in one system, a plan reused with other
//! parameters, all four base types through get/set, and a resource file read by the FMU.

use crate::common;

use common::*;
use master::{Fmu, Instance, InstanceOptions, Plan, RunOptions, System};

fn assert_send_sync<T: Send + Sync>() {}
fn assert_send<T: Send>() {}

#[test]
fn fmus_are_send_and_sync_and_instances_send() {
    assert_send_sync::<Fmu>();
    assert_send_sync::<System>();
    assert_send_sync::<Plan<'static>>();
    assert_send::<Instance>();
}

#[test]
fn the_lifecycle_and_all_four_types_work_by_value_reference() {
    let f = Fmu::load(&fmu("alltypes")).unwrap();
    let md = f.description();
    let vr = |n: &str| md.variable(n).unwrap().value_reference;
    let mut i = f.instantiate("types", &InstanceOptions::default()).unwrap();
    i.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    i.set_real(&[vr("p_real"), vr("u_real")], &[1.5, 4.0])
        .unwrap();
    i.set_integer(&[vr("p_int"), vr("u_int")], &[-2, 7])
        .unwrap();
    i.set_boolean(&[vr("p_bool"), vr("u_bool")], &[true, true])
        .unwrap();
    i.set_string(&[vr("p_str"), vr("u_str")], &["α", "β,γ"])
        .unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    let (mut r, mut n, mut b, mut s) = ([0.0; 2], [0; 1], [true; 1], vec![String::new()]);
    i.get_real(&[vr("y_real"), vr("time_out")], &mut r).unwrap();
    i.get_integer(&[vr("y_int")], &mut n).unwrap();
    i.get_boolean(&[vr("y_bool")], &mut b).unwrap();
    i.get_string(&[vr("y_str")], &mut s).unwrap();
    assert_eq!(r, [6.0, 0.0]);
    assert_eq!(n, [-14]);
    assert_eq!(b, [false]);
    assert_eq!(s, ["α/β,γ/0"]);
    i.do_step(0.0, 0.5).unwrap();
    i.get_real(&[vr("y_real"), vr("time_out")], &mut r).unwrap();
    i.get_integer(&[vr("y_int")], &mut n).unwrap();
    i.get_boolean(&[vr("y_bool")], &mut b).unwrap();
    i.get_string(&[vr("y_str")], &mut s).unwrap();
    assert_eq!(r, [6.0 + 0.5f64.sin(), 0.5]);
    assert_eq!((n, b), ([-13], [true]));
    assert_eq!(s, ["α/β,γ/1"]);
    assert_eq!(i.time(), 0.5);
    // Lengths that disagree are refused by the master, not passed to the FMU.
    let e = i.get_real(&[0, 1], &mut [0.0]).unwrap_err().to_string();
    assert!(e.contains("2 value references but 1 values"), "{e}");
    // An unknown value reference is the FMU's error, with its message.
    let e = i.get_real(&[99], &mut [0.0]).unwrap_err().to_string();
    assert!(e.contains("fmi2GetReal") && e.contains("99"), "{e}");
    i.reset().unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i.get_real(&[vr("y_real")], &mut r[..1]).unwrap();
    assert_eq!(r[0], 2.0 * 0.5, "reset restores the start values");
    i.terminate().unwrap();
}

#[test]
fn the_resource_folder_is_passed_and_read() {
    let t = System::load(&fmu("resource_table"))
        .unwrap()
        .run(&RunOptions {
            stop: Some(0.5),
            step: Some(0.125),
            ..Default::default()
        })
        .unwrap();
    // Table rows (0, 0), (0.25, 0.5), (0.5, 2): linear in between.
    assert_eq!(
        t.real("resource_table.w").unwrap(),
        [0.0, 0.25, 0.5, 1.25, 2.0]
    );
    assert_eq!(t.integer("resource_table.rows").unwrap()[0], 6);
    assert_eq!(
        t.string("resource_table.title").unwrap()[4],
        "vertical gust speed profile (test fixture)"
    );
}

#[test]
fn one_fmu_many_instances_in_one_system_and_across_threads() {
    // cycle.ssd has two instances (g1, g2) of gain.fmu; both share one loaded Fmu.
    let (_dir, ssd) = system_dir("chain.ssd", &["source", "gain", "sink"]);
    let system = System::load(&ssd).unwrap();
    let plan = Plan::new(
        &system,
        &RunOptions {
            record: Some(vec!["sink.integral".into()]),
            ..Default::default()
        },
    )
    .unwrap();
    let ks = [0.5, 1.0, 2.0, 4.0, 8.0, 16.0];
    let results: Vec<f64> = std::thread::scope(|s| {
        let handles: Vec<_> = ks
            .iter()
            .map(|&k| {
                let plan = &plan;
                let system = &system;
                s.spawn(move || {
                    let set = system.parse_setting(&format!("gain.k={k}")).unwrap();
                    let (t, _) = plan.run_with(&[set], &mut |_, _| {}).unwrap();
                    *t.real("sink.integral").unwrap().last().unwrap()
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    // sink.integral(1) = Σ k 2 t_j² h over t_j = 0.25..1 = k * 0.9375.
    for (k, r) in ks.iter().zip(&results) {
        assert_eq!(*r, k * 0.9375, "k = {k}");
    }
    let (_d2, cyc) = system_dir("cycle.ssd", &["gain"]);
    let two = System::load(&cyc).unwrap();
    assert_eq!(
        two.components[0].fmu.unpacked(),
        two.components[1].fmu.unpacked(),
        "one unpacked FMU for both instances"
    );
}

#[test]
fn instances_of_one_loaded_fmu_are_independent() {
    let f = Fmu::load(&fmu("dahlquist")).unwrap();
    let k_vr = f.description().variable("k").unwrap().value_reference;
    let x_vr = f.description().variable("x").unwrap().value_reference;
    let finals: Vec<f64> = std::thread::scope(|s| {
        let hs: Vec<_> = (1..=4)
            .map(|j| {
                let f = f.clone();
                s.spawn(move || {
                    let mut i = f
                        .instantiate(&format!("d{j}"), &InstanceOptions::default())
                        .unwrap();
                    i.setup_experiment(None, 0.0, Some(1.0)).unwrap();
                    i.set_real(&[k_vr], &[j as f64]).unwrap();
                    i.enter_initialization_mode().unwrap();
                    i.exit_initialization_mode().unwrap();
                    for n in 0..100 {
                        i.do_step(n as f64 * 0.01, 0.01).unwrap();
                    }
                    let mut x = [0.0];
                    i.get_real(&[x_vr], &mut x).unwrap();
                    x[0]
                })
            })
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (j, x) in finals.iter().enumerate() {
        let k = (j + 1) as f64;
        assert!((x - (-k).exp()).abs() < 1e-13, "k = {k}: x(1) = {x}");
    }
}

#[test]
fn the_unpacked_folder_is_removed_when_the_fmu_is_dropped() {
    let f = Fmu::load(&fmu("gain")).unwrap();
    let dir = f.unpacked().to_path_buf();
    assert!(dir.join("binaries/linux64/gain.so").is_file());
    assert!(f.resource_uri().starts_with("file:///"));
    let i = f.instantiate("g", &InstanceOptions::default()).unwrap();
    drop(f);
    assert!(dir.is_dir(), "a live instance keeps the FMU loaded");
    drop(i);
    assert!(!dir.exists());
}

#[test]
fn csv_output_has_time_first_and_component_variable_headers() {
    let (_dir, ssd) = system_dir("chain.ssd", &["source", "gain", "sink"]);
    let t = System::load(&ssd)
        .unwrap()
        .run(&RunOptions::default())
        .unwrap();
    let mut out = Vec::new();
    t.write_csv(&mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time,sink.last,sink.integral,gain.y,src.y,src.count"
    );
    assert_eq!(lines.last().unwrap(), "1,6,2.8125,6,2,4");
}

/// A one-gain SSD whose input comes from a system connector `U`; the values of `U` and of
/// `g.k` are bound at system level.
fn system_level_ssd(
    dir: &std::path::Path,
    connector_type: &str,
    extra_connector: &str,
) -> std::path::PathBuf {
    let text = format!(
        r#"<?xml version="1.0"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="sys">
  <ssd:System name="sys">
    <ssd:Connectors><ssd:Connector name="U" kind="input">{connector_type}</ssd:Connector></ssd:Connectors>
    <ssd:Elements>
      <ssd:Component name="g" source="{}">
        <ssd:Connectors>{extra_connector}</ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections><ssd:Connection startConnector="U" endElement="g" endConnector="u"/></ssd:Connections>
    <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
      <ssv:ParameterSet version="1.0" name="top"><ssv:Parameters>
        <ssv:Parameter name="U"><ssv:Real value="0.5"/></ssv:Parameter>
        <ssv:Parameter name="g.k"><ssv:Real value="4"/></ssv:Parameter>
      </ssv:Parameters></ssv:ParameterSet>
    </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="0.5"/>
</ssd:SystemStructureDescription>"#,
        fmu("gain").display()
    );
    let p = dir.join("sys.ssd");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn system_connectors_and_system_level_parameters_are_applied() {
    let dir = tempfile::tempdir().unwrap();
    let ssd = system_level_ssd(
        dir.path(),
        r#"<ssc:Real unit="m"/>"#,
        r#"<ssd:Connector name="y" kind="output"><ssc:Real unit="m"/></ssd:Connector>"#,
    );
    let system = System::load(&ssd).unwrap();
    assert_eq!(
        system.experiment.step,
        Some(0.01),
        "the step falls back to the first FMU's DefaultExperiment"
    );
    let t = system
        .run(&RunOptions {
            step: Some(0.25),
            ..Default::default()
        })
        .unwrap();
    assert_eq!(t.real("g.y").unwrap(), [2.0, 2.0, 2.0]);
    // A declared connector that is not a variable, or of the wrong type or unit, is refused.
    let bad = system_level_ssd(dir.path(), "", r#"<ssd:Connector name="z" kind="output"/>"#);
    let msg = System::load(&bad).unwrap_err().to_string();
    assert!(msg.contains("sys.ssd:9") && msg.contains("`z`"), "{msg}");
    let bad = system_level_ssd(
        dir.path(),
        "",
        r#"<ssd:Connector name="y" kind="output"><ssc:Real unit="s"/></ssd:Connector>"#,
    );
    let msg = System::load(&bad).unwrap_err().to_string();
    assert!(
        msg.contains("unit mismatch") && msg.contains("`s`") && msg.contains("`m`"),
        "{msg}"
    );
    let bad = system_level_ssd(dir.path(), "<ssc:Boolean/>", "");
    let msg = System::load(&bad).unwrap_err().to_string();
    assert!(
        msg.contains("type mismatch") && msg.contains("Boolean") && msg.contains("g.u"),
        "{msg}"
    );
}
