//! Consistency of the marching scheme: the gust-free steady start is a fixed point, the
//! optimised marching equals a literal Katz & Plotkin marching, and bad input is refused.

use faer::linalg::solvers::Solve;
use faer::Mat;
use fmu_aero::geometry::VortexLattice;
use fmu_aero::gust::Gust;
use fmu_aero::influence::bound_influence;
use fmu_aero::loads::{panel_loads, FlowState};
use fmu_aero::wake::FrozenWake;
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
    assert!(worst <= 1e-10 * scale, "{worst}");
}

/// Literal Katz & Plotkin marching: A Γ(n) = b0 + δb(n) − Σ_k C_k γ(n−1−k), γ(m) = PΓ(m),
/// with the steady wake (γ(m<0) = γ_0) or no wake (γ(m<0) = 0) before the start.
// The loops are the scheme's index notation written out (k wake row, p collocation point,
// j strip), which is the point of a literal reference.
#[allow(clippy::needless_range_loop)]
fn literal_march(cfg: &AeroConfig, steps: usize) -> Vec<Vec<f64>> {
    let lat = VortexLattice::new(&cfg.wing, cfg.nc, cfg.ns).unwrap();
    let (n, ns, w) = (lat.panel_count(), cfg.ns, cfg.wake_rows);
    let d = cfg.stream_direction();
    let a = bound_influence(&lat);
    let wake = FrozenWake::new(&lat, d, cfg.v_inf, cfg.dt, w, false);
    let blocks: Vec<Mat<f64>> = (0..w).map(|k| wake.block(k)).collect();
    let te = (cfg.nc - 1) * ns;
    let b0: Vec<f64> = (0..n)
        .map(|p| -cfg.v_inf * (d[0] * lat.normals[p][0] + d[2] * lat.normals[p][2]))
        .collect();
    // Initial state.
    let gamma0: Vec<f64> = match cfg.start {
        Start::SteadyWake => {
            let mut m = a.clone();
            for k in 0..w {
                for p in 0..n {
                    for j in 0..ns {
                        m[(p, te + j)] += blocks[k][(p, j)];
                    }
                }
            }
            let mut x = Mat::from_fn(n, 1, |p, _| b0[p]);
            m.partial_piv_lu().solve_in_place(x.as_mut());
            (0..n).map(|p| x[(p, 0)]).collect()
        }
        Start::Impulsive => {
            let mut x = Mat::from_fn(n, 1, |p, _| b0[p]);
            a.partial_piv_lu().solve_in_place(x.as_mut());
            (0..n).map(|p| x[(p, 0)]).collect()
        }
    };
    let before: Vec<f64> = match cfg.start {
        Start::SteadyWake => (0..ns).map(|j| gamma0[te + j]).collect(),
        Start::Impulsive => vec![0.0; ns],
    };
    let gust = Gust::new(&cfg.gust, cfg.v_inf, lat.x_le_root);
    let lu = a.partial_piv_lu();
    let mut hist: Vec<Vec<f64>> = vec![gamma0.clone()];
    for step in 1..=steps {
        let t = step as f64 * cfg.dt;
        let mut r = Mat::from_fn(n, 1, |p, _| {
            b0[p] - gust.velocity(lat.collocation[p][0], t) * lat.normals[p][2]
        });
        for k in 0..w {
            let m = step as i64 - 1 - k as i64;
            let g: Vec<f64> = if m >= 0 {
                (0..ns).map(|j| hist[m as usize][te + j]).collect()
            } else {
                before.clone()
            };
            for p in 0..n {
                for j in 0..ns {
                    r[(p, 0)] -= blocks[k][(p, j)] * g[j];
                }
            }
        }
        lu.solve_in_place(r.as_mut());
        hist.push((0..n).map(|p| r[(p, 0)]).collect());
    }
    hist
}

#[test]
fn optimised_marching_equals_the_literal_scheme() {
    for start in [Start::SteadyWake, Start::Impulsive] {
        // 45 steps with 12 wake rows: rows leave the wake; 1 and 3 internal steps per advance.
        for per in [1usize, 3] {
            let cfg = small(start);
            let steps = 45;
            let hist = literal_march(&cfg, steps);
            let lat = VortexLattice::new(&cfg.wing, cfg.nc, cfg.ns).unwrap();
            let gust = Gust::new(&cfg.gust, cfg.v_inf, lat.x_le_root);
            let mut s = AeroSolver::new(cfg.clone()).unwrap();
            let mut worst: f64 = 0.0;
            let scale = s.loads().fz.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for step in (per..=steps).step_by(per) {
                s.advance(per as f64 * cfg.dt).unwrap();
                assert_eq!(s.steps(), step);
                let t = step as f64 * cfg.dt;
                let w: Vec<f64> = (0..lat.panel_count())
                    .map(|p| gust.velocity(lat.collocation[p][0], t))
                    .collect();
                let st = FlowState {
                    rho: cfg.rho,
                    v_inf: cfg.v_inf,
                    q_speed: cfg.v_inf,
                    dir: cfg.stream_direction(),
                    dt: cfg.dt,
                    gamma: &hist[step],
                    gamma_prev: &hist[step - 1],
                    gust: &w,
                };
                let mut fz = vec![0.0; lat.panel_count()];
                let tot = panel_loads(&lat, &st, |k, f| fz[k] = f[2]);
                for (f, g) in fz.iter().zip(&s.loads().fz) {
                    worst = worst.max((f - g).abs() / scale);
                }
                worst = worst.max((tot.lift - s.loads().lift).abs() / tot.lift.abs());
            }
            println!("{start:?}, {per} steps per advance: optimised vs literal marching, max relative difference {worst:e}");
            assert!(worst < 1e-10, "{start:?}: {worst}");
        }
    }
}

#[test]
fn steady_start_is_the_fixed_point_of_the_finite_wake() {
    let cfg = small(Start::SteadyWake);
    let s = AeroSolver::new(cfg.clone()).unwrap();
    let lat = s.lattice();
    let (n, ns) = (lat.panel_count(), cfg.ns);
    let a = bound_influence(lat);
    let g = s.initial_circulation();
    let te = (cfg.nc - 1) * ns;
    let d = cfg.stream_direction();
    let mut worst: f64 = 0.0;
    for p in 0..n {
        let mut r = -cfg.v_inf * (d[0] * lat.normals[p][0] + d[2] * lat.normals[p][2]);
        for q in 0..n {
            r -= a[(p, q)] * g[q];
        }
        for k in 0..cfg.wake_rows {
            let b = s.wake().block(k);
            for j in 0..ns {
                r -= b[(p, j)] * g[te + j];
            }
        }
        worst = worst.max(r.abs());
    }
    println!("steady residual of A G + sum_k C_k P G - b0: {worst:e} m/s");
    assert!(worst < 1e-12 * cfg.v_inf, "{worst}");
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
