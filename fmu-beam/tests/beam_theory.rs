//! Beam-theory checks of the element, the section and the integrator on their own.
//!
//! - Uniform cantilever (Timoshenko & Gere, *Mechanics of Materials*, section 9.5; shear term
//!   from Timoshenko & Goodier / Przemieniecki ch. 5): tip deflection under a tip force P is
//!   P L³/(3EI) + P L/(G A_s) in each bending plane, tip rotation P L²/(2EI), tip twist
//!   T L/(GJ), elongation N L/(EA); the Timoshenko element is nodally exact, so 1e-6 holds at
//!   any element count (checked at 20 and 37).
//! - First cantilever frequency (Euler-Bernoulli, shear stiffness made very large):
//!   ω₁ = (1.875104069)² √(EI/(μL⁴)) (Blevins, *Formulas for Natural Frequency and Mode Shape*,
//!   table 8-1), consistent mass converging at O(h⁴).
//! - Thin-walled rectangular box (Megson ch. 15-17): I, J by closed form, shear centre on the
//!   axis of symmetry, moving toward the thicker web when the webs differ.
//! - Newmark average acceleration, undamped free vibration of the box beam: ½vᵀMv + ½uᵀKu
//!   constant to 1e-9 relative over 1000 steps; with Rayleigh damping it decreases.
//! - Newmark period of a single mode: started in the first mode shape, the box beam vibrates
//!   in that mode with the discrete frequency of the trapezoidal rule, ω̄Δt = 2 atan(ωΔt/2)
//!   (Hughes, *The Finite Element Method*, section 9.3; period elongation ≈ (ωΔt)²/12).

use faer::Mat;
use fmu_beam::beam::{element_axes, Beam, Element};
use fmu_beam::dynamics::{matvec, modes, Cholesky};
use fmu_beam::element::ElementProperties;
use fmu_beam::section::{box_section, box_walls, cell_properties, Wall};
use fmu_beam::{BeamConfig, BeamModel};
use struct_interface::{PanelLoads, Start, StructuralModel, WingBoxConfig};
use wing::Wing;

const L: f64 = 3.0;

fn props(gas: f64) -> ElementProperties {
    ElementProperties {
        ea: 2.0e8,
        gj: 3.0e5,
        ei_3: 4.0e5,
        ei_2: 9.0e5,
        gas_3: gas,
        gas_2: 2.0 * gas,
        mu: 12.0,
        polar: 0.3,
        rotary_3: 0.0,
        rotary_2: 0.0,
        mass_offset: [0.0, 0.0],
    }
}

/// A straight cantilever along global y (root node 0 clamped) of `n` elements.
fn cantilever(n: usize, p: ElementProperties) -> Beam {
    let nodes: Vec<[f64; 3]> = (0..=n)
        .map(|i| [0.2, L * i as f64 / n as f64, -0.1])
        .collect();
    let elements = (0..n)
        .map(|e| Element {
            nodes: [e, e + 1],
            axes: element_axes(nodes[e], nodes[e + 1], [0.0, 0.0, 1.0]),
            properties: p,
        })
        .collect();
    Beam::assemble(nodes, elements, vec![], (0..6).collect())
}

fn free_matrix(beam: &Beam, a: &Mat<f64>) -> Mat<f64> {
    let f = beam.free_dofs();
    Mat::from_fn(f.len(), f.len(), |i, j| a[(f[i], f[j])])
}

/// Static displacement (full length) of `beam` under the full-length load `load`.
fn solve(beam: &Beam, load: &[f64]) -> Vec<f64> {
    let free = beam.free_dofs();
    let chol = Cholesky::new(&free_matrix(beam, &beam.k), "K").unwrap();
    let mut x: Vec<f64> = free.iter().map(|&d| load[d]).collect();
    chol.solve(&mut x);
    let mut u = vec![0.0; beam.dof_count()];
    free.iter().zip(&x).for_each(|(&d, &v)| u[d] = v);
    u
}

