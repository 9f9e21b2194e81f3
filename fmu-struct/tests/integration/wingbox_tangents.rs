//! Tangent outputs against central finite differences of the input-load perturbation, and
//! the model's input checks. The outputs are linear (tip_dz, root bending moment) or
//! quadratic (energies) in the loads, so the central difference with any step is exact up
//! to round-off: the tolerance is 1e-8 relative.

use fmu_struct::model::{
    ModelError, PanelLoads, SolverKind, Start, StructConfig, StructModel, StructuralModel,
};
use fmu_struct::wingbox::WingBoxConfig;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const STEPS: usize = 12;

fn coarse(solver: SolverKind, start: Start, alpha: f64, beta: f64) -> StructConfig {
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
        start,
        rayleigh_alpha: alpha,
        rayleigh_beta: beta,
        ..Default::default()
    }
}

fn random_loads(rng: &mut ChaCha8Rng, n: usize) -> PanelLoads {
    let mut v = || {
        (0..n)
            .map(|_| rng.random_range(-100.0..100.0))
            .collect::<Vec<f64>>()
    };
    PanelLoads {
        fx: v(),
        fy: v(),
        fz: v(),
    }
}

fn axpy(a: &PanelLoads, s: f64, b: &PanelLoads) -> PanelLoads {
    let f = |x: &Vec<f64>, y: &Vec<f64>| x.iter().zip(y).map(|(x, y)| x + s * y).collect();
    PanelLoads {
        fx: f(&a.fx, &b.fx),
        fy: f(&a.fy, &b.fy),
        fz: f(&a.fz, &b.fz),
    }
}

/// The four scalar outputs at every time of a run.
fn history(
    cfg: &StructConfig,
    loads: &[PanelLoads],
    tangents: &[Vec<PanelLoads>],
) -> (Vec<[f64; 4]>, Vec<Vec<[f64; 4]>>) {
    let mut m = StructModel::new(cfg.clone()).unwrap();
    let mut out = Vec::new();
    let mut tan = Vec::new();
    for (k, l) in loads.iter().enumerate() {
        if k == 0 {
            m.initialize(l, &tangents[k]).unwrap();
        } else {
            m.step(l, &tangents[k]).unwrap();
        }
        let o = m.outputs();
        out.push([
            o.tip_dz,
            o.strain_energy,
            o.kinetic_energy,
            o.root_bending_moment,
        ]);
        tan.push(
            o.tangents
                .iter()
                .map(|t| {
                    [
                        t.tip_dz,
                        t.strain_energy,
                        t.kinetic_energy,
                        t.root_bending_moment,
                    ]
                })
                .collect(),
        );
    }
    (out, tan)
}

fn check(cfg_base: StructConfig, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = cfg_base.nc * cfg_base.ns;
    let loads: Vec<PanelLoads> = (0..=STEPS).map(|_| random_loads(&mut rng, n)).collect();
    let dirs: Vec<Vec<PanelLoads>> = (0..=STEPS)
        .map(|_| (0..3).map(|_| random_loads(&mut rng, n)).collect())
        .collect();
    let cfg = StructConfig {
        tangent_channels: 3,
        ..cfg_base.clone()
    };
    let (_, tan) = history(&cfg, &loads, &dirs);
    let none: Vec<Vec<PanelLoads>> = vec![Vec::new(); STEPS + 1];
    let h = 1.0;
    let mut worst: f64 = 0.0;
    for ch in 0..3 {
        let plus: Vec<PanelLoads> = loads
            .iter()
            .zip(&dirs)
            .map(|(l, d)| axpy(l, h, &d[ch]))
            .collect();
        let minus: Vec<PanelLoads> = loads
            .iter()
            .zip(&dirs)
            .map(|(l, d)| axpy(l, -h, &d[ch]))
            .collect();
        let (yp, _) = history(&cfg_base, &plus, &none);
        let (ym, _) = history(&cfg_base, &minus, &none);
        for q in 0..4 {
            let scale = (0..=STEPS).map(|k| tan[k][ch][q].abs()).fold(0.0, f64::max);
            assert!(scale > 0.0);
            for k in 0..=STEPS {
                let fd = (yp[k][q] - ym[k][q]) / (2.0 * h);
                let err = (fd - tan[k][ch][q]).abs() / scale;
                worst = worst.max(err);
                assert!(
                    err < 1e-8,
                    "channel {ch} output {q} step {k}: tangent {} vs fd {fd}",
                    tan[k][ch][q]
                );
            }
        }
    }
    println!(
        "{:?} {:?}: largest tangent-vs-FD error {worst:.2e} (relative to the output's tangent scale)",
        cfg_base.solver, cfg_base.start
    );
}

#[test]
fn full_model_tangents_equal_finite_differences() {
    check(
        coarse(SolverKind::Full, Start::StaticEquilibrium, 0.0, 0.0),
        1,
    );
}

#[test]
fn damped_rest_start_tangents_equal_finite_differences() {
    check(coarse(SolverKind::Full, Start::Rest, 0.5, 1e-4), 2);
}

#[test]
fn modal_model_tangents_equal_finite_differences() {
    check(
        coarse(SolverKind::Modal { modes: 10 }, Start::Rest, 0.2, 2e-4),
        3,
    );
}

