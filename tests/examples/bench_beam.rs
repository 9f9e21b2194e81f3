//! Timings of the beam unit against the shell unit on the reference case: building the
//! structure, 100 Newmark steps (1 s at Δt = 0.01 s) of a 1-cos load history, with and without
//! the three tangent channels, and the QoIs of both models (max tip_dz, mean strain energy).
//!
//! `cargo run --release -p gust-uq-tests --example bench_beam` (among the cross-crate tests:
//! it needs both units, which do not depend on each other)

use fmu_beam::{BeamConfig, BeamModel};
use fmu_struct::model::{PanelLoads, StructConfig, StructModel, StructuralModel};
use std::time::Instant;

fn history(t: f64) -> PanelLoads {
    let s = 1.0
        + if t < 0.12 {
            0.5 * (1.0 - (2.0 * std::f64::consts::PI * t / 0.12).cos())
        } else {
            0.0
        };
    PanelLoads {
        fz: vec![100.0 * s; 144],
        ..PanelLoads::zeros(144)
    }
}

fn main() {
    let reps = 20;
    let t0 = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(BeamModel::new(BeamConfig::default()).expect("reference beam"));
    }
    let build = t0.elapsed().as_secs_f64() / reps as f64;
    let run = |channels: usize| -> (f64, f64, f64) {
        let mut m = BeamModel::new(BeamConfig {
            tangent_channels: channels,
            ..Default::default()
        })
        .expect("reference beam");
        let tan = |t: f64| vec![history(t); channels];
        let t0 = Instant::now();
        m.initialize(&history(0.0), &tan(0.0)).expect("initialize");
        let (mut max_dz, mut se) = (m.outputs().tip_dz, m.outputs().strain_energy);
        for k in 1..=100 {
            let t = k as f64 * 0.01;
            m.step(&history(t), &tan(t)).expect("step");
            max_dz = max_dz.max(m.outputs().tip_dz);
            se += m.outputs().strain_energy;
        }
        (t0.elapsed().as_secs_f64(), max_dz, se / 101.0)
    };
    let (t_plain, dz_b, se_b) = run(0);
    let (t_tan, _, _) = run(3);
    println!(
        "beam (40 elements): build {:.3} ms, 100 steps {:.3} ms, with 3 tangent channels {:.3} ms",
        1e3 * build,
        1e3 * t_plain,
        1e3 * t_tan
    );

    let t0 = Instant::now();
    let mut shell = StructModel::new(StructConfig::default()).expect("reference shell");
    let shell_build = t0.elapsed().as_secs_f64();
    let t0 = Instant::now();
    shell.initialize(&history(0.0), &[]).expect("initialize");
    let (mut max_dz, mut se) = (shell.outputs().tip_dz, shell.outputs().strain_energy);
    for k in 1..=100 {
        shell.step(&history(k as f64 * 0.01), &[]).expect("step");
        max_dz = max_dz.max(shell.outputs().tip_dz);
        se += shell.outputs().strain_energy;
    }
    let t_shell = t0.elapsed().as_secs_f64();
    println!(
        "shell (reference mesh): build {:.1} ms, 100 steps {:.1} ms",
        1e3 * shell_build,
        1e3 * t_shell
    );
    println!(
        "speed-up of 100 steps beam vs shell: {:.0}x",
        t_shell / t_plain
    );
    println!("QoIs: max tip_dz beam {dz_b:.6} m, shell {max_dz:.6} m (ratio {:.4}); mean strain energy beam {se_b:.3} J, shell {:.3} J (ratio {:.4})",
        dz_b / max_dz, se / 101.0, se_b / (se / 101.0));
}
