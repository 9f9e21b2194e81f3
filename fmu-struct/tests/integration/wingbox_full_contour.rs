//! The full-contour wing box (`box.contour = full`): conformity, mass against an independent
//! quadrature of the section's surfaces, bending and torsion against thin-walled beam theory,
//! mesh convergence, and the modal-basis key.
//!
//! Independent references:
//! - Mass: the skin area ∫∫ |S_ξ × S_y| dξ dy of the surfaces S(ξ, y) = (x_LE + ξ c, y,
//!   z_LE + ζ(ξ) c) of both skins (ξ = s², so the √ξ nose is smooth in s), the spar webs'
//!   areas ∫ c Δζ(x_f) √(1 + x_y²) dy and the ribs' areas c² ∫ (ζ_u − ζ_l) dξ, by composite
//!   Gauss-Legendre rules, times thickness and density.
//! - Bending (Megson, *Aircraft Structures for Engineering Students*, 4th ed., section 15.1;
//!   moment-area method): I(y) = Σ ∫ t (z − z̄)² ds over the whole contour and both spar webs,
//!   tip deflection ∫ (b/2 − y) M(y)/(E I(y)) dy under a uniform pressure and a tip load.
//! - Torsion (Megson section 18.1, multi-cell Bredt-Batho): three cells (nose, box, tail)
//!   with shear flows q_i of a common twist rate, 2 A_i G θ' = ∮_i (q_i − q_neighbour) ds/t,
//!   T = 2 Σ A_i q_i, GJ = T/θ'; tip twist ∫ T/(G J(y)) dy under a tip torque.

use crate::common::uniform_lift;
use fmu_struct::model::{
    LoadPath, PanelLoads, SolverKind, StructConfig, StructModel, StructuralModel,
};
use fmu_struct::wingbox::{Contour, WingBox, WingBoxConfig, WingBoxError};
use std::collections::HashMap;
use wing::{Section, Wing};

/// Nodes and weights of the 5-point Gauss-Legendre rule on [−1, 1].
const GL5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// ∫_a^b f by `n` panels of 5-point Gauss-Legendre.
fn gauss(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    (0..n)
        .map(|k| {
            let m = a + (k as f64 + 0.5) * h;
            GL5.iter()
                .map(|(x, w)| w * 0.5 * h * f(m + 0.5 * h * x))
                .sum::<f64>()
        })
        .sum()
}

fn full(cfg: WingBoxConfig) -> StructConfig {
    StructConfig {
        wing_box: cfg,
        contour: Contour::Full,
        ..StructConfig::default()
    }
}

/// Mass of the full-contour shell by quadrature of the section's surfaces (module docs) [kg].
fn quadrature_mass(wing: &Wing, b: &WingBoxConfig) -> f64 {
    let pl = &wing.planform;
    let a = &wing.airfoil;
    let half = pl.semi_span;
    let d = 1e-6;
    // S_y by central differences of the (linear in y) planform.
    let s_y = |xi: f64, y: f64, z: f64| {
        let (p, m) = (
            wing.surface_point(xi, y + d, z),
            wing.surface_point(xi, y - d, z),
        );
        [0, 1, 2].map(|k| (p[k] - m[k]) / (2.0 * d))
    };
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let mut skin = 0.0;
    for upper in [true, false] {
        let zeta = |xi: f64| if upper { a.upper_z(xi) } else { a.lower_z(xi) };
        // ξ = s²: S_s = 2 s S_ξ = c (2s, 0, dζ(s²)/ds).
        let integrand = |s: f64, y: f64| {
            let c = pl.chord(y);
            let dz = (zeta((s + d) * (s + d)) - zeta((s - d).max(0.0).powi(2)))
                / ((s + d) - (s - d).max(0.0));
            let ss = [2.0 * s * c, 0.0, dz * c];
            norm(cross(ss, s_y(s * s, y, zeta(s * s))))
        };
        skin += gauss(|y| gauss(|s| integrand(s, y), 0.0, 1.0, 200), 0.0, half, 4);
    }
    let spars: f64 = [b.front_spar, b.rear_spar]
        .iter()
        .map(|&xi| {
            let dz = a.upper_z(xi) - a.lower_z(xi);
            gauss(
                |y| {
                    let sy = s_y(xi, y, 0.0);
                    pl.chord(y) * dz * (sy[0] * sy[0] + sy[1] * sy[1]).sqrt()
                },
                0.0,
                half,
                4,
            )
        })
        .sum();
    let rib_section = gauss(
        |s| 2.0 * s * (a.upper_z(s * s) - a.lower_z(s * s)),
        0.0,
        1.0,
        200,
    );
    let ribs: f64 = (0..b.ribs)
        .map(|r| {
            let y = half * r as f64 / (b.ribs - 1) as f64;
            pl.chord(y).powi(2) * rib_section
        })
        .sum();
    b.material.rho * (b.skin_thickness * skin + b.spar_thickness * spars + b.rib_thickness * ribs)
}

