//! Forward-mode tangents of whole runs against central finite differences (docs/design.md
//! section 5: exact derivatives of the discrete solver with respect to V_inf, gust length
//! and gust peak).

use fmu_aero::{AeroConfig, AeroSolver, GustConvention, Loads, Start};

/// A small tapered, cambered wing at 3° in the nominal gust; wake shorter than the run.
fn small(start: Start) -> AeroConfig {
    AeroConfig {
        nc: 4,
        ns: 8,
        dt: 0.005,
        wake_rows: 40,
        alpha_deg: 3.0,
        start,
        ..AeroConfig::reference()
    }
}

/// The compared outputs: lift, root bending moment, CL, and three panel forces.
fn outputs(l: &Loads) -> Vec<f64> {
    vec![
        l.lift,
        l.root_bending_moment,
        l.cl,
        l.fz[0],
        l.fz[13],
        l.fx[5],
        l.fz[27],
        l.gust_velocity_root_le,
    ]
}

fn run(cfg: &AeroConfig) -> (Vec<Vec<f64>>, Vec<[Vec<f64>; 3]>) {
    let mut s = AeroSolver::new(cfg.clone()).unwrap();
    let (mut v, mut d) = (Vec::new(), Vec::new());
    for _ in 0..15 {
        s.advance(0.02).unwrap();
        v.push(outputs(s.loads()));
        if cfg.tangents {
            d.push([0, 1, 2].map(|k| outputs(s.tangent(k).unwrap())));
        }
    }
    (v, d)
}

fn check(start: Start, tweak: impl Fn(&mut AeroConfig)) {
    let mut cfg = small(start);
    tweak(&mut cfg);
    cfg.tangents = true;
    let (v_ad, d_ad) = run(&cfg);
    let mut plain = cfg.clone();
    plain.tangents = false;
    // Tangents on or off: the same values.
    let (v_plain, _) = run(&plain);
    for (a, b) in v_ad.iter().flatten().zip(v_plain.iter().flatten()) {
        assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
    }
    let names = ["V_inf", "gust_length", "gust_peak"];
    let steps = [1e-4, 1e-4, 1e-3];
    for k in 0..3 {
        let (mut up, mut dn) = (plain.clone(), plain.clone());
        let h = steps[k];
        match k {
            0 => {
                up.v_inf += h;
                dn.v_inf -= h;
            }
            1 => {
                up.gust.length += h;
                dn.gust.length -= h;
            }
            _ => {
                up.gust.peak += h;
                dn.gust.peak -= h;
            }
        }
        let (vu, vd) = (run(&up).0, run(&dn).0);
        let nout = vu[0].len();
        let mut worst: f64 = 0.0;
        for q in 0..nout {
            let fd: Vec<f64> = (0..vu.len())
                .map(|t| (vu[t][q] - vd[t][q]) / (2.0 * h))
                .collect();
            let scale = fd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if scale < 1e-9 {
                continue; // e.g. the gust velocity at the root LE after the gust has passed
            }
            for t in 0..fd.len() {
                let ad = d_ad[t][k][q];
                // Relative to the derivative itself where it is not ~0, else to its scale.
                let e = (ad - fd[t]).abs() / fd[t].abs().max(1e-2 * scale);
                worst = worst.max(e);
            }
        }
        println!(
            "{start:?}: d/d{}: max relative difference AD vs central FD (h = {h}) = {worst:e}",
            names[k]
        );
        assert!(worst < 1e-5, "{}: {worst}", names[k]);
    }
}

#[test]
fn tangents_match_central_differences_steady_start() {
    check(Start::SteadyWake, |_| {});
}

#[test]
fn tangents_match_central_differences_impulsive_start() {
    check(Start::Impulsive, |_| {});
}

/// The companion script's conventions: loads at the dynamic pressure of a fixed cruise speed
/// (so d/dV_inf also differentiates the factor (V_q/V_inf)²) and the full-amplitude gust.
#[test]
fn tangents_match_central_differences_with_the_script_conventions() {
    check(Start::SteadyWake, |c| {
        c.dynamic_pressure_speed = Some(61.25);
        c.gust.convention = GustConvention::Script;
    });
}

#[test]
fn tangents_off_gives_none() {
    let s = AeroSolver::new(small(Start::SteadyWake)).unwrap();
    assert!(s.tangent(0).is_none());
    let mut c = small(Start::SteadyWake);
    c.tangents = true;
    let s = AeroSolver::new(c).unwrap();
    assert!(s.tangent(2).is_some() && s.tangent(3).is_none());
}
