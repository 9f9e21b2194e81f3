//! Consistency of the marching scheme: the gust-free steady start is a fixed point, the
//! optimised marching equals a literal Katz & Plotkin marching written here from scratch, and
//! bad input is refused.
//!
//! The reference (`reference` below) shares only the lattice geometry with the crate (ring
//! corners, collocation points, normals, panel areas, tangents and lengths of
//! `VortexLattice`, docs/design.md section 5); the Biot-Savart law, the image rings, the
//! frozen wake, the 1-cos gust, the linear solves and the Bernoulli loads are written out
//! plainly below from Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed. (eqs. 10.115,
//! 12.24-12.25, 13.31-13.37), none of the crate's `bound_influence`, `FrozenWake`,
//! `panel_loads` or `Gust`.

// The loops are the scheme's index notation written out (k wake row, p collocation point,
// j strip, q ring), which is the point of a literal reference.
#![allow(clippy::needless_range_loop)]

use fmu_aero::geometry::VortexLattice;
use fmu_aero::{AeroConfig, AeroError, AeroSolver, GustProfile, Start};

/// A small version of the reference case (tapered, cambered wing).
fn small(start: Start) -> AeroConfig {
    AeroConfig {
        nc: 4,
        ns: 8,
        dt: 0.01,
        wake_rows: 12,
        start,
        alpha_deg: 3.0,
        ..AeroConfig::reference()
    }
}

#[test]
fn zero_gust_peak_keeps_the_steady_solution() {
    // Reference case itself, whole second, every communication point.
    let mut cfg = AeroConfig::reference();
    cfg.gust.peak = 0.0;
    let mut s = AeroSolver::new(cfg).unwrap();
    let l0 = s.loads().clone();
    let mut worst: f64 = 0.0;
    let scale = l0.fz.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for _ in 0..100 {
        s.advance(0.01).unwrap();
        let l = s.loads();
        for k in 0..l.fz.len() {
            worst = worst
                .max((l.fx[k] - l0.fx[k]).abs())
                .max((l.fy[k] - l0.fy[k]).abs())
                .max((l.fz[k] - l0.fz[k]).abs());
        }
        worst = worst.max((l.lift - l0.lift).abs() / l0.lift.abs().max(1.0));
    }
    println!("zero gust: max |F(t) - F(0)| = {worst:e} N (max |Fz| = {scale:.1} N)");
    // Measured exactly 0: the scheme marches deviations from the start, which stay zero.
    assert!(worst == 0.0 && scale > 0.0, "{worst}");
}

/// The independent reference: a plain unsteady vortex-lattice method on the crate's lattice
/// geometry (module docs).
mod reference {
    use fmu_aero::geometry::VortexLattice;
    use fmu_aero::{AeroConfig, GustConvention, GustProfile, Start};

    fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }

    fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }

    /// Velocity at p of a straight vortex segment a → b of unit circulation (K&P eq. 10.115),
    /// zero within 1e-8 of the segment length of its line (the cut-off of docs/design.md
    /// section 5).
    pub fn segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        let (r1, r2, r0) = (sub(p, a), sub(p, b), sub(b, a));
        let c = cross(r1, r2);
        let c2 = dot(c, c);
        if c2 <= (1e-8 * dot(r0, r0)).powi(2) {
            return [0.0; 3];
        }
        let k = dot(
            r0,
            [
                r1[0] / dot(r1, r1).sqrt() - r2[0] / dot(r2, r2).sqrt(),
                r1[1] / dot(r1, r1).sqrt() - r2[1] / dot(r2, r2).sqrt(),
                r1[2] / dot(r1, r1).sqrt() - r2[2] / dot(r2, r2).sqrt(),
            ],
        ) / (4.0 * std::f64::consts::PI * c2);
        [k * c[0], k * c[1], k * c[2]]
    }

    /// Normal velocity at (p, n) of the vortex ring with corners `c` (traversed in order) and
    /// of its image in the plane y = 0 (mirrored corners traversed the other way round).
    pub fn ring_and_image(p: [f64; 3], n: [f64; 3], c: [[f64; 3]; 4]) -> f64 {
        let m = |x: [f64; 3]| [x[0], -x[1], x[2]];
        let mut v = 0.0;
        for s in 0..4 {
            let (a, b) = (c[s], c[(s + 1) % 4]);
            v += dot(n, segment(p, a, b)) + dot(n, segment(p, m(b), m(a)));
        }
        v
    }

    /// Solves M x = r by Gaussian elimination with partial pivoting.
    pub fn solve(mut m: Vec<Vec<f64>>, mut r: Vec<f64>) -> Vec<f64> {
        let n = r.len();
        for col in 0..n {
            let piv = (col..n)
                .max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))
                .unwrap();
            m.swap(col, piv);
            r.swap(col, piv);
            for row in col + 1..n {
                let f = m[row][col] / m[col][col];
                for k in col..n {
                    m[row][k] -= f * m[col][k];
                }
                r[row] -= f * r[col];
            }
        }
        let mut x = vec![0.0; n];
        for row in (0..n).rev() {
            let s: f64 = (row + 1..n).map(|k| m[row][k] * x[k]).sum();
            x[row] = (r[row] - s) / m[row][row];
        }
        x
    }

    /// The influence matrices of the lattice: A (panel p, ring q) of the bound rings and
    /// C_k (panel p, strip j) of wake row k, whose ring spans Q_j + kΔd … Q_(j+1) + (k+1)Δd
    /// behind the trailing-edge ring nodes Q_j (Δ = V_inf Δt, d the stream direction).
    pub struct Influence {
        pub a: Vec<Vec<f64>>,
        pub c: Vec<Vec<Vec<f64>>>,
        pub d: [f64; 3],
    }

    impl Influence {
        pub fn new(lat: &VortexLattice, cfg: &AeroConfig) -> Self {
            let (nc, ns) = (lat.nc, lat.ns);
            let n = nc * ns;
            let alpha = cfg.alpha_deg.to_radians();
            let d = [alpha.cos(), 0.0, alpha.sin()];
            let node = |i: usize, j: usize| lat.ring_nodes[i * (ns + 1) + j];
            let a = (0..n)
                .map(|p| {
                    (0..n)
                        .map(|q| {
                            let (i, j) = (q / ns, q % ns);
                            let c = [
                                node(i, j),
                                node(i, j + 1),
                                node(i + 1, j + 1),
                                node(i + 1, j),
                            ];
                            ring_and_image(lat.collocation[p], lat.normals[p], c)
                        })
                        .collect()
                })
                .collect();
            let delta = cfg.v_inf * cfg.dt;
            let at = |j: usize, k: usize| {
                let q = node(nc, j);
                let s = k as f64 * delta;
                [q[0] + s * d[0], q[1] + s * d[1], q[2] + s * d[2]]
            };
            let c = (0..cfg.wake_rows)
                .map(|k| {
                    (0..n)
                        .map(|p| {
                            (0..ns)
                                .map(|j| {
                                    let c =
                                        [at(j, k), at(j + 1, k), at(j + 1, k + 1), at(j, k + 1)];
                                    ring_and_image(lat.collocation[p], lat.normals[p], c)
                                })
                                .collect()
                        })
                        .collect()
                })
                .collect();
            Influence { a, c, d }
        }
    }

    /// The 1-cos (or step) gust at x and t: ξ = V_inf (t − T0) − (x − x_LE,root),
    /// w = a Vp (1 − cos(2π ξ/l_g)) on 0 < ξ < l_g (a = ½ paper, 1 script), else 0.
    pub fn gust(cfg: &AeroConfig, x_le_root: f64, x: f64, t: f64) -> f64 {
        let g = &cfg.gust;
        let xi = cfg.v_inf * (t - g.onset) - (x - x_le_root);
        match g.profile {
            GustProfile::OneMinusCosine if xi > 0.0 && xi < g.length => {
                let a = match g.convention {
                    GustConvention::Paper => 0.5,
                    GustConvention::Script => 1.0,
                };
                a * g.peak * (1.0 - (2.0 * std::f64::consts::PI * xi / g.length).cos())
            }
            GustProfile::Step if xi > 0.0 => g.peak,
            _ => 0.0,
        }
    }

    /// The circulation history Γ(0..=steps) of the literal marching: at step n,
    /// A Γ(n) = −(V_inf d + w_g e_z)·n − Σ_k C_k γ(n−1−k), γ(m) the trailing-edge row of Γ(m);
    /// before the start the wake carries γ(Γ0) (steady wake, (A + Σ_k C_k P) Γ0 = b0) or
    /// nothing (impulsive start, A Γ0 = b0).
    pub fn march(
        lat: &VortexLattice,
        cfg: &AeroConfig,
        inf: &Influence,
        steps: usize,
    ) -> Vec<Vec<f64>> {
        let (n, ns) = (lat.nc * lat.ns, lat.ns);
        let te = (lat.nc - 1) * ns;
        let d = inf.d;
        let b0: Vec<f64> = (0..n)
            .map(|p| -cfg.v_inf * dot(d, lat.normals[p]))
            .collect();
        let gamma0 = match cfg.start {
            Start::SteadyWake => {
                let mut m = inf.a.clone();
                for p in 0..n {
                    for j in 0..ns {
                        m[p][te + j] += inf.c.iter().map(|ck| ck[p][j]).sum::<f64>();
                    }
                }
                solve(m, b0.clone())
            }
            Start::Impulsive => solve(inf.a.clone(), b0.clone()),
        };
        let before: Vec<f64> = match cfg.start {
            Start::SteadyWake => gamma0[te..te + ns].to_vec(),
            Start::Impulsive => vec![0.0; ns],
        };
        let mut hist = vec![gamma0];
        for step in 1..=steps {
            let t = step as f64 * cfg.dt;
            let mut r: Vec<f64> = (0..n)
                .map(|p| {
                    b0[p] - gust(cfg, lat.x_le_root, lat.collocation[p][0], t) * lat.normals[p][2]
                })
                .collect();
            for (k, ck) in inf.c.iter().enumerate() {
                let g = if step > k {
                    hist[step - 1 - k][te..te + ns].to_vec()
                } else {
                    before.clone()
                };
                for p in 0..n {
                    for j in 0..ns {
                        r[p] -= ck[p][j] * g[j];
                    }
                }
            }
            let x = solve(inf.a.clone(), r);
            hist.push(x);
        }
        hist
    }

    /// Panel normal forces F_z [N] and the lift [N] at time t from the unsteady Bernoulli
    /// equation (K&P eq. 13.37), Δp = ρ [(Q·τ_i)(Γ_ij − Γ_(i−1)j)/Δc plus
    /// (Q·τ_j)(Γ_ij − Γ_i(j−1))/Δb plus (Γ_ij − Γ_ij(t − Δt))/Δt] with Γ_(−1)j = 0,
    /// Γ_i(−1) = Γ_i0 and Q = V_inf d + w_g e_z; F = Δp ΔS n and L = Σ (F_z cos α − F_x sin α).
    pub fn loads(
        lat: &VortexLattice,
        cfg: &AeroConfig,
        d: [f64; 3],
        t: f64,
        g: &[f64],
        g_prev: &[f64],
    ) -> (Vec<f64>, f64) {
        let ns = lat.ns;
        let mut fz = vec![0.0; g.len()];
        let mut lift = 0.0;
        for k in 0..g.len() {
            let (i, j) = (k / ns, k % ns);
            let front = if i == 0 { 0.0 } else { g[k - ns] };
            let root = if j == 0 { g[k] } else { g[k - 1] };
            let w = gust(cfg, lat.x_le_root, lat.collocation[k][0], t);
            let q = [cfg.v_inf * d[0], cfg.v_inf * d[1], cfg.v_inf * d[2] + w];
            let dp = cfg.rho
                * (dot(q, lat.tau_chord[k]) * (g[k] - front) / lat.chord_len[k]
                    + dot(q, lat.tau_span[k]) * (g[k] - root) / lat.span_len[k]
                    + (g[k] - g_prev[k]) / cfg.dt);
            let f = dp * lat.area[k];
            let n = lat.normals[k];
            fz[k] = f * n[2];
            lift += f * n[2] * d[0] - f * n[0] * d[2];
        }
        (fz, lift)
    }
}