#[test]
fn uniform_cantilever_matches_timoshenko_beam_theory_to_1e_6() {
    let p = props(6.0e6);
    for n in [20, 37] {
        let beam = cantilever(n, p);
        let tip = 6 * n;
        let rel = |got: f64, want: f64| ((got - want) / want).abs();
        // Flap: force along z (e₃), deflection P L³/(3 EI₃) + P L/(G A_s,3).
        let (pz, px, t, nf) = (1.0e3, 2.0e3, 500.0, 1.0e5);
        let mut f = vec![0.0; beam.dof_count()];
        f[tip + 2] = pz;
        f[tip] = px;
        f[tip + 4] = t; // torque about y (the axis)
        f[tip + 1] = nf;
        let u = solve(&beam, &f);
        let w = pz * L.powi(3) / (3.0 * p.ei_3) + pz * L / p.gas_3;
        let v = px * L.powi(3) / (3.0 * p.ei_2) + px * L / p.gas_2;
        let errs = [
            rel(u[tip + 2], w),
            rel(u[tip], v),
            rel(u[tip + 3], pz * L * L / (2.0 * p.ei_3)), // θ_x = +dw/dy
            rel(u[tip + 4], t * L / p.gj),
            rel(u[tip + 1], nf * L / p.ea),
        ];
        println!("{n} elements: flap tip {:.9e} m (theory {w:.9e}), lag tip {:.9e} m (theory {v:.9e}); rel. errors {errs:?}", u[tip + 2], u[tip]);
        assert!(errs.iter().all(|&e| e < 1e-6), "{errs:?}");
    }
}

#[test]
fn cantilever_first_frequency_converges_to_euler_bernoulli() {
    let p = props(1.0e16);
    let exact = 1.875_104_068_711_961f64.powi(2) * (p.ei_3 / (p.mu * L.powi(4))).sqrt();
    let mut errs = Vec::new();
    for n in [5, 10, 20] {
        let beam = cantilever(n, p);
        let m = modes(&free_matrix(&beam, &beam.k), &free_matrix(&beam, &beam.m)).unwrap();
        // Lowest flap mode: the first mode with a z tip motion.
        let free = beam.free_dofs();
        let iz = free.iter().position(|&d| d == 6 * n + 2).unwrap();
        let k = (0..m.omega.len())
            .find(|&k| m.shapes[k][iz].abs() > 1e-6)
            .unwrap();
        errs.push((m.omega[k] - exact) / exact);
        println!(
            "{n} elements: omega_1 {:.9} rad/s, exact {exact:.9}, rel. error {:.3e}",
            m.omega[k],
            errs.last().unwrap()
        );
    }
    assert!(
        errs.iter().all(|&e| e > 0.0),
        "consistent mass approaches from above: {errs:?}"
    );
    assert!(errs[2].abs() < 1e-6, "{errs:?}");
    let rate = (errs[1] / errs[2]).log2();
    assert!(rate > 3.5, "convergence rate {rate}");
}

/// Rectangle b x h (midline), skins t_s, webs t_1 (x = 0) and t_2 (x = b).
fn rectangle(b: f64, h: f64, ts: f64, t1: f64, t2: f64) -> Vec<Wall> {
    let n = 7;
    let mut w = Vec::new();
    for i in 0..n {
        w.push(Wall {
            a: [b * i as f64 / n as f64, 0.0],
            b: [b * (i + 1) as f64 / n as f64, 0.0],
            t: ts,
        });
    }
    w.push(Wall {
        a: [b, 0.0],
        b: [b, h],
        t: t2,
    });
    for i in (0..n).rev() {
        w.push(Wall {
            a: [b * (i + 1) as f64 / n as f64, h],
            b: [b * i as f64 / n as f64, h],
            t: ts,
        });
    }
    w.push(Wall {
        a: [0.0, h],
        b: [0.0, 0.0],
        t: t1,
    });
    w
}