#[test]
fn full_contour_mesh_is_closed_and_conforming() {
    let wing = Wing::default();
    for section in ["NACA 2417", "LS(1)-0417"] {
        let wing = Wing {
            airfoil: Section::parse(section).unwrap(),
            ..wing.clone()
        };
        let wb = WingBox::build(&wing, &WingBoxConfig::default(), Contour::Full).unwrap();
        let m = &wb.mesh;
        // Every edge is shared by at least two cells: no free edge, no hanging node (the
        // shell is closed by the root and tip ribs).
        let mut edges: HashMap<(usize, usize), usize> = HashMap::new();
        for q in &m.quads {
            for e in 0..4 {
                let (a, b) = (q[e], q[(e + 1) % 4]);
                assert_ne!(a, b, "{section}: collapsed edge");
                *edges.entry((a.min(b), a.max(b))).or_default() += 1;
            }
        }
        let free = edges.values().filter(|&&n| n < 2).count();
        assert_eq!(free, 0, "{section}: {free} free edges");
        // Every node is used.
        let mut used = vec![false; m.nodes.len()];
        m.quads.iter().flatten().for_each(|&n| used[n] = true);
        assert!(used.iter().all(|&u| u), "{section}: unused nodes");
        // The chord is covered: nodes at the leading and the trailing edge of the root.
        let xs: Vec<f64> = wb.root_nodes.iter().map(|&n| m.nodes[n][0]).collect();
        let (lo, hi) = xs
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        assert!(lo.abs() < 1e-12 && (hi - wing.planform.root_chord).abs() < 1e-12);
        println!(
            "{section}: {} cells, {} nodes, mass {:.2} kg",
            m.quads.len(),
            m.nodes.len(),
            wb.mesh_mass()
        );
        // Every cell is a valid MITC4 element (assembly checks corner normals).
        fmu_struct::assemble(m, &Default::default()).unwrap();
    }
    // The rib split needs four cells through the height.
    let coarse = WingBoxConfig {
        height_cells: 2,
        ..Default::default()
    };
    assert!(matches!(
        WingBox::build(&wing, &coarse, Contour::Full),
        Err(WingBoxError::Parameter {
            name: "mesh.height_cells",
            ..
        })
    ));
    // The box contour is the box mesher.
    assert_eq!(
        WingBox::build(&wing, &WingBoxConfig::default(), Contour::Box).unwrap(),
        WingBox::new(&wing, &WingBoxConfig::default()).unwrap()
    );
}

#[test]
fn full_contour_mass_matches_the_quadrature_and_converges() {
    let wing = Wing::default();
    let base = WingBoxConfig::default();
    let exact = quadrature_mass(&wing, &base);
    let err: Vec<f64> = [1, 2]
        .iter()
        .map(|&r| {
            let wb =
                WingBox::build(&wing, &WingBoxConfig { refine: r, ..base }, Contour::Full).unwrap();
            wb.mesh_mass() / exact - 1.0
        })
        .collect();
    println!(
        "NACA 2417 full contour: quadrature {exact:.3} kg, mesh error {:.2e} (refine 1), {:.2e} (refine 2), ratio {:.2}",
        err[0],
        err[1],
        err[0] / err[1]
    );
    // Measured −1.04e-3 and −2.76e-4 (ratio 3.77: second order, the chords of the polygonal
    // contour fall short of the arcs); bound 1.5 times the first, and the ratio of a
    // second-order error.
    assert!(err[0] < 0.0 && err[0].abs() < 1.6e-3, "{err:?}");
    assert!((3.5..4.5).contains(&(err[0] / err[1])), "{err:?}");

    // The companion script's section and starting thicknesses (skins 10 mm, spars 1 mm, ribs
    // 0.1 mm): mass beside the script's 418.6 kg and our box's.
    let ls = Wing {
        airfoil: Section::parse("LS(1)-0417").unwrap(),
        ..wing.clone()
    };
    let script = WingBoxConfig {
        rib_thickness: 0.0001,
        ..base
    };
    let m_full = WingBox::build(&ls, &script, Contour::Full)
        .unwrap()
        .mesh_mass();
    let m_box = WingBox::build(&ls, &script, Contour::Box)
        .unwrap()
        .mesh_mass();
    let q_ls = quadrature_mass(&ls, &script);
    println!(
        "LS(1)-0417, script thicknesses: full contour {m_full:.1} kg (quadrature of the open contour {q_ls:.1} kg, {:+.2e}), box {m_box:.1} kg, script 418.6 kg",
        m_full / q_ls - 1.0
    );
    // The blunt trailing edge is pinched closed over the last skin cells and the polygonal
    // contour's chords fall short as for the NACA section: measured −7.5e-4; bound 1.5e-3.
    assert!((m_full / q_ls - 1.0).abs() < 1.5e-3, "{m_full} vs {q_ls}");
    assert!((m_box - 273.4).abs() < 0.1, "{m_box}");
}

