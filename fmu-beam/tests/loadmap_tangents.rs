//! Load mapping (static equivalence, the transpose as a rigid-section motion), the root
//! bending moment in static equilibrium, and the tangent outputs against finite differences
//! of the load perturbation.

#![allow(clippy::needless_range_loop)] // load-point index p runs over several arrays

use fmu_beam::{BeamConfig, BeamModel};
use struct_interface::{PanelLoads, Start, StructOutputs, StructuralModel};

/// Deterministic loads with all three components varying over the grid.
fn loads(n: usize, seed: f64) -> PanelLoads {
    let g = |k: usize, c: f64| ((k as f64 + 1.0) * (0.37 + c) + seed).sin();
    PanelLoads {
        fx: (0..n).map(|k| 10.0 * g(k, 0.1)).collect(),
        fy: (0..n).map(|k| 5.0 * g(k, 0.2)).collect(),
        fz: (0..n).map(|k| 100.0 + 40.0 * g(k, 0.3)).collect(),
    }
}

#[test]
fn load_map_preserves_force_and_moment_and_its_transpose_is_rigid() {
    let cfg = BeamConfig {
        wing: wing::Wing {
            planform: wing::Planform {
                sweep_le_deg: 10.0,
                dihedral_deg: 3.0,
                ..Default::default()
            },
            ..Default::default()
        },
        ..Default::default()
    };
    let m = BeamModel::new(cfg.clone()).unwrap();
    let lp = cfg.wing.lattice(cfg.nc, cfg.ns).unwrap().load_points;
    let nodes = &m.structure().beam.nodes;
    let map = m.load_map();
    let l = loads(lp.len(), 0.3);
    let f_lp: Vec<f64> = (0..lp.len())
        .flat_map(|p| [l.fx[p], l.fy[p], l.fz[p]])
        .collect();
    let mut f = vec![0.0; map.n_dof];
    map.spread(&f_lp, &mut f);
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let o = [0.3, -1.0, 0.2]; // any reference point
    let (mut fa, mut ma, mut fn_, mut mn) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    for p in 0..lp.len() {
        let force = [l.fx[p], l.fy[p], l.fz[p]];
        let mo = cross([lp[p][0] - o[0], lp[p][1] - o[1], lp[p][2] - o[2]], force);
        (0..3).for_each(|d| {
            fa[d] += force[d];
            ma[d] += mo[d];
        });
    }
    for (i, x) in nodes.iter().enumerate() {
        let force = [f[6 * i], f[6 * i + 1], f[6 * i + 2]];
        let mo = cross([x[0] - o[0], x[1] - o[1], x[2] - o[2]], force);
        (0..3).for_each(|d| {
            fn_[d] += force[d];
            mn[d] += mo[d] + f[6 * i + 3 + d];
        });
    }
    let scale_f = fa.iter().map(|v: &f64| v.abs()).fold(0.0, f64::max);
    let scale_m = ma.iter().map(|v: &f64| v.abs()).fold(0.0, f64::max);
    let ef = (0..3).map(|d| (fn_[d] - fa[d]).abs()).fold(0.0, f64::max) / scale_f;
    let em = (0..3).map(|d| (mn[d] - ma[d]).abs()).fold(0.0, f64::max) / scale_m;
    println!("applied force {fa:.6?} N, moment {ma:.6?} N.m; nodal sums rel. error force {ef:.2e}, moment {em:.2e}");
    assert!(ef < 1e-10 && em < 1e-10, "{ef} {em}");

    // Transpose: a rigid-body motion of the beam moves the load points rigidly.
    let (t, w) = ([1e-3, -2e-3, 3e-3], [2e-4, -1e-4, 3e-4]);
    let mut u = vec![0.0; map.n_dof];
    for (i, x) in nodes.iter().enumerate() {
        let r = cross(w, *x);
        (0..3).for_each(|d| {
            u[6 * i + d] = t[d] + r[d];
            u[6 * i + 3 + d] = w[d];
        });
    }
    let mut u_lp = vec![0.0; 3 * lp.len()];
    map.gather(&u, &mut u_lp);
    let err = (0..lp.len())
        .map(|p| {
            let r = cross(w, lp[p]);
            (0..3)
                .map(|d| (u_lp[3 * p + d] - t[d] - r[d]).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    println!("rigid motion at the load points: max error {err:.2e} m");
    assert!(err < 1e-15);
    // Virtual work: F·(Gᵀu) = (G F)·u for any u.
    let uu: Vec<f64> = (0..map.n_dof)
        .map(|k| ((k * 7 % 13) as f64 - 6.0) * 1e-3)
        .collect();
    map.gather(&uu, &mut u_lp);
    let lhs: f64 = f_lp.iter().zip(&u_lp).map(|(a, b)| a * b).sum();
    let rhs: f64 = f.iter().zip(&uu).map(|(a, b)| a * b).sum();
    assert!(
        (lhs - rhs).abs() < 1e-12 * lhs.abs().max(rhs.abs()),
        "{lhs} {rhs}"
    );
}

#[test]
fn static_root_bending_moment_is_the_moment_of_the_applied_loads() {
    let swept = wing::Wing {
        planform: wing::Planform {
            sweep_le_deg: 15.0,
            dihedral_deg: 5.0,
            ..Default::default()
        },
        ..Default::default()
    };
    for w in [wing::Wing::default(), swept] {
        let cfg = BeamConfig {
            wing: w,
            ..Default::default()
        };
        let lp = cfg.wing.lattice(cfg.nc, cfg.ns).unwrap().load_points;
        let l = loads(lp.len(), 1.1);
        let mut m = BeamModel::new(cfg.clone()).unwrap();
        m.initialize(&l, &[]).unwrap();
        let applied: f64 = (0..lp.len())
            .map(|p| lp[p][1] * l.fz[p] - lp[p][2] * l.fy[p])
            .sum();
        let got = m.outputs().root_bending_moment;
        let p = cfg.wing.planform;
        println!("sweep {} deg, dihedral {} deg: root bending moment {got:.6} N.m, sum (y F_z - z F_y) {applied:.6} N.m, tip_dz {:.6} m",
            p.sweep_le_deg, p.dihedral_deg, m.outputs().tip_dz);
        assert!(
            (got - applied).abs() < 1e-10 * applied.abs(),
            "{got} vs {applied}"
        );
    }
}

fn scalars(o: &StructOutputs) -> [f64; 4] {
    [
        o.tip_dz,
        o.strain_energy,
        o.kinetic_energy,
        o.root_bending_moment,
    ]
}

#[test]
fn tangent_outputs_equal_finite_differences_of_the_load_perturbation() {
    let n = 144;
    let base = loads(n, 0.0);
    let dirs: Vec<PanelLoads> = (0..3).map(|k| loads(n, 2.0 + k as f64)).collect();
    let pulse = |t: f64| {
        if t < 0.12 {
            0.5 * (1.0 - (2.0 * std::f64::consts::PI * t / 0.12).cos())
        } else {
            0.0
        }
    };
    let scaled = |l: &PanelLoads, s: f64| PanelLoads {
        fx: l.fx.iter().map(|v| v * s).collect(),
        fy: l.fy.iter().map(|v| v * s).collect(),
        fz: l.fz.iter().map(|v| v * s).collect(),
    };
    let add = |a: &PanelLoads, b: &PanelLoads, e: f64| PanelLoads {
        fx: a.fx.iter().zip(&b.fx).map(|(x, y)| x + e * y).collect(),
        fy: a.fy.iter().zip(&b.fy).map(|(x, y)| x + e * y).collect(),
        fz: a.fz.iter().zip(&b.fz).map(|(x, y)| x + e * y).collect(),
    };
    for start in [Start::StaticEquilibrium, Start::Rest] {
        let cfg = BeamConfig {
            start,
            tangent_channels: 3,
            rayleigh_alpha: 0.2,
            rayleigh_beta: 2e-4,
            ..Default::default()
        };
        let at = |t: f64| scaled(&base, 1.0 + pulse(t));
        let dat = |t: f64| -> Vec<PanelLoads> {
            dirs.iter().map(|d| scaled(d, 0.5 + pulse(t))).collect()
        };
        let mut m = BeamModel::new(cfg.clone()).unwrap();
        let eps = 1e-3;
        let plain = BeamConfig {
            tangent_channels: 0,
            ..cfg
        };
        let mut plus: Vec<BeamModel> = (0..3)
            .map(|_| BeamModel::new(plain.clone()).unwrap())
            .collect();
        let mut minus: Vec<BeamModel> = (0..3)
            .map(|_| BeamModel::new(plain.clone()).unwrap())
            .collect();
        let mut worst = 0.0f64;
        for step in 0..=30 {
            let t = step as f64 * 0.01;
            let (f, df) = (at(t), dat(t));
            if step == 0 {
                m.initialize(&f, &df).unwrap();
            } else {
                m.step(&f, &df).unwrap();
            }
            for k in 0..3 {
                let (fp, fm) = (add(&f, &df[k], eps), add(&f, &df[k], -eps));
                if step == 0 {
                    plus[k].initialize(&fp, &[]).unwrap();
                    minus[k].initialize(&fm, &[]).unwrap();
                } else {
                    plus[k].step(&fp, &[]).unwrap();
                    minus[k].step(&fm, &[]).unwrap();
                }
                let (sp, sm) = (scalars(plus[k].outputs()), scalars(minus[k].outputs()));
                let tg = m.outputs().tangents[k];
                let tan = [
                    tg.tip_dz,
                    tg.strain_energy,
                    tg.kinetic_energy,
                    tg.root_bending_moment,
                ];
                // Scale of each output's tangent over the run: its value scale.
                let scale = [1e-3, 10.0, 1.0, 1e3];
                for q in 0..4 {
                    let fd = (sp[q] - sm[q]) / (2.0 * eps);
                    let e = (fd - tan[q]).abs() / tan[q].abs().max(scale[q]);
                    worst = worst.max(e);
                }
            }
        }
        println!("{start:?}: worst relative difference tangent vs central difference over 31 steps, 3 channels, 4 outputs: {worst:.2e}");
        assert!(worst < 1e-8, "{worst}");
    }
}