#[test]
fn rectangular_box_has_the_closed_form_properties() {
    let (b, h, ts, tw) = (1.0, 0.3, 0.01, 0.002);
    let c = cell_properties(&rectangle(b, h, ts, tw, tw), 0.0).unwrap();
    let i_xx = 2.0 * b * ts * (h / 2.0).powi(2) + 2.0 * tw * h.powi(3) / 12.0;
    let i_zz = 2.0 * ts * b.powi(3) / 12.0 + 2.0 * tw * h * (b / 2.0).powi(2);
    let j = 4.0 * (b * h).powi(2) / (2.0 * b / ts + 2.0 * h / tw);
    let rel = |a: f64, e: f64| ((a - e) / e).abs();
    println!("rectangle: I_xx {:.6e} (closed form {i_xx:.6e}), J {:.6e} ({j:.6e}), shear centre {:?}, A_s flap {:.4e} (webs 2 h t_w = {:.4e})",
        c.i_xx, c.torsion_constant, c.shear_centre, c.shear_area_flap, 2.0 * h * tw);
    assert!(rel(c.area, 2.0 * b * ts + 2.0 * h * tw) < 1e-12);
    assert!(rel(c.i_xx, i_xx) < 1e-12 && rel(c.i_zz, i_zz) < 1e-12 && c.i_xz.abs() < 1e-15);
    assert!(rel(c.torsion_constant, j) < 1e-12);
    assert!(
        (c.shear_centre[0] - b / 2.0).abs() < 1e-12 && (c.shear_centre[1] - h / 2.0).abs() < 1e-12
    );
    // Shear area in closed form: by symmetry q = 0 at the skin midpoints; skins q = S t_s (h/2) s / I,
    // webs q = (S/I) (t_s h b/4 + t_w (h s − s²)/2); A_s = S² / ∮ q²/t ds.
    let (a, bb) = (ts * h * b / 4.0, tw / 2.0);
    let energy = (h * h * ts * b.powi(3) / 24.0
        + 2.0 / tw * (a * a * h + a * bb * h.powi(3) / 3.0 + bb * bb * h.powi(5) / 30.0))
        / (i_xx * i_xx);
    println!("A_s flap closed form {:.6e}", 1.0 / energy);
    assert!(
        rel(c.shear_area_flap, 1.0 / energy) < 1e-12,
        "{} vs {}",
        c.shear_area_flap,
        1.0 / energy
    );
    // Thicker rear web: the shear centre moves toward it.
    let d = cell_properties(&rectangle(b, h, ts, tw, 3.0 * tw), 0.0).unwrap();
    println!(
        "rear web 3x thicker: shear centre x {:.6} m",
        d.shear_centre[0]
    );
    assert!(d.shear_centre[0] > b / 2.0 + 0.01 && d.shear_centre[0] < b);
}

#[test]
fn wing_box_section_is_converged_in_the_skin_pieces_and_scales_with_the_chord() {
    let wing = Wing::default();
    let cfg = WingBoxConfig::default();
    let fine = cell_properties(&box_walls(&wing, &cfg, 0.0, 800), 0.0).unwrap();
    let s = box_section(&wing, &cfg, 0.0).unwrap().cell;
    let rel = |a: f64, e: f64| ((a - e) / e).abs();
    let errs = [
        rel(s.i_flap, fine.i_flap),
        rel(s.torsion_constant, fine.torsion_constant),
        rel(s.shear_area_flap, fine.shear_area_flap),
    ];
    println!("root section (100 vs 800 skin pieces): rel. differences I_flap, J, A_s {errs:?}");
    assert!(errs.iter().all(|&e| e < 1e-4), "{errs:?}");
    // Same box with all thicknesses scaled with the chord: I ∝ c⁴ (tip/root).
    let tip_y = wing.planform.semi_span;
    let lam = wing.planform.taper;
    let scaled = WingBoxConfig {
        skin_thickness: cfg.skin_thickness * lam,
        spar_thickness: cfg.spar_thickness * lam,
        ..cfg
    };
    let t = cell_properties(&box_walls(&wing, &scaled, tip_y, 100), tip_y).unwrap();
    assert!(
        rel(t.i_flap / s.i_flap, lam.powi(4)) < 1e-9,
        "{}",
        t.i_flap / s.i_flap
    );
    assert!(rel(t.torsion_constant / s.torsion_constant, lam.powi(4)) < 1e-9);
}

