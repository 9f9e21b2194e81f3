//! The skin-pressure load path (`load_path = skin_pressure`, docs/design.md section 6) on the
//! full-contour box: force and moment equivalence without the spill, the spill's excess
//! against an independent count from the spill cells' areas, and the modal model against the
//! full model in this mode.

use fmu_struct::loadmap::LoadMap;
use fmu_struct::model::{
    LoadPath, PanelLoads, SolverKind, Start, StructConfig, StructModel, StructuralModel,
    DEFAULT_MODES,
};
use fmu_struct::pressure::skin_pressure;
use fmu_struct::wingbox::{quad_area, Contour, WingBox, WingBoxConfig, LOWER_SKIN, UPPER_SKIN};
use wing::{Lattice, Section, Wing};

/// Panel forces: vertical F_z of an elliptic span loading with a 1/√ξ-like chordwise
/// peak toward the leading edge (a flat plate's Δp ∝ √((1 − ξ)/ξ), averaged over each
/// panel), plus a small drag and side force so that all three components are exercised.
fn lifting_loads(l: &Lattice, total: f64) -> PanelLoads {
    let (nc, ns) = (l.nc, l.ns);
    let half = *l.y.last().unwrap();
    let mut loads = PanelLoads::zeros(nc * ns);
    let chordwise = |a: f64, b: f64| {
        // ∫ √((1 − ξ)/ξ) dξ = √(ξ(1 − ξ)) + asin(√ξ) (flat-plate loading).
        let f = |x: f64| (x * (1.0 - x)).sqrt() + x.sqrt().asin();
        f(b) - f(a)
    };
    let mut sum = 0.0;
    for i in 0..nc {
        for j in 0..ns {
            let ym = 0.5 * (l.y[j] + l.y[j + 1]);
            let w = (1.0 - (ym / half).powi(2)).sqrt() * (l.y[j + 1] - l.y[j]);
            let v = w * chordwise(l.xc[i], l.xc[i + 1]);
            loads.fz[l.panel_index(i, j)] = v;
            sum += v;
        }
    }
    for k in 0..nc * ns {
        loads.fz[k] *= total / sum;
        loads.fx[k] = -0.02 * loads.fz[k];
        loads.fy[k] = 0.01 * loads.fz[k];
    }
    loads
}

/// Bound on the spill's vertical excess against the count: measured up to 1.0e-5 (the
/// skin cells are slightly warped, so the planar corner-share formula is not exact for their
/// lumped areas); three times that.
const TOL_Z: f64 = 3e-5;
/// Bound on the spill's root-moment excess against the count: measured up to 8.8e-5 (the
/// count puts a spar cell's share at the skin node's station); three times that.
const TOL_M: f64 = 3e-4;

fn forces(l: &PanelLoads) -> Vec<f64> {
    (0..l.fz.len())
        .flat_map(|k| [l.fx[k], l.fy[k], l.fz[k]])
        .collect()
}

/// (Σ f_z [N], M_x = Σ (y f_z − z f_y) + Σ m_x [N·m]) of nodal forces `f`.
fn vertical_and_moment(wb: &WingBox, f: &[f64]) -> (f64, f64) {
    let mut z = 0.0;
    let mut m = 0.0;
    for (n, x) in wb.mesh.nodes.iter().enumerate() {
        z += f[6 * n + 2];
        m += x[1] * f[6 * n + 2] - x[2] * f[6 * n + 1] + f[6 * n + 3];
    }
    (z, m)
}

struct Case {
    wing: Wing,
    wb: WingBox,
    lattice: Lattice,
}

fn case(section: &str, refine: usize) -> Case {
    let wing = Wing {
        airfoil: Section::parse(section).unwrap(),
        ..Wing::default()
    };
    let wb = WingBox::build(
        &wing,
        &WingBoxConfig {
            refine,
            ..Default::default()
        },
        Contour::Full,
    )
    .unwrap();
    let lattice = wing.lattice(6, 24).unwrap();
    Case { wing, wb, lattice }
}

fn spread(map: &LoadMap, f_lp: &[f64]) -> Vec<f64> {
    let mut f = vec![0.0; map.n_dof];
    map.spread(f_lp, &mut f);
    f
}

#[test]
fn without_spill_the_force_and_root_moment_are_the_aerodynamic_ones() {
    for section in ["NACA 2417", "LS(1)-0417"] {
        let c = case(section, 1);
        let loads = lifting_loads(&c.lattice, 15_000.0);
        let f_lp = forces(&loads);
        let map = skin_pressure(&c.wb, &c.wing, &c.lattice, false).unwrap();
        let (z, m) = vertical_and_moment(&c.wb, &spread(&map, &f_lp));
        let lp = &c.lattice.load_points;
        let z_aero: f64 = loads.fz.iter().sum();
        let m_aero: f64 = (0..lp.len())
            .map(|k| lp[k][1] * loads.fz[k] - lp[k][2] * loads.fy[k])
            .sum();
        println!(
            "{section}, no spill: vertical {z:.6} N vs {z_aero:.6} N ({:.1e}), M_x {m:.5} vs {m_aero:.5} N·m ({:.1e})",
            z / z_aero - 1.0,
            m / m_aero - 1.0
        );
        // Measured within 4e-16 and 7e-16 (round-off of the 2 x 2 solve per load point and
        // the sums); bound 1e-13.
        assert!((z / z_aero - 1.0).abs() < 1e-13 && (m / m_aero - 1.0).abs() < 1e-13);
        // The box contour has no skin under the front and rear panels: refused.
        let boxed = WingBox::new(&c.wing, &WingBoxConfig::default()).unwrap();
        assert!(matches!(
            skin_pressure(&boxed, &c.wing, &c.lattice, false),
            Err(fmu_struct::loadmap::LoadMapError::NoSkin { .. })
        ));
    }
}

