//! Shared helpers of the validation tests.
#![allow(dead_code)]

use fmu_aero::{AeroConfig, AeroSolver, GustConfig, GustProfile, Scheme, Start};

/// Flat (NACA 0012 camber line = chord line) rectangular wing of chord 1 m and aspect
/// ratio `ar` (full span ar m).
pub fn flat_rectangular(ar: f64) -> wing::Wing {
    wing::Wing {
        planform: wing::Planform {
            semi_span: 0.5 * ar,
            root_chord: 1.0,
            taper: 1.0,
            sweep_le_deg: 0.0,
            dihedral_deg: 0.0,
        },
        airfoil: wing::Section::parse("NACA 0012").expect("code"),
    }
}

/// Configuration on `wing` with no gust, V = 1 m/s, ρ = 1 kg/m³.
pub fn base(wing: wing::Wing, nc: usize, ns: usize) -> AeroConfig {
    AeroConfig {
        wing,
        nc,
        ns,
        v_inf: 1.0,
        alpha_deg: 0.0,
        rho: 1.0,
        dynamic_pressure_speed: None,
        gust: GustConfig {
            profile: GustProfile::OneMinusCosine,
            length: 1.0,
            peak: 0.0,
            onset: 0.0,
            ..GustConfig::default()
        },
        dt: 1.0 / nc as f64,
        row_length: None,
        scheme: Scheme::KATZ_PLOTKIN,
        wake_rows: 1,
        start: Start::SteadyWake,
        tangents: false,
    }
}

/// Steady lift slope dCL/dα [1/rad] at α → 0 with a wake 1000 chords long. The model gives
/// CL = K sin α cos² α for a flat wing (normal-force loads, chordwise onset V cos α), so
/// K = CL / (sin α cos² α) is the slope at α = 0 whatever α is used.
pub fn lift_slope(wing: wing::Wing, nc: usize, ns: usize) -> f64 {
    let mut cfg = base(wing, nc, ns);
    cfg.alpha_deg = 2.0;
    cfg.dt = 1000.0 * cfg.wing.planform.root_chord / cfg.v_inf;
    cfg.wake_rows = 1;
    let s = AeroSolver::new(cfg).expect("steady");
    let a = 2f64.to_radians();
    s.loads().cl / (a.sin() * a.cos() * a.cos())
}

/// Runs `cfg` with communication step `dt_comm` until `t_end`, returning (t, CL).
pub fn cl_history(cfg: AeroConfig, dt_comm: f64, t_end: f64) -> Vec<(f64, f64)> {
    let mut s = AeroSolver::new(cfg).expect("config");
    let mut out = vec![(s.time(), s.loads().cl)];
    while s.time() < t_end - 1e-9 {
        s.advance(dt_comm).expect("step");
        out.push((s.time(), s.loads().cl));
    }
    out
}

/// Linear interpolation of a (t, y) history at time t.
pub fn interp(h: &[(f64, f64)], t: f64) -> f64 {
    let k = h.partition_point(|p| p.0 < t).clamp(1, h.len() - 1);
    let (a, b) = (h[k - 1], h[k]);
    a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
}

/// Aspect ratio of the "2-D" wing of the indicial tests and its spanwise panel count
/// (cosine-clustered toward the tip, so the wide inboard strips are nearly two-dimensional).
pub const AR_2D: f64 = 1000.0;
/// Spanwise panels of the "2-D" wing.
pub const NS_2D: usize = 12;

/// R.T. Jones' approximation of Wagner's function, s = 2 U t / c (docs/design.md section 9).
pub fn wagner(s: f64) -> f64 {
    1.0 - 0.165 * (-0.0455 * s).exp() - 0.335 * (-0.3 * s).exp()
}

/// Lomax's exponential fit of Küssner's function, s in semichords (Lomax, *Structural
/// Loads Analysis for Commercial Transport Aircraft*, AIAA 1996, chapter 5; docs/design.md
/// section 9).
pub fn kussner(s: f64) -> f64 {
    1.0 - 0.236 * (-0.058 * s).exp() - 0.513 * (-0.364 * s).exp() - 0.171 * (-2.42 * s).exp()
}

/// Relative errors of CL/CL_ss after an impulsive start at α = 2° against Wagner's function
/// at s = 5, 7.5, …, 20, on the 2-D wing with `nc` chordwise panels, dt = c/(nc U).
pub fn wagner_errors(nc: usize, scheme: Scheme) -> Vec<(f64, f64)> {
    let k = lift_slope(flat_rectangular(AR_2D), nc, NS_2D);
    let mut cfg = base(flat_rectangular(AR_2D), nc, NS_2D);
    cfg.scheme = scheme;
    cfg.alpha_deg = 2.0;
    cfg.start = Start::Impulsive;
    cfg.wake_rows = (10.0 / cfg.dt).ceil() as usize + 10; // covers the run
    let a = 2f64.to_radians();
    let cl_ss = k * a.sin() * a.cos() * a.cos();
    let h = cl_history(cfg.clone(), cfg.dt, 10.0);
    [5.0, 7.5, 10.0, 12.5, 15.0, 17.5, 20.0]
        .iter()
        .map(|&s| (s, interp(&h, s / 2.0) / cl_ss / wagner(s) - 1.0))
        .collect()
}

/// Relative errors of CL/CL_ss in a sharp-edged gust against [`kussner`] at s = 5, 10,
/// 20, on the 2-D wing with `nc` chordwise panels, dt = c/(nc U).
pub fn kussner_errors(nc: usize, scheme: Scheme) -> Vec<(f64, f64)> {
    let k = lift_slope(flat_rectangular(AR_2D), nc, NS_2D);
    let mut cfg = base(flat_rectangular(AR_2D), nc, NS_2D);
    cfg.scheme = scheme;
    let w0 = 0.01;
    cfg.gust = GustConfig {
        profile: GustProfile::Step,
        length: 1.0,
        peak: w0,
        onset: 0.0,
        ..GustConfig::default()
    };
    cfg.wake_rows = (10.0 / cfg.dt).ceil() as usize + 10;
    let cl_ss = k * w0 / cfg.v_inf;
    let h = cl_history(cfg.clone(), cfg.dt, 10.0);
    [5.0, 10.0, 20.0]
        .iter()
        .map(|&s| (s, interp(&h, s / 2.0) / cl_ss / kussner(s) - 1.0))
        .collect()
}

/// Steady zero-lift angle \[deg\] of an untwisted AR 100 wing of `section` with `nc` x 24
/// panels: −2 CL(0) / (CL(2°) − CL(0)).
pub fn lattice_zero_lift_angle(section: &str, nc: usize, scheme: Scheme) -> f64 {
    let mut w = flat_rectangular(100.0);
    w.airfoil = wing::Section::parse(section).expect("section");
    let cl = |alpha: f64| {
        let mut cfg = base(w.clone(), nc, 24);
        cfg.scheme = scheme;
        cfg.alpha_deg = alpha;
        cfg.dt = 1000.0 / cfg.v_inf;
        AeroSolver::new(cfg).expect("steady").loads().cl
    };
    let (c0, c2) = (cl(0.0), cl(2.0));
    -2.0 * c0 / (c2 - c0)
}
