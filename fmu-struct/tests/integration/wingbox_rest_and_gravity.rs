//! The paper case's structural options: the start at rest under the full load (a step load on
//! the undamped box) and gravity (self-weight and boom weights as constant loads), with the
//! moment balance of the root reaction against all applied loads.

use fmu_struct::model::{
    Gravity, PanelLoads, PointWeight, SolverKind, Start, StructConfig, StructModel,
    StructuralModel, LPC_BOOMS,
};
use fmu_struct::wingbox::WingBoxConfig;

fn coarse(solver: SolverKind, start: Start) -> StructConfig {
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
        ..Default::default()
    }
}

fn lift(n: usize) -> PanelLoads {
    PanelLoads {
        fx: (0..n).map(|p| 2.0 + (p % 3) as f64).collect(),
        fy: vec![0.0; n],
        fz: (0..n).map(|p| 50.0 + 5.0 * p as f64).collect(),
    }
}

/// At rest the state at t = 0 is zero whatever the load: u = v = 0 in the full model (so tip,
/// strain and kinetic energy are 0) and q = q̇ = 0 in the modal one, with the consistent
/// accelerations M a₀ = f₀ and q̈₀ = Φᵀ f₀.
#[test]
fn at_rest_the_state_at_t0_is_zero() {
    let cfg = coarse(SolverKind::Full, Start::Rest);
    let n = cfg.nc * cfg.ns;
    let mut full = StructModel::new(cfg).unwrap();
    full.initialize(&lift(n), &[]).unwrap();
    let s = full.full_state().unwrap();
    assert!(s.u.iter().chain(&s.v).all(|&x| x == 0.0));
    assert!(
        s.a.iter().any(|&x| x != 0.0),
        "the consistent acceleration M⁻¹f₀ is not zero"
    );
    let o = full.outputs();
    assert_eq!(
        (o.tip_dz, o.strain_energy, o.kinetic_energy),
        (0.0, 0.0, 0.0)
    );

    let mut modal = StructModel::new(coarse(SolverKind::Modal { modes: 6 }, Start::Rest)).unwrap();
    modal.initialize(&lift(n), &[]).unwrap();
    let q = modal.modal_state().unwrap();
    assert!(q.q.iter().chain(&q.v).all(|&x| x == 0.0));
    assert!(q.a.iter().any(|&x| x != 0.0));
}

/// A single-mode model started at rest under a constant load is an undamped oscillator under
/// a step load. Average-acceleration Newmark reproduces the exact response with the
/// lengthened period: qₙ = (p/ω²)(1 − cos(n ω̄Δt)), ω̄Δt = 2 atan(ωΔt/2) (the scheme is the
/// trapezoidal rule, whose amplification factor for q̇ = iωq is (1 + iωΔt/2)/(1 − iωΔt/2)).
/// Checked at the first step and over 200 steps.
#[test]
fn a_single_mode_follows_the_closed_form_newmark_step_response() {
    let cfg = coarse(SolverKind::Modal { modes: 1 }, Start::Rest);
    let (n, dt) = (cfg.nc * cfg.ns, cfg.dt);
    let mut m = StructModel::new(cfg).unwrap();
    let loads = lift(n);
    m.initialize(&loads, &[]).unwrap();
    let fundamental = m.prepared().clone();
    let fmu_struct::model::Integrator::Modal { basis, .. } = &fundamental.integrator else {
        panic!("modal engine")
    };
    let w = basis.omega[0];
    let p = m.modal_state().unwrap().a[0];
    let q_static = p / (w * w);
    let phase = 2.0 * (w * dt / 2.0).atan();
    // First step: q₁ = (Δt²/2) p / (1 + (ωΔt/2)²).
    m.step(&loads, &[]).unwrap();
    let q1 = m.modal_state().unwrap().q[0];
    let first = 0.5 * dt * dt * p / (1.0 + (w * dt / 2.0).powi(2));
    // Measured 1.5e-16 (one rounding); bound three times that.
    assert!(
        (q1 - first).abs() <= 4.5e-16 * first.abs(),
        "first step {q1} vs {first}"
    );
    let mut worst: f64 = 0.0;
    for k in 2..=200 {
        m.step(&loads, &[]).unwrap();
        let exact = q_static * (1.0 - (k as f64 * phase).cos());
        worst = worst.max((m.modal_state().unwrap().q[0] - exact).abs() / q_static.abs());
    }
    println!("f1 = {:.3} Hz, ω̄Δt = {phase:.6}: worst deviation over 200 steps {worst:.2e} of the static q", w / std::f64::consts::TAU);
    // Measured 2.9e-14; bound three times that.
    assert!(worst < 9e-14, "{worst}");
}