#[test]
fn the_spill_adds_what_the_spill_cells_areas_predict() {
    for (section, refine) in [("NACA 2417", 1), ("LS(1)-0417", 1), ("LS(1)-0417", 2)] {
        let c = case(section, refine);
        let loads = lifting_loads(&c.lattice, 15_000.0);
        let f_lp = forces(&loads);
        let skin = spread(
            &skin_pressure(&c.wb, &c.wing, &c.lattice, false).unwrap(),
            &f_lp,
        );
        let with = spread(
            &skin_pressure(&c.wb, &c.wing, &c.lattice, true).unwrap(),
            &f_lp,
        );
        let (z0, m0) = vertical_and_moment(&c.wb, &skin);
        let (z1, m1) = vertical_and_moment(&c.wb, &with);
        // Independent count: the corner share of a planar bilinear cell is
        // ∫ N_a dA = (A + T_a)/6, T_a the area of the triangle of corner a and its two
        // neighbours (A/4 for a parallelogram). Lumped skin areas A_a = Σ over the skin cells,
        // nodal tractions t_a = f_a/A_a, and each spar or rib cell adds Σ_a (A + T_a)/6 t_a
        // over its skin nodes.
        let mesh = &c.wb.mesh;
        let is_skin = |s: usize| s == UPPER_SKIN || s == LOWER_SKIN;
        let share = |q: &[usize; 4], k: usize| {
            let x = q.map(|n| mesh.nodes[n]);
            let (p, a, b) = (x[k], x[(k + 1) % 4], x[(k + 3) % 4]);
            let (u, v) = (
                [0, 1, 2].map(|d| a[d] - p[d]),
                [0, 1, 2].map(|d| b[d] - p[d]),
            );
            let cr = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            let t = 0.5 * (cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]).sqrt();
            (quad_area(x) + t) / 6.0
        };
        let mut a = vec![0.0; mesh.nodes.len()];
        for (q, &s) in mesh.quads.iter().zip(&mesh.cell_section) {
            if is_skin(s) {
                (0..4).for_each(|k| a[q[k]] += share(q, k));
            }
        }
        let (mut dz, mut dm) = (0.0, 0.0);
        for (q, &s) in mesh.quads.iter().zip(&mesh.cell_section) {
            if !is_skin(s) {
                for k in (0..4).filter(|&k| a[q[k]] > 0.0) {
                    let n = q[k];
                    let (tz, ty) = (skin[6 * n + 2] / a[n], skin[6 * n + 1] / a[n]);
                    // About the x axis with the share at the skin node's station (exact
                    // for the ribs, to first order in the cell's span for the spars).
                    let x = mesh.nodes[n];
                    dz += share(q, k) * tz;
                    dm += share(q, k) * (x[1] * tz - x[2] * ty);
                }
            }
        }
        let (ez, em) = ((z1 - z0) / z0, (m1 - m0) / m0);
        println!(
            "{section}, refine {refine}: spill adds {:.2} % to the vertical force ({:.1} N; count {:.1} N) and {:.2} % to the root bending moment ({:.1} N·m; count {:.1} N·m)",
            100.0 * ez,
            z1 - z0,
            dz,
            100.0 * em,
            m1 - m0,
            dm
        );
        let (cz, cm) = ((z1 - z0) / dz - 1.0, (m1 - m0) / dm - 1.0);
        println!("  map against the count: vertical {cz:.1e}, moment {cm:.1e}");
        assert!(cz.abs() < TOL_Z, "{} vs {dz}", z1 - z0);
        assert!(cm.abs() < TOL_M, "{} vs {dm}", m1 - m0);
        assert!(ez > 0.0 && em > 0.0);
    }
}

