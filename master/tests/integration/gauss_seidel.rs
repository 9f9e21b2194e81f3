//! The stepping order: a source -> gain -> sink chain in an SSP gives exactly the sequence a
//! Gauss-Seidel sweep must give, computed by hand here; a cycle stepped Jacobi-style obeys
//! the Jacobi relation exactly.

use crate::common;

use common::*;
use master::{Plan, RunOptions, System};

/// source: y = a t², a = 2 (inline SSD value); gain: y = k u, k = 3 (gain.ssv);
/// sink: last = u, integral = Σ u h. h = 0.25 (SSD annotation), t in [0, 1].
/// Gauss-Seidel: every component sees its upstream output at the end of the step, so
/// sink.last(t) = 6 t² and sink.integral(t_n) = Σ_{j<=n} 6 t_j² h. All values are dyadic,
/// hence exact in floating point: the comparison is `==`.
const TIMES: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];
const SRC_Y: [f64; 5] = [0.0, 0.125, 0.5, 1.125, 2.0];
const GAIN_Y: [f64; 5] = [0.0, 0.375, 1.5, 3.375, 6.0];
const SINK_LAST: [f64; 5] = [0.0, 0.375, 1.5, 3.375, 6.0];
const SINK_INTEGRAL: [f64; 5] = [0.0, 0.09375, 0.46875, 1.3125, 2.8125];

fn check_chain(system: &System) {
    let names: Vec<&str> = system
        .schedule
        .order()
        .iter()
        .map(|&k| system.components[k].name.as_str())
        .collect();
    assert_eq!(
        names,
        ["src", "gain", "sink"],
        "upstream first, although the file lists sink first"
    );
    let t = system.run(&RunOptions::default()).unwrap();
    assert_eq!(t.time, TIMES);
    assert_eq!(t.real("src.y").unwrap(), SRC_Y);
    assert_eq!(t.integer("src.count").unwrap(), [0, 1, 2, 3, 4]);
    assert_eq!(t.real("gain.y").unwrap(), GAIN_Y);
    assert_eq!(t.real("sink.last").unwrap(), SINK_LAST);
    assert_eq!(t.real("sink.integral").unwrap(), SINK_INTEGRAL);
}

#[test]
fn a_chain_in_an_ssd_follows_the_gauss_seidel_sequence() {
    let (_dir, ssd) = system_dir("chain.ssd", &["source", "gain", "sink"]);
    check_chain(&System::load(&ssd).unwrap());
}

#[test]
fn the_same_chain_packed_as_an_ssp_archive_gives_the_same_sequence() {
    let dir = tempfile::tempdir().unwrap();
    let mut e = vec![
        (
            "SystemStructure.ssd".to_string(),
            std::fs::read(data("chain.ssd")).unwrap(),
        ),
        ("resources/".to_string(), Vec::new()),
    ];
    for id in ["source", "gain", "sink"] {
        e.push((
            format!("resources/{id}.fmu"),
            std::fs::read(fmu(id)).unwrap(),
        ));
    }
    e.push((
        "resources/gain.ssv".to_string(),
        std::fs::read(data("gain.ssv")).unwrap(),
    ));
    let ssp = dir.path().join("chain.ssp");
    write_zip(&ssp, &e);
    check_chain(&System::load(&ssp).unwrap());
}

#[test]
fn initialisation_propagates_along_the_chain() {
    // Starting at t0 = 0.5, the outputs recorded at t0 come from the initialisation sweep:
    // sink.last(t0) = 3 * 2 * 0.25 = 1.5 only if gain's output was set as sink's input
    // between enter and exit initialisation mode, after src's output was set as gain's.
    let (_dir, ssd) = system_dir("chain.ssd", &["source", "gain", "sink"]);
    let system = System::load(&ssd).unwrap();
    let t = system
        .run(&RunOptions {
            start: Some(0.5),
            stop: Some(0.75),
            ..Default::default()
        })
        .unwrap();
    assert_eq!(t.time, [0.5, 0.75]);
    assert_eq!(t.real("sink.last").unwrap(), [1.5, 3.375]);
    assert_eq!(t.real("sink.integral").unwrap(), [0.0, 3.375 * 0.25]);
}

#[test]
fn cli_style_settings_override_the_system_file() {
    let (_dir, ssd) = system_dir("chain.ssd", &["source", "gain", "sink"]);
    let system = System::load(&ssd).unwrap();
    let k = system.parse_setting("gain.k=0.5").unwrap();
    let plan = Plan::new(
        &system,
        &RunOptions {
            settings: vec![k],
            record: Some(vec!["sink.last".into()]),
            ..Default::default()
        },
    )
    .unwrap();
    let t = plan.run().unwrap();
    // sink.last = 0.5 * 2 t².
    assert_eq!(
        t.real("sink.last").unwrap(),
        [0.0, 0.0625, 0.25, 0.5625, 1.0]
    );
    assert_eq!(t.columns.len(), 1);
}

#[test]
fn a_cycle_stepped_jacobi_style_obeys_the_jacobi_relation() {
    let (_dir, ssd) = system_dir("cycle.ssd", &["gain"]);
    let system = System::load(&ssd).unwrap();
    assert_eq!(
        system.cycles(),
        vec![vec!["g1".to_string(), "g2".to_string()]]
    );
    let settings = vec![
        system.parse_setting("g1.k=0.5").unwrap(),
        system.parse_setting("g2.k=3").unwrap(),
        system.parse_setting("g1.u=1").unwrap(),
    ];
    let t = system
        .run(&RunOptions {
            step: Some(0.125),
            jacobi: true,
            settings,
            ..Default::default()
        })
        .unwrap();
    let (y1, y2) = (t.real("g1.y").unwrap(), t.real("g2.y").unwrap());
    assert_eq!(y1.len(), 9);
    assert!(y1.iter().chain(y2).any(|&y| y != 0.0));
    for n in 0..8 {
        // Jacobi: each member's input for t_n -> t_(n+1) is the other's output at t_n.
        assert_eq!(y1[n + 1], 0.5 * y2[n], "step {n}");
        assert_eq!(y2[n + 1], 3.0 * y1[n], "step {n}");
    }
}