#[test]
fn newmark_conserves_energy_undamped_and_dissipates_with_rayleigh_damping() {
    let n = 144;
    let lift = PanelLoads {
        fz: vec![100.0; n],
        fx: vec![5.0; n],
        ..PanelLoads::zeros(n)
    };
    let zero = PanelLoads::zeros(n);
    for (alpha, beta) in [(0.0, 0.0), (0.5, 1e-4)] {
        let cfg = BeamConfig {
            start: Start::StaticEquilibrium,
            rayleigh_alpha: alpha,
            rayleigh_beta: beta,
            ..Default::default()
        };
        let mut m = BeamModel::new(cfg).unwrap();
        m.initialize(&lift, &[]).unwrap();
        // The load drops to zero during the first step (external work ½ Δuᵀ f₀): the free
        // vibration starts after it.
        m.step(&zero, &[]).unwrap();
        let e0 = m.outputs().strain_energy + m.outputs().kinetic_energy;
        let (mut max_dev, mut prev, mut monotone, mut max_ke) = (0.0f64, e0, true, 0.0f64);
        for _ in 0..1000 {
            m.step(&zero, &[]).unwrap();
            let o = m.outputs();
            let e = o.strain_energy + o.kinetic_energy;
            max_dev = max_dev.max((e - e0).abs() / e0);
            monotone &= e <= prev * (1.0 + 1e-12);
            prev = e;
            max_ke = max_ke.max(o.kinetic_energy);
        }
        println!("alpha {alpha}, beta {beta}: E0 {e0:.6} J, max |E - E0|/E0 over the next 1000 steps {max_dev:.3e}, final E/E0 {:.6}, max KE {max_ke:.3} J", prev / e0);
        assert!(max_ke > 0.5 * e0, "the released beam vibrates");
        if alpha == 0.0 {
            assert!(max_dev < 1e-9, "{max_dev}");
        } else {
            assert!(monotone && prev < 0.5 * e0, "damped energy {prev} of {e0}");
        }
    }
}

#[test]
fn newmark_vibrates_a_single_mode_at_the_discrete_trapezoidal_frequency() {
    let m = BeamModel::new(BeamConfig::default()).unwrap();
    let (nm, dofs, beam) = (m.newmark(), m.dofs(), &m.structure().beam);
    let m_ff = free_matrix(beam, &beam.m);
    let md = modes(&free_matrix(beam, &beam.k), &m_ff).unwrap();
    let (w, phi) = (md.omega[0], md.shapes[0].clone());
    let n = phi.len();
    // Released from the mode shape at rest, with the consistent acceleration a₀ = −M⁻¹Kφ ≈ −ω²φ
    // (the states are full length, zero on the root dofs).
    let zero = vec![0.0; beam.dof_count()];
    let mut s = nm
        .initial_state(&dofs.expand(&phi).unwrap(), &zero, &zero)
        .unwrap();
    let mut mphi = vec![0.0; n];
    matvec(&m_ff, &phi, &mut mphi);
    // Modal coordinate q = φᵀ M u; its upward zero crossings, linearly interpolated.
    let dt = nm.dt();
    let (mut prev, mut crossings, mut leak) = (1.0f64, Vec::new(), 0.0f64);
    for k in 1..=2000 {
        nm.step(&mut s, &zero).unwrap();
        let u = dofs.reduce(&s.u).unwrap();
        let q: f64 = mphi.iter().zip(&u).map(|(x, y)| x * y).sum();
        let rest: f64 = u
            .iter()
            .zip(&phi)
            .map(|(u, p)| (u - q * p).abs())
            .fold(0.0, f64::max);
        leak = leak.max(rest / phi.iter().map(|p| p.abs()).fold(0.0, f64::max));
        if prev < 0.0 && q >= 0.0 {
            crossings.push(dt * ((k - 1) as f64 + prev / (prev - q)));
        }
        prev = q;
    }
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let discrete = std::f64::consts::PI * dt / (w * dt / 2.0).atan();
    let exact = std::f64::consts::TAU / w;
    println!("mode 1: {:.5} Hz; period exact {exact:.6} s, trapezoidal {discrete:.6} s (elongation {:.4} %, (w dt)^2/12 = {:.4} %), measured over {} cycles {measured:.8} s (discrete {discrete:.8} s); other modes stay below {leak:.1e}",
        w / std::f64::consts::TAU, 100.0 * (discrete / exact - 1.0), 100.0 * (w * dt).powi(2) / 12.0, crossings.len() - 1);
    // Linear interpolation of the crossings is accurate to O(ω²Δt²) of the ~1e-2 s step per crossing,
    // averaged over the cycles: 1e-4 relative.
    assert!(
        (measured / discrete - 1.0).abs() < 1e-4,
        "{measured} vs {discrete}"
    );
    // The other modes are excited only by the eigensolver's error in φ (the dense solver on a
    // problem with ω² from 3e3 to 1e12 rad²/s² gives φ to about 1e-7): they stay small.
    assert!(leak < 1e-5, "{leak}");
}