#[test]
fn modal_model_matches_the_full_model_on_the_skin_pressure_path() {
    let full_cfg = StructConfig {
        contour: Contour::Full,
        load_path: LoadPath::SkinPressure { spill: true },
        start: Start::Rest,
        ..StructConfig::default()
    };
    let l = full_cfg.wing.lattice(full_cfg.nc, full_cfg.ns).unwrap();
    let base = lifting_loads(&l, 15_000.0);
    let modal_cfg = StructConfig {
        solver: SolverKind::Modal {
            modes: DEFAULT_MODES,
        },
        ..full_cfg.clone()
    };
    let pulse = |t: f64| {
        if t <= 0.12 {
            0.5 * (1.0 - (2.0 * std::f64::consts::PI * t / 0.12).cos())
        } else {
            0.0
        }
    };
    let run = |cfg: StructConfig| {
        let mut m = StructModel::new(cfg).unwrap();
        let at = |t: f64| {
            let s = 1.0 + pulse(t);
            PanelLoads {
                fx: base.fx.iter().map(|v| v * s).collect(),
                fy: base.fy.iter().map(|v| v * s).collect(),
                fz: base.fz.iter().map(|v| v * s).collect(),
            }
        };
        m.initialize(&at(0.0), &[]).unwrap();
        let (mut max_dz, mut se) = (m.outputs().tip_dz, m.outputs().strain_energy);
        for k in 1..=60 {
            m.step(&at(k as f64 * 0.01), &[]).unwrap();
            max_dz = max_dz.max(m.outputs().tip_dz);
            se += m.outputs().strain_energy;
        }
        (max_dz, se / 61.0, m.outputs().uz.clone())
    };
    let (dz_f, se_f, uz_f) = run(full_cfg);
    let (dz_m, se_m, uz_m) = run(modal_cfg);
    let (e_dz, e_se) = ((dz_m / dz_f - 1.0).abs(), (se_m / se_f - 1.0).abs());
    let scale = uz_f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let e_uz = uz_f
        .iter()
        .zip(&uz_m)
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()))
        / scale;
    println!(
        "skin pressure with spill, {DEFAULT_MODES} modes: max tip_dz full {dz_f:.7} modal {dz_m:.7} m ({e_dz:.2e}); mean strain energy full {se_f:.5} modal {se_m:.5} J ({e_se:.2e}); load-point u_z at the end {e_uz:.2e} of its largest"
    );
    // The same bound as the default path's modal test (docs/design.md section 10: 0.5 %).
    assert!(
        e_dz < 5e-3 && e_se < 5e-3 && e_uz < 5e-3,
        "{e_dz} {e_se} {e_uz}"
    );
}

#[test]
fn static_response_of_the_script_shell_on_both_load_paths() {
    // The script's section and starting thicknesses (skins 10 mm, spars 1 mm, ribs 0.1 mm)
    // under one lifting load, statically: the box and the full contour on RBE3, and the full
    // contour on the skin pressure without and with the spill.
    let wing = Wing {
        airfoil: Section::parse("LS(1)-0417").unwrap(),
        ..Wing::default()
    };
    let base = StructConfig {
        wing: wing.clone(),
        wing_box: WingBoxConfig {
            rib_thickness: 0.0001,
            ..Default::default()
        },
        ..StructConfig::default()
    };
    let l = wing.lattice(base.nc, base.ns).unwrap();
    let loads = lifting_loads(&l, 15_000.0);
    let lp = &l.load_points;
    let m_aero: f64 = (0..lp.len())
        .map(|k| lp[k][1] * loads.fz[k] - lp[k][2] * loads.fy[k])
        .sum();
    let cases = [
        ("box, rbe3", Contour::Box, LoadPath::Rbe3),
        ("full, rbe3", Contour::Full, LoadPath::Rbe3),
        (
            "full, skin pressure, no spill",
            Contour::Full,
            LoadPath::SkinPressure { spill: false },
        ),
        (
            "full, skin pressure, spill",
            Contour::Full,
            LoadPath::SkinPressure { spill: true },
        ),
    ];
    let mut out = Vec::new();
    for (name, contour, load_path) in cases {
        let mut m = StructModel::new(StructConfig {
            contour,
            load_path,
            ..base.clone()
        })
        .unwrap();
        m.initialize(&loads, &[]).unwrap();
        let o = m.outputs();
        println!(
            "{name}: mass {:.1} kg, tip_dz {:.5} m, strain energy {:.3} J, root bending moment {:.1} N·m ({:+.2e} of the aerodynamic)",
            m.mass(),
            o.tip_dz,
            o.strain_energy,
            o.root_bending_moment,
            o.root_bending_moment / m_aero - 1.0
        );
        out.push((o.tip_dz, o.strain_energy, o.root_bending_moment));
    }
    // Static equilibrium: the root reaction's moment is that of the applied loads, which is
    // the aerodynamic moment on RBE3 and on the pressure without spill (measured 1.6e-11:
    // the reaction from K u); bound 1e-9.
    for (k, o) in out.iter().take(3).enumerate() {
        assert!((o.2 / m_aero - 1.0).abs() < 1e-9, "case {k}: {}", o.2);
    }
    // The spill adds load: larger moment, deflection and energy than without it.
    assert!(out[3].2 > out[2].2 && out[3].0 > out[2].0 && out[3].1 > out[2].1);
    println!(
        "spill / no spill: root moment {:.4}, tip_dz {:.4}, strain energy {:.4}; full / box on RBE3: tip_dz {:.4}, strain energy {:.4}",
        out[3].2 / out[2].2,
        out[3].0 / out[2].0,
        out[3].1 / out[2].1,
        out[1].0 / out[0].0,
        out[1].1 / out[0].1
    );
}