/// Walls of the full-contour section at chord `c` as polylines (z, t ds) pieces and the
/// multi-cell torsion data: (I [m⁴], J [m⁴]) (module docs).
fn section_properties(wing: &Wing, c: f64, b: &WingBoxConfig) -> (f64, f64) {
    let a = &wing.airfoil;
    let n = 600;
    let (xf, xr) = (b.front_spar, b.rear_spar);
    let (ts, tw) = (b.skin_thickness, b.spar_thickness);
    let mut pieces: Vec<(f64, f64)> = Vec::new();
    // Contour lengths of the three cells' skins and the enclosed areas.
    let mut len = [0.0; 3];
    let mut area = [0.0; 3];
    for (cell, (x0, x1)) in [(0.0, xf), (xf, xr), (xr, 1.0)].into_iter().enumerate() {
        for upper in [true, false] {
            let z = |xi: f64| c * if upper { a.upper_z(xi) } else { a.lower_z(xi) };
            for k in 0..n {
                // ξ = x0 + (x1 − x0) s², s uniform: resolves the nose.
                let f = |k: usize| x0 + (x1 - x0) * ((k as f64) / n as f64).powi(2);
                let (p0, p1) = (f(k), f(k + 1));
                let ds = ((c * (p1 - p0)).powi(2) + (z(p1) - z(p0)).powi(2)).sqrt();
                pieces.push((0.5 * (z(p0) + z(p1)), ts * ds));
                len[cell] += ds;
            }
        }
        area[cell] = gauss(|xi| c * c * (a.upper_z(xi) - a.lower_z(xi)), x0, x1, 100);
    }
    let h = [xf, xr].map(|xi| c * (a.upper_z(xi) - a.lower_z(xi)));
    for (xi, hh) in [xf, xr].iter().zip(h) {
        let zl = c * a.lower_z(*xi);
        for k in 0..n {
            pieces.push((zl + hh * (k as f64 + 0.5) / n as f64, tw * hh / n as f64));
        }
    }
    let at: f64 = pieces.iter().map(|p| p.1).sum();
    let zbar: f64 = pieces.iter().map(|p| p.0 * p.1).sum::<f64>() / at;
    let inertia: f64 = pieces.iter().map(|(z, da)| da * (z - zbar).powi(2)).sum();
    // Multi-cell torsion per unit G θ': δ_ii q_i − δ_ij q_j = 2 A_i, δ = ∮ ds/t.
    let (ln, lb, lt) = (len[0] / ts, len[1] / ts, len[2] / ts);
    let (wf, wr) = (h[0] / tw, h[1] / tw);
    let m = [
        [ln + wf, -wf, 0.0],
        [-wf, lb + wf + wr, -wr],
        [0.0, -wr, lt + wr],
    ];
    let rhs = [2.0 * area[0], 2.0 * area[1], 2.0 * area[2]];
    // Cramer's rule.
    let det3 = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det3(m);
    let q: Vec<f64> = (0..3)
        .map(|i| {
            let mut mi = m;
            for r in 0..3 {
                mi[r][i] = rhs[r];
            }
            det3(mi) / d
        })
        .collect();
    let j = 2.0 * (0..3).map(|i| area[i] * q[i]).sum::<f64>();
    (inertia, j)
}