#[test]
fn static_root_moment_is_the_moment_of_the_loads() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for solver in [SolverKind::Full, SolverKind::Modal { modes: 8 }] {
        let cfg = StructConfig {
            solver,
            ..coarse(solver, Start::StaticEquilibrium, 0.0, 0.0)
        };
        let loads = random_loads(&mut rng, cfg.nc * cfg.ns);
        let mut m = StructModel::new(cfg.clone()).unwrap();
        m.initialize(&loads, &[]).unwrap();
        let lp = &m.prepared().load_points;
        let mx: f64 = (0..lp.len())
            .map(|p| lp[p][1] * loads.fz[p] - lp[p][2] * loads.fy[p])
            .sum();
        let scale: f64 = (0..lp.len()).map(|p| (lp[p][1] * loads.fz[p]).abs()).sum();
        let rbm = m.outputs().root_bending_moment;
        println!("{solver:?}: root bending moment {rbm:.6} N·m, moment of the loads {mx:.6} N·m");
        assert!((rbm - mx).abs() < 1e-9 * scale, "{rbm} vs {mx}");
    }
}

#[test]
fn bad_loads_and_parameters_are_named() {
    let cfg = coarse(SolverKind::Full, Start::StaticEquilibrium, 0.0, 0.0);
    let n = cfg.nc * cfg.ns;
    let mut m = StructModel::new(cfg.clone()).unwrap();
    assert!(matches!(
        m.step(&PanelLoads::zeros(n), &[]),
        Err(ModelError::NotInitialized)
    ));
    m.initialize(&PanelLoads::zeros(n), &[]).unwrap();
    m.step(&PanelLoads::zeros(n), &[]).unwrap();
    let mut bad = PanelLoads::zeros(n);
    bad.fz[cfg.ns + 2] = f64::NAN; // panel (1, 2): Fz[2,3]
    let e = m.step(&bad, &[]).unwrap_err();
    assert!(
        matches!(&e, ModelError::NonFiniteLoad { variable, time, .. } if variable == "Fz[2,3]" && (*time - 0.02).abs() < 1e-12),
        "{e}"
    );
    assert!(
        e.to_string().contains("Fz[2,3]") && e.to_string().contains("0.02"),
        "{e}"
    );
    let mut bad = PanelLoads::zeros(n);
    bad.fx[0] = f64::INFINITY;
    assert!(m
        .initialize(&bad, &[])
        .unwrap_err()
        .to_string()
        .contains("Fx[1,1]"));
    let short = PanelLoads {
        fy: vec![0.0; n - 1],
        ..PanelLoads::zeros(n)
    };
    assert!(matches!(
        m.initialize(&short, &[]),
        Err(ModelError::LoadLength { .. })
    ));
    assert!(matches!(
        m.initialize(&PanelLoads::zeros(n), &[PanelLoads::zeros(n)]),
        Err(ModelError::TangentCount { .. })
    ));
    let mut tm = StructModel::new(StructConfig {
        tangent_channels: 1,
        ..cfg.clone()
    })
    .unwrap();
    let mut badt = PanelLoads::zeros(n);
    badt.fy[3] = f64::NAN;
    let e = tm.initialize(&PanelLoads::zeros(n), &[badt]).unwrap_err();
    assert!(e.to_string().contains("tangent 1 of Fy[1,4]"), "{e}");
    for (c, name) in [
        (
            StructConfig {
                dt: 0.0,
                ..cfg.clone()
            },
            "dt",
        ),
        (
            StructConfig {
                rayleigh_alpha: -1.0,
                ..cfg.clone()
            },
            "rayleigh_alpha",
        ),
        (
            StructConfig {
                tangent_channels: 4,
                ..cfg.clone()
            },
            "tangent_channels",
        ),
        (
            StructConfig {
                solver: SolverKind::Modal { modes: 0 },
                ..cfg.clone()
            },
            "modes",
        ),
        (
            StructConfig {
                wing_box: WingBoxConfig {
                    rib_thickness: -1e-3,
                    ..cfg.wing_box
                },
                ..cfg.clone()
            },
            "box.rib_thickness",
        ),
    ] {
        let e = StructModel::new(c).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
}

#[test]
fn vtk_time_series_of_a_run() {
    for solver in [SolverKind::Full, SolverKind::Modal { modes: 6 }] {
        let dir = std::env::temp_dir().join(format!(
            "wingbox_run_vtk_{}_{}",
            std::process::id(),
            matches!(solver, SolverKind::Full)
        ));
        let cfg = StructConfig {
            vtk_dir: Some(dir.clone()),
            ..coarse(solver, Start::StaticEquilibrium, 0.0, 0.0)
        };
        let n = cfg.nc * cfg.ns;
        let mut l = PanelLoads::zeros(n);
        l.fz.iter_mut().for_each(|v| *v = 50.0);
        let mut m = StructModel::new(cfg).unwrap();
        m.initialize(&l, &[]).unwrap();
        m.step(&l, &[]).unwrap();
        m.step(&l, &[]).unwrap();
        let pvd = std::fs::read_to_string(dir.join("series.pvd")).unwrap();
        assert_eq!(pvd.matches("<DataSet").count(), 3);
        let last = std::fs::read_to_string(dir.join("step_000002.vtu")).unwrap();
        assert!(last.contains("Name=\"displacement\""));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