#[test]
fn box_beam_tip_deflection_converges_with_the_element_count() {
    let lift = PanelLoads {
        fz: vec![100.0; 144],
        ..PanelLoads::zeros(144)
    };
    let tip = |n: usize| {
        let mut m = BeamModel::new(BeamConfig {
            elements: n,
            ..Default::default()
        })
        .unwrap();
        m.initialize(&lift, &[]).unwrap();
        m.outputs().tip_dz
    };
    let t: Vec<f64> = [24, 48, 96, 192].iter().map(|&n| tip(n)).collect();
    let d: Vec<f64> = t.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    let rates: Vec<f64> = d.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    let (t40, t192) = (tip(40), t[3]);
    println!("tip_dz at 24/48/96/192 elements {t:.8?} m; observed orders {rates:.2?}; 40 elements {t40:.8} m, rel. diff to 192: {:.2e}", (t40 / t192 - 1.0).abs());
    assert!(rates.iter().all(|&r| r > 1.5), "{rates:?}");
    assert!((t40 / t192 - 1.0).abs() < 2e-3);
}

#[test]
fn element_mass_with_offset_gives_the_rigid_body_kinetic_energy() {
    // Rigid motion u(s) = t + ω × s e₁, θ = ω of an element with its mass on an offset axis:
    // uᵀ M u = ∫₀ᴸ μ |t + ω × (s e₁ + e)|² ds + L (I_p ω₁² + ρI₂ ω₂² + ρI₃ ω₃²), exact because
    // rigid motions lie in the element's interpolation.
    use fmu_beam::element::local_mass;
    let mut p = props(1e7);
    p.rotary_3 = 0.05;
    p.rotary_2 = 0.25;
    p.polar = 0.3;
    p.mass_offset = [0.07, -0.03];
    let l = 0.8;
    let m = local_mass(&p, l);
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let e = [0.0, p.mass_offset[0], p.mass_offset[1]];
    for (t, w) in [
        ([1.0, -0.5, 0.3], [0.2, -0.7, 0.4]),
        ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
        ([0.0, 0.0, 1.0], [0.0, 0.3, 0.0]),
    ] {
        let mut u = [0.0; 12];
        for (n, s) in [(0, 0.0), (1, l)] {
            let r = cross(w, [s, 0.0, 0.0]);
            for d in 0..3 {
                u[6 * n + d] = t[d] + r[d];
                u[6 * n + 3 + d] = w[d];
            }
        }
        let fe: f64 = (0..12)
            .map(|i| (0..12).map(|j| u[i] * m[i][j] * u[j]).sum::<f64>())
            .sum();
        let c = [0, 1, 2].map(|d| t[d] + cross(w, e)[d]);
        let dd = cross(w, [1.0, 0.0, 0.0]);
        let exact = p.mu * (l * dot(c, c) + l * l * dot(c, dd) + l.powi(3) / 3.0 * dot(dd, dd))
            + l * (p.polar * w[0] * w[0] + p.rotary_3 * w[1] * w[1] + p.rotary_2 * w[2] * w[2]);
        println!("rigid motion t {t:?}, w {w:?}: u^T M u {fe:.12}, exact {exact:.12}");
        assert!((fe - exact).abs() < 1e-12 * exact, "{fe} vs {exact}");
    }
}