fn gravity() -> Gravity {
    Gravity {
        g: 9.80665,
        points: LPC_BOOMS.to_vec(),
    }
}

/// ∫ y dA over the bilinear cell with corners `x` by 2x2 Gauss points: y and the surface
/// Jacobian are bilinear in (ξ, η), so the rule is exact.
fn first_moment(x: [[f64; 3]; 4]) -> f64 {
    let g = 1.0 / 3f64.sqrt();
    let mut s = 0.0;
    for (xi, eta) in [(-g, -g), (g, -g), (g, g), (-g, g)] {
        let n = [
            (1.0 - xi) * (1.0 - eta),
            (1.0 + xi) * (1.0 - eta),
            (1.0 + xi) * (1.0 + eta),
            (1.0 - xi) * (1.0 + eta),
        ]
        .map(|v| 0.25 * v);
        let dn_dxi = [-(1.0 - eta), 1.0 - eta, 1.0 + eta, -(1.0 + eta)].map(|v| 0.25 * v);
        let dn_deta = [-(1.0 - xi), -(1.0 + xi), 1.0 + xi, 1.0 - xi].map(|v| 0.25 * v);
        let (mut a, mut b, mut y) = ([0.0; 3], [0.0; 3], 0.0);
        for c in 0..4 {
            y += n[c] * x[c][1];
            for d in 0..3 {
                a[d] += dn_dxi[c] * x[c][d];
                b[d] += dn_deta[c] * x[c][d];
            }
        }
        let cr = [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ];
        s += y * (cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]).sqrt();
    }
    s
}

/// The gravity load is the weight: its vertical resultant is −g (box mass + boom masses), its
/// moment about the x axis −g (∫ y dm + Σ m_b y_b), the box's first moment by exact cell
/// quadrature.
#[test]
fn the_gravity_load_is_the_weight_of_box_and_booms() {
    let cfg = StructConfig {
        gravity: gravity(),
        ..coarse(SolverKind::Full, Start::StaticEquilibrium)
    };
    let model = StructModel::new(cfg).unwrap();
    let prep = model.prepared();
    let f = prep.gravity_load.as_ref().expect("gravity on");
    let mesh = &prep.wing_box.mesh;
    let (mut fz, mut mx) = (0.0, 0.0);
    for (i, x) in mesh.nodes.iter().enumerate() {
        fz += f[6 * i + 2];
        mx += x[1] * f[6 * i + 2] - x[2] * f[6 * i + 1];
    }
    let booms: f64 = LPC_BOOMS.iter().map(|b| b.mass).sum();
    let first_moment: f64 = mesh
        .quads
        .iter()
        .zip(&mesh.cell_section)
        .map(|(q, &s)| {
            let sec = mesh.sections[s];
            sec.material.rho * sec.thickness * first_moment(q.map(|n| mesh.nodes[n]))
        })
        .sum();
    let g = 9.80665;
    let expect_fz = -g * (model.mass() + booms);
    let expect_mx = -g * (first_moment + LPC_BOOMS.iter().map(|b| b.mass * b.y).sum::<f64>());
    println!(
        "weight {fz:.6} N (expected {expect_fz:.6}, relative {:.1e}), moment {mx:.6} N m (expected {expect_mx:.6}, relative {:.1e})",
        fz / expect_fz - 1.0,
        mx / expect_mx - 1.0
    );
    // Measured 4.4e-16 and 2.2e-16; bounds three times the larger.
    assert!(
        (fz / expect_fz - 1.0).abs() < 1.3e-15,
        "{fz} vs {expect_fz}"
    );
    assert!(
        (mx / expect_mx - 1.0).abs() < 1.3e-15,
        "{mx} vs {expect_mx}"
    );
}