#[test]
fn full_contour_cantilever_against_thin_walled_beam_theory() {
    let cfg = full(WingBoxConfig::default());
    let wing = cfg.wing.clone();
    let b = cfg.wing_box;
    let pl = &wing.planform;
    let half = pl.semi_span;
    let (nc, ns) = (cfg.nc, cfg.ns);
    let mut model = StructModel::new(cfg.clone()).unwrap();

    // Bending under a uniform pressure.
    let p = 1000.0;
    model
        .initialize(&uniform_lift(&wing, nc, ns, p), &[])
        .unwrap();
    let fe = model.outputs().tip_dz;
    let n = 400;
    let hy = half / n as f64;
    let ys: Vec<f64> = (0..=n).map(|k| k as f64 * hy).collect();
    let props: Vec<(f64, f64)> = ys
        .iter()
        .map(|&y| section_properties(&wing, pl.chord(y), &b))
        .collect();
    let moment = |k0: usize| -> f64 {
        (k0..n)
            .map(|k| {
                let q = |k: usize| p * pl.chord(ys[k]);
                0.5 * hy * ((ys[k] - ys[k0]) * q(k) + (ys[k + 1] - ys[k0]) * q(k + 1))
            })
            .sum()
    };
    let kappa: Vec<f64> = (0..=n)
        .map(|k| moment(k) / (b.material.e * props[k].0))
        .collect();
    let hand: f64 = (0..n)
        .map(|k| 0.5 * hy * ((half - ys[k]) * kappa[k] + (half - ys[k + 1]) * kappa[k + 1]))
        .sum();
    println!(
        "full contour bending: root I {:.4e} m^4, hand tip {hand:.5} m, shell {fe:.5} m, ratio {:.4}",
        props[0].0,
        fe / hand
    );
    // Measured ratio 1.014 (shear deflection and shear lag, left out of the hand calculation,
    // soften the shell; the box's is 1.035); bound 5 %.
    assert!((fe / hand - 1.0).abs() < 0.05, "shell {fe} vs hand {hand}");

    // Bending under a tip load: P on the tip strip's panels, at its load points' station y_p;
    // M(y) = P (y_p − y) inboard of y_p.
    let l = wing.lattice(nc, ns).unwrap();
    let load = 1000.0;
    let mut tip = PanelLoads::zeros(nc * ns);
    for i in 0..nc {
        tip.fz[l.panel_index(i, ns - 1)] = load / nc as f64;
    }
    let yp = l.load_points[l.panel_index(0, ns - 1)][1];
    model.reset();
    model.initialize(&tip, &[]).unwrap();
    let fe_tip = model.outputs().tip_dz;
    let kappa_tip = |k: usize| load * (yp - ys[k]).max(0.0) / (b.material.e * props[k].0);
    let hand_tip: f64 = (0..n)
        .map(|k| 0.5 * hy * ((half - ys[k]) * kappa_tip(k) + (half - ys[k + 1]) * kappa_tip(k + 1)))
        .sum();
    println!(
        "full contour tip load {load} N: hand tip {hand_tip:.5e} m, shell {fe_tip:.5e} m, ratio {:.4}",
        fe_tip / hand_tip
    );
    // Measured ratio 1.016 (shear deflection, left out of the hand calculation); bound 5 %.
    assert!(
        (fe_tip / hand_tip - 1.0).abs() < 0.05,
        "shell {fe_tip} vs hand {hand_tip}"
    );

    // Torsion under a tip couple: ±F on the first and last chordwise panel of the tip strip.
    let (front, rear) = (l.panel_index(0, ns - 1), l.panel_index(nc - 1, ns - 1));
    let f = 1000.0;
    let mut loads = PanelLoads::zeros(nc * ns);
    loads.fz[front] = f;
    loads.fz[rear] = -f;
    let torque = f * (l.load_points[rear][0] - l.load_points[front][0]);
    model.reset();
    model.initialize(&loads, &[]).unwrap();
    // Twist of a station: least-squares slope of u_z against x over its ring (nose up > 0),
    // against the hand twist ∫_0^y T/(G J) dy.
    let u = model.displacement().unwrap().unwrap();
    let wb = &model.prepared().wing_box;
    let g = b.material.e / (2.0 * (1.0 + b.material.nu));
    let rate = |k: usize| torque / (g * props[k].1);
    let mut ratios = Vec::new();
    for st in wb.stations.iter().filter(|s| s.rib && s.y > 0.0) {
        let pts: Vec<(f64, f64)> = st
            .ring
            .iter()
            .map(|&i| (wb.mesh.nodes[i][0], u[6 * i + 2]))
            .collect();
        let nn = pts.len() as f64;
        let (mx, mz) = (
            pts.iter().map(|p| p.0).sum::<f64>() / nn,
            pts.iter().map(|p| p.1).sum::<f64>() / nn,
        );
        let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - mz)).sum::<f64>()
            / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
        let k = ((st.y / hy).round() as usize).min(n);
        let hand: f64 = (0..k).map(|i| 0.5 * hy * (rate(i) + rate(i + 1))).sum();
        println!(
            "torsion at rib y = {:.3} m: shell {:.4e} rad, hand {hand:.4e} rad, ratio {:.4}",
            st.y,
            -slope,
            -slope / hand
        );
        ratios.push(-slope / hand);
    }
    println!(
        "full contour torsion: torque {torque:.1} N·m, root J {:.4e} m^4",
        props[0].1
    );
    // Measured ratios 0.905 and 0.974 at ribs 2 and 3 (rib 1 is the root: the clamped root
    // restrains warping, which Bredt-Batho ignores), then 0.993, 1.000, 1.004, 1.006, 1.006
    // at ribs 4 to 8 and 1.164 at the tip (the couple enters there through the RBE3 ring and
    // the 1 mm tip rib, which distorts). Ribs 4 to 8 within 2 % (measured 0.7 %).
    let n_r = ratios.len();
    for (r, q) in ratios[2..n_r - 1].iter().enumerate() {
        assert!((q - 1.0).abs() < 0.02, "rib {}: ratio {q}", r + 4);
    }
}