#[test]
fn optimised_marching_equals_the_literal_scheme() {
    for start in [Start::SteadyWake, Start::Impulsive] {
        let cfg = small(start);
        let lat = VortexLattice::new(&cfg.wing, cfg.nc, cfg.ns).unwrap();
        let inf = reference::Influence::new(&lat, &cfg);
        // 45 steps with 12 wake rows: rows leave the wake.
        let steps = 45;
        let hist = reference::march(&lat, &cfg, &inf, steps);
        // 1 and 3 internal steps per advance.
        for per in [1usize, 3] {
            let mut s = AeroSolver::new(cfg.clone()).unwrap();
            let mut worst: f64 = 0.0;
            let scale = s.loads().fz.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for step in (per..=steps).step_by(per) {
                s.advance(per as f64 * cfg.dt).unwrap();
                assert_eq!(s.steps(), step);
                let t = step as f64 * cfg.dt;
                let (fz, lift) =
                    reference::loads(&lat, &cfg, inf.d, t, &hist[step], &hist[step - 1]);
                for (f, g) in fz.iter().zip(&s.loads().fz) {
                    worst = worst.max((f - g).abs() / scale);
                }
                worst = worst.max((lift - s.loads().lift).abs() / lift.abs());
            }
            println!("{start:?}, {per} steps per advance: optimised vs literal marching, max relative difference {worst:e}");
            // Measured 1.7e-14 at most (round-off); bound about three times that.
            assert!(worst < 6e-14, "{start:?}: {worst}");
        }
        // The gust acts: the loads at the end differ from the start by far more than the
        // agreement above.
        let (f0, _) = reference::loads(&lat, &cfg, inf.d, 0.0, &hist[0], &hist[0]);
        let (f1, _) = reference::loads(
            &lat,
            &cfg,
            inf.d,
            steps as f64 * cfg.dt,
            &hist[steps],
            &hist[steps - 1],
        );
        let change = f0
            .iter()
            .zip(&f1)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let scale = f0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            change > 1e-3 * scale,
            "{start:?}: the gust changed nothing ({change:e})"
        );
    }
}