/// In static equilibrium under lift and gravity, the modal model (static correction of the
/// constant load included) equals the full one, and the root bending moment of both is the
/// moment of all applied loads (panel loads at their load points plus the gravity load at the
/// nodes); gravity off leaves the model exactly as it was.
#[test]
fn gravity_in_the_modal_model_matches_the_full_model() {
    let n = 24;
    let run = |solver, gravity: Gravity| {
        let mut m = StructModel::new(StructConfig {
            gravity,
            ..coarse(solver, Start::StaticEquilibrium)
        })
        .unwrap();
        m.initialize(&lift(n), &[]).unwrap();
        m.outputs().clone()
    };
    let full = run(SolverKind::Full, gravity());
    let modal = run(SolverKind::Modal { modes: 8 }, gravity());
    // The moment of all applied loads about the x axis: the panel loads at their load points
    // and the gravity load at the nodes (forces on the translational dofs).
    let model = StructModel::new(StructConfig {
        gravity: gravity(),
        ..coarse(SolverKind::Full, Start::StaticEquilibrium)
    })
    .unwrap();
    let prep = model.prepared();
    let loads = lift(n);
    let mut applied = 0.0;
    for (k, p) in prep.load_points.iter().enumerate() {
        applied += p[1] * loads.fz[k] - p[2] * loads.fy[k];
    }
    let f = prep.gravity_load.as_ref().expect("gravity on");
    for (i, x) in prep.wing_box.mesh.nodes.iter().enumerate() {
        applied += x[1] * f[6 * i + 2] - x[2] * f[6 * i + 1];
    }
    println!(
        "tip full {:.9e} modal {:.9e}; SE {:.9e} {:.9e}; root moment full {:.9e} modal {:.9e}, applied loads {applied:.9e}",
        full.tip_dz, modal.tip_dz, full.strain_energy, modal.strain_energy, full.root_bending_moment, modal.root_bending_moment
    );
    println!(
        "full - modal: tip {:.1e}, SE {:.1e}, root moment {:.1e}; root moment - applied {:.1e}",
        (full.tip_dz / modal.tip_dz - 1.0),
        (full.strain_energy / modal.strain_energy - 1.0),
        (full.root_bending_moment / modal.root_bending_moment - 1.0),
        full.root_bending_moment / applied - 1.0
    );
    for m in [&full, &modal] {
        // Measured 5.6e-12 (both); bound three times that.
        assert!(
            (m.root_bending_moment / applied - 1.0).abs() < 1.7e-11,
            "root moment {} vs the moment of the applied loads {applied}",
            m.root_bending_moment
        );
    }
    // Measured 1.1e-15, 7.9e-12, 1.1e-15; bounds three times the measured values.
    assert!((full.tip_dz - modal.tip_dz).abs() < 3.3e-15 * full.tip_dz.abs());
    assert!((full.strain_energy / modal.strain_energy - 1.0).abs() < 2.4e-11);
    assert!((full.root_bending_moment / modal.root_bending_moment - 1.0).abs() < 3.3e-15);
    let off = run(
        SolverKind::Full,
        Gravity {
            g: 0.0,
            points: vec![PointWeight {
                mass: 1e3,
                y: 1.0,
                chord_fraction: 0.3,
            }],
        },
    );
    let plain = run(SolverKind::Full, Gravity::default());
    assert_eq!(off, plain);
    assert!(full.tip_dz < plain.tip_dz, "the weight lowers the tip");
}