#[test]
fn full_contour_static_tip_converges() {
    // Small meshes: 4 x 4 x 2 cells per bay, refined 1, 2, 4.
    let base = WingBoxConfig {
        chord_cells: 4,
        height_cells: 4,
        bay_cells: 2,
        ..Default::default()
    };
    let wing = Wing::default();
    let lift = uniform_lift(&wing, 6, 24, 1000.0);
    let tips: Vec<f64> = [1, 2, 4]
        .iter()
        .map(|&r| {
            let mut m = StructModel::new(full(WingBoxConfig { refine: r, ..base })).unwrap();
            m.initialize(&lift, &[]).unwrap();
            m.outputs().tip_dz
        })
        .collect();
    let (d1, d2) = (tips[1] - tips[0], tips[2] - tips[1]);
    let order = (d1 / d2).log2();
    println!("full contour tip_dz at refine 1, 2, 4: {tips:?}; observed order {order:.2}");
    // Monotone convergence (measured changes +3.4e-4 m, +6.7e-5 m: observed order 2.37).
    assert!(d1.abs() > d2.abs() && d1 * d2 > 0.0, "{tips:?}");
    assert!(order > 1.0, "{order}");
    // The finest change is small against the deflection.
    assert!((d2 / tips[2]).abs() < 0.02, "{tips:?}");
}

#[test]
fn contour_and_load_path_are_in_the_basis_key() {
    let boxed = StructConfig {
        solver: SolverKind::Modal { modes: 20 },
        ..StructConfig::default()
    };
    let fullc = StructConfig {
        contour: Contour::Full,
        ..boxed.clone()
    };
    let pressure = StructConfig {
        load_path: LoadPath::SkinPressure { spill: true },
        ..fullc.clone()
    };
    let no_spill = StructConfig {
        load_path: LoadPath::SkinPressure { spill: false },
        ..fullc.clone()
    };
    let keys = [&boxed, &fullc, &pressure, &no_spill].map(|c| c.basis_key());
    for a in 0..4 {
        for b in a + 1..4 {
            assert_ne!(keys[a], keys[b], "{a} {b}");
        }
    }
    // The reference key is what it was before the options: nothing appended.
    assert_eq!(
        keys[0].len(),
        StructConfig::default().basis_key().len(),
        "default key length"
    );
    // A change of box.contour rebuilds the prepared structure (and its modal basis): a
    // different mesh, from an empty disk cache.
    let dir = tempfile::tempdir().unwrap();
    let disk = unit_cache::Cache::at(dir.path());
    let small = |c: &StructConfig| StructConfig {
        nc: 3,
        ns: 8,
        wing_box: WingBoxConfig {
            chord_cells: 4,
            height_cells: 4,
            bay_cells: 2,
            ribs: 3,
            ..Default::default()
        },
        ..c.clone()
    };
    let p_box = fmu_struct::model::prepare_with(&small(&boxed), &disk).unwrap();
    let p_full = fmu_struct::model::prepare_with(&small(&fullc), &disk).unwrap();
    assert!(p_full.wing_box.mesh.nodes.len() > p_box.wing_box.mesh.nodes.len());
    let file = |p: &fmu_struct::model::Prepared| match &p.basis_source {
        Some(unit_cache::Outcome::Built(f)) => f.clone(),
        other => panic!("not built: {other:?}"),
    };
    assert_ne!(file(&p_box), file(&p_full));
}
