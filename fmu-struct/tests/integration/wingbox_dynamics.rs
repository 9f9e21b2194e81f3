//! Dynamics of the wing-box model: energy conservation in undamped free vibration, the root
//! bending moment as the moment of the loads minus that of the inertia forces, and the modal
//! displacement field against the full one.

use fmu_struct::assembly::sparse_matvec;
use fmu_struct::model::{
    PanelLoads, SolverKind, Start, StructConfig, StructModel, StructuralModel,
};
use fmu_struct::wingbox::WingBoxConfig;

fn coarse(solver: SolverKind) -> StructConfig {
    StructConfig {
        nc: 3,
        ns: 8,
        wing_box: WingBoxConfig {
            chord_cells: 4,
            height_cells: 2,
            bay_cells: 2,
            ..Default::default()
        },
        solver,
        ..Default::default()
    }
}

fn lift(n: usize, s: f64) -> PanelLoads {
    PanelLoads {
        fx: (0..n).map(|p| s * (2.0 + (p % 3) as f64)).collect(),
        fy: (0..n).map(|p| s * (p % 2) as f64).collect(),
        fz: (0..n).map(|p| s * (50.0 + 5.0 * p as f64)).collect(),
    }
}

/// Released from static equilibrium (the load drops to zero during the first step, which
/// does the trapezoidal work ½Δu·f₀), the undamped box then keeps SE + KE constant:
/// average-acceleration Newmark conserves energy exactly for f = 0, in the full model and in
/// the modal coordinates alike.
#[test]
fn free_vibration_conserves_energy() {
    for solver in [SolverKind::Full, SolverKind::Modal { modes: 10 }] {
        let cfg = coarse(solver);
        let n = cfg.nc * cfg.ns;
        let mut m = StructModel::new(cfg).unwrap();
        m.initialize(&lift(n, 1.0), &[]).unwrap();
        let e0 = m.outputs().strain_energy;
        let zero = PanelLoads::zeros(n);
        m.step(&zero, &[]).unwrap();
        let e1 = m.outputs().strain_energy + m.outputs().kinetic_energy;
        let mut worst: f64 = 0.0;
        for _ in 0..300 {
            m.step(&zero, &[]).unwrap();
            let e = m.outputs().strain_energy + m.outputs().kinetic_energy;
            worst = worst.max((e / e1 - 1.0).abs());
        }
        println!("{solver:?}: E(0) = {e0:.6e} J, E after release {e1:.6e} J, drift over 300 steps {worst:.2e}");
        // Measured 4.5e-11 (full) and 8.9e-15 (modal); bound three times the larger.
        assert!(worst < 1.4e-10, "{worst}");
    }
}

/// In motion, the root reaction moment equals the moment of the applied loads minus the
/// moment of the inertia forces, ρᵀf − ρᵀMa (K annihilates the rigid rotation ρ).
#[test]
fn dynamic_root_moment_includes_inertia() {
    let cfg = StructConfig {
        start: Start::Rest,
        ..coarse(SolverKind::Full)
    };
    let n = cfg.nc * cfg.ns;
    let mut m = StructModel::new(cfg.clone()).unwrap();
    m.initialize(&PanelLoads::zeros(n), &[]).unwrap();
    let prep = m.prepared().clone();
    let nodes = &prep.wing_box.mesh.nodes;
    let mut rho = vec![0.0; 6 * nodes.len()];
    for (i, x) in nodes.iter().enumerate() {
        rho[6 * i + 1] = -x[2];
        rho[6 * i + 2] = x[1];
        rho[6 * i + 3] = 1.0;
    }
    let lp = &prep.load_points;
    let mut worst: f64 = 0.0;
    let mut inertia_share: f64 = 0.0;
    for k in 1..=15 {
        let l = lift(n, (k as f64 * 0.4).sin());
        m.step(&l, &[]).unwrap();
        let s = m.full_state().unwrap();
        let mut ma = vec![0.0; s.a.len()];
        sparse_matvec(&prep.assembled.m, &s.a, &mut ma);
        let inertia: f64 = rho.iter().zip(&ma).map(|(r, f)| r * f).sum();
        let applied: f64 = (0..n)
            .map(|p| lp[p][1] * l.fz[p] - lp[p][2] * l.fy[p])
            .sum();
        let rbm = m.outputs().root_bending_moment;
        let scale = applied.abs().max(inertia.abs());
        worst = worst.max((rbm - (applied - inertia)).abs() / scale);
        inertia_share = inertia_share.max(inertia.abs() / scale);
    }
    println!("root moment vs loads − inertia: worst relative difference {worst:.2e}; inertia forces up to {:.0} % of the larger of the two moments", 100.0 * inertia_share);
    assert!(
        inertia_share > 0.05,
        "the check must exercise the inertia term"
    );
    // Measured 4.1e-12; bound three times that.
    assert!(worst < 1.3e-11, "{worst}");
}

/// The modal displacement field Φq + R f matches the full one in a slowly varying load
/// history, and the load-point displacements equal Gᵀu of that field.
#[test]
fn modal_displacement_field_matches_full() {
    let n = 24;
    let mut full = StructModel::new(coarse(SolverKind::Full)).unwrap();
    let mut modal = StructModel::new(coarse(SolverKind::Modal { modes: 12 })).unwrap();
    for k in 0..=30 {
        let l = lift(n, 1.0 + 0.5 * (k as f64 * 0.05).sin());
        for m in [&mut full, &mut modal] {
            if k == 0 {
                m.initialize(&l, &[]).unwrap();
            } else {
                m.step(&l, &[]).unwrap();
            }
        }
    }
    let uf = full.displacement().unwrap().unwrap();
    let um = modal.displacement().unwrap().unwrap();
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let diff: Vec<f64> = uf.iter().zip(&um).map(|(a, b)| a - b).collect();
    let rel = norm(&diff) / norm(&uf);
    let mut ulp = vec![0.0; 3 * n];
    modal.prepared().load_map.gather(&um, &mut ulp);
    let o = modal.outputs();
    let lp_err = (0..n)
        .map(|p| (ulp[3 * p + 2] - o.uz[p]).abs() + (ulp[3 * p] - o.ux[p]).abs())
        .fold(0.0, f64::max);
    println!("modal vs full displacement field: relative L2 difference {rel:.2e}; Gᵀu vs uz outputs {lp_err:.2e} m");
    assert!(rel < 5e-3, "{rel}");
    assert!(lp_err < 1e-12 * norm(&um), "{lp_err}");
}