/// The solver's steady start Γ0 satisfies the steady equations of the finite wake,
/// (A + Σ_k C_k P) Γ0 = b0, with A and C_k from the independent reference.
#[test]
fn steady_start_is_the_fixed_point_of_the_finite_wake() {
    let cfg = small(Start::SteadyWake);
    let s = AeroSolver::new(cfg.clone()).unwrap();
    let lat = s.lattice();
    let inf = reference::Influence::new(lat, &cfg);
    let (n, ns) = (lat.panel_count(), cfg.ns);
    let g = s.initial_circulation();
    let te = (cfg.nc - 1) * ns;
    let d = inf.d;
    let mut worst: f64 = 0.0;
    for p in 0..n {
        let mut r = -cfg.v_inf * (d[0] * lat.normals[p][0] + d[2] * lat.normals[p][2]);
        for q in 0..n {
            r -= inf.a[p][q] * g[q];
        }
        for ck in &inf.c {
            for j in 0..ns {
                r -= ck[p][j] * g[te + j];
            }
        }
        worst = worst.max(r.abs());
    }
    println!("steady residual of A G + sum_k C_k P G - b0: {worst:e} m/s");
    // Measured 1.7e-14 m/s (round-off of two different summations); bound three times that.
    assert!(worst < 6e-14, "{worst}");
}

#[test]
fn communication_step_must_be_a_multiple_of_dt() {
    let mut s = AeroSolver::new(small(Start::SteadyWake)).unwrap();
    for bad in [0.015, 0.0, -0.01, f64::NAN] {
        let e = s.advance(bad).unwrap_err();
        assert!(matches!(e, AeroError::CommunicationStep { .. }), "{e}");
    }
    s.advance(0.03).unwrap();
    assert!((s.time() - 0.03).abs() < 1e-15);
}

/// A change to a valid configuration that should make it invalid.
type ConfigEdit = Box<dyn Fn(&mut AeroConfig)>;

#[test]
fn bad_parameters_are_refused_with_their_name() {
    let cases: Vec<(&str, ConfigEdit)> = vec![
        ("V_inf", Box::new(|c| c.v_inf = 0.0)),
        ("V_inf", Box::new(|c| c.v_inf = -3.0)),
        ("V_inf", Box::new(|c| c.v_inf = f64::NAN)),
        ("alpha_deg", Box::new(|c| c.alpha_deg = f64::INFINITY)),
        ("rho", Box::new(|c| c.rho = 0.0)),
        ("gust_length", Box::new(|c| c.gust.length = 0.0)),
        ("gust_length", Box::new(|c| c.gust.length = f64::NAN)),
        ("gust_peak", Box::new(|c| c.gust.peak = f64::NAN)),
        ("gust_onset", Box::new(|c| c.gust.onset = -1.0)),
        ("dt", Box::new(|c| c.dt = 0.0)),
        ("nc", Box::new(|c| c.nc = 0)),
        ("ns", Box::new(|c| c.ns = 0)),
        ("wake_rows", Box::new(|c| c.wake_rows = 0)),
        ("wake_rows", Box::new(|c| c.wake_rows = usize::MAX)),
        (
            "wing.semi_span",
            Box::new(|c| c.wing.planform.semi_span = -7.0),
        ),
        (
            "wing.root_chord",
            Box::new(|c| c.wing.planform.root_chord = f64::NAN),
        ),
        ("wing.taper", Box::new(|c| c.wing.planform.taper = 0.0)),
        (
            "wing.sweep_le_deg",
            Box::new(|c| c.wing.planform.sweep_le_deg = 90.0),
        ),
        (
            "wing.dihedral_deg",
            Box::new(|c| c.wing.planform.dihedral_deg = 60.0),
        ),
    ];
    for (name, f) in cases {
        let mut c = AeroConfig::reference();
        f(&mut c);
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains(name), "{name}: {e}");
        let e = AeroSolver::new(c).err().expect("refused").to_string();
        assert!(e.contains(name), "{name}: {e}");
    }
    // The step profile does not use the gust length but still refuses a bad one.
    let mut c = AeroConfig::reference();
    c.gust.profile = GustProfile::Step;
    c.gust.length = -1.0;
    assert!(AeroSolver::new(c)
        .err()
        .unwrap()
        .to_string()
        .contains("gust_length"));
}

#[test]
fn solver_can_move_between_threads() {
    // FMI instances may live on any thread (docs/design.md section 2: no global state).
    fn check<T: Send + Sync>() {}
    check::<AeroSolver>();
    let h = std::thread::spawn(|| {
        let mut s = AeroSolver::new(small(Start::SteadyWake)).unwrap();
        s.advance(0.02).unwrap();
        s.loads().lift
    });
    assert!(h.join().unwrap().is_finite());
}
