//! The beam against the shell unit on the reference wing box (the same `WingBoxConfig` and
//! `Wing`, the reference shell mesh): static tip deflection under a uniform lift (all 144
//! panels F_z = 100 N) and the first bending frequency, each within 10 %; also the masses
//! and the root bending moment of the two.
//!
//! Shell frequency: `fmu_struct::eigen::lowest_modes` (shift-invert Lanczos) on the prepared
//! shell structure. The first bending mode of either model is the mode, among the lowest
//! six, with the largest effective mass in z, (φᵀ M e_z)² / (φᵀ M φ) (e_z the rigid
//! translation along z), printed with its fraction of the total mass.
//!
//! Here, among the cross-crate tests, because it needs both units, which do not depend on
//! each other.

use faer::Mat;
use fmu_beam::dynamics::{matvec, modes};
use fmu_beam::{BeamConfig, BeamModel};
use fmu_struct::assembly::sparse_matvec;
use fmu_struct::eigen::lowest_modes;
use fmu_struct::model::{PanelLoads, StructConfig, StructModel, StructuralModel};

fn uniform_lift() -> PanelLoads {
    PanelLoads {
        fz: vec![100.0; 144],
        ..PanelLoads::zeros(144)
    }
}

/// Index of the mode with the largest z effective mass among the first `n`, and its fraction.
fn first_bending(eff_z: &[f64], mass: f64, n: usize) -> (usize, f64) {
    let k = (0..n.min(eff_z.len()))
        .max_by(|&a, &b| eff_z[a].total_cmp(&eff_z[b]))
        .expect("modes");
    (k, eff_z[k] / mass)
}

#[test]
fn static_tip_deflection_and_first_bending_frequency_match_the_shell_within_10_percent() {
    let lift = uniform_lift();
    // Shell.
    let mut shell = StructModel::new(StructConfig::default()).unwrap();
    shell.initialize(&lift, &[]).unwrap();
    let so = shell.outputs().clone();
    let prep = shell.prepared().clone();
    let sm = lowest_modes(&prep.assembled, &prep.dofs, 6, 0.0).unwrap();
    let n = prep.dofs.dof_count();
    let mut ez = vec![0.0; n];
    (0..n / 6).for_each(|i| ez[6 * i + 2] = 1.0);
    let mut m_ez = vec![0.0; n];
    sparse_matvec(&prep.assembled.m, &ez, &mut m_ez);
    let shell_eff: Vec<f64> = sm
        .shapes
        .iter()
        .map(|phi| {
            phi.iter()
                .zip(&m_ez)
                .map(|(a, b)| a * b)
                .sum::<f64>()
                .powi(2)
        })
        .collect();
    let (ks, fs) = first_bending(&shell_eff, shell.mass(), 6);
    let f_shell = sm.frequencies_hz()[ks];

    // Beam.
    let mut beam = BeamModel::new(BeamConfig::default()).unwrap();
    beam.initialize(&lift, &[]).unwrap();
    let bo = beam.outputs().clone();
    let bfull = &beam.structure().beam;
    let free = beam.free_dofs();
    let free_block =
        |a: &Mat<f64>| Mat::from_fn(free.len(), free.len(), |i, j| a[(free[i], free[j])]);
    let bm = modes(&free_block(&bfull.k), &free_block(&bfull.m)).unwrap();
    let nb = bfull.dof_count();
    let mut bez = vec![0.0; nb];
    (0..nb / 6).for_each(|i| bez[6 * i + 2] = 1.0);
    let mut bm_ez_full = vec![0.0; nb];
    matvec(&bfull.m, &bez, &mut bm_ez_full);
    let bm_ez: Vec<f64> = beam.free_dofs().iter().map(|&d| bm_ez_full[d]).collect();
    let beam_eff: Vec<f64> = bm
        .shapes
        .iter()
        .map(|phi| {
            phi.iter()
                .zip(&bm_ez)
                .map(|(a, b)| a * b)
                .sum::<f64>()
                .powi(2)
        })
        .collect();
    let (kb, fb) = first_bending(&beam_eff, beam.mass(), 6);
    let f_beam = bm.omega[kb] / std::f64::consts::TAU;

    let hz = |w: &[f64]| {
        w.iter()
            .take(6)
            .map(|w| format!("{:.3}", w / std::f64::consts::TAU))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!("lowest shell modes [Hz]: {}", hz(&sm.omega));
    println!("lowest beam modes  [Hz]: {}", hz(&bm.omega));
    println!("first bending: shell mode {} {f_shell:.4} Hz (z eff. mass {:.1} %), beam mode {} {f_beam:.4} Hz ({:.1} %), ratio beam/shell {:.4}",
        ks + 1, 100.0 * fs, kb + 1, 100.0 * fb, f_beam / f_shell);
    println!(
        "tip_dz under 144 x 100 N: shell {:.6} m, beam {:.6} m, ratio beam/shell {:.4}",
        so.tip_dz,
        bo.tip_dz,
        bo.tip_dz / so.tip_dz
    );
    println!("strain energy: shell {:.3} J, beam {:.3} J; root bending moment shell {:.2} N.m, beam {:.2} N.m",
        so.strain_energy, bo.strain_energy, so.root_bending_moment, bo.root_bending_moment);
    println!(
        "mass: shell {:.3} kg, beam {:.3} kg, ratio {:.5}",
        shell.mass(),
        beam.mass(),
        beam.mass() / shell.mass()
    );
    assert!(
        (bo.tip_dz / so.tip_dz - 1.0).abs() < 0.10,
        "tip_dz beam {} shell {}",
        bo.tip_dz,
        so.tip_dz
    );
    assert!(
        (f_beam / f_shell - 1.0).abs() < 0.10,
        "first bending beam {f_beam} Hz shell {f_shell} Hz"
    );
    assert!(
        (beam.mass() / shell.mass() - 1.0).abs() < 0.01,
        "mass beam {} shell {}",
        beam.mass(),
        shell.mass()
    );
    // Both root bending moments equal the moment of the applied loads (static equilibrium).
    assert!((bo.root_bending_moment / so.root_bending_moment - 1.0).abs() < 1e-9);
}
